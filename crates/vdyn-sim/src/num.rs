//! Numbers in messages: plain decimals for everyday magnitudes, scientific notation for
//! extreme ones (Rust's `{}` writes `1e308` with 308 zeros).

use std::fmt;

/// Displays an `f64` rounded to 12 significant digits (so `13.299999999999999`, a product's
/// rounding noise, reads `13.3`, and any value typed with fewer digits reads as typed), as a
/// plain decimal when `1e-4 ≤ |x| < 1e7` (or 0), else in scientific notation (`1e308`,
/// `7.2e-298`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = if self.0.is_finite() {
            sig(self.0, 12)
        } else {
            self.0
        };
        let a = x.abs();
        if x == 0.0 || !x.is_finite() || (1e-4..1e7).contains(&a) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// `x` rounded to `digits` significant digits (for messages: `13.299999999999999` → `13.3`).
pub fn sig(x: f64, digits: usize) -> f64 {
    let d = digits.clamp(1, 17) - 1;
    format!("{x:.d$e}").parse().unwrap_or(x)
}

#[cfg(test)]
mod tests {
    use super::{sig, Num};

    #[test]
    fn everyday_numbers_stay_plain_and_extreme_ones_are_short() {
        for (x, s) in [
            (60.0, "60"),
            (0.001, "0.001"),
            (313700.0, "313700"),
            (1e308, "1e308"),
            (1e-300, "1e-300"),
            (-2.5e9, "-2.5e9"),
            (0.0, "0"),
            (13.299999999999999, "13.3"),
            (7.199999999999999e-298, "7.2e-298"),
            (f64::INFINITY, "inf"),
        ] {
            assert_eq!(Num(x).to_string(), s);
        }
        assert_eq!(sig(0.0133 / 4.0 * 1e3, 12), 3.325);
        assert_eq!(sig(5.5123e-5, 3), 5.51e-5);
    }
}
