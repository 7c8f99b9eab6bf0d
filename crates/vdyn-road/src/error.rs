//! Errors from building road specifications, profiles and road inputs.

use core::fmt;

/// Why a road specification, profile or road input is invalid.
#[derive(Clone, Debug, PartialEq)]
pub enum RoadError {
    /// A parameter is NaN or infinite.
    NotFinite {
        /// Parameter name.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A parameter that must be positive is zero or negative.
    NotPositive {
        /// Parameter name.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// The frequency band is empty: `n_min >= n_max`.
    EmptyBand {
        /// Lower band limit, cycles/m.
        n_min: f64,
        /// Upper band limit, cycles/m.
        n_max: f64,
    },
    /// The road is shorter than the longest wavelength of the band, `1/n_min`.
    TooShort {
        /// Requested length, m.
        length_m: f64,
        /// Required minimum, m.
        min_m: f64,
    },
    /// The sample spacing does not resolve `n_max` (it must be at most `1/(2·n_max)`).
    SpacingTooCoarse {
        /// Requested spacing, m.
        dx: f64,
        /// Largest allowed spacing, m.
        max_dx: f64,
    },
    /// The profile would need more samples than [`crate::MAX_SAMPLES`].
    TooManySamples {
        /// Samples the specification needs.
        samples: f64,
    },
    /// Two lists that must have one entry per road channel differ in length.
    LengthMismatch {
        /// What the lists are.
        what: &'static str,
        /// First length.
        left: usize,
        /// Second length.
        right: usize,
    },
    /// A profile's height and slope sample lists differ in length or are empty.
    BadSamples {
        /// Number of heights.
        heights: usize,
        /// Number of slopes.
        slopes: usize,
    },
}

impl fmt::Display for RoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RoadError::NotFinite { field, value } => {
                write!(f, "road parameter `{field}` must be finite, got {value}")
            }
            RoadError::NotPositive { field, value } => {
                write!(f, "road parameter `{field}` must be positive, got {value}")
            }
            RoadError::EmptyBand { n_min, n_max } => write!(
                f,
                "empty frequency band: n_min = {n_min} cycles/m must be below n_max = {n_max} cycles/m"
            ),
            RoadError::TooShort { length_m, min_m } => write!(
                f,
                "road length {length_m} m is shorter than the longest wavelength 1/n_min = {min_m} m"
            ),
            RoadError::SpacingTooCoarse { dx, max_dx } => write!(
                f,
                "sample spacing dx = {dx} m does not resolve n_max: it must be at most 1/(2·n_max) = {max_dx} m"
            ),
            RoadError::TooManySamples { samples } => write!(
                f,
                "profile would need {samples:.3e} samples, more than the limit {}",
                crate::MAX_SAMPLES
            ),
            RoadError::LengthMismatch { what, left, right } => {
                write!(f, "{what}: lengths differ ({left} vs {right})")
            }
            RoadError::BadSamples { heights, slopes } => write!(
                f,
                "profile needs equally many (and at least one) heights and slopes, got {heights} and {slopes}"
            ),
        }
    }
}

impl std::error::Error for RoadError {}

/// `Ok(v)` when `v` is finite, else [`RoadError::NotFinite`].
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, RoadError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(RoadError::NotFinite { field, value })
    }
}

/// `Ok(v)` when `v` is finite and positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, RoadError> {
    if finite(field, value)? > 0.0 {
        Ok(value)
    } else {
        Err(RoadError::NotPositive { field, value })
    }
}
