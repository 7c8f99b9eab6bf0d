//! Tolerances and step-size control settings of the adaptive integrator.

use crate::IntegrateError;

/// Settings of [`crate::DormandPrince45`]. Defaults follow Hairer's `DOPRI5`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Relative tolerance, 0 to 1 (default 1e-6).
    pub rtol: f64,
    /// Absolute tolerance, in the state's units; must be positive (default 1e-9: well
    /// below the µm and µm/s that matter for vehicle states).
    pub atol: f64,
    /// Largest step, s (default unbounded). Bound it when the right-hand side has features
    /// shorter than the natural step, e.g. a sampled road at high speed.
    pub h_max: f64,
    /// First step, s; `None` (default) chooses it from the right-hand side (Hairer's
    /// algorithm).
    pub h_init: Option<f64>,
    /// Safety factor on the predicted step (default 0.9).
    pub safety: f64,
    /// Smallest step change factor per step (default 0.2).
    pub fac_min: f64,
    /// Largest step change factor per step (default 10).
    pub fac_max: f64,
    /// PI-control exponent β on the previous error (default 0.04; 0 gives the standard
    /// controller `h·(1/err)^(1/5)`).
    pub beta: f64,
    /// Most steps (accepted plus rejected) one `advance_to` call may take (default 10⁷).
    pub max_steps: u64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rtol: 1e-6,
            atol: 1e-9,
            h_max: f64::INFINITY,
            h_init: None,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            beta: 0.04,
            max_steps: 10_000_000,
        }
    }
}

impl Options {
    /// Defaults with the given tolerances.
    pub fn with_tolerances(rtol: f64, atol: f64) -> Self {
        Options {
            rtol,
            atol,
            ..Options::default()
        }
    }

    /// Check every setting.
    pub fn validate(&self) -> Result<(), IntegrateError> {
        let bad = |name, value| Err(IntegrateError::InvalidOption { name, value });
        let ok = |v: f64, lo: f64, hi: f64| v.is_finite() && v >= lo && v <= hi;
        if !ok(self.rtol, 0.0, 1.0) {
            return bad("rtol", self.rtol);
        }
        if !(ok(self.atol, 0.0, f64::MAX) && self.atol > 0.0) {
            return bad("atol", self.atol);
        }
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return bad("h_max", self.h_max);
        }
        if let Some(h) = self.h_init {
            if !(h.is_finite() && h > 0.0) {
                return bad("h_init", h);
            }
        }
        if !(ok(self.safety, 0.0, 1.0) && self.safety > 0.0) {
            return bad("safety", self.safety);
        }
        if !(ok(self.fac_min, 0.0, 1.0) && self.fac_min > 0.0) {
            return bad("fac_min", self.fac_min);
        }
        if !ok(self.fac_max, 1.0, 1e6) {
            return bad("fac_max", self.fac_max);
        }
        if !ok(self.beta, 0.0, 0.19) {
            return bad("beta", self.beta);
        }
        if self.max_steps == 0 {
            return bad("max_steps", 0.0);
        }
        Ok(())
    }
}
