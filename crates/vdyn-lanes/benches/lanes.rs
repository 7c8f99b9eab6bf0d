//! One derivative call per shipped model: scalar `f64`, and per lane on every instruction
//! set this CPU has (`ns` per lane = time of one lane call / lanes).

use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use vdyn_kernels::with_model;
use vdyn_lanes::{run, Isa, LaneTask};
use vdyn_model::{Array, LaneModel, Model, Real, Vector};

/// `iters` lane calls at a slightly perturbed equilibrium; returns the time taken.
struct Calls<M: LaneModel> {
    params: M::Params,
    iters: u64,
}

impl<M: LaneModel> LaneTask for Calls<M> {
    type Output = Duration;

    #[inline(always)]
    fn run<R: Real>(self) -> Duration {
        let v = M::gather::<R>(&[M::values(&self.params)]);
        let eq = M::equilibrium(&self.params);
        let mut x = M::StateOf::<R>::splat(R::from(0.0));
        for (i, (a, b)) in x.as_mut().iter_mut().zip(eq.as_ref()).enumerate() {
            *a = R::from_fn(|l| b + 1e-4 * (i + l) as f64);
        }
        let u = M::InputOf::<R>::splat(R::from(1e-3));
        let mut dx = x;
        let start = Instant::now();
        for _ in 0..self.iters {
            M::derivatives_in(R::from(0.0), std::hint::black_box(&x), &u, &v, &mut dx);
            std::hint::black_box(&mut dx);
        }
        start.elapsed() / R::LANES as u32
    }
}

fn scalar<M: Model>(c: &mut Criterion) {
    let p = M::default_params();
    let x = M::equilibrium(&p);
    let u = M::Input::zeros();
    let mut dx = M::State::zeros();
    c.bench_function(&format!("{}/derivatives/scalar", M::NAME), |b| {
        b.iter(|| M::derivatives(0.0, std::hint::black_box(&x), &u, &p, &mut dx))
    });
}

fn lanes<M: LaneModel>(c: &mut Criterion) {
    let mut g = c.benchmark_group(format!("{}/derivatives/per-lane", M::NAME));
    for isa in Isa::ALL.into_iter().filter(|i| i.available()) {
        g.bench_function(BenchmarkId::from_parameter(isa.name()), |b| {
            b.iter_custom(|iters| {
                run(
                    isa,
                    Calls::<M> {
                        params: M::default_params(),
                        iters,
                    },
                )
            })
        });
    }
    g.finish();
}

fn all(c: &mut Criterion) {
    for name in vdyn_kernels::MODEL_NAMES {
        with_model!(name, |M| {
            scalar::<M>(c);
            lanes::<M>(c)
        });
    }
}

criterion_group!(benches, all);
criterion_main!(benches);
