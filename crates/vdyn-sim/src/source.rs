//! Road excitations: anything that fills a model input `[heights, rates]` at a time.
//!
//! The simulation core ([`crate::simulate()`]) takes any [`RoadSource`]: the ISO 8608 road of a
//! study ([`vdyn_road::RoadInput`]), a single sinusoid (the known-answer test) or a cosine
//! bump (the paper's validation, Section 4).

use core::f64::consts::TAU;

use vdyn_model::ParamSet;
use vdyn_road::RoadInput;

use crate::error::ConfigError;
use crate::values::{non_negative, positive};

/// A road excitation of a vehicle at constant speed.
pub trait RoadSource: Send + Sync {
    /// Number of road channels.
    fn channels(&self) -> usize;
    /// Write `[h_0.., ḣ_0..]` at time `t` into `u` (length `2·channels()`). Must not
    /// allocate: it runs every integrator stage.
    fn fill(&self, t: f64, u: &mut [f64]);
}

impl RoadSource for RoadInput {
    fn channels(&self) -> usize {
        RoadInput::channels(self)
    }

    #[inline]
    fn fill(&self, t: f64, u: &mut [f64]) {
        RoadInput::fill(self, t, u)
    }
}

/// The road channel offsets of the model of `p` (m behind the front axle's contact point).
pub fn model_offsets(p: &ParamSet) -> Vec<f64> {
    let model = p.model();
    let mut off = vec![0.0; model.n_road];
    // A parameter set's values have its model's size, and `off` is sized here.
    let sized = model.road_offsets(p.values(), &mut off).is_ok();
    debug_assert!(sized);
    off
}

/// Fill `u` from a profile `h(x)`, `dh/dx(x)` read at `x_i = v·t − offsets[i]`.
#[inline]
fn fill_profile(
    speed: f64,
    offsets: &[f64],
    t: f64,
    u: &mut [f64],
    eval: impl Fn(f64) -> (f64, f64),
) {
    let n = offsets.len();
    if u.len() != 2 * n {
        u.fill(f64::NAN);
        return;
    }
    let (h, r) = u.split_at_mut(n);
    for ((h, r), &off) in h.iter_mut().zip(r.iter_mut()).zip(offsets) {
        let (hx, sx) = eval(speed * t - off);
        *h = hx;
        *r = speed * sx;
    }
}

/// One sinusoid under every wheel: `h(x) = A·sin(2πx/λ)`, each channel delayed by its offset.
#[derive(Clone, Debug)]
pub struct Sinusoid {
    amplitude: f64,
    wavenumber: f64,
    speed: f64,
    offsets: Vec<f64>,
}

impl Sinusoid {
    /// Amplitude `A` (m), wavelength `λ` (m), speed (m/s), channel offsets (m).
    pub fn new(
        amplitude_m: f64,
        wavelength_m: f64,
        speed_mps: f64,
        offsets: Vec<f64>,
    ) -> Result<Self, ConfigError> {
        non_negative("sinusoid amplitude (m)", amplitude_m)?;
        positive("sinusoid wavelength (m)", wavelength_m)?;
        positive("speed (m/s)", speed_mps)?;
        Ok(Sinusoid {
            amplitude: amplitude_m,
            wavenumber: TAU / wavelength_m,
            speed: speed_mps,
            offsets,
        })
    }

    /// Temporal frequency of the excitation, Hz.
    pub fn frequency_hz(&self) -> f64 {
        self.speed * self.wavenumber / TAU
    }
}

impl RoadSource for Sinusoid {
    fn channels(&self) -> usize {
        self.offsets.len()
    }

    #[inline]
    fn fill(&self, t: f64, u: &mut [f64]) {
        let (a, k) = (self.amplitude, self.wavenumber);
        fill_profile(self.speed, &self.offsets, t, u, |x| {
            let (s, c) = (k * x).sin_cos();
            (a * s, a * k * c)
        });
    }
}

/// A cosine bump under every wheel (both sides): `h = H/2·(1 − cos(2π(x − x₀)/ℓ))` for
/// `x₀ ≤ x ≤ x₀ + ℓ`, zero elsewhere; height `H`, length `ℓ`. Height and slope are
/// continuous.
#[derive(Clone, Debug)]
pub struct CosineBump {
    height: f64,
    length: f64,
    start: f64,
    speed: f64,
    offsets: Vec<f64>,
}

impl CosineBump {
    /// Height `H` (m), length `ℓ` (m), start `x₀` (m, in the road frame in which the front
    /// contact point is at `x = v·t`), speed (m/s), channel offsets (m).
    pub fn new(
        height_m: f64,
        length_m: f64,
        start_m: f64,
        speed_mps: f64,
        offsets: Vec<f64>,
    ) -> Result<Self, ConfigError> {
        non_negative("bump height (m)", height_m)?;
        positive("bump length (m)", length_m)?;
        positive("speed (m/s)", speed_mps)?;
        if !start_m.is_finite() {
            return Err(ConfigError::NotPositive {
                what: "bump start (m, finite)",
                value: start_m,
            });
        }
        Ok(CosineBump {
            height: height_m,
            length: length_m,
            start: start_m,
            speed: speed_mps,
            offsets,
        })
    }
}

impl RoadSource for CosineBump {
    fn channels(&self) -> usize {
        self.offsets.len()
    }

    #[inline]
    fn fill(&self, t: f64, u: &mut [f64]) {
        let (hh, l, x0) = (self.height, self.length, self.start);
        fill_profile(self.speed, &self.offsets, t, u, |x| {
            let s = x - x0;
            if (0.0..=l).contains(&s) {
                let (sn, cs) = (TAU * s / l).sin_cos();
                (0.5 * hh * (1.0 - cs), 0.5 * hh * TAU / l * sn)
            } else {
                (0.0, 0.0)
            }
        });
    }
}
