//! Welch estimates of one-sided (cross-)spectral densities, to check profiles against
//! their target PSD and coherence.

use crate::fft::{fft, Direction};

/// One-sided spectral densities of two equally sampled signals, by Welch's method.
#[derive(Clone, Debug, PartialEq)]
pub struct CrossSpectrum {
    /// Frequencies `j/(M·dx)`, `j = 1..M/2` (cycles per unit of `dx`).
    pub freq: Vec<f64>,
    /// One-sided PSD of the first signal (units² per cycle/unit).
    pub gaa: Vec<f64>,
    /// One-sided PSD of the second signal.
    pub gbb: Vec<f64>,
    /// Real part of the one-sided cross-spectrum (co-spectrum).
    pub gab_re: Vec<f64>,
}

/// Welch estimate of the one-sided PSD of `x` sampled at spacing `dx`: Hann-windowed
/// segments of `segment` samples (a power of two, at least 4) with 50 % overlap.
/// Returns `(frequencies, psd)`, or `None` when `segment` is invalid or longer than `x`.
///
/// Normalised so that `Σ psd·Δf` is the mean square of `x` (for a sinusoid of amplitude
/// `a` resolved by the segment: `a²/2`).
pub fn welch(x: &[f64], dx: f64, segment: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    cross_welch(x, x, dx, segment).map(|s| (s.freq, s.gaa))
}

/// Welch estimate of the PSDs and co-spectrum of `a` and `b` (same length); see [`welch`].
pub fn cross_welch(a: &[f64], b: &[f64], dx: f64, segment: usize) -> Option<CrossSpectrum> {
    let m = segment;
    if !m.is_power_of_two()
        || m < 4
        || a.len() != b.len()
        || a.len() < m
        || !(dx.is_finite() && dx > 0.0)
    {
        return None;
    }
    let window: Vec<f64> = (0..m)
        .map(|k| 0.5 - 0.5 * (core::f64::consts::TAU * k as f64 / m as f64).cos())
        .collect();
    let w2: f64 = window.iter().map(|w| w * w).sum();
    let half = m / 2;
    let mut out = CrossSpectrum {
        freq: (1..half).map(|j| j as f64 / (m as f64 * dx)).collect(),
        gaa: vec![0.0; half - 1],
        gbb: vec![0.0; half - 1],
        gab_re: vec![0.0; half - 1],
    };
    let mut buf = vec![[0.0, 0.0]; m];
    let mut segments = 0usize;
    let mut start = 0;
    while start + m <= a.len() {
        // Two real signals in one complex transform: z = a + i·b.
        for (k, z) in buf.iter_mut().enumerate() {
            *z = [a[start + k] * window[k], b[start + k] * window[k]];
        }
        fft(&mut buf, Direction::Forward);
        for j in 1..half {
            let (z, zc) = (buf[j], buf[m - j]);
            // A_j = (Z_j + conj Z_{m-j})/2, B_j = (Z_j − conj Z_{m-j})/(2i).
            let fa = [0.5 * (z[0] + zc[0]), 0.5 * (z[1] - zc[1])];
            let fb = [0.5 * (z[1] + zc[1]), -0.5 * (z[0] - zc[0])];
            out.gaa[j - 1] += fa[0] * fa[0] + fa[1] * fa[1];
            out.gbb[j - 1] += fb[0] * fb[0] + fb[1] * fb[1];
            out.gab_re[j - 1] += fa[0] * fb[0] + fa[1] * fb[1];
        }
        segments += 1;
        start += half;
    }
    let scale = 2.0 * dx / (w2 * segments as f64);
    for v in out
        .gaa
        .iter_mut()
        .chain(out.gbb.iter_mut())
        .chain(out.gab_re.iter_mut())
    {
        *v *= scale;
    }
    Some(out)
}
