//! Gaussian expectations: a quadrature rule for the normal density and its distribution
//! function.

/// Panels per side of the normal rule ([`normal_rule`]), each one unit of `ξ` wide.
const PANELS: usize = 6;

/// Nodes and weights of the 4-point Gauss–Legendre rule on `[-1, 1]`.
const LEGENDRE_4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

/// Nodes of [`normal_rule`].
pub const NORMAL_NODES: usize = 2 * PANELS * LEGENDRE_4.len();

/// The nodes `ξ_i` and weights `w_i` (`Σ w_i = 1`) of a rule for the standard normal
/// density, `E[g(ξ)] ≈ Σ w_i·g(ξ_i)`: 4-point Gauss–Legendre on unit panels out to
/// `|ξ| = 6` (the tail beyond holds 2e-9), the density folded into the weights. The panels
/// meet at 0, so a law whose derivative jumps at rest (`|s|^β·sign(s)`) is integrated to
/// about 1e-6 (a Gauss–Hermite rule converges only algebraically for it: 2e-4 at 48 nodes).
pub fn normal_rule() -> (Vec<f64>, Vec<f64>) {
    let mut nodes = Vec::with_capacity(NORMAL_NODES);
    let mut weights = Vec::with_capacity(NORMAL_NODES);
    for side in [-1.0, 1.0] {
        for j in 0..PANELS {
            for (x, w) in LEGENDRE_4 {
                let xi = side * (j as f64 + 0.5 + 0.5 * x);
                nodes.push(xi);
                weights.push(0.5 * w * (-0.5 * xi * xi).exp() / (core::f64::consts::TAU).sqrt());
            }
        }
    }
    let total: f64 = weights.iter().sum();
    weights.iter_mut().for_each(|w| *w /= total);
    (nodes, weights)
}

/// The standard normal distribution function `Φ(x)`.
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / core::f64::consts::SQRT_2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rule_integrates_gaussian_moments_and_a_fractional_power() {
        let (x, w) = normal_rule();
        assert_eq!(x.len(), NORMAL_NODES);
        let moment = |p: i32| x.iter().zip(&w).map(|(x, w)| w * x.powi(p)).sum::<f64>();
        assert!((moment(0) - 1.0).abs() < 1e-13);
        assert!(moment(1).abs() < 1e-13);
        assert!((moment(2) - 1.0).abs() < 1e-6);
        assert!((moment(4) - 3.0).abs() < 1e-5);
        // E|ξ|^2.8 = 2^1.4·Γ(1.9)/√π: what the equivalent slope of the orifice law
        // `|s|^1.8·sign(s)` needs (E[g(σξ)·ξ]); the rule converges algebraically for |ξ|^p.
        // As `LinearModel::equivalent_columns` uses it: over the rule's own second moment.
        let got: f64 = x
            .iter()
            .zip(&w)
            .map(|(x, w)| w * x.abs().powf(2.8))
            .sum::<f64>()
            / moment(2);
        let want = 2f64.powf(1.4) * 0.961_765_831_907_387_3 / core::f64::consts::PI.sqrt();
        assert!(((got - want) / want).abs() < 1e-5, "{got} against {want}");
    }

    #[test]
    fn normal_cdf_known_values() {
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-15);
        assert!((normal_cdf(-1.959_963_984_540_054) - 0.025).abs() < 1e-12);
        assert!((normal_cdf(-2.326_347_874_040_841) - 0.01).abs() < 1e-12);
    }
}
