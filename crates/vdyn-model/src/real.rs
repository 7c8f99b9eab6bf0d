//! The scalar types generated kernels are generic over: `f64`, and [`Lanes`] of `f64` that
//! run several independent evaluations at once.
//!
//! `f64` computes its elementary functions with the platform's libm ([`crate::math`]);
//! [`Lanes`] with vdyn's branch-free [`crate::math::elementary`] functions lane by lane. A
//! lane kernel therefore equals the scalar kernel to rounding, and equals it bit for bit
//! where no elementary function is involved. [`Lanes`] is the portable reference for lane
//! types: a SIMD implementation (`vdyn-lanes`) gives the same bits in every lane.

use core::fmt::Debug;
use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::math;
use crate::math::elementary;

/// A scalar or a vector of lanes that kernels compute with.
pub trait Real:
    Copy
    + Send
    + Sync
    + Debug
    + PartialEq
    + 'static
    + From<f64>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// Number of lanes (1 for `f64`).
    const LANES: usize;

    /// `a·b + c`. Lane types round once (a fused multiply-add); `f64` rounds the product
    /// and the sum (the portable scalar kernel, fast on every target).
    fn mul_add(a: Self, b: Self, c: Self) -> Self;
    /// `a·b - c`, fused like [`Real::mul_add`].
    fn mul_sub(a: Self, b: Self, c: Self) -> Self;
    /// `c - a·b`, fused like [`Real::mul_add`].
    fn neg_mul_add(a: Self, b: Self, c: Self) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Sine and cosine from one argument reduction.
    fn sin_cos(self) -> (Self, Self);
    /// Tangent.
    fn tan(self) -> Self;
    /// Arc sine.
    fn asin(self) -> Self;
    /// Arc cosine.
    fn acos(self) -> Self;
    /// Arc tangent.
    fn atan(self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Exponential.
    fn exp(self) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// `self^e`.
    fn powf(self, e: Self) -> Self;
    /// `self^n`.
    fn powi(self, n: i32) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// -1, 0 or +1 (0 at 0 and NaN).
    fn sign(self) -> Self;
    /// `if a > b { t } else { e }` lane by lane, branch-free.
    fn select_gt(a: Self, b: Self, t: Self, e: Self) -> Self;
    /// Lane `i` is `f(i)`.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// Lane `i` (NaN for a lane that does not exist).
    fn lane(self, i: usize) -> f64;
    /// Set lane `i` (ignored for a lane that does not exist).
    fn set_lane(&mut self, i: usize, v: f64);
    /// Write lanes `0..min(LANES, out.len())` into `out`.
    fn store(self, out: &mut [f64]);
    /// Lanes `0..LANES` from `from` (0 for a lane past its end): one vector load when it
    /// holds a vector.
    fn load(from: &[f64]) -> Self;
    /// Bit `i` set where lane `i` of `a` is greater than lane `i` of `b` (clear where either
    /// is NaN): a condition on every lane tested at once.
    fn gt_mask(a: Self, b: Self) -> u32;
}

impl Real for f64 {
    const LANES: usize = 1;

    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
    #[inline(always)]
    fn mul_sub(a: f64, b: f64, c: f64) -> f64 {
        a * b - c
    }
    #[inline(always)]
    fn neg_mul_add(a: f64, b: f64, c: f64) -> f64 {
        c - a * b
    }

    #[inline(always)]
    fn sin(self) -> f64 {
        math::sin(self)
    }
    #[inline(always)]
    fn cos(self) -> f64 {
        math::cos(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (f64, f64) {
        math::sin_cos(self)
    }
    #[inline(always)]
    fn tan(self) -> f64 {
        math::tan(self)
    }
    #[inline(always)]
    fn asin(self) -> f64 {
        math::asin(self)
    }
    #[inline(always)]
    fn acos(self) -> f64 {
        math::acos(self)
    }
    #[inline(always)]
    fn atan(self) -> f64 {
        math::atan(self)
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        math::sqrt(self)
    }
    #[inline(always)]
    fn exp(self) -> f64 {
        math::exp(self)
    }
    #[inline(always)]
    fn ln(self) -> f64 {
        math::ln(self)
    }
    #[inline(always)]
    fn powf(self, e: f64) -> f64 {
        math::powf(self, e)
    }
    #[inline(always)]
    fn powi(self, n: i32) -> f64 {
        math::powi(self, n)
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        math::abs(self)
    }
    #[inline(always)]
    fn sign(self) -> f64 {
        math::sign(self)
    }
    #[inline(always)]
    fn select_gt(a: f64, b: f64, t: f64, e: f64) -> f64 {
        math::select(a > b, t, e)
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> f64 {
        f(0)
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        if i == 0 {
            self
        } else {
            f64::NAN
        }
    }
    #[inline(always)]
    fn set_lane(&mut self, i: usize, v: f64) {
        if i == 0 {
            *self = v;
        }
    }
    #[inline(always)]
    fn store(self, out: &mut [f64]) {
        if let Some(o) = out.first_mut() {
            *o = self;
        }
    }
    #[inline(always)]
    fn load(from: &[f64]) -> f64 {
        from.first().copied().unwrap_or(0.0)
    }
    #[inline(always)]
    fn gt_mask(a: f64, b: f64) -> u32 {
        u32::from(a > b)
    }
}

/// `N` independent `f64` values computed with together: lane `i` of every operation is the
/// `f64` operation on lane `i`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(transparent)]
pub struct Lanes<const N: usize>(pub [f64; N]);

impl<const N: usize> Lanes<N> {
    /// Every lane `v`.
    #[inline(always)]
    pub fn splat(v: f64) -> Self {
        Lanes([v; N])
    }

    /// Lane `i` is `f(i)`.
    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Lanes(core::array::from_fn(f))
    }

    /// `f` on every lane.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut r = self.0;
        for v in r.iter_mut() {
            *v = f(*v);
        }
        Lanes(r)
    }

    /// `f` on every pair of lanes.
    #[inline(always)]
    pub fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut r = self.0;
        for (v, w) in r.iter_mut().zip(o.0) {
            *v = f(*v, w);
        }
        Lanes(r)
    }
}

/// A lane-by-lane loop calling `math::$f` directly (a call through a closure or a function
/// pointer would not be inlined into SIMD code).
macro_rules! each {
    ($x:expr, |$v:ident| $body:expr) => {{
        let mut r = $x.0;
        for $v in r.iter_mut() {
            *$v = $body;
        }
        Lanes(r)
    }};
}

impl<const N: usize> From<f64> for Lanes<N> {
    #[inline(always)]
    fn from(v: f64) -> Self {
        Lanes::splat(v)
    }
}

macro_rules! lane_op {
    ($($tr:ident $f:ident $op:tt;)*) => {$(
        impl<const N: usize> $tr for Lanes<N> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                let mut r = self.0;
                for (a, b) in r.iter_mut().zip(o.0) {
                    *a $op b;
                }
                Lanes(r)
            }
        }
    )*};
}

lane_op! {
    Add add +=;
    Sub sub -=;
    Mul mul *=;
    Div div /=;
}

impl<const N: usize> Neg for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        each!(self, |v| -*v)
    }
}

impl<const N: usize> Real for Lanes<N> {
    const LANES: usize = N;

    #[inline(always)]
    fn mul_add(a: Self, b: Self, c: Self) -> Self {
        Lanes::from_fn(|i| math::fma(a.0[i], b.0[i], c.0[i]))
    }
    #[inline(always)]
    fn mul_sub(a: Self, b: Self, c: Self) -> Self {
        Lanes::from_fn(|i| math::fma(a.0[i], b.0[i], -c.0[i]))
    }
    #[inline(always)]
    fn neg_mul_add(a: Self, b: Self, c: Self) -> Self {
        Lanes::from_fn(|i| math::fma(-a.0[i], b.0[i], c.0[i]))
    }

    #[inline(always)]
    fn sin(self) -> Self {
        each!(self, |v| elementary::sin(*v))
    }
    #[inline(always)]
    fn cos(self) -> Self {
        each!(self, |v| elementary::cos(*v))
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (mut s, mut c) = (self.0, self.0);
        for ((s, c), x) in s.iter_mut().zip(c.iter_mut()).zip(self.0) {
            (*s, *c) = elementary::sin_cos(x);
        }
        (Lanes(s), Lanes(c))
    }
    #[inline(always)]
    fn tan(self) -> Self {
        each!(self, |v| math::tan(*v))
    }
    #[inline(always)]
    fn asin(self) -> Self {
        each!(self, |v| math::asin(*v))
    }
    #[inline(always)]
    fn acos(self) -> Self {
        each!(self, |v| math::acos(*v))
    }
    #[inline(always)]
    fn atan(self) -> Self {
        each!(self, |v| math::atan(*v))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        each!(self, |v| math::sqrt(*v))
    }
    #[inline(always)]
    fn exp(self) -> Self {
        each!(self, |v| elementary::exp(*v))
    }
    #[inline(always)]
    fn ln(self) -> Self {
        each!(self, |v| elementary::ln(*v))
    }
    #[inline(always)]
    fn powf(self, e: Self) -> Self {
        let mut r = self.0;
        for (v, e) in r.iter_mut().zip(e.0) {
            *v = elementary::powf(*v, e);
        }
        Lanes(r)
    }
    #[inline(always)]
    fn powi(self, n: i32) -> Self {
        each!(self, |v| math::powi(*v, n))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        each!(self, |v| math::abs(*v))
    }
    #[inline(always)]
    fn sign(self) -> Self {
        each!(self, |v| math::sign(*v))
    }
    #[inline(always)]
    fn select_gt(a: Self, b: Self, t: Self, e: Self) -> Self {
        let mut r = e.0;
        for (i, v) in r.iter_mut().enumerate() {
            *v = math::select(a.0[i] > b.0[i], t.0[i], *v);
        }
        Lanes(r)
    }
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Lanes::from_fn(f)
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        self.0.get(i).copied().unwrap_or(f64::NAN)
    }
    #[inline(always)]
    fn set_lane(&mut self, i: usize, v: f64) {
        if let Some(l) = self.0.get_mut(i) {
            *l = v;
        }
    }
    #[inline(always)]
    fn store(self, out: &mut [f64]) {
        for (o, v) in out.iter_mut().zip(self.0) {
            *o = v;
        }
    }
    #[inline(always)]
    fn load(from: &[f64]) -> Self {
        Lanes::from_fn(|i| from.get(i).copied().unwrap_or(0.0))
    }
    #[inline(always)]
    fn gt_mask(a: Self, b: Self) -> u32 {
        (0..N).fold(0, |m, i| m | (u32::from(a.0[i] > b.0[i]) << i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_compute_lane_by_lane() {
        let a = Lanes([0.3, -1.2, 2.0, 7.5]);
        let b = Lanes([1.0, 0.5, -2.0, 3.0]);
        let r = (a * b + a / b - (-a)).sin_cos();
        for i in 0..4 {
            let (x, y) = (a.0[i], b.0[i]);
            let s = elementary::sin_cos(x * y + x / y - (-x));
            assert_eq!((r.0.lane(i), r.1.lane(i)), s);
        }
        let s = Lanes::select_gt(a, b, a, b);
        assert_eq!(s, Lanes([1.0, 0.5, 2.0, 7.5]));
        let p = Lanes([1.5, 0.3]).powf(Lanes::splat(2.5));
        assert_eq!(p.lane(1), elementary::powf(0.3, 2.5));
        assert!(a.lane(9).is_nan());
    }
}
