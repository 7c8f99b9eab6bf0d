//! One fused derivatives-and-outputs evaluation of a model at many points, in lanes: what
//! tests compare kernels with (every lane type against the portable reference, one kernel
//! against another).

use vdyn_model::abi::{LaneFns, SizeMismatch};
use vdyn_model::isa::{run, Isa, LaneTask};
use vdyn_model::{ModelAbi, Real};

use crate::runner::lane_fns;

/// One evaluation point: kernel values, state and input.
#[derive(Clone, Copy, Debug)]
pub struct Point<'a> {
    /// Kernel values (`n_values`).
    pub values: &'a [f64],
    /// State (`n_state`).
    pub x: &'a [f64],
    /// Input (`n_input`).
    pub u: &'a [f64],
}

/// `[dx, y]` of `model` at every point at time `t`, in the lanes of `isa` (or of the
/// instruction set [`lane_fns`] falls back to), as many points per call as the lanes hold.
pub fn evaluate(
    model: &ModelAbi,
    isa: Isa,
    t: f64,
    points: &[Point<'_>],
) -> Result<Vec<Vec<f64>>, SizeMismatch> {
    let check = SizeMismatch::check;
    for p in points {
        check("values", p.values.len(), model.n_values)?;
        check("x", p.x.len(), model.n_state)?;
        check("u", p.u.len(), model.n_input())?;
    }
    let (isa, fns) = lane_fns(model, isa);
    let mut out = Vec::with_capacity(points.len());
    for chunk in points.chunks(fns.lanes) {
        out.extend(run(
            isa,
            Eval {
                model,
                fns,
                t,
                points: chunk,
            },
        ));
    }
    Ok(out)
}

struct Eval<'a> {
    model: &'a ModelAbi,
    fns: LaneFns,
    t: f64,
    points: &'a [Point<'a>],
}

impl LaneTask for Eval<'_> {
    type Output = Vec<Vec<f64>>;

    #[inline(always)]
    fn run<R: Real>(self) -> Vec<Vec<f64>> {
        if R::LANES != self.fns.lanes || self.points.is_empty() {
            return Vec::new();
        }
        let m = self.model;
        let last = self.points.len() - 1;
        // Lanes beyond the points repeat the last one.
        let point = |i: usize| &self.points[i.min(last)];
        fn gather<'p, R: Real>(n: usize, point: impl Fn(usize) -> &'p [f64]) -> Vec<R> {
            (0..n).map(|c| R::from_fn(|i| point(i)[c])).collect()
        }
        let v: Vec<R> = gather(m.n_values, |i| point(i).values);
        let x: Vec<R> = gather(m.n_state, |i| point(i).x);
        let u: Vec<R> = gather(m.n_input(), |i| point(i).u);
        let (mut dx, mut y) = (
            vec![R::from(0.0); m.n_state],
            vec![R::from(0.0); m.n_output],
        );
        let t = R::from(self.t);
        // SAFETY: `R` is the lane type of `self.fns` (checked above; the dispatch chose the
        // table's instruction set); every buffer is a `Vec<R>` of the model's size.
        unsafe {
            (self.fns.derivatives_outputs)(
                (&t as *const R).cast(),
                x.as_ptr().cast(),
                u.as_ptr().cast(),
                v.as_ptr().cast(),
                dx.as_mut_ptr().cast(),
                y.as_mut_ptr().cast(),
            );
        }
        (0..self.points.len())
            .map(|i| dx.iter().chain(&y).map(|c| c.lane(i)).collect())
            .collect()
    }
}
