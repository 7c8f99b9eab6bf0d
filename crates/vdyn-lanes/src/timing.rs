//! Timing of lane calls, for benchmarks (`vdyn bench`, criterion, the scaling benchmark).

use std::time::Instant;

use vdyn_model::{Array, LaneModel, Real};

use crate::dispatch::{run, Isa, LaneTask};

/// `calls` derivative calls in the lanes of `isa` at a slightly perturbed equilibrium of
/// `params` (every lane its own state); returns the time per lane of one call, s.
pub fn lane_call<M: LaneModel>(isa: Isa, params: &M::Params, calls: u64) -> f64 {
    run(isa, Calls::<M> { params, calls })
}

struct Calls<'a, M: LaneModel> {
    params: &'a M::Params,
    calls: u64,
}

impl<M: LaneModel> LaneTask for Calls<'_, M> {
    type Output = f64;

    #[inline(always)]
    fn run<R: Real>(self) -> f64 {
        let v = M::gather::<R>(&[M::values(self.params)]);
        let eq = M::equilibrium(self.params);
        let mut x = M::StateOf::<R>::splat(R::from(0.0));
        for (i, (a, b)) in x.as_mut().iter_mut().zip(eq.as_ref()).enumerate() {
            *a = R::from_fn(|l| b + 1e-6 * (i + l) as f64);
        }
        let u = M::InputOf::<R>::splat(R::from(1e-3));
        let mut dx = x;
        let start = Instant::now();
        for _ in 0..self.calls {
            M::derivatives_in(R::from(0.0), std::hint::black_box(&x), &u, &v, &mut dx);
            std::hint::black_box(&mut dx);
        }
        start.elapsed().as_secs_f64() / (self.calls.max(1) as f64 * R::LANES as f64)
    }
}
