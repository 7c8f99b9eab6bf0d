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
#[cfg(target_arch = "x86_64")]
use vdyn_model::isa::four_lanes;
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
    /// Arguments: 1 or 2 doubles, one double returned; or, for a four-lane shim
    /// ([`Shim::pointers`]), 1 or 2 pointers to four doubles, the result in the first.
    pub arity: usize,
    /// A four-lane shim: arguments are pointers to 32-byte buffers.
    pub pointers: bool,
    /// The four-lane shim of the same function, when this CPU has one.
    pub wide: Option<&'static str>,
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
    ($($variant:ident: $method:ident, $libm:ident, $lanes:ident, $lanes_fma:ident, $four:ident;)*) => {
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
            /// Four lanes at `x`, in place, with AVX2 (the compiled AVX2 kernels' code).
            #[cfg(target_arch = "x86_64")]
            extern "C" fn $four(x: *mut f64) {
                // SAFETY: registered only where the CPU has AVX2 and FMA
                // (`hardware_fma`); JIT code passes a 32-byte buffer.
                unsafe { four_lanes::unary(Unary::$variant, &mut *x.cast::<[f64; 4]>()) }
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
                        pointers: false,
                        wide: None,
                        address: $libm as *const u8,
                    }),
                    (Unary::$variant, Math::Lanes) => Some(Shim {
                        symbol: stringify!($lanes),
                        arity: 1,
                        pointers: false,
                        wide: fma.then_some(stringify!($four)),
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

        /// The four-lane shims (where this CPU has AVX2 and FMA).
        fn wide_shims() -> Vec<Shim> {
            let mut v = Vec::new();
            #[cfg(target_arch = "x86_64")]
            if hardware_fma() {
                $(
                    v.push(Shim {
                        symbol: stringify!($four),
                        arity: 1,
                        pointers: true,
                        wide: None,
                        address: $four as *const u8,
                    });
                )*
                v.push(Shim {
                    symbol: "vdyn_jit_lane4_powf",
                    arity: 2,
                    pointers: true,
                    wide: None,
                    address: vdyn_jit_lane4_powf as *const u8,
                });
            }
            v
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
            v.extend(wide_shims());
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
    Sin: sin, vdyn_jit_sin, vdyn_jit_lane_sin, lane_sin_fma, vdyn_jit_lane4_sin;
    Cos: cos, vdyn_jit_cos, vdyn_jit_lane_cos, lane_cos_fma, vdyn_jit_lane4_cos;
    Tan: tan, vdyn_jit_tan, vdyn_jit_lane_tan, lane_tan_fma, vdyn_jit_lane4_tan;
    Asin: asin, vdyn_jit_asin, vdyn_jit_lane_asin, lane_asin_fma, vdyn_jit_lane4_asin;
    Acos: acos, vdyn_jit_acos, vdyn_jit_lane_acos, lane_acos_fma, vdyn_jit_lane4_acos;
    Atan: atan, vdyn_jit_atan, vdyn_jit_lane_atan, lane_atan_fma, vdyn_jit_lane4_atan;
    Exp: exp, vdyn_jit_exp, vdyn_jit_lane_exp, lane_exp_fma, vdyn_jit_lane4_exp;
    Ln: ln, vdyn_jit_ln, vdyn_jit_lane_ln, lane_ln_fma, vdyn_jit_lane4_ln;
}

/// `x^y` on four lanes at `x` and `y`, into `x`, with AVX2.
#[cfg(target_arch = "x86_64")]
extern "C" fn vdyn_jit_lane4_powf(x: *mut f64, y: *mut f64) {
    // SAFETY: as the four-lane unary shims.
    unsafe { four_lanes::powf(&mut *x.cast::<[f64; 4]>(), &*y.cast::<[f64; 4]>()) }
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
            pointers: false,
            wide: None,
            address: vdyn_jit_powf as *const u8,
        },
        Math::Lanes => Shim {
            symbol: "vdyn_jit_lane_powf",
            arity: 2,
            pointers: false,
            wide: hardware_fma().then_some("vdyn_jit_lane4_powf"),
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
        let names: Vec<_> = all()
            .iter()
            .filter(|s| !s.pointers)
            .map(|s| s.symbol)
            .collect();
        assert_eq!(names.len(), 18);
        assert!(unary(Unary::Sqrt, Math::Libm).is_none());
    }
}
