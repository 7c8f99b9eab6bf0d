//! Streaming statistics of one force channel (Welford's algorithm).

use crate::DlcError;

/// Running statistics of the total tire force of one wheel or axle, against its static load.
///
/// Mean and variance are updated by Welford's method (stable for forces of ~10⁵ N with
/// fluctuations of ~10² N). Variances are population variances (÷n): the DLC is a time
/// average over the record (paper Eq. 23), and so `dlc_rms = dlc` exactly when the mean
/// equals the static load. A NaN sample makes the mean and spread NaN (failures stay
/// visible); min and max ignore it. Queries on an empty accumulator return NaN.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadStats {
    f_static: f64,
    n: u64,
    mean: f64,
    m2: f64,
    min: f64,
    max: f64,
    liftoff: u64,
}

impl LoadStats {
    /// An empty accumulator for a channel with static load `f_static` (N, positive).
    pub fn new(f_static: f64) -> Result<Self, DlcError> {
        if !(f_static.is_finite() && f_static > 0.0) {
            return Err(DlcError::BadStaticLoad(f_static));
        }
        let mut s = LoadStats {
            f_static,
            n: 0,
            mean: 0.0,
            m2: 0.0,
            min: 0.0,
            max: 0.0,
            liftoff: 0,
        };
        s.clear();
        Ok(s)
    }

    /// Forget all samples; keep the static load.
    pub fn clear(&mut self) {
        *self = LoadStats {
            f_static: self.f_static,
            n: 0,
            mean: 0.0,
            m2: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            liftoff: 0,
        };
    }

    /// Add one force sample, N.
    #[inline]
    pub fn push(&mut self, f: f64) {
        self.n += 1;
        (self.mean, self.m2) = welford(self.n as f64, self.mean, self.m2, f);
        self.min = self.min.min(f);
        self.max = self.max.max(f);
        self.liftoff += u64::from(f <= 0.0);
    }

    /// Combine with statistics of another stretch of the same channel (Chan et al.).
    pub fn merge(&mut self, o: &LoadStats) -> Result<(), DlcError> {
        if o.f_static != self.f_static {
            return Err(DlcError::StaticLoadMismatch {
                left: self.f_static,
                right: o.f_static,
            });
        }
        if o.n == 0 {
            return Ok(());
        }
        let n = self.n + o.n;
        let d = o.mean - self.mean;
        let (na, nb) = (self.n as f64, o.n as f64);
        self.mean += d * nb / n as f64;
        self.m2 += o.m2 + d * d * na * nb / n as f64;
        self.n = n;
        self.min = self.min.min(o.min);
        self.max = self.max.max(o.max);
        self.liftoff += o.liftoff;
        Ok(())
    }

    /// Static load, N.
    pub fn f_static(&self) -> f64 {
        self.f_static
    }

    /// Number of samples.
    pub fn count(&self) -> u64 {
        self.n
    }

    /// Mean force, N.
    pub fn mean(&self) -> f64 {
        self.or_nan(self.mean)
    }

    /// Population variance of the force, N².
    pub fn variance(&self) -> f64 {
        self.or_nan(self.m2 / self.n as f64)
    }

    /// Standard deviation of the force, N.
    pub fn std(&self) -> f64 {
        self.variance().sqrt()
    }

    /// RMS of the dynamic load `F − F_static`, N: `√(variance + (mean − F_static)²)`.
    pub fn rms_dynamic(&self) -> f64 {
        let bias = self.mean() - self.f_static;
        (self.variance() + bias * bias).sqrt()
    }

    /// Smallest force, N.
    pub fn min(&self) -> f64 {
        self.or_nan(self.min)
    }

    /// Largest force, N.
    pub fn max(&self) -> f64 {
        self.or_nan(self.max)
    }

    /// Fraction of samples with force ≤ 0 (wheel off the road).
    pub fn liftoff_fraction(&self) -> f64 {
        self.or_nan(self.liftoff as f64 / self.n as f64)
    }

    /// Dynamic load coefficient `std(F)/F_static` (Sweatman, Cebon): the one to report.
    pub fn dlc(&self) -> f64 {
        self.std() / self.f_static
    }

    /// The paper's form `rms(F − F_static)/F_static` (Eqs 22–23). Equals [`dlc`](Self::dlc)
    /// while the mean force is the static load; larger when it is not (e.g. with lift-off).
    pub fn dlc_rms(&self) -> f64 {
        self.rms_dynamic() / self.f_static
    }

    /// The statistics of samples accumulated elsewhere ([`crate::LaneLoad`]): `n` samples
    /// with mean `mean`, sum of squared deviations `m2`, extremes `min`, `max` and `liftoff`
    /// of them ≤ 0.
    pub(crate) fn from_parts(
        f_static: f64,
        n: u64,
        [mean, m2, min, max]: [f64; 4],
        liftoff: u64,
    ) -> Self {
        LoadStats {
            f_static,
            n,
            mean,
            m2,
            min,
            max,
            liftoff,
        }
    }

    fn or_nan(&self, v: f64) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            v
        }
    }
}

/// One Welford step: the mean and the sum of squared deviations after the `n`-th sample `f`
/// (`n` counted with it), from those before. The one formula of the scalar and the lane
/// statistics.
#[inline(always)]
pub(crate) fn welford<R: vdyn_model::Real>(n: R, mean: R, m2: R, f: R) -> (R, R) {
    let d = f - mean;
    let mean = mean + d / n;
    (mean, m2 + d * (f - mean))
}
