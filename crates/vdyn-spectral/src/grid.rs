//! The quadrature over the road's spatial frequencies: Simpson's rule on nodes uniform in
//! `ln n` at low frequencies (resonance peaks have a relative width, the damping ratio) and
//! uniform in `n` above (the wheels' delays make the integrand oscillate with period
//! `1/span` in `n`).

/// Quadrature nodes (cycles/m) and weights over a band.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Spatial frequencies, increasing, cycles/m.
    pub nodes: Vec<f64>,
    /// Weights: `∫ g(n) dn ≈ Σ w_i·g(n_i)`.
    pub weights: Vec<f64>,
}

/// Simpson's rule over `intervals` (made even, at least 2) equal steps of a parameter `s`
/// from `s0` to `s1`, mapped to `n = map(s)` with `dn/ds = jacobian(s)`.
fn simpson(
    grid: &mut Grid,
    (s0, s1): (f64, f64),
    intervals: usize,
    map: impl Fn(f64) -> f64,
    jacobian: impl Fn(f64) -> f64,
) {
    let m = intervals.max(2).next_multiple_of(2);
    let h = (s1 - s0) / m as f64;
    for i in 0..=m {
        let s = s0 + h * i as f64;
        let coef = match i {
            0 => 1.0,
            i if i == m => 1.0,
            i if i % 2 == 1 => 4.0,
            _ => 2.0,
        };
        let w = coef * h / 3.0 * jacobian(s);
        let n = map(s);
        // A segment starts where the previous one ended: one node, weights added.
        if i == 0 && grid.nodes.last().is_some_and(|&last| last == n) {
            if let Some(l) = grid.weights.last_mut() {
                *l += w;
            }
            continue;
        }
        grid.nodes.push(n);
        grid.weights.push(w);
    }
}

impl Grid {
    /// Nodes over `[a, b]` (cycles/m, `0 < a < b`) no farther apart than `relative·n` and
    /// than `step` (cycles/m): log-uniform up to `n* = step/relative`, uniform above.
    pub fn new(a: f64, b: f64, relative: f64, step: f64) -> Grid {
        let mut g = Grid {
            nodes: Vec::new(),
            weights: Vec::new(),
        };
        let knee = (step / relative).clamp(a, b);
        if knee > a {
            let (l0, l1) = (a.ln(), knee.ln());
            let intervals = ((l1 - l0) / relative).ceil() as usize;
            simpson(&mut g, (l0, l1), intervals, f64::exp, f64::exp);
        }
        if b > knee {
            let intervals = ((b - knee) / step).ceil() as usize;
            simpson(&mut g, (knee, b), intervals, |s| s, |_| 1.0);
        }
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_a_power_law_and_an_oscillation() {
        let g = Grid::new(0.011, 2.83, 0.02, 0.01);
        let sum = |f: &dyn Fn(f64) -> f64| -> f64 {
            g.nodes.iter().zip(&g.weights).map(|(n, w)| w * f(*n)).sum()
        };
        let want = 1.0 / 0.011 - 1.0 / 2.83;
        assert!((sum(&|n| n.powi(-2)) / want - 1.0).abs() < 1e-7);
        let d = 14.0;
        let tau = core::f64::consts::TAU;
        let want = ((tau * d * 2.83).sin() - (tau * d * 0.011).sin()) / (tau * d);
        assert!((sum(&|n| (tau * d * n).cos()) - want).abs() < 1e-4 * (2.83 - 0.011));
        assert!(g.nodes.windows(2).all(|w| w[1] > w[0]));
    }
}
