//! Branch-free elementary functions: `sin`, `cos`, `sin_cos`, `exp`, `ln`, `powf`.
//!
//! Written once over [`Simd`] with arithmetic, comparisons as masks, selects and bit
//! operations only, so the same code runs on `f64` and on SIMD vectors and gives the same
//! bits in every lane. No table look-ups, no branches, no float → integer conversions
//! (integers are read from the bits of `v + 1.5·2⁵²`), no `std`. Polynomials use fused
//! multiply-adds, which every lane type computes correctly rounded, so results do not
//! depend on the instruction set.
//!
//! Accuracy (measured by the tests against the platform's libm over random arguments):
//! `sin`, `cos` within 1 ulp for `|x| ≤ 1e5` (Cody–Waite reduction with a 119-bit π/2;
//! the error grows beyond, linearly in `|x|`); `exp`, `ln` within 1 ulp over their whole
//! range, subnormals included; `powf(x, y) = exp(y·ln x)` within `2 + 2·|y·ln x|` ulp.

use super::simd::Simd;

/// `1.5·2⁵²`: adding it rounds a value below 2⁵¹ in magnitude to an integer (ties to even)
/// held in the low bits of the sum.
const ROUND: f64 = 6_755_399_441_055_744.0;
/// The bits of [`ROUND`].
const ROUND_BITS: u64 = 0x4338_0000_0000_0000;

/// `2/π`.
const FRAC_2_PI: f64 = core::f64::consts::FRAC_2_PI;
/// π/2 in three parts (33, 33 and 53 significant bits): `k·PIO2_1` and `k·PIO2_2` are exact
/// for `|k| < 2²⁰`.
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_795_950_6e-21;

/// Taylor coefficients of `sin r` (`(-1)^k/(2k+1)!`, k = 1..8); on `|r| ≤ π/4` the
/// truncation error is below 1e-19.
const SIN: [f64; 8] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5_040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
    1.0 / 355_687_428_096_000.0,
];
/// Taylor coefficients of `cos r` from `r⁴` on (`(-1)^k/(2k)!`, k = 2..9).
const COS: [f64; 8] = [
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
    -1.0 / 6_402_373_705_728_000.0,
];

/// `log₂ e`.
const LOG2_E: f64 = core::f64::consts::LOG2_E;
/// ln 2 in two parts: `k·LN2_HI` is exact for `|k| < 2²¹`.
const LN2_HI: f64 = 0.693_147_180_369_123_8;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
/// Taylor coefficients of `eʳ` from `r²` on (`1/k!`, k = 2..13); on `|r| ≤ ln2/2` the
/// truncation error is below 1e-17.
const EXP: [f64; 12] = [
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5_040.0,
    1.0 / 40_320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
];
/// `√2`.
const SQRT_2: f64 = core::f64::consts::SQRT_2;
/// `2⁵⁴`, to scale subnormal arguments of `ln` into the normal range.
const TWO_54: f64 = 18_014_398_509_481_984.0;

/// `S::splat`, short.
#[inline(always)]
fn k<S: Simd>(v: f64) -> S {
    S::splat(v)
}

/// The integer nearest to `v` (|v| < 2⁵¹), and its two's-complement bits.
#[inline(always)]
fn round_int<S: Simd>(v: S) -> (S, S::Bits) {
    let s = v + k(ROUND);
    (s - k(ROUND), S::bsub(s.to_bits(), S::bits(ROUND_BITS)))
}

/// `2^j` for an integral `j` in `[-1022, 1023]`.
#[inline(always)]
fn pow2<S: Simd>(j: S) -> S {
    let (_, bits) = round_int(j + k(1023.0));
    S::from_bits(S::shl::<52>(bits))
}

/// Horner's scheme over `c`, highest degree last.
#[inline(always)]
fn horner<S: Simd>(x: S, c: &[f64]) -> S {
    let mut acc = k(0.0);
    let mut i = c.len();
    while i > 0 {
        i -= 1;
        acc = S::fma(acc, x, k(c[i]));
    }
    acc
}

/// `x` reduced to `r + rr ∈ [-π/4, π/4]` (a double-double) with `x = r + rr + k·π/2`, and
/// the quadrant `k mod 4`.
#[inline(always)]
fn reduce<S: Simd>(x: S) -> (S, S, S::Bits) {
    let (kq, bits) = round_int(x * k(FRAC_2_PI));
    // x - k·PIO2_1 is exact; the subtraction of k·PIO2_2 keeps its rounding error (Fast2Sum).
    let t = x - kq * k(PIO2_1);
    let p2 = kq * k(PIO2_2);
    let hi = t - p2;
    let tail = ((t - hi) - p2) - kq * k(PIO2_3);
    let r = hi + tail;
    let rr = (hi - r) + tail;
    (r, rr, S::band(bits, S::bits(3)))
}

/// `sin(r + rr)` and `cos(r + rr)` for `|r| ≤ π/4`, `|rr| ≤ ulp(r)`.
#[inline(always)]
fn sin_cos_kernel<S: Simd>(r: S, rr: S) -> (S, S) {
    let r2 = r * r;
    // 1 - r²/2 with its rounding error recovered (|r²/2| < 1, so the error is exact).
    let h = k::<S>(0.5) * r2;
    let w = k::<S>(1.0) - h;
    let s = r + S::fma(r * r2, horner(r2, &SIN), rr * w);
    let c = w + (((k::<S>(1.0) - w) - h) + S::fma(r2 * r2, horner(r2, &COS), -(r * rr)));
    (s, c)
}

/// Sign bit mask.
const SIGN: u64 = 1 << 63;

/// Sine and cosine of `x` from one reduction.
#[inline(always)]
pub fn sin_cos<S: Simd>(x: S) -> (S, S) {
    let (r, rr, q) = reduce(x);
    let (s, c) = sin_cos_kernel(r, rr);
    // Quadrant q: sin x = [s, c, -s, -c][q], cos x = [c, -s, -c, s][q].
    let swap = S::beq(S::band(q, S::bits(1)), S::bits(1));
    let (sv, cv) = (S::select(swap, c, s), S::select(swap, s, c));
    let sin_neg = S::shl::<62>(S::band(q, S::bits(2)));
    let cos_neg = S::shl::<62>(S::band(S::badd(q, S::bits(1)), S::bits(2)));
    (
        S::from_bits(S::bxor(sv.to_bits(), sin_neg)),
        S::from_bits(S::bxor(cv.to_bits(), cos_neg)),
    )
}

/// Sine.
#[inline(always)]
pub fn sin<S: Simd>(x: S) -> S {
    sin_cos(x).0
}

/// Cosine.
#[inline(always)]
pub fn cos<S: Simd>(x: S) -> S {
    sin_cos(x).1
}

/// `eˣ`.
#[inline(always)]
pub fn exp<S: Simd>(x: S) -> S {
    // Beyond these, the result is 0 or ∞ anyway; NaN passes through.
    let x = S::select(x.gt(k(710.0)), k(710.0), x);
    let x = S::select(x.lt(k(-746.0)), k(-746.0), x);
    let (kk, _) = round_int(x * k(LOG2_E));
    let r = (x - kk * k(LN2_HI)) - kk * k(LN2_LO);
    let p = k::<S>(1.0) + S::fma(r * r, horner(r, &EXP), r);
    // 2^k in two factors so that neither over- nor underflows on its own.
    let (k1, _) = round_int(kk * k(0.5));
    (p * pow2(k1)) * pow2(kk - k1)
}

/// Coefficients of `R(s²) = 2s²/3 + 2s⁴/5 + …` in `ln(1+f) = f - (h - s·(h + R))`,
/// `s = f/(2+f)`, `h = f²/2`; `|s| ≤ 0.172` keeps the truncation error below 1e-18.
const LN: [f64; 10] = [
    2.0 / 3.0,
    2.0 / 5.0,
    2.0 / 7.0,
    2.0 / 9.0,
    2.0 / 11.0,
    2.0 / 13.0,
    2.0 / 15.0,
    2.0 / 17.0,
    2.0 / 19.0,
    2.0 / 21.0,
];

/// Natural logarithm.
#[inline(always)]
pub fn ln<S: Simd>(x: S) -> S {
    let subnormal = x.lt(k(f64::MIN_POSITIVE));
    let xs = S::select(subnormal, x * k(TWO_54), x);
    let bits = xs.to_bits();
    let biased = S::band(S::shr::<52>(bits), S::bits(0x7ff));
    // Mantissa in [1, 2), then in [√½, √2).
    let m = S::from_bits(S::bor(
        S::band(bits, S::bits(0x000f_ffff_ffff_ffff)),
        S::bits(0x3ff0_0000_0000_0000),
    ));
    let big = m.gt(k(SQRT_2));
    let m = S::select(big, k::<S>(0.5) * m, m);
    // The exponent as a float, read through the bits of ROUND + biased (no int conversion).
    let e = (S::from_bits(S::badd(S::bits(ROUND_BITS), biased)) - k(ROUND) - k(1023.0))
        + S::select(big, k(1.0), k(0.0))
        - S::select(subnormal, k(54.0), k(0.0));
    let f = m - k(1.0);
    let s = f / (k::<S>(2.0) + f);
    let s2 = s * s;
    let h = k::<S>(0.5) * f * f;
    let r = s2 * horner(s2, &LN);
    let v = S::fma(e, k(LN2_HI), f - (h - S::fma(s, h + r, e * k(LN2_LO))));
    // Special arguments: 0 → -∞, negative → NaN, ∞ → ∞, NaN → NaN.
    let v = S::select(x.eq(k(f64::INFINITY)), k(f64::INFINITY), v);
    let v = S::select(x.eq(k(0.0)), k(f64::NEG_INFINITY), v);
    S::select(S::or(x.lt(k(0.0)), x.is_nan()), k(f64::NAN), v)
}

/// `x^y` as `exp(y·ln|x|)`, with IEEE `pow`'s special cases: `x^0 = 1`, `1^y = 1`,
/// `0^y = 0` (y > 0) or `∞` (y < 0), a negative `x` only with an integral `y`.
#[inline(always)]
pub fn powf<S: Simd>(x: S, y: S) -> S {
    let not_sign = S::bits(!SIGN);
    let ax = S::from_bits(S::band(x.to_bits(), not_sign));
    let ay = S::from_bits(S::band(y.to_bits(), not_sign));
    let v = exp(y * ln(ax));
    // Integral and odd exponents (every |y| ≥ 2⁵² is integral, and even from 2⁵³ on).
    let small = ay.lt(k(4_503_599_627_370_496.0));
    let t = S::select(small, ay + k(4_503_599_627_370_496.0), ay);
    let integral = S::or(S::not(small), (t - k(4_503_599_627_370_496.0)).eq(ay));
    let odd = S::and(
        S::and(integral, ay.lt(k(9_007_199_254_740_992.0))),
        S::beq(S::band(t.to_bits(), S::bits(1)), S::bits(1)),
    );
    let v = S::select(
        x.lt(k(0.0)),
        S::select(integral, S::select(odd, -v, v), k(f64::NAN)),
        v,
    );
    let at_zero = S::select(
        y.gt(k(0.0)),
        k(0.0),
        S::select(y.lt(k(0.0)), k(f64::INFINITY), v),
    );
    let v = S::select(x.eq(k(0.0)), at_zero, v);
    S::select(S::or(y.eq(k(0.0)), x.eq(k(1.0))), k(1.0), v)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b || (a.is_nan() && b.is_nan()) {
            return 0.0;
        }
        let scale = b.abs().max(f64::MIN_POSITIVE);
        let ulp = f64::from_bits(scale.to_bits() + 1) - scale;
        ((a - b) / ulp).abs()
    }

    /// A reproducible stream of values (SplitMix64).
    struct Stream(u64);
    impl Stream {
        fn unit(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn worst(f: impl Fn(f64) -> f64, reference: impl Fn(f64) -> f64, args: &[f64]) -> f64 {
        args.iter()
            .map(|&x| ulps(f(x), reference(x)))
            .fold(0.0, f64::max)
    }

    fn args(lo: f64, hi: f64, n: usize, seed: u64) -> Vec<f64> {
        let mut s = Stream(seed);
        (0..n).map(|_| lo + (hi - lo) * s.unit()).collect()
    }

    #[test]
    fn sine_and_cosine_within_one_ulp() {
        for (lo, hi) in [(-0.8, 0.8), (-10.0, 10.0), (-1e5, 1e5)] {
            let a = args(lo, hi, 200_000, 1);
            let ws = worst(sin, f64::sin, &a);
            let wc = worst(cos, f64::cos, &a);
            assert!(
                ws <= 1.0 && wc <= 1.0,
                "[{lo}, {hi}]: sin {ws} ulp, cos {wc} ulp"
            );
        }
        for x in [0.0, -0.0, 1e-300, core::f64::consts::FRAC_PI_4, 1.0e-8] {
            assert!(
                ulps(sin(x), x.sin()) <= 1.0 && ulps(cos(x), x.cos()) <= 1.0,
                "{x}"
            );
        }
        assert!(sin(f64::NAN).is_nan() && cos(f64::INFINITY).is_nan());
    }

    #[test]
    fn sin_cos_is_sin_and_cos() {
        for x in args(-50.0, 50.0, 10_000, 2) {
            assert_eq!(sin_cos(x), (sin(x), cos(x)));
        }
    }

    #[test]
    fn exponential_within_one_ulp() {
        for (lo, hi) in [(-1.0, 1.0), (-700.0, 709.0), (-745.0, -708.0)] {
            let a = args(lo, hi, 200_000, 3);
            let w = worst(exp, f64::exp, &a);
            assert!(w <= 1.0, "[{lo}, {hi}]: {w} ulp");
        }
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(710.0), f64::INFINITY);
        assert_eq!(exp(f64::INFINITY), f64::INFINITY);
        assert_eq!(exp(-800.0), 0.0);
        assert_eq!(exp(f64::NEG_INFINITY), 0.0);
        assert!(exp(f64::NAN).is_nan());
    }

    #[test]
    fn logarithm_within_one_ulp() {
        let mut s = Stream(4);
        let wide: Vec<f64> = (0..200_000)
            .map(|_| f64::from_bits((s.unit() * (0x7fefffffffffffffu64 as f64)) as u64))
            .collect();
        for a in [
            args(0.5, 2.0, 200_000, 5),
            args(1e-3, 1e3, 200_000, 6),
            wide,
        ] {
            let w = worst(ln, f64::ln, &a);
            assert!(w <= 1.0, "{w} ulp");
        }
        assert_eq!(ln(1.0), 0.0);
        assert_eq!(ln(0.0), f64::NEG_INFINITY);
        assert_eq!(ln(f64::INFINITY), f64::INFINITY);
        assert!(ln(-1.0).is_nan() && ln(f64::NAN).is_nan());
        assert!(ulps(ln(5e-324), 5e-324f64.ln()) <= 1.0);
    }

    #[test]
    fn power_follows_exp_ln_accuracy_and_ieee_special_cases() {
        let xs = args(0.0, 3.0, 100_000, 7);
        let ys = args(0.5, 2.5, 100_000, 8);
        for (&x, &y) in xs.iter().zip(&ys) {
            let bound = 2.0 + 2.0 * (y * x.ln()).abs();
            let e = ulps(powf(x, y), x.powf(y));
            assert!(e <= bound, "{x}^{y}: {e} ulp > {bound}");
        }
        for (x, y) in [
            (0.0, 1.8),
            (0.0, -1.0),
            (0.0, 0.0),
            (-2.0, 0.5),
            (1.0, f64::NAN),
            (f64::NAN, 0.0),
            (2.0, 1e300),
            (2.0, -1e300),
            (-8.0, 1.0 / 3.0),
            (f64::INFINITY, 2.0),
            (f64::INFINITY, -2.0),
        ] {
            let (a, b) = (powf(x, y), x.powf(y));
            assert!(a == b || (a.is_nan() && b.is_nan()), "{x}^{y}: {a} vs {b}");
        }
        // Negative bases with integral exponents keep the sign of (-1)^y.
        assert!(ulps(powf(-2.0, 3.0), -8.0) <= 4.0 && ulps(powf(-2.0, 2.0), 4.0) <= 4.0);
        assert!(ulps(powf(-3.0, -1.0), -1.0 / 3.0) <= 4.0);
    }
}
