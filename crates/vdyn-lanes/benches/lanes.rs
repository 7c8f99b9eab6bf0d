//! One derivative call per shipped model: scalar `f64`, and per lane on every instruction
//! set this CPU has (`ns` per lane = time of one lane call / lanes).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use vdyn_kernels::with_model;
use vdyn_lanes::timing::lane_call;
use vdyn_lanes::Isa;
use vdyn_model::abi::value_words;
use vdyn_model::{LaneModel, Model, Vector};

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
            let p = M::default_params();
            let (values, x0) = (value_words::<M>(&p), M::equilibrium(&p));
            b.iter_custom(|iters| {
                let per_lane = lane_call(M::abi(), isa, values, x0.as_ref(), iters);
                std::time::Duration::from_secs_f64(per_lane * iters as f64)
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
