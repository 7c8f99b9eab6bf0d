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
        let n = self.samples.len();
        let u = (x - self.x0) * self.inv_dx;
        // floor(u) without a libm call: truncate, then one down for a negative fraction
        // (`as` saturates and maps NaN to 0; then `s` is NaN, and so is the result).
        let t = u as i64;
        let kf = t - i64::from((t as f64) > u);
        let s = u - kf as f64;
        // Wrap into one period: a comparison on the hot path, the division only outside.
        let k = if kf >= 0 && (kf as usize) < n {
            kf as usize
        } else {
            kf.rem_euclid(n as i64) as usize
        };
        let k1 = if k + 1 == n { 0 } else { k + 1 };
        let ([h0, d0], [h1, d1]) = match (self.samples.get(k), self.samples.get(k1)) {
            (Some(a), Some(b)) => (*a, *b),
            _ => return (f64::NAN, f64::NAN),
        };
        let (m0, m1) = (d0 * self.dx, d1 * self.dx);
        let s2 = s * s;
        let s3 = s2 * s;
        let h = h0 * (2.0 * s3 - 3.0 * s2 + 1.0)
            + m0 * (s3 - 2.0 * s2 + s)
            + h1 * (3.0 * s2 - 2.0 * s3)
            + m1 * (s3 - s2);
        let dh = (h1 - h0) * 6.0 * (s - s2) * self.inv_dx
            + d0 * (3.0 * s2 - 4.0 * s + 1.0)
            + d1 * (3.0 * s2 - 2.0 * s);
        (h, dh)
    }
}
