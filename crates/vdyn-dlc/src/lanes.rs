//! Load statistics in SIMD lanes: every lane its own channel, the arithmetic of
//! [`LoadStats::push`] lane by lane, so a lane's statistics are the bits of the scalar ones.

use vdyn_model::Real;

use crate::load::welford;
use crate::LoadStats;

/// The running statistics of one force channel in every lane of `R` (each lane its own
/// record): count, Welford mean and sum of squared deviations, extremes and lift-offs.
/// Taken out of a lane as a [`LoadStats`] ([`LaneLoad::take`]).
#[derive(Clone, Copy, Debug)]
pub struct LaneLoad<R> {
    n: R,
    mean: R,
    m2: R,
    min: R,
    max: R,
    liftoff: R,
}

impl<R: Real> Default for LaneLoad<R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<R: Real> LaneLoad<R> {
    /// No samples in any lane.
    pub fn new() -> Self {
        let zero = R::from(0.0);
        LaneLoad {
            n: zero,
            mean: zero,
            m2: zero,
            min: R::from(f64::INFINITY),
            max: R::from(f64::NEG_INFINITY),
            liftoff: zero,
        }
    }

    /// Add sample `f` in the lanes where `live` is 1 (the others, 0, keep theirs). A NaN
    /// sample counts as a lift-off here (not in [`LoadStats::push`]); its mean is NaN in both.
    #[inline(always)]
    pub fn push(&mut self, f: R, live: R) {
        let (zero, half) = (R::from(0.0), R::from(0.5));
        let n = self.n + live;
        let (mean, m2) = welford(n, self.mean, self.m2, f);
        self.mean = R::select_gt(live, half, mean, self.mean);
        self.m2 = R::select_gt(live, half, m2, self.m2);
        self.n = n;
        let min = R::select_gt(self.min, f, f, self.min);
        let max = R::select_gt(f, self.max, f, self.max);
        self.min = R::select_gt(live, half, min, self.min);
        self.max = R::select_gt(live, half, max, self.max);
        self.liftoff = self.liftoff + R::select_gt(f, zero, zero, live);
    }

    /// Samples in lane `i`.
    pub fn count(&self, i: usize) -> u64 {
        self.n.lane(i) as u64
    }

    /// Lane `i` without samples.
    pub fn clear(&mut self, i: usize) {
        let empty = Self::new();
        for (v, e) in [
            (&mut self.n, empty.n),
            (&mut self.mean, empty.mean),
            (&mut self.m2, empty.m2),
            (&mut self.min, empty.min),
            (&mut self.max, empty.max),
            (&mut self.liftoff, empty.liftoff),
        ] {
            v.set_lane(i, e.lane(i));
        }
    }

    /// Lane `i`'s statistics, against static load `f_static`; the lane starts again empty.
    pub fn take(&mut self, i: usize, f_static: f64) -> LoadStats {
        let s = LoadStats::from_parts(
            f_static,
            self.count(i),
            [self.mean, self.m2, self.min, self.max].map(|v| v.lane(i)),
            self.liftoff.lane(i) as u64,
        );
        self.clear(i);
        s
    }
}
