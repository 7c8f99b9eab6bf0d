//! Numbers in messages: plain decimals for everyday magnitudes, scientific notation for
//! extreme ones (Rust's `{}` writes `1e308` with 308 zeros).

use std::fmt;

/// Displays an `f64` as Rust's shortest round-trip decimal when `1e-4 ≤ |x| < 1e7` (or 0),
/// else in scientific notation (`1e308`, `7.2e-298`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = x.abs();
        if x == 0.0 || !x.is_finite() || (1e-4..1e7).contains(&a) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Num;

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
            (f64::INFINITY, "inf"),
        ] {
            assert_eq!(Num(x).to_string(), s);
        }
    }
}
