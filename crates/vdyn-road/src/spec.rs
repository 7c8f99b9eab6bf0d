//! What road to generate: class, band, length, spacing, seed and track model.

use crate::error::{finite, positive, RoadError};
use crate::RoadClass;

/// Default lower band limit, cycles/m (100 m wavelength; ISO 8608 asks for at least 0.011).
pub const DEFAULT_N_MIN: f64 = 0.01;
/// Default upper band limit, cycles/m (0.1 m wavelength; ISO 8608 asks for at least 2.83,
/// and wheel hop at 20 km/h sits near 2.3).
pub const DEFAULT_N_MAX: f64 = 10.0;
/// Default road length, m.
pub const DEFAULT_LENGTH_M: f64 = 2000.0;
/// Default largest sample spacing, m.
pub const DEFAULT_DX: f64 = 0.05;
/// Largest number of samples per track a specification may need (2^24: 268 MB per track).
pub const MAX_SAMPLES: usize = 1 << 24;

/// How the right track relates to the left one.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum TrackModel {
    /// Right track = left track (the most likely reading of the source paper, which shows no
    /// roll results). Axle and wheel DLC then coincide.
    #[default]
    Identical,
    /// Right track drawn independently (its own phase stream), same PSD.
    Independent,
    /// Partially coherent tracks of an isotropic road, wheel paths `track_width_m` apart:
    /// per frequency, `c_R = γ·c_L + √(1-γ²)·c_indep` with
    /// `γ(n) = 2πnB·K1(2πnB)` (see [`crate::isotropic_coherence`]).
    Isotropic {
        /// Lateral distance between the wheel paths, m.
        track_width_m: f64,
    },
}

/// A random road: ISO 8608 class, frequency band, length, sampling, seed and track model.
///
/// Defaults ([`RoadSpec::new`]): length 2000 m, band 0.01–10 cycles/m, `dx` 0.05 m,
/// identical tracks. The profile is the sinusoid sum
/// `h(x) = Σ_i √(2·Gd(n_i)·Δn)·cos(2π n_i x + φ_i)`, `n_i = i·Δn`, `Δn = 1/L`, over every
/// `i` with `n_min ≤ n_i ≤ n_max`; it is exactly periodic with period `L`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoadSpec {
    /// Roughness class.
    pub class: RoadClass,
    /// Road length `L`, m; also the period of the profile. Must be at least `1/n_min`.
    pub length_m: f64,
    /// Lower band limit, cycles/m.
    pub n_min: f64,
    /// Upper band limit, cycles/m.
    pub n_max: f64,
    /// Largest sample spacing, m; must be at most `1/(2·n_max)`. The spacing used is
    /// `L/N` with `N` the smallest power of two that makes it no larger than this and that
    /// puts `n_max` below the Nyquist frequency (see [`Sampling`]).
    pub dx: f64,
    /// Seed of the phase streams (`ChaCha8Rng::seed_from_u64`).
    pub seed: u64,
    /// How the right track relates to the left.
    pub tracks: TrackModel,
}

/// The discretisation a valid [`RoadSpec`] leads to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampling {
    /// Index of the first frequency, `n_i = i·Δn`.
    pub i_min: usize,
    /// Index of the last frequency (inclusive).
    pub i_max: usize,
    /// Frequency step `Δn = 1/L`, cycles/m.
    pub dn: f64,
    /// Samples per track `N` (a power of two, `N > 2·i_max`).
    pub samples: usize,
    /// Sample spacing used, `L/N`, m.
    pub dx: f64,
}

impl RoadSpec {
    /// A specification with the documented defaults for `class` and `seed`.
    pub fn new(class: RoadClass, seed: u64) -> Self {
        RoadSpec {
            class,
            length_m: DEFAULT_LENGTH_M,
            n_min: DEFAULT_N_MIN,
            n_max: DEFAULT_N_MAX,
            dx: DEFAULT_DX,
            seed,
            tracks: TrackModel::Identical,
        }
    }

    /// Check the specification and compute its [`Sampling`].
    pub fn sampling(&self) -> Result<Sampling, RoadError> {
        let length = positive("length_m", self.length_m)?;
        let n_min = positive("n_min", self.n_min)?;
        let n_max = positive("n_max", self.n_max)?;
        let dx = positive("dx", self.dx)?;
        if let TrackModel::Isotropic { track_width_m } = self.tracks {
            if finite("track_width_m", track_width_m)? < 0.0 {
                return Err(RoadError::NotPositive {
                    field: "track_width_m",
                    value: track_width_m,
                });
            }
        }
        if n_min >= n_max {
            return Err(RoadError::EmptyBand { n_min, n_max });
        }
        let min_m = 1.0 / n_min;
        if length < min_m * (1.0 - 1e-12) {
            return Err(RoadError::TooShort {
                length_m: length,
                min_m,
            });
        }
        let max_dx = 0.5 / n_max;
        if dx > max_dx {
            return Err(RoadError::SpacingTooCoarse { dx, max_dx });
        }
        // Slack of 1e-9 cycles per road length absorbs rounding in n·L at the band edges.
        let i_min = (n_min * length - 1e-9).ceil().max(1.0);
        let i_max = (n_max * length + 1e-9).floor();
        let needed = (length / dx).ceil().max(2.0 * i_max + 1.0);
        if needed > MAX_SAMPLES as f64 {
            return Err(RoadError::TooManySamples { samples: needed });
        }
        if i_max < i_min {
            return Err(RoadError::EmptyBand { n_min, n_max });
        }
        let samples = (needed as usize).next_power_of_two();
        Ok(Sampling {
            i_min: i_min as usize,
            i_max: i_max as usize,
            dn: 1.0 / length,
            samples,
            dx: length / samples as f64,
        })
    }
}
