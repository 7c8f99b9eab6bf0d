//! The slowest decaying mode of a model: how long a transient must be discarded.

use vdyn_model::ModelAbi;

use crate::error::ConfigError;
use crate::params::{build_params, Override};

/// The mode with the longest decay time `1/(ζω) = −1/Re λ`.
#[derive(Clone, Debug, PartialEq)]
pub struct Decay {
    /// Model name.
    pub model: String,
    /// Decay time constant, s (infinite for an undamped or unstable mode).
    pub tau_s: f64,
    /// Its natural frequency, Hz.
    pub natural_hz: f64,
    /// Its damping ratio.
    pub damping_ratio: f64,
    /// Its dominant coordinates.
    pub dominant: String,
}

/// The slowest decaying mode of `M` with `overrides` applied, at its static equilibrium;
/// `None` if the modal analysis fails.
pub fn slowest(
    model: &'static ModelAbi,
    overrides: &[Override],
) -> Result<Option<Decay>, ConfigError> {
    let p = build_params(model, overrides)?;
    let Ok(modes) = vdyn_analysis::modes(&p) else {
        return Ok(None);
    };
    Ok(modes
        .iter()
        .map(|m| {
            let sigma = -m.eigenvalue.re;
            let tau = if sigma > 0.0 {
                1.0 / sigma
            } else {
                f64::INFINITY
            };
            (tau, m)
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(tau_s, m)| Decay {
            model: model.name.to_string(),
            tau_s,
            natural_hz: m.natural_hz,
            damping_ratio: m.damping_ratio,
            dominant: m.dominant(0.1),
        }))
}
