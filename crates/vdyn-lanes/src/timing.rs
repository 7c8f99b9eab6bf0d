//! Timing of lane calls, for benchmarks (`vdyn bench`, criterion, the scaling benchmark).

use std::time::Instant;

use vdyn_model::isa::{run, Isa, LaneTask};
use vdyn_model::{ModelAbi, Real};

use crate::runner::lane_fns;

/// `calls` derivative calls of `model` in the lanes of `isa` at a slightly perturbed state
/// `x0` with kernel values `values` (every lane its own state); returns the time per lane
/// of one call, s. Buffers of the wrong size give NaN.
pub fn lane_call(model: &ModelAbi, isa: Isa, values: &[f64], x0: &[f64], calls: u64) -> f64 {
    if values.len() != model.n_values || x0.len() != model.n_state {
        return f64::NAN;
    }
    let (isa, fns) = lane_fns(model, isa);
    run(
        isa,
        Calls {
            model,
            fns,
            values,
            x0,
            calls,
        },
    )
}

struct Calls<'a> {
    model: &'a ModelAbi,
    fns: vdyn_model::abi::LaneFns,
    values: &'a [f64],
    x0: &'a [f64],
    calls: u64,
}

impl LaneTask for Calls<'_> {
    type Output = f64;

    #[inline(always)]
    fn run<R: Real>(self) -> f64 {
        if R::LANES != self.fns.lanes {
            return f64::NAN;
        }
        let v: Vec<R> = self.values.iter().map(|&w| R::from(w)).collect();
        let x: Vec<R> = (self.x0.iter().enumerate())
            .map(|(i, b)| R::from_fn(|l| b + 1e-6 * (i + l) as f64))
            .collect();
        let u = vec![R::from(1e-3); self.model.n_input()];
        let mut dx = x.clone();
        let t = R::from(0.0);
        let start = Instant::now();
        for _ in 0..self.calls {
            let x = std::hint::black_box(&x);
            // SAFETY: `R` is the lane type of `self.fns` (checked above; the dispatch chose
            // the table's instruction set); the buffers are `Vec<R>` of the model's sizes.
            unsafe {
                (self.fns.derivatives)(
                    (&t as *const R).cast(),
                    x.as_ptr().cast(),
                    u.as_ptr().cast(),
                    v.as_ptr().cast(),
                    dx.as_mut_ptr().cast(),
                    core::ptr::null_mut(),
                );
            }
            std::hint::black_box(&mut dx);
        }
        start.elapsed().as_secs_f64() / (self.calls.max(1) as f64 * R::LANES as f64)
    }
}
