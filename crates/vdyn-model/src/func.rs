//! The functions of vdyn's expression language, in one table.
//!
//! The spec parser reads function names from here, the spec evaluator and the generator's
//! build-time checks evaluate with [`Unary::apply`] and [`Binary::apply`], the IR
//! differentiates with [`Unary::chain`] (over [`Unary::derivative`]) and lowers `min`/`max` with [`Binary::expand`],
//! and generated code calls `R::<name>` or `vdyn_model::math::<name>`, the very functions
//! [`Unary::apply`] and [`Unary::apply_real`] call. So every stage agrees on every value:
//! `sign(NaN)` is 0 and `min`/`max` are branch-free choices everywhere.
//!
//! Adding a function: one line in [`unary_table!`] (with its derivative in
//! [`Unary::derivative`] and its unit rule), and the `math` and [`crate::Real`] method of
//! that name.

use crate::{math, Real};

/// What a function does to the unit (dimension) of its argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnitRule {
    /// The argument must be dimensionless (an angle in rad counts as one); so is the result.
    Dimensionless,
    /// The result has the argument's unit (`abs`; for two arguments both must agree).
    Same,
    /// The result's unit is the argument's to the power ½ (`sqrt`).
    SquareRoot,
    /// Any argument; the result is dimensionless (`sign`).
    ToDimensionless,
}

/// The operations a symbolic or numeric value supports, in which the table writes
/// derivatives and definitions: the generator's IR implements it (symbolic), [`Numeric`]
/// evaluates (`f64`).
pub trait Algebra {
    /// A value (an IR node, a number).
    type Value: Copy;
    /// A constant.
    fn constant(&mut self, v: f64) -> Self::Value;
    /// `a + b`.
    fn add(&mut self, a: Self::Value, b: Self::Value) -> Self::Value;
    /// `a - b`.
    fn sub(&mut self, a: Self::Value, b: Self::Value) -> Self::Value;
    /// `a · b`.
    fn mul(&mut self, a: Self::Value, b: Self::Value) -> Self::Value;
    /// `a / b`.
    fn div(&mut self, a: Self::Value, b: Self::Value) -> Self::Value;
    /// `-a`.
    fn neg(&mut self, a: Self::Value) -> Self::Value;
    /// `a^n`.
    fn powi(&mut self, a: Self::Value, n: i32) -> Self::Value;
    /// `f(a)`.
    fn unary(&mut self, f: Unary, a: Self::Value) -> Self::Value;
    /// `if a > b { t } else { e }`, branch-free.
    fn select_gt(
        &mut self,
        a: Self::Value,
        b: Self::Value,
        t: Self::Value,
        e: Self::Value,
    ) -> Self::Value;
}

/// [`Algebra`] on `f64` with the runtime's [`math`] functions.
#[derive(Clone, Copy, Debug, Default)]
pub struct Numeric;

impl Algebra for Numeric {
    type Value = f64;
    fn constant(&mut self, v: f64) -> f64 {
        v
    }
    fn add(&mut self, a: f64, b: f64) -> f64 {
        a + b
    }
    fn sub(&mut self, a: f64, b: f64) -> f64 {
        a - b
    }
    fn mul(&mut self, a: f64, b: f64) -> f64 {
        a * b
    }
    fn div(&mut self, a: f64, b: f64) -> f64 {
        a / b
    }
    fn neg(&mut self, a: f64) -> f64 {
        -a
    }
    fn powi(&mut self, a: f64, n: i32) -> f64 {
        math::powi(a, n)
    }
    fn unary(&mut self, f: Unary, a: f64) -> f64 {
        f.apply(a)
    }
    fn select_gt(&mut self, a: f64, b: f64, t: f64, e: f64) -> f64 {
        math::select(a > b, t, e)
    }
}

/// Declares [`Unary`] from one row per function: variant, name (the `math` function and the
/// [`Real`] method of that name), unit rule, doc. Name, evaluation and generated code
/// therefore cannot disagree.
macro_rules! unary_table {
    ($($(#[$m:meta])* $variant:ident => $name:ident, $rule:ident;)*) => {
        /// A function of one argument: an IR node kind and a `math` function.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Unary {
            $($(#[$m])* $variant,)*
        }

        impl Unary {
            /// Every one-argument function.
            pub const ALL: &'static [Unary] = &[$(Unary::$variant,)*];

            /// The name in specs, in `vdyn_model::math` and as a [`Real`] method.
            pub fn name(self) -> &'static str {
                match self {
                    $(Unary::$variant => stringify!($name),)*
                }
            }

            /// What it does to units.
            pub fn unit_rule(self) -> UnitRule {
                match self {
                    $(Unary::$variant => UnitRule::$rule,)*
                }
            }

            /// Its value on `f64`: the `math` function of that name.
            pub fn apply(self, x: f64) -> f64 {
                match self {
                    $(Unary::$variant => math::$name(x),)*
                }
            }

            /// Its value on any [`Real`]: the method of that name.
            pub fn apply_real<R: Real>(self, x: R) -> R {
                match self {
                    $(Unary::$variant => R::$name(x),)*
                }
            }
        }
    };
}

unary_table! {
    /// Sine.
    Sin => sin, Dimensionless;
    /// Cosine.
    Cos => cos, Dimensionless;
    /// Tangent.
    Tan => tan, Dimensionless;
    /// Arc sine.
    Asin => asin, Dimensionless;
    /// Arc cosine.
    Acos => acos, Dimensionless;
    /// Arc tangent.
    Atan => atan, Dimensionless;
    /// Square root.
    Sqrt => sqrt, SquareRoot;
    /// Exponential.
    Exp => exp, Dimensionless;
    /// Natural logarithm.
    Ln => ln, Dimensionless;
    /// Absolute value.
    Abs => abs, Same;
    /// Sign: -1, 0 or +1 (0 at 0 and at NaN).
    Sign => sign, ToDimensionless;
}

impl Unary {
    /// `f'(x)`, written in `alg`, given `x` and `fx = f(x)`.
    pub fn derivative<A: Algebra>(self, alg: &mut A, x: A::Value, fx: A::Value) -> A::Value {
        match self {
            Unary::Sin => alg.unary(Unary::Cos, x),
            Unary::Cos => {
                let s = alg.unary(Unary::Sin, x);
                alg.neg(s)
            }
            Unary::Tan => {
                let one = alg.constant(1.0);
                let t2 = alg.powi(fx, 2);
                alg.add(one, t2)
            }
            Unary::Asin | Unary::Acos => {
                let one = alg.constant(1.0);
                let x2 = alg.powi(x, 2);
                let r = alg.sub(one, x2);
                let s = alg.unary(Unary::Sqrt, r);
                let inv = alg.div(one, s);
                if self == Unary::Asin {
                    inv
                } else {
                    alg.neg(inv)
                }
            }
            Unary::Atan => {
                let one = alg.constant(1.0);
                let x2 = alg.powi(x, 2);
                let r = alg.add(one, x2);
                alg.div(one, r)
            }
            Unary::Sqrt => {
                let one = alg.constant(1.0);
                let two = alg.constant(2.0);
                let den = alg.mul(two, fx);
                alg.div(one, den)
            }
            Unary::Exp => fx,
            Unary::Ln => {
                let one = alg.constant(1.0);
                alg.div(one, x)
            }
            Unary::Abs => alg.unary(Unary::Sign, x),
            Unary::Sign => alg.constant(0.0),
        }
    }

    /// The chain rule `f'(x)·dx`, written in `alg` given `x`, `fx = f(x)` and the tangent
    /// `dx`, in as few operations as the function allows: `sqrt` as `(½·dx)/fx` (whose `½`
    /// cancels the `2` of a square's tangent), `ln` as `dx/x`, the rest as
    /// [`Unary::derivative`] times `dx`.
    pub fn chain<A: Algebra>(
        self,
        alg: &mut A,
        x: A::Value,
        fx: A::Value,
        dx: A::Value,
    ) -> A::Value {
        match self {
            Unary::Sqrt => {
                let half = alg.constant(0.5);
                let h = alg.mul(half, dx);
                alg.div(h, fx)
            }
            Unary::Ln => alg.div(dx, x),
            _ => {
                let d = self.derivative(alg, x, fx);
                alg.mul(d, dx)
            }
        }
    }
}

/// A function of two arguments, defined as a branch-free choice (so its derivative is the
/// choice of the arguments' derivatives).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Binary {
    /// `min(a, b)`: `if b > a { a } else { b }`.
    Min,
    /// `max(a, b)`: `if a > b { a } else { b }`.
    Max,
}

impl Binary {
    /// Every two-argument function.
    pub const ALL: &'static [Binary] = &[Binary::Min, Binary::Max];

    /// The name in specs and in `vdyn_model::math`.
    pub fn name(self) -> &'static str {
        match self {
            Binary::Min => "min",
            Binary::Max => "max",
        }
    }

    /// What it does to units: both arguments agree, the result has their unit.
    pub fn unit_rule(self) -> UnitRule {
        UnitRule::Same
    }

    /// The definition, written in `alg`.
    pub fn expand<A: Algebra>(self, alg: &mut A, a: A::Value, b: A::Value) -> A::Value {
        match self {
            Binary::Min => alg.select_gt(b, a, a, b),
            Binary::Max => alg.select_gt(a, b, a, b),
        }
    }

    /// Its value on `f64` (the same as `math::min`/`math::max`).
    pub fn apply(self, a: f64, b: f64) -> f64 {
        self.expand(&mut Numeric, a, b)
    }
}

/// Any function of the expression language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func {
    /// One argument.
    Unary(Unary),
    /// Two arguments.
    Binary(Binary),
}

impl Func {
    /// The function of that name.
    pub fn from_name(name: &str) -> Option<Func> {
        Func::all().find(|f| f.name() == name)
    }

    /// Every function, one-argument ones first.
    pub fn all() -> impl Iterator<Item = Func> {
        let unary = Unary::ALL.iter().map(|&u| Func::Unary(u));
        unary.chain(Binary::ALL.iter().map(|&b| Func::Binary(b)))
    }

    /// The name as written.
    pub fn name(self) -> &'static str {
        match self {
            Func::Unary(u) => u.name(),
            Func::Binary(b) => b.name(),
        }
    }

    /// Number of arguments.
    pub fn arity(self) -> usize {
        match self {
            Func::Unary(_) => 1,
            Func::Binary(_) => 2,
        }
    }

    /// What it does to units.
    pub fn unit_rule(self) -> UnitRule {
        match self {
            Func::Unary(u) => u.unit_rule(),
            Func::Binary(b) => b.unit_rule(),
        }
    }

    /// Its value on `f64` (missing arguments are NaN).
    pub fn apply(self, args: &[f64]) -> f64 {
        let arg = |i: usize| args.get(i).copied().unwrap_or(f64::NAN);
        match self {
            Func::Unary(u) => u.apply(arg(0)),
            Func::Binary(b) => b.apply(arg(0), arg(1)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Lanes;

    /// Points inside each function's domain where it is smooth.
    fn samples(f: Unary) -> &'static [f64] {
        match f {
            Unary::Asin | Unary::Acos | Unary::Atan | Unary::Tan => &[-0.7, -0.2, 0.3, 0.9],
            Unary::Sqrt | Unary::Ln => &[0.05, 0.5, 2.0, 30.0],
            Unary::Abs | Unary::Sign => &[-3.0, -0.4, 0.6, 5.0],
            _ => &[-2.5, -0.3, 0.0, 0.8, 3.1],
        }
    }

    #[test]
    fn derivatives_match_central_differences() {
        for &f in Unary::ALL {
            for &x in samples(f) {
                let h = 1e-6 * (1.0 + x.abs());
                let fd = (f.apply(x + h) - f.apply(x - h)) / (2.0 * h);
                let d = f.derivative(&mut Numeric, x, f.apply(x));
                assert!(
                    (fd - d).abs() <= 1e-6 * (1.0 + d.abs()),
                    "{}'({x}) = {d}, central difference {fd}",
                    f.name()
                );
            }
        }
    }

    #[test]
    fn the_chain_rule_is_the_derivative_times_the_tangent() {
        for &f in Unary::ALL {
            for &x in samples(f) {
                let dx = -1.7;
                let c = f.chain(&mut Numeric, x, f.apply(x), dx);
                let d = f.derivative(&mut Numeric, x, f.apply(x)) * dx;
                assert!(
                    (c - d).abs() <= 1e-14 * (1.0 + d.abs()),
                    "{}: chain {c}, derivative times tangent {d}",
                    f.name()
                );
            }
        }
    }

    #[test]
    fn evaluation_is_the_runtime_math_on_every_scalar_type() {
        let edge = [
            f64::NAN,
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            7.25,
            f64::INFINITY,
            -1e3,
        ];
        for &f in Unary::ALL {
            for &x in &edge {
                let a = f.apply(x);
                let r = f.apply_real(x);
                assert_eq!(a.to_bits(), r.to_bits(), "{}({x})", f.name());
                // Lanes compute with vdyn's own elementary functions: equal within an ulp.
                let l = f.apply_real(Lanes::<4>::splat(x)).lane(2);
                let close = (a.is_nan() && l.is_nan())
                    || a == l
                    || (a - l).abs() <= 4.0 * f64::EPSILON * a.abs();
                assert!(close, "{}({x}): {a} on f64, {l} in lanes", f.name());
            }
        }
        assert_eq!(Unary::Sign.apply(f64::NAN), 0.0);
    }

    #[test]
    fn min_max_are_the_runtime_choices_also_for_nan() {
        let vals = [f64::NAN, -1.0, 0.0, 2.0];
        for &a in &vals {
            for &b in &vals {
                let same = |x: f64, y: f64| x.to_bits() == y.to_bits();
                assert!(
                    same(Binary::Min.apply(a, b), math::min(a, b)),
                    "min({a}, {b})"
                );
                assert!(
                    same(Binary::Max.apply(a, b), math::max(a, b)),
                    "max({a}, {b})"
                );
            }
        }
    }

    #[test]
    fn names_are_unique_and_round_trip() {
        let names: Vec<&str> = Func::all().map(Func::name).collect();
        for (i, n) in names.iter().enumerate() {
            assert!(!names[..i].contains(n), "`{n}` twice");
            assert_eq!(Func::from_name(n).map(Func::name), Some(*n));
        }
        assert_eq!(Func::from_name("nope"), None);
    }
}
