//! The elementary functions JIT code calls: the very functions the compiled kernels call, so
//! a JIT kernel gives their numbers.
//!
//! Two sets, as in the compiled kernels: [`Math::Libm`] for the scalar (`f64`) kernel — the
//! `vdyn_model::math` functions, the platform's libm — and [`Math::Lanes`] for the lane
//! kernels — the [`Real`] methods of one portable lane (`Lanes<1>`), whose bits every lane
//! type of the compiled kernels reproduces (vdyn's own branch-free sine, cosine,
//! exponential, logarithm and power). `sqrt`, `abs` and `sign` are emitted inline (correctly
//! rounded, a sign mask and two selects: the same bits either way).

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
    /// Arguments (1 or 2 doubles; one double returned).
    pub arity: usize,
    /// The implementation.
    pub address: *const u8,
}

/// One lane of the portable lane type.
#[inline(always)]
fn lane(x: f64) -> Lanes<1> {
    Lanes([x])
}

/// True when this CPU has FMA and AVX2: the lane shims then run vdyn's elementary functions
/// with fused multiply-adds in hardware (the same bits as in software, many times faster).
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

macro_rules! shims {
    ($($variant:ident: $method:ident, $libm:ident, $lanes:ident, $lanes_fma:ident;)*) => {
        $(
            extern "C" fn $libm(x: f64) -> f64 {
                <f64 as Real>::$method(x)
            }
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

        /// The shim of one-argument function `f` in `math`, or `None` when it is emitted
        /// inline.
        pub(crate) fn unary(f: Unary, math: Math) -> Option<Shim> {
            let fma = hardware_fma();
            match (f, math) {
                $(
                    (Unary::$variant, Math::Libm) => Some(Shim {
                        symbol: stringify!($libm),
                        arity: 1,
                        address: $libm as *const u8,
                    }),
                    (Unary::$variant, Math::Lanes) => Some(Shim {
                        symbol: stringify!($lanes),
                        arity: 1,
                        address: lane_address($lanes as *const u8, fma, {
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

        /// Every shim (the JIT's symbol table).
        pub(crate) fn all() -> Vec<Shim> {
            let mut v = Vec::new();
            $(
                v.extend(unary(Unary::$variant, Math::Libm));
                v.extend(unary(Unary::$variant, Math::Lanes));
            )*
            v.push(powf(Math::Libm));
            v.push(powf(Math::Lanes));
            v
        }
    };
}

/// The FMA build of a lane shim where the CPU has it, else the portable one.
fn lane_address(portable: *const u8, fma: bool, with_fma: *const u8) -> *const u8 {
    if fma {
        with_fma
    } else {
        portable
    }
}

shims! {
    Sin: sin, vdyn_jit_sin, vdyn_jit_lane_sin, lane_sin_fma;
    Cos: cos, vdyn_jit_cos, vdyn_jit_lane_cos, lane_cos_fma;
    Tan: tan, vdyn_jit_tan, vdyn_jit_lane_tan, lane_tan_fma;
    Asin: asin, vdyn_jit_asin, vdyn_jit_lane_asin, lane_asin_fma;
    Acos: acos, vdyn_jit_acos, vdyn_jit_lane_acos, lane_acos_fma;
    Atan: atan, vdyn_jit_atan, vdyn_jit_lane_atan, lane_atan_fma;
    Exp: exp, vdyn_jit_exp, vdyn_jit_lane_exp, lane_exp_fma;
    Ln: ln, vdyn_jit_ln, vdyn_jit_lane_ln, lane_ln_fma;
}

extern "C" fn vdyn_jit_powf(x: f64, y: f64) -> f64 {
    <f64 as Real>::powf(x, y)
}

extern "C" fn vdyn_jit_lane_powf(x: f64, y: f64) -> f64 {
    lane(x).powf(lane(y)).0[0]
}

/// As [`vdyn_jit_lane_powf`], compiled with FMA (the same bits).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
extern "C" fn lane_powf_fma(x: f64, y: f64) -> f64 {
    lane(x).powf(lane(y)).0[0]
}

/// `x^y` in `math`.
pub(crate) fn powf(math: Math) -> Shim {
    match math {
        Math::Libm => Shim {
            symbol: "vdyn_jit_powf",
            arity: 2,
            address: vdyn_jit_powf as *const u8,
        },
        Math::Lanes => Shim {
            symbol: "vdyn_jit_lane_powf",
            arity: 2,
            address: lane_address(vdyn_jit_lane_powf as *const u8, hardware_fma(), {
                #[cfg(target_arch = "x86_64")]
                {
                    lane_powf_fma as *const u8
                }
                #[cfg(not(target_arch = "x86_64"))]
                {
                    vdyn_jit_lane_powf as *const u8
                }
            }),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shims_are_the_kernels_functions() {
        // `f64::powf` is what `Real::powf` on f64 calls (vdyn_model::math::powf with std).
        assert_eq!(vdyn_jit_powf(1.7, 2.3), <f64 as Real>::powf(1.7, 2.3));
        assert_eq!(
            vdyn_jit_lane_powf(1.7, 2.3).to_bits(),
            vdyn_model::math::elementary::powf(1.7, 2.3).to_bits()
        );
        assert_eq!(vdyn_jit_sin(0.3), <f64 as Real>::sin(0.3));
        assert_eq!(
            vdyn_jit_lane_exp(0.3),
            vdyn_model::math::elementary::exp(0.3)
        );
        // The FMA builds give the portable builds' bits.
        #[cfg(target_arch = "x86_64")]
        if hardware_fma() {
            for k in 0..1000 {
                let x = -20.0 + 0.04 * k as f64;
                // SAFETY: this CPU has AVX2 and FMA (checked).
                let (s, e, p) = unsafe {
                    (
                        lane_sin_fma(x),
                        lane_exp_fma(x),
                        lane_powf_fma(x.abs(), 1.3),
                    )
                };
                assert_eq!(s.to_bits(), vdyn_jit_lane_sin(x).to_bits());
                assert_eq!(e.to_bits(), vdyn_jit_lane_exp(x).to_bits());
                assert_eq!(p.to_bits(), vdyn_jit_lane_powf(x.abs(), 1.3).to_bits());
            }
        }
        let names: Vec<_> = all().iter().map(|s| s.symbol).collect();
        assert_eq!(names.len(), 18);
        assert!(unary(Unary::Sqrt, Math::Libm).is_none());
    }
}
