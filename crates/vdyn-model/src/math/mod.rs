//! Elementary functions for generated code, the same with and without `std`.
//!
//! The scalar functions here forward to `f64`'s inherent methods (the platform's libm) with
//! the `std` feature and to the `libm` crate without it: the fastest accurate choice for one
//! value at a time. [`elementary`] holds vdyn's own branch-free `sin`, `cos`, `sin_cos`,
//! `exp`, `ln` and `powf`, written once over [`simd::Simd`] so that SIMD lanes and a scalar
//! reference give the same bits (within 1 ulp of these). `select` is the branch-free choice
//! used for every piecewise law.

pub mod elementary;
pub mod simd;

macro_rules! unary {
    ($($(#[$m:meta])* $name:ident => $libm:ident;)*) => {$(
        $(#[$m])*
        #[inline(always)]
        pub fn $name(x: f64) -> f64 {
            #[cfg(feature = "std")]
            { x.$name() }
            #[cfg(not(feature = "std"))]
            { libm::$libm(x) }
        }
    )*};
}

unary! {
    /// Sine.
    sin => sin;
    /// Cosine.
    cos => cos;
    /// Exponential.
    exp => exp;
    /// Natural logarithm.
    ln => log;
    /// Tangent.
    tan => tan;
    /// Arc sine.
    asin => asin;
    /// Arc cosine.
    acos => acos;
    /// Arc tangent.
    atan => atan;
    /// Square root (IEEE-exact).
    sqrt => sqrt;
}

/// Sine and cosine together.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    #[cfg(feature = "std")]
    {
        x.sin_cos()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sincos(x)
    }
}

/// `a·b + c` rounded once (correctly rounded; in software where the target has no FMA).
#[inline(always)]
pub fn fma(a: f64, b: f64, c: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        a.mul_add(b, c)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::fma(a, b, c)
    }
}

/// `x` raised to a real power.
#[inline(always)]
pub fn powf(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.powf(y)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::pow(x, y)
    }
}

/// `x` raised to an integer power by repeated squaring (unrolled when `n` is a constant).
#[inline(always)]
pub fn powi(x: f64, n: i32) -> f64 {
    let mut result = 1.0;
    let mut base = x;
    let mut k = n.unsigned_abs();
    while k > 0 {
        if k & 1 == 1 {
            result *= base;
        }
        base *= base;
        k >>= 1;
    }
    if n < 0 {
        1.0 / result
    } else {
        result
    }
}

/// Absolute value.
#[inline(always)]
pub fn abs(x: f64) -> f64 {
    f64::from_bits(x.to_bits() & !(1u64 << 63))
}

/// Sign: -1, 0 or +1 (0 at 0 and NaN, unlike `f64::signum`), as selects.
#[inline(always)]
pub fn sign(x: f64) -> f64 {
    select(x > 0.0, 1.0, select(x < 0.0, -1.0, 0.0))
}

/// Branch-free choice: `a` where `c`, else `b`. Compiles to a select, never a jump.
#[inline(always)]
pub fn select(c: bool, a: f64, b: f64) -> f64 {
    if c {
        a
    } else {
        b
    }
}

/// The larger of two values (NaN-propagating through the select: `max(NaN, x)` is `x` only when
/// the comparison says so, matching the IR's semantics `select(a > b, a, b)`).
#[inline(always)]
pub fn max(a: f64, b: f64) -> f64 {
    select(a > b, a, b)
}

/// The smaller of two values, `select(a < b, a, b)`.
#[inline(always)]
pub fn min(a: f64, b: f64) -> f64 {
    select(a < b, a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_is_zero_at_zero() {
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(sign(-0.0), 0.0);
        assert_eq!(sign(2.5), 1.0);
        assert_eq!(sign(-1e-300), -1.0);
    }

    #[test]
    fn abs_clears_sign_bit() {
        assert_eq!(abs(-3.0), 3.0);
        assert_eq!(abs(3.0), 3.0);
    }

    #[test]
    fn max_min_select() {
        assert_eq!(max(1.0, 2.0), 2.0);
        assert_eq!(min(1.0, 2.0), 1.0);
        assert_eq!(select(true, 1.0, 2.0), 1.0);
    }
}
