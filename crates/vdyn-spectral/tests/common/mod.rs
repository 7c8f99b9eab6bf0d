//! The quarter car's closed forms, shared by the tests (each test uses some of them).
#![allow(dead_code)]

use core::f64::consts::TAU;

use vdyn_analysis::Complex;
use vdyn_model::ParamSet;

/// The quarter car's parameters: sprung and unsprung mass, suspension and tyre rates and
/// damping coefficients.
pub struct QuarterCar {
    ms: f64,
    mu: f64,
    ks: f64,
    cs: f64,
    kt: f64,
    ct: f64,
}

impl QuarterCar {
    /// The parameters of `p` (a quarter car's).
    pub fn of(p: &ParamSet) -> Self {
        let get = |n: &str| p.get(n).expect(n);
        QuarterCar {
            ms: get("ms"),
            mu: get("mu"),
            ks: get("ks"),
            cs: get("cs"),
            kt: get("kt"),
            ct: get("ct"),
        }
    }

    /// The wheel's heave per unit road height at `f` Hz, and the Laplace variable.
    fn wheel(&self, f: f64) -> (Complex<f64>, Complex<f64>) {
        let s = Complex::new(0.0, TAU * f);
        let (susp, tyre) = (self.cs * s + self.ks, self.ct * s + self.kt);
        let body = susp * self.ms * s * s / (self.ms * s * s + susp);
        (tyre / (self.mu * s * s + body + tyre), s)
    }

    /// The tyre force per unit road height at `f` Hz, N/m.
    pub fn tyre_force(&self, f: f64) -> Complex<f64> {
        let (zu, s) = self.wheel(f);
        (self.ct * s + self.kt) * (Complex::new(1.0, 0.0) - zu)
    }

    /// The suspension deflection `z_hub − z_top` per unit road height at `f` Hz.
    pub fn deflection(&self, f: f64) -> Complex<f64> {
        let (zu, s) = self.wheel(f);
        let susp = self.cs * s + self.ks;
        zu * (self.ms * s * s) / (self.ms * s * s + susp)
    }
}
