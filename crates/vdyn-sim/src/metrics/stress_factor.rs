//! The dynamic road stress factor of each axle: Eisenmann's `φ = 1 + 6s² + 3s⁴` of its DLC
//! `s`.
//!
//! Eisenmann (1975, "Dynamic wheel load fluctuations — road stress", Strasse und Autobahn
//! 26(4)) took the fourth-power law's damage ratio `E[(F/F_static)⁴]` for normally
//! distributed wheel loads, which depends on the coefficient of variation alone (Cebon
//! 1999, Section 9.3). It is reported beside the measured [`super::fourth_power`] ratio: where
//! the two differ, the force distribution is not Gaussian (lift-off, stops, a dominant
//! sinusoid).

use super::{gaussian_fourth_moment, Measure, Metric, Scope};

/// The metric.
pub(super) const METRIC: Metric = Metric {
    name: "stress_factor",
    unit: "1",
    description: "dynamic road stress factor 1 + 6 s^2 + 3 s^4 of the DLC s: the fourth-power \
                  ratio of Gaussian forces (Eisenmann 1975; Cebon 1999)",
    scope: Scope::Axle,
    measure: Measure::Gaussian,
    gaussian: Some(gaussian_fourth_moment),
    bytes_per_sample: 0.0,
};
