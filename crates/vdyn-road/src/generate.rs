//! Synthesis of the sinusoid sum by one inverse FFT per track.
//!
//! On the grid `x_k = k·L/N` the sum `h(x_k) = Σ_i a_i cos(2π i k/N + φ_i)` is an inverse
//! DFT, and so is its slope. Both come out of one complex transform: with the track's
//! phasors `c_i = a_i e^{iφ_i}`, put `(1 − 2πn_i)·c_i/2` in bin `i` and
//! `(1 + 2πn_i)·conj(c_i)/2` in bin `N − i`; the real part of the inverse transform is the
//! height and the imaginary part the slope. Cost: `O(N log N)`, a few ms for 2 km.

use core::f64::consts::TAU;

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::fft::{fft, Direction};
use crate::spec::{RoadSpec, Sampling, TrackModel};
use crate::{gd, isotropic_coherence, Profile, RoadError};

/// Both tracks of a generated road.
#[derive(Clone, Debug, PartialEq)]
pub struct Road {
    /// Left wheel path.
    pub left: Profile,
    /// Right wheel path.
    pub right: Profile,
}

/// Phase stream of the left track (and the only one for identical tracks).
pub const LEFT_STREAM: u64 = 0;
/// Phase stream of the right track's independent part.
pub const RIGHT_STREAM: u64 = 1;

impl RoadSpec {
    /// Generate both tracks.
    ///
    /// Random numbers: `ChaCha8Rng::seed_from_u64(seed)` with `set_stream(0)` for the left
    /// track and `set_stream(1)` for the right track's independent part (independent and
    /// isotropic models). Each stream gives one phase per frequency, in increasing order of
    /// `i`: `φ_i = 2π·(next_u64() >> 11)·2⁻⁵³ ∈ [0, 2π)`. With `libm` twiddles and no
    /// platform math the profile is bit-identical on every platform.
    pub fn generate(&self) -> Result<Road, RoadError> {
        let s = self.sampling()?;
        let gd_n0 = self.class.gd_n0();
        let amplitudes: Vec<f64> = (s.i_min..=s.i_max)
            .map(|i| (2.0 * gd(gd_n0, i as f64 * s.dn) * s.dn).sqrt())
            .collect();
        let left = phasors(&amplitudes, phases(self.seed, LEFT_STREAM));
        let right = match self.tracks {
            TrackModel::Identical => None,
            TrackModel::Independent => Some(phasors(&amplitudes, phases(self.seed, RIGHT_STREAM))),
            TrackModel::Isotropic { track_width_m } => {
                let indep = phasors(&amplitudes, phases(self.seed, RIGHT_STREAM));
                Some(
                    left.iter()
                        .zip(indep)
                        .enumerate()
                        .map(|(j, (l, r))| {
                            let g = isotropic_coherence((s.i_min + j) as f64 * s.dn, track_width_m);
                            let q = (1.0 - g * g).max(0.0).sqrt();
                            [g * l[0] + q * r[0], g * l[1] + q * r[1]]
                        })
                        .collect(),
                )
            }
        };
        let left = synthesize(&s, &left);
        let right = match right {
            None => left.clone(),
            Some(c) => synthesize(&s, &c),
        };
        Ok(Road { left, right })
    }
}

/// The phase stream `stream` of `seed`: `φ = 2π·u`, `u` uniform on `[0, 1)` with 53 bits.
fn phases(seed: u64, stream: u64) -> impl Iterator<Item = f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    core::iter::repeat_with(move || {
        TAU * ((rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64))
    })
}

/// Phasors `a_i e^{iφ_i}`.
fn phasors(amplitudes: &[f64], phases: impl Iterator<Item = f64>) -> Vec<[f64; 2]> {
    amplitudes
        .iter()
        .zip(phases)
        .map(|(&a, phi)| {
            let (s, c) = libm::sincos(phi);
            [a * c, a * s]
        })
        .collect()
}

/// Height and slope samples of the sum with phasors `c` (frequency `i_min + j` at index `j`).
fn synthesize(s: &Sampling, c: &[[f64; 2]]) -> Profile {
    let n = s.samples;
    let mut bins = vec![[0.0, 0.0]; n];
    for (j, c) in c.iter().enumerate() {
        let i = s.i_min + j;
        let w = TAU * (i as f64 * s.dn);
        let (lo, hi) = (0.5 * (1.0 - w), 0.5 * (1.0 + w));
        // `Sampling` guarantees 0 < i < N/2, so both bins exist and are distinct.
        if let Some(b) = bins.get_mut(i) {
            *b = [lo * c[0], lo * c[1]];
        }
        if let Some(b) = bins.get_mut(n - i) {
            *b = [hi * c[0], -hi * c[1]];
        }
    }
    // `samples` is a power of two by construction, so the transform always runs.
    fft(&mut bins, Direction::Inverse);
    Profile::from_pairs(0.0, s.dx, bins)
}
