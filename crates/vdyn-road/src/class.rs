//! ISO 8608:2016 road classes and the displacement PSD with waviness 2.

use core::fmt;
use core::str::FromStr;

/// Reference spatial frequency of ISO 8608, cycles/m.
pub const N0: f64 = 0.1;

/// ISO 8608 road roughness class, A (smoothest) to H.
///
/// Each class is defined by the geometric mean `Gd(n0)` of its displacement PSD at
/// `n0 = 0.1` cycles/m; its limits are that mean ÷2 and ×2. The lower limit of A is 0
/// and H has no upper limit, so every non-negative `Gd(n0)` belongs to exactly one class:
/// A `[0, 32)`, B `[32, 128)`, C `[128, 512)`, ..., H `[131072, ∞)` (units 1e-6 m³).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RoadClass {
    /// Geometric mean 16e-6 m³.
    A,
    /// Geometric mean 64e-6 m³.
    B,
    /// Geometric mean 256e-6 m³.
    C,
    /// Geometric mean 1024e-6 m³.
    D,
    /// Geometric mean 4096e-6 m³.
    E,
    /// Geometric mean 16384e-6 m³.
    F,
    /// Geometric mean 65536e-6 m³.
    G,
    /// Geometric mean 262144e-6 m³.
    H,
}

impl RoadClass {
    /// All classes, A to H.
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    /// Geometric mean `Gd(n0)` of the class, m³ (= m²/(cycles/m)).
    pub fn gd_n0(self) -> f64 {
        16e-6 * f64::from(1u32 << (2 * self as u32))
    }

    /// Class limits `[lower, upper)` of `Gd(n0)`, m³: ÷2 and ×2 of the geometric mean,
    /// except that A starts at 0 and H is unbounded above.
    pub fn limits(self) -> (f64, f64) {
        let g = self.gd_n0();
        let lower = if self == RoadClass::A { 0.0 } else { g / 2.0 };
        let upper = if self == RoadClass::H {
            f64::INFINITY
        } else {
            g * 2.0
        };
        (lower, upper)
    }

    /// The class whose limits contain `gd_n0` (m³). Values below 32e-6, including negative
    /// ones and NaN, give A; a value exactly on a limit belongs to the rougher class.
    pub fn classify(gd_n0: f64) -> RoadClass {
        RoadClass::ALL
            .into_iter()
            .rev()
            .find(|c| gd_n0 >= c.limits().0)
            .unwrap_or(RoadClass::A)
    }

    /// Displacement PSD `Gd(n) = Gd(n0)·(n/n0)^-2` of the class, m³, at `n` cycles/m.
    pub fn gd(self, n: f64) -> f64 {
        gd(self.gd_n0(), n)
    }

    /// The class letter.
    pub fn letter(self) -> char {
        (b'A' + self as u8) as char
    }
}

/// Displacement PSD with waviness 2: `Gd(n) = gd_n0·(n0/n)²`, m³, at `n` cycles/m.
///
/// Written as a product (no `powf`) so that it is bit-identical on every platform.
pub fn gd(gd_n0: f64, n: f64) -> f64 {
    let r = N0 / n;
    gd_n0 * r * r
}

impl fmt::Display for RoadClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.letter())
    }
}

/// A string that is not a road class letter.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseRoadClassError(pub String);

impl fmt::Display for ParseRoadClassError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown ISO 8608 road class {:?}: expected one letter A to H",
            self.0
        )
    }
}

impl std::error::Error for ParseRoadClassError {}

impl FromStr for RoadClass {
    type Err = ParseRoadClassError;

    /// Parses "A".."H", case-insensitive, surrounding whitespace ignored.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        let mut chars = t.chars();
        match (chars.next(), chars.next()) {
            (Some(c), None) => RoadClass::ALL
                .into_iter()
                .find(|k| k.letter() == c.to_ascii_uppercase())
                .ok_or_else(|| ParseRoadClassError(s.to_string())),
            _ => Err(ParseRoadClassError(s.to_string())),
        }
    }
}
