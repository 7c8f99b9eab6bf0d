//! The lane operations vdyn's elementary functions are written in.
//!
//! [`Simd`] is implemented by `f64` (one lane) here and by SIMD vector types elsewhere
//! (`vdyn-lanes`). An implementation applies each IEEE operation lane by lane, so a function
//! written once over `S: Simd` gives, in every lane, the bits it gives on `f64`.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// Arithmetic, comparisons as masks, selects and the bit operations of IEEE doubles, lane
/// by lane.
pub trait Simd:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A per-lane condition.
    type Mask: Copy;
    /// The raw bits of every lane (`u64`).
    type Bits: Copy;

    /// Every lane `v`.
    fn splat(v: f64) -> Self;
    /// `a·b + c` rounded once (a fused multiply-add).
    fn fma(a: Self, b: Self, c: Self) -> Self;
    /// `self < o`.
    fn lt(self, o: Self) -> Self::Mask;
    /// `self > o`.
    fn gt(self, o: Self) -> Self::Mask;
    /// `self == o` (false for NaN).
    fn eq(self, o: Self) -> Self::Mask;
    /// Lanes that are NaN.
    fn is_nan(self) -> Self::Mask;
    /// Both conditions.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Either condition.
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// The opposite condition.
    fn not(a: Self::Mask) -> Self::Mask;
    /// `a` where `m`, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// The bits of every lane.
    fn to_bits(self) -> Self::Bits;
    /// Lanes from their bits.
    fn from_bits(b: Self::Bits) -> Self;
    /// Every lane's bits `u`.
    fn bits(u: u64) -> Self::Bits;
    /// `a & b`.
    fn band(a: Self::Bits, b: Self::Bits) -> Self::Bits;
    /// `a | b`.
    fn bor(a: Self::Bits, b: Self::Bits) -> Self::Bits;
    /// `a ^ b`.
    fn bxor(a: Self::Bits, b: Self::Bits) -> Self::Bits;
    /// `a + b`, wrapping.
    fn badd(a: Self::Bits, b: Self::Bits) -> Self::Bits;
    /// `a - b`, wrapping.
    fn bsub(a: Self::Bits, b: Self::Bits) -> Self::Bits;
    /// `a << N`.
    fn shl<const N: u32>(a: Self::Bits) -> Self::Bits;
    /// `a >> N` (logical).
    fn shr<const N: u32>(a: Self::Bits) -> Self::Bits;
    /// `a == b`.
    fn beq(a: Self::Bits, b: Self::Bits) -> Self::Mask;
}

impl Simd for f64 {
    type Mask = bool;
    type Bits = u64;

    #[inline(always)]
    fn splat(v: f64) -> f64 {
        v
    }
    #[inline(always)]
    fn fma(a: f64, b: f64, c: f64) -> f64 {
        crate::math::fma(a, b, c)
    }
    #[inline(always)]
    fn lt(self, o: f64) -> bool {
        self < o
    }
    #[inline(always)]
    fn gt(self, o: f64) -> bool {
        self > o
    }
    #[inline(always)]
    fn eq(self, o: f64) -> bool {
        self == o
    }
    #[inline(always)]
    fn is_nan(self) -> bool {
        self.is_nan()
    }
    #[inline(always)]
    fn and(a: bool, b: bool) -> bool {
        a & b
    }
    #[inline(always)]
    fn or(a: bool, b: bool) -> bool {
        a | b
    }
    #[inline(always)]
    fn not(a: bool) -> bool {
        !a
    }
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn to_bits(self) -> u64 {
        f64::to_bits(self)
    }
    #[inline(always)]
    fn from_bits(b: u64) -> f64 {
        f64::from_bits(b)
    }
    #[inline(always)]
    fn bits(u: u64) -> u64 {
        u
    }
    #[inline(always)]
    fn band(a: u64, b: u64) -> u64 {
        a & b
    }
    #[inline(always)]
    fn bor(a: u64, b: u64) -> u64 {
        a | b
    }
    #[inline(always)]
    fn bxor(a: u64, b: u64) -> u64 {
        a ^ b
    }
    #[inline(always)]
    fn badd(a: u64, b: u64) -> u64 {
        a.wrapping_add(b)
    }
    #[inline(always)]
    fn bsub(a: u64, b: u64) -> u64 {
        a.wrapping_sub(b)
    }
    #[inline(always)]
    fn shl<const N: u32>(a: u64) -> u64 {
        a << N
    }
    #[inline(always)]
    fn shr<const N: u32>(a: u64) -> u64 {
        a >> N
    }
    #[inline(always)]
    fn beq(a: u64, b: u64) -> bool {
        a == b
    }
}
