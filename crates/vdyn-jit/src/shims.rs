//! The elementary functions JIT code calls: the very functions the compiled kernels call, so
//! a JIT kernel gives their numbers.
//!
//! Two sets, as in the compiled kernels: [`Math::Libm`] for the scalar (`f64`) kernel — the
//! `vdyn_model::math` functions, the platform's libm — and [`Math::Lanes`] for the lane
//! kernels — the [`Real`] methods of one portable lane (`Lanes<1>`), whose bits every lane
//! type of the compiled kernels reproduces. Of the lane set only the functions vdyn has no
//! branch-free implementation of (tangent, arc sine, arc cosine, arc tangent) are calls; the
//! sine, cosine, exponential, logarithm and power are emitted inline ([`crate::inline`]), and
//! `sqrt`, `abs` and `sign` are single instructions or selects (the same bits either way).

use vdyn_model::func::Unary;
use vdyn_model::{Lanes, Real};

/// Which implementation of the elementary functions a kernel calls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Math {
    /// `vdyn_model::math` on `f64` (the scalar kernel's).
    Libm,
    /// The `Real` methods of `Lanes<1>` (every lane kernel's).
    Lanes,
}

/// A function JIT code calls, with the address of its implementation.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Shim {
    /// The symbol JIT code imports.
    pub symbol: &'static str,
    /// Arguments: 1 or 2 doubles; one double is returned.
    pub arity: usize,
    /// The implementation.
    pub address: *const u8,
}

/// One lane of the portable lane type.
#[inline(always)]
fn lane(x: f64) -> Lanes<1> {
    Lanes([x])
}

/// True when this CPU has FMA and AVX2: the lane shims then run with fused multiply-adds in
/// hardware (the same bits as in software, many times faster).
fn hardware_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("fma") && std::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The FMA build of a lane shim where the CPU has it, else the portable one.
fn lane_address(portable: *const u8, with_fma: *const u8) -> *const u8 {
    if hardware_fma() {
        with_fma
    } else {
        portable
    }
}

macro_rules! libm_shims {
    ($($variant:ident: $method:ident, $libm:ident;)*) => {
        $(
            extern "C" fn $libm(x: f64) -> f64 {
                <f64 as Real>::$method(x)
            }
        )*

        /// The scalar kernel's shim of one-argument function `f`, or `None` when it is
        /// emitted inline.
        fn libm_unary(f: Unary) -> Option<Shim> {
            match f {
                $(
                    Unary::$variant => Some(Shim {
                        symbol: stringify!($libm),
                        arity: 1,
                        address: $libm as *const u8,
                    }),
                )*
                _ => None,
            }
        }

        /// Every scalar-kernel shim.
        fn libm_all() -> Vec<Shim> {
            [$(Unary::$variant),*].into_iter().filter_map(libm_unary).collect()
        }
    };
}

macro_rules! lane_shims {
    ($($variant:ident: $method:ident, $lanes:ident, $lanes_fma:ident;)*) => {
        $(
            extern "C" fn $lanes(x: f64) -> f64 {
                <Lanes<1> as Real>::$method(lane(x)).0[0]
            }
            /// As the portable shim, compiled with FMA (the same bits).
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2,fma")]
            extern "C" fn $lanes_fma(x: f64) -> f64 {
                <Lanes<1> as Real>::$method(lane(x)).0[0]
            }
        )*

        /// The lane kernels' shim of one-argument function `f`, or `None` when it is
        /// emitted inline.
        fn lane_unary(f: Unary) -> Option<Shim> {
            match f {
                $(
                    Unary::$variant => Some(Shim {
                        symbol: stringify!($lanes),
                        arity: 1,
                        address: lane_address($lanes as *const u8, {
                            #[cfg(target_arch = "x86_64")]
                            { $lanes_fma as *const u8 }
                            #[cfg(not(target_arch = "x86_64"))]
                            { $lanes as *const u8 }
                        }),
                    }),
                )*
                _ => None,
            }
        }

        /// Every lane-kernel shim.
        fn lane_all() -> Vec<Shim> {
            [$(Unary::$variant),*].into_iter().filter_map(lane_unary).collect()
        }
    };
}

libm_shims! {
    Sin: sin, vdyn_jit_sin;
    Cos: cos, vdyn_jit_cos;
    Tan: tan, vdyn_jit_tan;
    Asin: asin, vdyn_jit_asin;
    Acos: acos, vdyn_jit_acos;
    Atan: atan, vdyn_jit_atan;
    Exp: exp, vdyn_jit_exp;
    Ln: ln, vdyn_jit_ln;
}

lane_shims! {
    Tan: tan, vdyn_jit_lane_tan, lane_tan_fma;
    Asin: asin, vdyn_jit_lane_asin, lane_asin_fma;
    Acos: acos, vdyn_jit_lane_acos, lane_acos_fma;
    Atan: atan, vdyn_jit_lane_atan, lane_atan_fma;
}

/// The shim of one-argument function `f` in `math`, or `None` when it is emitted inline.
pub(crate) fn unary(f: Unary, math: Math) -> Option<Shim> {
    match math {
        Math::Libm => libm_unary(f),
        Math::Lanes => lane_unary(f),
    }
}

extern "C" fn vdyn_jit_powf(x: f64, y: f64) -> f64 {
    <f64 as Real>::powf(x, y)
}

/// The scalar kernel's `x^y` (the lane kernels' is inline).
pub(crate) fn powf() -> Shim {
    Shim {
        symbol: "vdyn_jit_powf",
        arity: 2,
        address: vdyn_jit_powf as *const u8,
    }
}

/// Every shim (the JIT's symbol table).
pub(crate) fn all() -> Vec<Shim> {
    let mut v = libm_all();
    v.extend(lane_all());
    v.push(powf());
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shims_are_the_kernels_functions() {
        // `f64::powf` is what `Real::powf` on f64 calls (vdyn_model::math::powf with std).
        assert_eq!(vdyn_jit_powf(1.7, 2.3), <f64 as Real>::powf(1.7, 2.3));
        assert_eq!(vdyn_jit_sin(0.3), <f64 as Real>::sin(0.3));
        assert_eq!(
            vdyn_jit_lane_asin(0.3),
            <Lanes<1> as Real>::asin(lane(0.3)).0[0]
        );
        // The FMA builds give the portable builds' bits.
        #[cfg(target_arch = "x86_64")]
        if hardware_fma() {
            for k in 0..1000 {
                let x = -1.0 + 0.002 * k as f64;
                // SAFETY: this CPU has AVX2 and FMA (checked).
                let (a, t) = unsafe { (lane_asin_fma(x), lane_tan_fma(x)) };
                assert_eq!(a.to_bits(), vdyn_jit_lane_asin(x).to_bits());
                assert_eq!(t.to_bits(), vdyn_jit_lane_tan(x).to_bits());
            }
        }
        assert_eq!(all().len(), 8 + 4 + 1);
        assert!(unary(Unary::Sqrt, Math::Libm).is_none());
        // Emitted inline in lanes.
        assert!(unary(Unary::Sin, Math::Lanes).is_none());
        assert!(unary(Unary::Exp, Math::Lanes).is_none());
    }
}
