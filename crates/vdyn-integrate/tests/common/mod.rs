//! Test problems with known solutions.
#![allow(dead_code)]

/// Harmonic oscillator x'' = -x; exact solution from (1, 0): (cos t, -sin t).
pub fn oscillator(_t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
    *dx = [x[1], -x[0]];
}
/// Exact oscillator state.
pub fn oscillator_exact(t: f64) -> [f64; 2] {
    [t.cos(), -t.sin()]
}

/// Forced linear decay y' = -y + sin t; exact from y(0) = 1.
pub fn forced(t: f64, x: &[f64; 1], dx: &mut [f64; 1]) {
    dx[0] = -x[0] + t.sin();
}
/// Exact solution of [`forced`].
pub fn forced_exact(t: f64) -> [f64; 1] {
    [0.5 * (t.sin() - t.cos()) + 1.5 * (-t).exp()]
}

/// Nonlinear, time-dependent y' = -2t·y²; exact from y(0) = 1: 1/(1 + t²).
pub fn riccati(t: f64, x: &[f64; 1], dx: &mut [f64; 1]) {
    dx[0] = -2.0 * t * x[0] * x[0];
}
/// Exact solution of [`riccati`].
pub fn riccati_exact(t: f64) -> [f64; 1] {
    [1.0 / (1.0 + t * t)]
}

/// Max-abs difference.
pub fn err<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}
