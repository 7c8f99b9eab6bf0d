//! Every lane type computes, lane by lane, the bits of the portable one-lane reference, and
//! the scalar `f64` kernel to rounding: for every shipped model, on random states and road
//! inputs, with a different parameter set in every lane.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vdyn_kernels::with_model;
use vdyn_lanes::{run, Isa, LaneTask};
use vdyn_model::{Array, LaneModel, Real, Vector};

/// One random evaluation point per lane: parameters, state, input.
struct Case<M: LaneModel> {
    params: Vec<M::Params>,
    states: Vec<M::State>,
    inputs: Vec<M::Input>,
}

/// `[dx, y]` of every lane, evaluated with the lane type of the dispatch.
struct Eval<'a, M: LaneModel>(&'a Case<M>, usize);

impl<M: LaneModel> LaneTask for Eval<'_, M> {
    type Output = Vec<Vec<f64>>;

    #[inline(always)]
    fn run<R: Real>(self) -> Vec<Vec<f64>> {
        let (case, start) = (self.0, self.1);
        let lanes = |i: usize| (start + i).min(case.states.len() - 1);
        let values: Vec<&M::Values<f64>> = (0..R::LANES)
            .map(|i| M::values(&case.params[lanes(i)]))
            .collect();
        let v = M::gather::<R>(&values);
        let mut x = M::StateOf::<R>::splat(R::from(0.0));
        for (k, c) in x.as_mut().iter_mut().enumerate() {
            *c = R::from_fn(|i| case.states[lanes(i)].as_ref()[k]);
        }
        let mut u = M::InputOf::<R>::splat(R::from(0.0));
        for (k, c) in u.as_mut().iter_mut().enumerate() {
            *c = R::from_fn(|i| case.inputs[lanes(i)].as_ref()[k]);
        }
        let (mut dx, mut y) = (x, M::OutputOf::<R>::splat(R::from(0.0)));
        M::derivatives_outputs_in(R::from(0.0), &x, &u, &v, &mut dx, &mut y);
        (0..R::LANES)
            .map(|i| {
                dx.as_ref()
                    .iter()
                    .chain(y.as_ref())
                    .map(|c| c.lane(i))
                    .collect()
            })
            .collect()
    }
}

fn case<M: LaneModel>(n: usize, seed: u64) -> Case<M> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let settable: Vec<_> = M::param_info().iter().filter(|p| !p.derived).collect();
    let mut params = Vec::new();
    while params.len() < n {
        let mut p = M::default_params();
        // Three parameters scaled by up to ±5 % (a set without statics is drawn again).
        let ok = (0..3).all(|_| {
            let info = settable[rng.gen_range(0..settable.len())];
            let v = M::get_param(&p, info.name).unwrap_or(0.0);
            M::set_param(&mut p, info.name, v * rng.gen_range(0.95..1.05)).is_ok()
        });
        if ok {
            params.push(p);
        }
    }
    let states = params
        .iter()
        .map(|p| {
            let mut x = M::equilibrium(p);
            for (k, c) in x.as_mut().iter_mut().enumerate() {
                let scale = if k < M::N_COORD { 0.01 } else { 0.2 };
                *c += scale * rng.gen_range(-1.0..1.0);
            }
            x
        })
        .collect();
    let inputs = (0..n)
        .map(|_| {
            let mut u = M::Input::zeros();
            for (k, c) in u.as_mut().iter_mut().enumerate() {
                let scale = if k < M::N_ROAD { 0.02 } else { 0.3 };
                *c = scale * rng.gen_range(-1.0..1.0);
            }
            u
        })
        .collect();
    Case {
        params,
        states,
        inputs,
    }
}

/// Scalar `f64` results of every point.
fn scalar<M: LaneModel>(c: &Case<M>) -> Vec<Vec<f64>> {
    (0..c.states.len())
        .map(|i| {
            let (mut dx, mut y) = (M::State::zeros(), M::Output::zeros());
            M::derivatives_outputs(
                0.0,
                &c.states[i],
                &c.inputs[i],
                &c.params[i],
                &mut dx,
                &mut y,
            );
            dx.as_ref().iter().chain(y.as_ref()).copied().collect()
        })
        .collect()
}

/// Results of every point with the lane type of `isa`.
fn lanes<M: LaneModel>(c: &Case<M>, isa: Isa) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    let mut start = 0;
    while start < c.states.len() {
        let batch = run(isa, Eval(c, start));
        let take = isa.lanes().min(c.states.len() - start);
        out.extend(batch.into_iter().take(take));
        start += take;
    }
    out
}

fn check<M: LaneModel>() {
    let n = 64;
    let c = case::<M>(n, 7);
    let reference = lanes(&c, Isa::Single);
    for isa in Isa::ALL.into_iter().filter(|i| i.available()) {
        let got = lanes(&c, isa);
        for (i, (a, b)) in got.iter().zip(&reference).enumerate() {
            for (k, (x, y)) in a.iter().zip(b).enumerate() {
                assert!(
                    x.to_bits() == y.to_bits(),
                    "{} on {}: point {i}, component {k}: {x:e} vs reference {y:e}",
                    M::NAME,
                    isa.name()
                );
            }
        }
    }
    // Against the scalar kernel (libm functions, unfused products): rounding only. The scale
    // of a component is its largest magnitude over the points.
    let s = scalar(&c);
    let width = s[0].len();
    for k in 0..width {
        let scale = s.iter().map(|r| r[k].abs()).fold(1e-300, f64::max);
        for (i, (a, b)) in reference.iter().zip(&s).enumerate() {
            let err = (a[k] - b[k]).abs() / scale;
            assert!(
                err < 1e-9,
                "{}: point {i}, component {k}: lanes {:e} vs scalar {:e} (relative to the component's scale {scale:e}: {err:e})",
                M::NAME,
                a[k],
                b[k]
            );
        }
    }
}

#[test]
fn every_lane_type_equals_the_reference_bit_for_bit_and_the_scalar_kernel_to_rounding() {
    for name in vdyn_kernels::MODEL_NAMES {
        with_model!(name, |M| check::<M>());
    }
}
