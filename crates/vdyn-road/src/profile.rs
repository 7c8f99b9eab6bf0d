//! One sampled, periodic road track with C¹ (cubic Hermite) interpolation.

use crate::error::{positive, RoadError};

/// Heights and slopes of one track at `N` equally spaced points, read back by cubic
/// Hermite interpolation.
///
/// Between samples the height is the cubic that matches the sampled heights *and* slopes at
/// both ends, so `height` is C¹ and `slope` (its exact derivative) is continuous: the
/// tire force and its rate stay continuous, which adaptive integrators need. Generated
/// profiles carry the exact slope of the sinusoid sum at each sample.
///
/// The profile is periodic with period `N·dx` (a generated profile is exactly periodic in
/// its length `L`), so any finite `x`, negative or beyond the end, reads the periodic
/// continuation: no clamping, no panic. Note that driving beyond one period repeats the
/// same road and adds no statistical information. NaN or infinite `x` gives NaN.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    x0: f64,
    dx: f64,
    inv_dx: f64,
    /// `[height, slope]` per sample.
    samples: Vec<[f64; 2]>,
}

impl Profile {
    /// A profile with sample `k` at `x0 + k·dx`, from heights (m) and slopes (m/m).
    pub fn new(x0: f64, dx: f64, heights: &[f64], slopes: &[f64]) -> Result<Self, RoadError> {
        crate::error::finite("x0", x0)?;
        positive("dx", dx)?;
        if heights.is_empty() || heights.len() != slopes.len() {
            return Err(RoadError::BadSamples {
                heights: heights.len(),
                slopes: slopes.len(),
            });
        }
        for &v in heights {
            crate::error::finite("heights", v)?;
        }
        for &v in slopes {
            crate::error::finite("slopes", v)?;
        }
        let samples = heights.iter().zip(slopes).map(|(&h, &s)| [h, s]).collect();
        Ok(Self::from_pairs(x0, dx, samples))
    }

    /// From already checked `[height, slope]` pairs.
    pub(crate) fn from_pairs(x0: f64, dx: f64, samples: Vec<[f64; 2]>) -> Self {
        Profile {
            x0,
            dx,
            inv_dx: 1.0 / dx,
            samples,
        }
    }

    /// Position of sample 0, m.
    pub fn x0(&self) -> f64 {
        self.x0
    }

    /// Sample spacing, m.
    pub fn dx(&self) -> f64 {
        self.dx
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Always false: a profile has at least one sample.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Period `N·dx`, m.
    pub fn period(&self) -> f64 {
        self.samples.len() as f64 * self.dx
    }

    /// The sampled heights, m, in order.
    pub fn heights(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        self.samples.iter().map(|s| s[0])
    }

    /// The sampled slopes dh/dx, in order.
    pub fn slopes(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        self.samples.iter().map(|s| s[1])
    }

    /// Height (m) at `x` (m).
    #[inline]
    pub fn height(&self, x: f64) -> f64 {
        self.eval(x).0
    }

    /// Slope dh/dx at `x` (m): the exact derivative of [`Profile::height`].
    #[inline]
    pub fn slope(&self, x: f64) -> f64 {
        self.eval(x).1
    }

    /// Height and slope at `x` together (one lookup).
    #[inline]
    pub fn eval(&self, x: f64) -> (f64, f64) {
        let (k, s) = self.locate(x);
        self.cubic(k).at(s)
    }

    /// [`Profile::eval`] through a [`Cursor`] that keeps the cubic of the last interval read,
    /// for a reader that walks along the profile (a wheel at constant speed): the same values,
    /// at a fraction of the cost while it stays in one interval.
    #[inline]
    pub fn eval_with(&self, cursor: &mut Cursor, x: f64) -> (f64, f64) {
        let (k, s) = self.locate(x);
        if cursor.interval != k {
            cursor.interval = k;
            cursor.cubic = self.cubic(k);
        }
        cursor.cubic.at(s)
    }

    /// The interval of `x` (wrapped into one period) and the position in it, `s ∈ [0, 1)`.
    #[inline]
    fn locate(&self, x: f64) -> (usize, f64) {
        let (_, k, s) = self.locate_scaled(self.scaled(x));
        (k, s)
    }

    /// `x` in intervals from the profile's start, `(x − x0)/dx`.
    #[inline]
    pub(crate) fn scaled(&self, x: f64) -> f64 {
        (x - self.x0) * self.inv_dx
    }

    /// The first sample's position `x0` and `1/dx`.
    #[inline]
    pub(crate) fn scale(&self) -> (f64, f64) {
        (self.x0, self.inv_dx)
    }

    /// The interval of a scaled position `u` ([`Profile::scaled`]): its index `⌊u⌋`, that
    /// index wrapped into one period, and the position in it `u − ⌊u⌋`.
    #[inline]
    pub(crate) fn locate_scaled(&self, u: f64) -> (i64, usize, f64) {
        let n = self.samples.len();
        // floor(u) without a libm call: truncate, then one down for a negative fraction
        // (`as` saturates and maps NaN to 0); a non-finite `x` reads NaN.
        let t = u as i64;
        let kf = t - i64::from((t as f64) > u);
        let s = if u.is_finite() {
            u - kf as f64
        } else {
            f64::NAN
        };
        // Wrap into one period: a comparison on the hot path, the division only outside.
        let k = if kf >= 0 && (kf as usize) < n {
            kf as usize
        } else {
            kf.rem_euclid(n.max(1) as i64) as usize
        };
        (kf, k, s)
    }

    /// The cubic Hermite segment of interval `k` in monomial form.
    #[inline]
    pub(crate) fn cubic(&self, k: usize) -> Cubic {
        let n = self.samples.len();
        let k1 = if k + 1 >= n { 0 } else { k + 1 };
        let ([h0, d0], [h1, d1]) = match (self.samples.get(k), self.samples.get(k1)) {
            (Some(a), Some(b)) => (*a, *b),
            _ => return Cubic::NAN,
        };
        let (m0, m1) = (d0 * self.dx, d1 * self.dx);
        let c2 = 3.0 * (h1 - h0) - 2.0 * m0 - m1;
        let c3 = 2.0 * (h0 - h1) + m0 + m1;
        Cubic {
            h: [h0, m0, c2, c3],
            slope: [d0, 2.0 * c2 * self.inv_dx, 3.0 * c3 * self.inv_dx],
        }
    }
}

/// One interval's cubic: `h(s) = h₀ + s(h₁ + s(h₂ + s·h₃))` and its exact derivative in `x`,
/// `dh/dx(s) = d₀ + s(d₁ + s·d₂)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Cubic {
    /// `h₀..h₃`.
    pub(crate) h: [f64; 4],
    /// `d₀..d₂`.
    pub(crate) slope: [f64; 3],
}

impl Cubic {
    const NAN: Cubic = Cubic {
        h: [f64::NAN; 4],
        slope: [f64::NAN; 3],
    };

    #[inline]
    fn at(&self, s: f64) -> (f64, f64) {
        let [a, b, c, d] = self.h;
        let [e, f, g] = self.slope;
        (a + s * (b + s * (c + s * d)), e + s * (f + s * g))
    }
}

/// The last interval a reader of a [`Profile`] visited, with its cubic (see
/// [`Profile::eval_with`]).
#[derive(Clone, Copy, Debug)]
pub struct Cursor {
    interval: usize,
    cubic: Cubic,
}

impl Default for Cursor {
    fn default() -> Self {
        Cursor {
            interval: usize::MAX,
            cubic: Cubic::NAN,
        }
    }
}

#[cfg(test)]
mod cursor_tests {
    use super::*;

    #[test]
    fn a_cursor_gives_the_values_of_a_plain_look_up_walking_or_jumping() {
        let n = 64;
        let heights: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin() * 0.01).collect();
        let slopes: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).cos() * 0.02).collect();
        let p = match Profile::new(-1.0, 0.05, &heights, &slopes) {
            Ok(p) => p,
            Err(e) => panic!("{e}"),
        };
        let mut c = Cursor::default();
        let mut x = -5.0;
        while x < 8.0 {
            assert_eq!(p.eval_with(&mut c, x), p.eval(x), "{x}");
            x += 0.0137;
        }
        for x in [3.0, -200.0, 1e4, 0.0, 3.0, f64::NAN] {
            let (a, b) = (p.eval_with(&mut c, x), p.eval(x));
            assert!(a == b || (a.0.is_nan() && b.0.is_nan()), "{x}");
        }
    }
}
