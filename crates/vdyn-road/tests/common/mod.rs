//! Helpers shared by the road tests.
#![allow(dead_code)]

/// Pearson correlation coefficient.
pub fn corr(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

/// Root mean square.
pub fn rms(a: &[f64]) -> f64 {
    (a.iter().map(|v| v * v).sum::<f64>() / a.len() as f64).sqrt()
}

/// Octave bands `[lo, 2·lo)` from `lo0` while `2·lo ≤ hi`.
pub fn octaves(lo0: f64, hi: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut lo = lo0;
    while 2.0 * lo <= hi * (1.0 + 1e-12) {
        out.push((lo, 2.0 * lo));
        lo *= 2.0;
    }
    out
}
