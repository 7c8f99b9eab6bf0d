//! Every lane type computes, lane by lane, the bits of the portable one-lane reference, and
//! the scalar `f64` kernel to rounding: for every shipped model, on random states and road
//! inputs, with a different parameter set in every lane. All through the kernel ABI (the
//! entry points the study runs), whose scalar entry points equal the `Model` trait's bit for
//! bit.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vdyn_kernels::with_model;
use vdyn_lanes::eval::{evaluate, Point};
use vdyn_lanes::Isa;
use vdyn_model::abi::value_words;
use vdyn_model::{LaneModel, Vector};

/// One random evaluation point per lane: parameters, state, input.
struct Case<M: LaneModel> {
    params: Vec<M::Params>,
    states: Vec<M::State>,
    inputs: Vec<M::Input>,
}

impl<M: LaneModel> Case<M> {
    fn points(&self) -> Vec<Point<'_>> {
        (0..self.states.len())
            .map(|i| Point {
                values: value_words::<M>(&self.params[i]),
                x: self.states[i].as_ref(),
                u: self.inputs[i].as_ref(),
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

/// Scalar `f64` results of every point, through the `Model` trait; the ABI's scalar entry
/// points must give the same bits.
fn scalar<M: LaneModel>(c: &Case<M>) -> Vec<Vec<f64>> {
    let abi = M::abi();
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
            let (mut dx_abi, mut y_abi) = (M::State::zeros(), M::Output::zeros());
            let v = value_words::<M>(&c.params[i]);
            let (x, u) = (c.states[i].as_ref(), c.inputs[i].as_ref());
            abi.derivatives_outputs(0.0, x, u, v, dx_abi.as_mut(), y_abi.as_mut())
                .unwrap_or_else(|e| panic!("{e}"));
            let bits = |v: &[f64]| v.iter().map(|c| c.to_bits()).collect::<Vec<_>>();
            assert_eq!(
                bits(dx.as_ref()),
                bits(dx_abi.as_ref()),
                "{}: ABI dx",
                M::NAME
            );
            assert_eq!(bits(y.as_ref()), bits(y_abi.as_ref()), "{}: ABI y", M::NAME);
            let mut d = M::State::zeros();
            abi.derivatives(0.0, x, u, v, d.as_mut())
                .unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(
                bits(d.as_ref()),
                bits(dx.as_ref()),
                "{}: ABI derivatives",
                M::NAME
            );
            let mut o = M::Output::zeros();
            abi.outputs(0.0, x, u, v, o.as_mut())
                .unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(
                bits(o.as_ref()),
                bits(y.as_ref()),
                "{}: ABI outputs",
                M::NAME
            );
            let e = abi.energy(x, u, v).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(
                e.to_bits(),
                M::energy(&c.states[i], &c.inputs[i], &c.params[i]).to_bits()
            );
            dx.as_ref().iter().chain(y.as_ref()).copied().collect()
        })
        .collect()
}

/// Results of every point with the lane type of `isa`.
fn lanes<M: LaneModel>(c: &Case<M>, isa: Isa) -> Vec<Vec<f64>> {
    let got = evaluate(M::abi(), isa, 0.0, &c.points()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(got.len(), c.states.len());
    got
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

/// Loads, stores and lane masks of every lane type: what they read and write, lane by lane.
struct Primitives<'a>(&'a [f64]);

impl vdyn_lanes::LaneTask for Primitives<'_> {
    type Output = (usize, Vec<f64>, Vec<f64>, u32, u32);

    #[inline(always)]
    fn run<R: vdyn_model::Real>(self) -> Self::Output {
        let n = R::LANES;
        let full = R::load(self.0);
        // A short slice: the lanes past its end are 0.
        let short = R::load(&self.0[..n - 1]);
        let mut out = vec![-1.0; n + 1];
        full.store(&mut out);
        let mut part = vec![-1.0; n - 1];
        short.store(&mut part);
        part.push(short.lane(n - 1));
        let gt = R::gt_mask(full, R::from(0.5));
        let nan = R::gt_mask(R::from(f64::NAN), full) | R::gt_mask(full, R::from(f64::NAN));
        (n, out, part, gt, nan)
    }
}

#[test]
fn loads_stores_and_masks_are_the_lanes_of_every_instruction_set() {
    let values = [0.25, 1.5, -3.0, f64::NAN, 0.5, 7.0, 0.75, -0.0, 9.0];
    for isa in Isa::ALL.into_iter().filter(|i| i.available()) {
        let (n, out, part, gt, nan) = vdyn_lanes::run(isa, Primitives(&values));
        assert_eq!(n, isa.lanes(), "{isa:?}");
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let mut expected = values[..n].to_vec();
        expected.push(-1.0);
        assert_eq!(bits(&out), bits(&expected), "{isa:?}: store of a load");
        let mut expected = values[..n - 1].to_vec();
        expected.push(0.0);
        assert_eq!(bits(&part), bits(&expected), "{isa:?}: a short load");
        let want = (0..n).fold(0, |m, i| m | (u32::from(values[i] > 0.5) << i));
        assert_eq!(gt, want, "{isa:?}: greater than 0.5");
        assert_eq!(nan, 0, "{isa:?}: no lane compares greater with NaN");
    }
}
