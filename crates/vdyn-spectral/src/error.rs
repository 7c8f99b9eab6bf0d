//! Why a spectral computation failed.

/// Why a spectral computation failed: each names what to look at.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SpectralError {
    /// The model's static equilibrium is not finite.
    #[error("model `{0}` has no finite static equilibrium")]
    NoEquilibrium(&'static str),
    /// The linearised model is not finite (a kernel call failed or overflowed).
    #[error("the linearised model `{model}` is not finite at its equilibrium ({what})")]
    NotFinite {
        /// The model.
        model: &'static str,
        /// Which matrix or quantity.
        what: String,
    },
    /// The response is not finite (the linearised model is unstable or undamped in the band).
    #[error("the response of `{model}` at {speed_mps} m/s is not finite: {what}")]
    Response {
        /// The model.
        model: &'static str,
        /// The speed, m/s.
        speed_mps: f64,
        /// What was not finite.
        what: String,
    },
    /// The statistical linearisation did not reach its fixed point.
    #[error("the statistical linearisation of `{model}` did not converge in {iterations} iterations at {speed_mps} m/s (state `{state}`: rms {last} after {previous})")]
    NoFixedPoint {
        /// The model.
        model: &'static str,
        /// The speed, m/s.
        speed_mps: f64,
        /// The state whose rms moved most in the last iteration.
        state: String,
        /// Iterations done.
        iterations: usize,
        /// Its rms before the last iteration.
        previous: f64,
        /// Its rms after.
        last: f64,
    },
    /// The road cannot be sampled as specified.
    #[error(transparent)]
    Road(#[from] vdyn_road::RoadError),
    /// A speed that is not positive and finite.
    #[error("the speed must be positive and finite, got {0} m/s")]
    Speed(f64),
}
