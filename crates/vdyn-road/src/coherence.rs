//! Coherence between the two wheel tracks of an isotropic road with waviness 2.
//!
//! For an isotropic surface whose track PSD is `Gd(n) ∝ n^-2`, the cross-spectrum of two
//! parallel tracks `B` apart divided by the track PSD is real and equals
//! `γ(n) = 2πnB·K1(2πnB)` (K1: modified Bessel function of the second kind, order 1).
//! γ falls from 1 at long wavelengths to 0.5 at `n ≈ 0.22/B` and is below 0.01 for
//! `n > 1.3/B`.

/// Isotropic-road coherence `γ(n) = 2πnB·K1(2πnB)` at `n` cycles/m for tracks `b` m apart.
/// Returns 1 when `2πnB` is 0 and 0 when it is infinite; NaN input gives NaN.
pub fn isotropic_coherence(n: f64, b: f64) -> f64 {
    x_k1(core::f64::consts::TAU * (n * b).abs())
}

/// `x·K1(x)` for `x ≥ 0` (1 at 0), from Abramowitz & Stegun 9.8.3, 9.8.7 and 9.8.8:
/// relative error below about 2e-7.
pub fn x_k1(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 1.0;
    }
    if x <= 2.0 {
        let y = x * x / 4.0;
        let poly = 1.0
            + y * (0.154_431_44
                + y * (-0.672_785_79
                    + y * (-0.181_568_97
                        + y * (-0.019_194_02 + y * (-0.001_104_04 + y * (-0.000_046_86))))));
        x * libm::log(x / 2.0) * bessel_i1(x) + poly
    } else if x.is_finite() {
        let y = 2.0 / x;
        let poly = 1.253_314_14
            + y * (0.234_986_19
                + y * (-0.036_556_20
                    + y * (0.015_042_68
                        + y * (-0.007_803_53 + y * (0.003_256_14 + y * (-0.000_682_45))))));
        libm::sqrt(x) * libm::exp(-x) * poly
    } else {
        0.0
    }
}

/// Modified Bessel function `I1(x)` for `|x| ≤ 3.75` (A&S 9.8.3, error below 8e-9·|x|).
fn bessel_i1(x: f64) -> f64 {
    let t = x / 3.75;
    let y = t * t;
    x * (0.5
        + y * (0.878_905_94
            + y * (0.514_988_69
                + y * (0.150_849_34 + y * (0.026_587_33 + y * (0.003_015_32 + y * 0.000_324_11))))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn k1_known_values() {
        // K1 from standard tables (Abramowitz & Stegun Table 9.8 / high-precision references).
        for (x, k1) in [
            (0.1, 9.853_844_780_870_606),
            (0.5, 1.656_441_120_003_301),
            (1.0, 0.601_907_230_197_234_6),
            (2.0, 0.139_865_881_816_522_4),
            (3.0, 0.040_156_431_128_194_18),
            (5.0, 0.004_044_613_445_452_164),
            (10.0, 1.864_877_345_382_558e-5),
        ] {
            let got = x_k1(x) / x;
            assert!(((got - k1) / k1).abs() < 3e-7, "K1({x}) = {got}, want {k1}");
        }
    }

    #[test]
    fn coherence_limits() {
        assert_eq!(isotropic_coherence(0.0, 1.8), 1.0);
        assert_eq!(isotropic_coherence(1.0, 0.0), 1.0);
        assert_eq!(isotropic_coherence(f64::INFINITY, 1.8), 0.0);
        assert!(isotropic_coherence(f64::NAN, 1.8).is_nan());
        // Monotone decreasing in n.
        let mut prev = 1.0;
        for k in 1..200 {
            let g = isotropic_coherence(k as f64 * 0.01, 1.8);
            assert!(g < prev && g > 0.0);
            prev = g;
        }
        // Near-continuity at the x = 2 switch between the two approximations.
        assert!((x_k1(2.0 - 1e-12) - x_k1(2.0 + 1e-12)).abs() < 1e-7);
    }
}
