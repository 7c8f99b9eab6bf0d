//! x86-64 lane types: 4 lanes on AVX2 ([`F64x4`]) and 8 lanes on AVX-512F ([`F64x8`]).
//!
//! Every operation is the IEEE operation lane by lane, and the elementary functions are
//! vdyn's [`elementary`] ones written over [`Simd`], so each lane holds the bits the
//! portable [`crate::Lanes`] reference computes.
//!
//! Safety: the methods execute AVX2 + FMA / AVX-512F instructions. The types are private to this
//! crate and only ever created inside the `#[target_feature]` functions of
//! [`crate::isa`], which run after the CPU was checked to support the instructions.

use core::arch::x86_64::*;
use core::fmt;
use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::math::{self, elementary, simd::Simd};
use crate::Real;

/// Sign bit of an `f64`.
const SIGN: u64 = 1 << 63;

macro_rules! lane_type {
    (
        $name:ident, $bits:ident, $n:literal, $vec:ty, $ivec:ty,
        add $add:ident, sub $sub:ident, mul $mul:ident, div $div:ident, sqrt $sqrt:ident,
        set1 $set1:ident, load $load:ident, store $store:ident,
        fmadd $fmadd:ident, fmsub $fmsub:ident, fnmadd $fnmadd:ident
    ) => {
        #[doc = concat!(stringify!($n), " lanes of `f64`.")]
        #[derive(Clone, Copy)]
        #[repr(transparent)]
        pub(crate) struct $name($vec);

        #[doc = concat!("The bits of ", stringify!($n), " lanes.")]
        #[derive(Clone, Copy)]
        #[repr(transparent)]
        pub(crate) struct $bits($ivec);

        impl $name {
            /// The lanes as an array.
            #[inline(always)]
            fn to_array(self) -> [f64; $n] {
                let mut a = [0.0; $n];
                // SAFETY: the type exists only where its instructions run (module docs); the
                // store writes exactly `$n` doubles into `a`.
                unsafe { $store(a.as_mut_ptr(), self.0) };
                a
            }

            /// Lanes from an array.
            #[inline(always)]
            fn from_array(a: [f64; $n]) -> Self {
                // SAFETY: as above; the load reads exactly `$n` doubles from `a`.
                $name(unsafe { $load(a.as_ptr()) })
            }
        }

        impl fmt::Debug for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                self.to_array().fmt(f)
            }
        }

        impl PartialEq for $name {
            fn eq(&self, o: &Self) -> bool {
                self.to_array() == o.to_array()
            }
        }

        impl From<f64> for $name {
            #[inline(always)]
            fn from(v: f64) -> Self {
                // SAFETY: module docs.
                $name(unsafe { $set1(v) })
            }
        }

        impl Add for $name {
            type Output = Self;
            #[inline(always)]
            fn add(self, o: Self) -> Self {
                // SAFETY: module docs.
                $name(unsafe { $add(self.0, o.0) })
            }
        }

        impl Sub for $name {
            type Output = Self;
            #[inline(always)]
            fn sub(self, o: Self) -> Self {
                // SAFETY: module docs.
                $name(unsafe { $sub(self.0, o.0) })
            }
        }

        impl Mul for $name {
            type Output = Self;
            #[inline(always)]
            fn mul(self, o: Self) -> Self {
                // SAFETY: module docs.
                $name(unsafe { $mul(self.0, o.0) })
            }
        }

        impl Div for $name {
            type Output = Self;
            #[inline(always)]
            fn div(self, o: Self) -> Self {
                // SAFETY: module docs.
                $name(unsafe { $div(self.0, o.0) })
            }
        }

        impl Neg for $name {
            type Output = Self;
            #[inline(always)]
            fn neg(self) -> Self {
                Self::from_bits(Self::bxor(self.to_bits(), Self::bits(SIGN)))
            }
        }

        impl Real for $name {
            const LANES: usize = $n;

            #[inline(always)]
            fn mul_add(a: Self, b: Self, c: Self) -> Self {
                // SAFETY: module docs.
                $name(unsafe { $fmadd(a.0, b.0, c.0) })
            }
            #[inline(always)]
            fn mul_sub(a: Self, b: Self, c: Self) -> Self {
                // SAFETY: module docs.
                $name(unsafe { $fmsub(a.0, b.0, c.0) })
            }
            #[inline(always)]
            fn neg_mul_add(a: Self, b: Self, c: Self) -> Self {
                // SAFETY: module docs.
                $name(unsafe { $fnmadd(a.0, b.0, c.0) })
            }

            #[inline(always)]
            fn sin(self) -> Self {
                elementary::sin(self)
            }
            #[inline(always)]
            fn cos(self) -> Self {
                elementary::cos(self)
            }
            #[inline(always)]
            fn sin_cos(self) -> (Self, Self) {
                elementary::sin_cos(self)
            }
            #[inline(always)]
            fn tan(self) -> Self {
                self.per_lane(math::tan)
            }
            #[inline(always)]
            fn asin(self) -> Self {
                self.per_lane(math::asin)
            }
            #[inline(always)]
            fn acos(self) -> Self {
                self.per_lane(math::acos)
            }
            #[inline(always)]
            fn atan(self) -> Self {
                self.per_lane(math::atan)
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                // SAFETY: module docs.
                $name(unsafe { $sqrt(self.0) })
            }
            #[inline(always)]
            fn exp(self) -> Self {
                elementary::exp(self)
            }
            #[inline(always)]
            fn ln(self) -> Self {
                elementary::ln(self)
            }
            #[inline(always)]
            fn powf(self, e: Self) -> Self {
                elementary::powf(self, e)
            }
            #[inline(always)]
            fn powi(self, n: i32) -> Self {
                // The same multiplications as `vdyn_model::math::powi`.
                let mut result = Self::from(1.0);
                let mut base = self;
                let mut k = n.unsigned_abs();
                while k > 0 {
                    if k & 1 == 1 {
                        result = result * base;
                    }
                    base = base * base;
                    k >>= 1;
                }
                if n < 0 {
                    Self::from(1.0) / result
                } else {
                    result
                }
            }
            #[inline(always)]
            fn abs(self) -> Self {
                Self::from_bits(Self::band(self.to_bits(), Self::bits(!SIGN)))
            }
            #[inline(always)]
            fn sign(self) -> Self {
                let zero = Self::from(0.0);
                let neg = Self::select(self.lt(zero), Self::from(-1.0), zero);
                Self::select(self.gt(zero), Self::from(1.0), neg)
            }
            #[inline(always)]
            fn select_gt(a: Self, b: Self, t: Self, e: Self) -> Self {
                Self::select(a.gt(b), t, e)
            }
            #[inline(always)]
            fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
                // A plain loop rather than `core::array::from_fn`, whose wrapper closure the
                // compiler may keep out of line (outside the instruction-set context).
                let mut a = [0.0; $n];
                for (i, v) in a.iter_mut().enumerate() {
                    *v = f(i);
                }
                Self::from_array(a)
            }
            #[inline(always)]
            fn lane(self, i: usize) -> f64 {
                self.to_array().get(i).copied().unwrap_or(f64::NAN)
            }
            #[inline(always)]
            fn set_lane(&mut self, i: usize, v: f64) {
                let mut a = self.to_array();
                if let Some(l) = a.get_mut(i) {
                    *l = v;
                }
                *self = Self::from_array(a);
            }
            #[inline(always)]
            fn store(self, out: &mut [f64]) {
                if out.len() >= $n {
                    // SAFETY: module docs; `out` holds at least `$n` doubles.
                    unsafe { $store(out.as_mut_ptr(), self.0) };
                } else {
                    for (o, v) in out.iter_mut().zip(self.to_array()) {
                        *o = v;
                    }
                }
            }
            #[inline(always)]
            fn load(from: &[f64]) -> Self {
                if from.len() >= $n {
                    // SAFETY: module docs; `from` holds at least `$n` doubles.
                    $name(unsafe { $load(from.as_ptr()) })
                } else {
                    Self::from_fn(|i| from.get(i).copied().unwrap_or(0.0))
                }
            }
            #[inline(always)]
            fn gt_mask(a: Self, b: Self) -> u32 {
                a.gt_bits(b)
            }
        }

        impl $name {
            /// `f` on every lane, one at a time (functions with no SIMD implementation).
            #[inline(always)]
            fn per_lane(self, f: fn(f64) -> f64) -> Self {
                let mut a = self.to_array();
                for v in a.iter_mut() {
                    *v = f(*v);
                }
                Self::from_array(a)
            }
        }
    };
}

lane_type!(
    F64x4, B4, 4, __m256d, __m256i,
    add _mm256_add_pd, sub _mm256_sub_pd, mul _mm256_mul_pd, div _mm256_div_pd,
    sqrt _mm256_sqrt_pd, set1 _mm256_set1_pd, load _mm256_loadu_pd, store _mm256_storeu_pd,
    fmadd _mm256_fmadd_pd, fmsub _mm256_fmsub_pd, fnmadd _mm256_fnmadd_pd
);

lane_type!(
    F64x8, B8, 8, __m512d, __m512i,
    add _mm512_add_pd, sub _mm512_sub_pd, mul _mm512_mul_pd, div _mm512_div_pd,
    sqrt _mm512_sqrt_pd, set1 _mm512_set1_pd, load _mm512_loadu_pd, store _mm512_storeu_pd,
    fmadd _mm512_fmadd_pd, fmsub _mm512_fmsub_pd, fnmadd _mm512_fnmadd_pd
);

/// A condition per lane of [`F64x4`]: all bits set where true.
#[derive(Clone, Copy)]
#[repr(transparent)]
pub(crate) struct M4(__m256d);

impl F64x4 {
    /// Bit `i` set where lane `i` of `self` is greater than that of `o` (ordered).
    #[inline(always)]
    fn gt_bits(self, o: Self) -> u32 {
        // SAFETY: module docs.
        unsafe { _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0)) as u32 }
    }
}

// SAFETY (every `unsafe` block below): module docs — the instructions are AVX2, and the
// types exist only inside functions that run with AVX2 and FMA enabled.
impl Simd for F64x4 {
    type Mask = M4;
    type Bits = B4;

    #[inline(always)]
    fn splat(v: f64) -> Self {
        Self::from(v)
    }
    #[inline(always)]
    fn fma(a: Self, b: Self, c: Self) -> Self {
        Self::mul_add(a, b, c)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M4 {
        M4(unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M4 {
        M4(unsafe { _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn eq(self, o: Self) -> M4 {
        M4(unsafe { _mm256_cmp_pd::<_CMP_EQ_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn is_nan(self) -> M4 {
        M4(unsafe { _mm256_cmp_pd::<_CMP_UNORD_Q>(self.0, self.0) })
    }
    #[inline(always)]
    fn and(a: M4, b: M4) -> M4 {
        M4(unsafe { _mm256_and_pd(a.0, b.0) })
    }
    #[inline(always)]
    fn or(a: M4, b: M4) -> M4 {
        M4(unsafe { _mm256_or_pd(a.0, b.0) })
    }
    #[inline(always)]
    fn not(a: M4) -> M4 {
        M4(unsafe { _mm256_xor_pd(a.0, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))) })
    }
    #[inline(always)]
    fn select(m: M4, a: Self, b: Self) -> Self {
        F64x4(unsafe { _mm256_blendv_pd(b.0, a.0, m.0) })
    }
    #[inline(always)]
    fn to_bits(self) -> B4 {
        B4(unsafe { _mm256_castpd_si256(self.0) })
    }
    #[inline(always)]
    fn from_bits(b: B4) -> Self {
        F64x4(unsafe { _mm256_castsi256_pd(b.0) })
    }
    #[inline(always)]
    fn bits(u: u64) -> B4 {
        B4(unsafe { _mm256_set1_epi64x(u as i64) })
    }
    #[inline(always)]
    fn band(a: B4, b: B4) -> B4 {
        B4(unsafe { _mm256_and_si256(a.0, b.0) })
    }
    #[inline(always)]
    fn bor(a: B4, b: B4) -> B4 {
        B4(unsafe { _mm256_or_si256(a.0, b.0) })
    }
    #[inline(always)]
    fn bxor(a: B4, b: B4) -> B4 {
        B4(unsafe { _mm256_xor_si256(a.0, b.0) })
    }
    #[inline(always)]
    fn badd(a: B4, b: B4) -> B4 {
        B4(unsafe { _mm256_add_epi64(a.0, b.0) })
    }
    #[inline(always)]
    fn bsub(a: B4, b: B4) -> B4 {
        B4(unsafe { _mm256_sub_epi64(a.0, b.0) })
    }
    #[inline(always)]
    fn shl<const N: u32>(a: B4) -> B4 {
        B4(unsafe { _mm256_sll_epi64(a.0, _mm_cvtsi64_si128(N as i64)) })
    }
    #[inline(always)]
    fn shr<const N: u32>(a: B4) -> B4 {
        B4(unsafe { _mm256_srl_epi64(a.0, _mm_cvtsi64_si128(N as i64)) })
    }
    #[inline(always)]
    fn beq(a: B4, b: B4) -> M4 {
        M4(unsafe { _mm256_castsi256_pd(_mm256_cmpeq_epi64(a.0, b.0)) })
    }
}

/// A condition per lane of [`F64x8`]: one bit per lane.
#[derive(Clone, Copy)]
#[repr(transparent)]
pub(crate) struct M8(__mmask8);

impl F64x8 {
    /// Bit `i` set where lane `i` of `self` is greater than that of `o` (ordered).
    #[inline(always)]
    fn gt_bits(self, o: Self) -> u32 {
        // SAFETY: module docs.
        u32::from(unsafe { _mm512_cmp_pd_mask::<_CMP_GT_OQ>(self.0, o.0) })
    }
}

// SAFETY (every `unsafe` block below): module docs — the instructions are AVX-512F, and the
// types exist only inside functions that run with AVX-512F enabled.
impl Simd for F64x8 {
    type Mask = M8;
    type Bits = B8;

    #[inline(always)]
    fn splat(v: f64) -> Self {
        Self::from(v)
    }
    #[inline(always)]
    fn fma(a: Self, b: Self, c: Self) -> Self {
        Self::mul_add(a, b, c)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M8 {
        M8(unsafe { _mm512_cmp_pd_mask::<_CMP_LT_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M8 {
        M8(unsafe { _mm512_cmp_pd_mask::<_CMP_GT_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn eq(self, o: Self) -> M8 {
        M8(unsafe { _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn is_nan(self) -> M8 {
        M8(unsafe { _mm512_cmp_pd_mask::<_CMP_UNORD_Q>(self.0, self.0) })
    }
    #[inline(always)]
    fn and(a: M8, b: M8) -> M8 {
        M8(a.0 & b.0)
    }
    #[inline(always)]
    fn or(a: M8, b: M8) -> M8 {
        M8(a.0 | b.0)
    }
    #[inline(always)]
    fn not(a: M8) -> M8 {
        M8(!a.0)
    }
    #[inline(always)]
    fn select(m: M8, a: Self, b: Self) -> Self {
        F64x8(unsafe { _mm512_mask_blend_pd(m.0, b.0, a.0) })
    }
    #[inline(always)]
    fn to_bits(self) -> B8 {
        B8(unsafe { _mm512_castpd_si512(self.0) })
    }
    #[inline(always)]
    fn from_bits(b: B8) -> Self {
        F64x8(unsafe { _mm512_castsi512_pd(b.0) })
    }
    #[inline(always)]
    fn bits(u: u64) -> B8 {
        B8(unsafe { _mm512_set1_epi64(u as i64) })
    }
    #[inline(always)]
    fn band(a: B8, b: B8) -> B8 {
        B8(unsafe { _mm512_and_si512(a.0, b.0) })
    }
    #[inline(always)]
    fn bor(a: B8, b: B8) -> B8 {
        B8(unsafe { _mm512_or_si512(a.0, b.0) })
    }
    #[inline(always)]
    fn bxor(a: B8, b: B8) -> B8 {
        B8(unsafe { _mm512_xor_si512(a.0, b.0) })
    }
    #[inline(always)]
    fn badd(a: B8, b: B8) -> B8 {
        B8(unsafe { _mm512_add_epi64(a.0, b.0) })
    }
    #[inline(always)]
    fn bsub(a: B8, b: B8) -> B8 {
        B8(unsafe { _mm512_sub_epi64(a.0, b.0) })
    }
    #[inline(always)]
    fn shl<const N: u32>(a: B8) -> B8 {
        B8(unsafe { _mm512_slli_epi64::<N>(a.0) })
    }
    #[inline(always)]
    fn shr<const N: u32>(a: B8) -> B8 {
        B8(unsafe { _mm512_srli_epi64::<N>(a.0) })
    }
    #[inline(always)]
    fn beq(a: B8, b: B8) -> M8 {
        M8(unsafe { _mm512_cmpeq_epi64_mask(a.0, b.0) })
    }
}
