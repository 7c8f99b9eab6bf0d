//! Physical dimensions: exponents of the SI base units, each a rational number plus, for
//! laws such as `N*(s/m)^beta`, rational multiples of dimensionless parameters.

use std::fmt;

/// A rational number in lowest terms, denominator positive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Rational {
    num: i64,
    den: i64,
}

fn gcd(a: i64, b: i64) -> i64 {
    let (mut a, mut b) = (a.unsigned_abs(), b.unsigned_abs());
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a.max(1) as i64
}

impl Rational {
    /// Zero.
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    /// One.
    pub const ONE: Rational = Rational { num: 1, den: 1 };

    /// `num / den` (`den` not zero), or `None` when the terms overflow.
    pub fn new(num: i64, den: i64) -> Option<Rational> {
        if den == 0 {
            return None;
        }
        let g = gcd(num, den);
        let s = if den < 0 { -1 } else { 1 };
        Some(Rational {
            num: (num / g).checked_mul(s)?,
            den: (den / g).checked_mul(s)?,
        })
    }

    /// An integer.
    pub fn int(n: i64) -> Rational {
        Rational { num: n, den: 1 }
    }

    /// The rational with denominator at most 1000 equal to `x` within `1e-9·(1 + |x|)`, if
    /// any: exponents are small fractions (`0.5`, `1.4 = 7/5`), never arbitrary reals.
    pub fn approximate(x: f64) -> Option<Rational> {
        if !x.is_finite() || x.abs() > 1e6 {
            return None;
        }
        // Continued fraction convergents.
        let (mut h0, mut h1, mut k0, mut k1) = (0i64, 1i64, 1i64, 0i64);
        let mut r = x;
        for _ in 0..32 {
            let a = r.floor();
            let ai = a as i64;
            let h2 = ai.checked_mul(h1)?.checked_add(h0)?;
            let k2 = ai.checked_mul(k1)?.checked_add(k0)?;
            if k2 > 1000 {
                break;
            }
            (h0, h1, k0, k1) = (h1, h2, k1, k2);
            if (h1 as f64 / k1 as f64 - x).abs() <= 1e-9 * (1.0 + x.abs()) {
                return Rational::new(h1, k1);
            }
            let frac = r - a;
            if frac.abs() < 1e-15 {
                break;
            }
            r = 1.0 / frac;
        }
        None
    }

    /// True when negative.
    pub fn is_negative(self) -> bool {
        self.num < 0
    }

    /// True for an integer.
    pub fn is_integer(self) -> bool {
        self.den == 1
    }

    /// True for zero.
    pub fn is_zero(self) -> bool {
        self.num == 0
    }

    /// Its value.
    pub fn value(self) -> f64 {
        self.num as f64 / self.den as f64
    }

    /// `self + o`.
    pub fn plus(self, o: Rational) -> Option<Rational> {
        let g = gcd(self.den, o.den);
        let l = (self.den / g).checked_mul(o.den)?;
        let a = self.num.checked_mul(l / self.den)?;
        let b = o.num.checked_mul(l / o.den)?;
        Rational::new(a.checked_add(b)?, l)
    }

    /// `self · o`.
    pub fn times(self, o: Rational) -> Option<Rational> {
        Rational::new(self.num.checked_mul(o.num)?, self.den.checked_mul(o.den)?)
    }

    /// `1 / self`; `None` for zero.
    pub fn recip(self) -> Option<Rational> {
        Rational::new(self.den, self.num)
    }

    /// `-self`.
    pub fn negated(self) -> Rational {
        Rational {
            num: -self.num,
            den: self.den,
        }
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

/// An exponent: `constant + Σ coefficient·parameter`, the parameters dimensionless (by
/// index into the spec's parameters, with their names for messages).
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct Exponent {
    /// The constant part.
    pub constant: Rational,
    /// `(parameter index, name, coefficient)`, sorted by index, no zero coefficients.
    pub terms: Vec<(usize, String, Rational)>,
}

impl Default for Rational {
    fn default() -> Self {
        Rational::ZERO
    }
}

impl Exponent {
    /// A constant exponent.
    pub fn constant(c: Rational) -> Exponent {
        Exponent {
            constant: c,
            terms: Vec::new(),
        }
    }

    /// The exponent `1·p` of parameter `index` called `name`.
    pub fn param(index: usize, name: &str) -> Exponent {
        Exponent {
            constant: Rational::ZERO,
            terms: vec![(index, name.to_string(), Rational::ONE)],
        }
    }

    /// True for the constant 0.
    pub fn is_zero(&self) -> bool {
        self.constant.is_zero() && self.terms.is_empty()
    }

    /// The constant, when there are no parameter terms.
    pub fn as_constant(&self) -> Option<Rational> {
        self.terms.is_empty().then_some(self.constant)
    }

    /// `self + o`; `None` on overflow.
    pub fn add(&self, o: &Exponent) -> Option<Exponent> {
        let mut terms = self.terms.clone();
        for (i, n, c) in &o.terms {
            match terms.iter_mut().find(|(j, _, _)| j == i) {
                Some(t) => t.2 = t.2.plus(*c)?,
                None => terms.push((*i, n.clone(), *c)),
            }
        }
        terms.retain(|t| !t.2.is_zero());
        terms.sort_by_key(|t| t.0);
        Some(Exponent {
            constant: self.constant.plus(o.constant)?,
            terms,
        })
    }

    /// `s · self`; `None` on overflow.
    pub fn scale(&self, s: Rational) -> Option<Exponent> {
        let mut terms = Vec::with_capacity(self.terms.len());
        for (i, n, c) in &self.terms {
            let c = c.times(s)?;
            if !c.is_zero() {
                terms.push((*i, n.clone(), c));
            }
        }
        Some(Exponent {
            constant: self.constant.times(s)?,
            terms,
        })
    }

    /// `self · o` when one of them is constant (else the product is not linear).
    pub fn mul(&self, o: &Exponent) -> Option<Exponent> {
        match (self.as_constant(), o.as_constant()) {
            (Some(c), _) => o.scale(c),
            (_, Some(c)) => self.scale(c),
            _ => None,
        }
    }

    /// `-self`.
    pub fn neg(&self) -> Exponent {
        self.scale(Rational::int(-1))
            .unwrap_or_else(|| Exponent::constant(Rational::ZERO))
    }
}

impl fmt::Display for Exponent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        if !self.constant.is_zero() || self.terms.is_empty() {
            write!(f, "{}", self.constant)?;
            first = false;
        }
        for (_, name, c) in &self.terms {
            let (neg, abs) = if c.num < 0 {
                (true, c.negated())
            } else {
                (false, *c)
            };
            match (first, neg) {
                (true, true) => f.write_str("-")?,
                (true, false) => {}
                (false, true) => f.write_str("-")?,
                (false, false) => f.write_str("+")?,
            }
            if abs != Rational::ONE {
                write!(f, "{abs}*")?;
            }
            f.write_str(name)?;
            first = false;
        }
        Ok(())
    }
}

/// The SI base units, in the order of [`Dim`]'s exponents.
pub const BASE: [&str; 7] = ["kg", "m", "s", "A", "K", "mol", "cd"];

/// A dimension: the exponents of the seven SI base units.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct Dim(pub [Exponent; 7]);

impl Dim {
    /// Dimensionless (1; also an angle in rad).
    pub fn one() -> Dim {
        Dim::default()
    }

    /// Base unit `i` of [`BASE`] to the power 1.
    pub fn base(i: usize) -> Dim {
        let mut d = Dim::one();
        d.0[i] = Exponent::constant(Rational::ONE);
        d
    }

    /// kg.
    pub fn kg() -> Dim {
        Dim::base(0)
    }

    /// m.
    pub fn m() -> Dim {
        Dim::base(1)
    }

    /// s.
    pub fn s() -> Dim {
        Dim::base(2)
    }

    /// True when dimensionless.
    pub fn is_one(&self) -> bool {
        self.0.iter().all(Exponent::is_zero)
    }

    /// `self · o`; `None` on overflow.
    pub fn mul(&self, o: &Dim) -> Option<Dim> {
        let mut d = Dim::one();
        for i in 0..7 {
            d.0[i] = self.0[i].add(&o.0[i])?;
        }
        Some(d)
    }

    /// `self / o`; `None` on overflow.
    pub fn div(&self, o: &Dim) -> Option<Dim> {
        self.mul(&o.pow(&Exponent::constant(Rational::int(-1)))?)
    }

    /// `self ^ e`; `None` when not linear (a parameter exponent of a parameter exponent) or
    /// on overflow.
    pub fn pow(&self, e: &Exponent) -> Option<Dim> {
        let mut d = Dim::one();
        for i in 0..7 {
            d.0[i] = self.0[i].mul(e)?;
        }
        Some(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rationals_approximate_small_fractions_only() {
        assert_eq!(Rational::approximate(0.5), Rational::new(1, 2));
        assert_eq!(Rational::approximate(1.4), Rational::new(7, 5));
        assert_eq!(Rational::approximate(-2.0), Some(Rational::int(-2)));
        assert_eq!(Rational::approximate(1.0 / 3.0), Rational::new(1, 3));
        assert_eq!(Rational::approximate(std::f64::consts::PI), None);
        assert_eq!(Rational::approximate(f64::NAN), None);
    }

    #[test]
    fn symbolic_exponents_add_and_scale() {
        let beta = Exponent::param(3, "beta");
        let two = Exponent::constant(Rational::int(2));
        let e = two.add(&beta.neg()).unwrap();
        assert_eq!(e.to_string(), "2-beta");
        assert!(e.add(&beta).unwrap().add(&two.neg()).unwrap().is_zero());
        assert!(beta.mul(&beta).is_none());
    }
}
