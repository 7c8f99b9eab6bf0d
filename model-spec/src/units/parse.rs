//! Unit strings: `N/m`, `kg*m^2`, `N*(s/m)^beta`, `km/h`, `kg·m²`.
//!
//! Grammar: factors joined by `*`, `·`, a space or `/` (left to right: `N*s/m` and `N s/m`
//! are `(N*s)/m`, and `a/b*c` is `(a/b)*c`), a factor being a symbol, `1`, or a parenthesised unit, optionally
//! raised by `^` (or `²`, `³`). An exponent is a number (`2`, `-1`, `0.5`), a name, or a
//! parenthesised linear expression of numbers and names (`(2-beta)`); a name is resolved by
//! the caller (a dimensionless parameter of the spec, or an argument of a law). An empty
//! unit is dimensionless, like `1`.
//!
//! Symbols: the SI base units `kg m s A K mol cd`, the coherent derived units `N Pa J W Hz`,
//! `rad` and `sr` (dimensionless), and, with a scale other than 1, `g t min h bar deg °
//! rpm l L` and every SI-prefixed `m s g N Pa J W Hz` (`mm`, `kN`, `MPa`, `ms`, ...).

use super::dim::{Dim, Exponent, Rational};

/// A parsed unit: its dimension and the factor that converts a value in it to SI.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    /// The dimension.
    pub dim: Dim,
    /// SI value of one of it (1 for coherent SI units; 1000 for `kN`, 1/3.6 for `km/h`).
    pub scale: f64,
}

/// Why a unit string does not parse, at byte offsets into it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnitError {
    /// Byte offset of the offending text.
    pub start: usize,
    /// Byte offset one past it.
    pub end: usize,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub help: Option<String>,
}

/// How the names a unit string may contain besides the symbols are resolved.
pub struct Names<'a> {
    /// A symbol that is not an SI symbol (the `D` of law schemas), or `None`.
    pub symbol: &'a dyn Fn(&str) -> Option<Dim>,
    /// A name in an exponent: its exponent, or why it cannot be one.
    pub exponent: &'a dyn Fn(&str) -> Result<Exponent, String>,
}

/// No names beyond the SI symbols.
pub fn no_names() -> Names<'static> {
    Names {
        symbol: &|_| None,
        exponent: &|n| Err(format!("`{n}` cannot be an exponent here")),
    }
}

/// `(symbol, base exponents kg m s, scale)`.
const SYMBOLS: &[(&str, [i64; 3], f64)] = &[
    ("kg", [1, 0, 0], 1.0),
    ("m", [0, 1, 0], 1.0),
    ("s", [0, 0, 1], 1.0),
    ("N", [1, 1, -2], 1.0),
    ("Pa", [1, -1, -2], 1.0),
    ("J", [1, 2, -2], 1.0),
    ("W", [1, 2, -3], 1.0),
    ("Hz", [0, 0, -1], 1.0),
    ("rad", [0, 0, 0], 1.0),
    ("sr", [0, 0, 0], 1.0),
    ("g", [1, 0, 0], 1e-3),
    ("t", [1, 0, 0], 1e3),
    ("min", [0, 0, 1], 60.0),
    ("h", [0, 0, 1], 3600.0),
    ("bar", [1, -1, -2], 1e5),
    ("deg", [0, 0, 0], std::f64::consts::PI / 180.0),
    ("°", [0, 0, 0], std::f64::consts::PI / 180.0),
    ("rpm", [0, 0, -1], std::f64::consts::PI / 30.0),
    ("l", [0, 3, 0], 1e-3),
    ("L", [0, 3, 0], 1e-3),
];

/// The SI base units beyond kg, m and s, by their index in [`super::dim::BASE`].
const OTHER_BASE: &[(&str, usize)] = &[("A", 3), ("K", 4), ("mol", 5), ("cd", 6)];

/// SI prefixes and the symbols they may precede.
const PREFIXES: &[(&str, f64)] = &[
    ("G", 1e9),
    ("M", 1e6),
    ("k", 1e3),
    ("c", 1e-2),
    ("m", 1e-3),
    ("u", 1e-6),
    ("µ", 1e-6),
    ("n", 1e-9),
];
const PREFIXABLE: &[&str] = &["m", "s", "g", "N", "Pa", "J", "W", "Hz"];

fn dim_of(e: [i64; 3]) -> Dim {
    let mut d = Dim::one();
    for (i, &n) in e.iter().enumerate() {
        d.0[i] = Exponent::constant(Rational::int(n));
    }
    d
}

/// The unit of an SI symbol (prefixed or not).
fn symbol(s: &str) -> Option<Unit> {
    if let Some(&(_, e, scale)) = SYMBOLS.iter().find(|(n, _, _)| *n == s) {
        return Some(Unit {
            dim: dim_of(e),
            scale,
        });
    }
    if let Some(&(_, i)) = OTHER_BASE.iter().find(|(n, _)| *n == s) {
        return Some(Unit {
            dim: Dim::base(i),
            scale: 1.0,
        });
    }
    for (p, factor) in PREFIXES {
        if let Some(rest) = s.strip_prefix(p) {
            if PREFIXABLE.contains(&rest) {
                let base = symbol(rest)?;
                return Some(Unit {
                    dim: base.dim,
                    scale: base.scale * factor,
                });
            }
        }
    }
    None
}

/// Parses a unit string.
pub fn parse_unit(text: &str, names: &Names) -> Result<Unit, UnitError> {
    if text.trim().is_empty() {
        return Ok(Unit {
            dim: Dim::one(),
            scale: 1.0,
        });
    }
    let mut p = Parser {
        text,
        pos: 0,
        names,
        depth: 0,
    };
    let u = p.product()?;
    p.skip_ws();
    if p.pos < text.len() {
        return Err(p.error_here("expected `*`, `/` or the end of the unit"));
    }
    Ok(u)
}

struct Parser<'a> {
    text: &'a str,
    pos: usize,
    names: &'a Names<'a>,
    depth: usize,
}

/// Parentheses a unit or exponent may nest (units are short).
const MAX_DEPTH: usize = 16;

impl Parser<'_> {
    fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.pos += c.len_utf8();
        Some(c)
    }

    fn skip_ws(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.bump();
        }
    }

    fn error(&self, start: usize, end: usize, message: impl Into<String>) -> UnitError {
        UnitError {
            start,
            end,
            message: message.into(),
            help: None,
        }
    }

    fn error_here(&self, message: &str) -> UnitError {
        let end = self.pos + self.peek().map_or(0, char::len_utf8);
        let found = match self.peek() {
            Some(c) => format!("`{c}`"),
            None => "the end".into(),
        };
        self.error(self.pos, end, format!("{message}, found {found}"))
    }

    fn nested<T>(
        &mut self,
        f: impl FnOnce(&mut Self) -> Result<T, UnitError>,
    ) -> Result<T, UnitError> {
        if self.depth >= MAX_DEPTH {
            return Err(self.error(self.pos, self.pos + 1, "unit nests too deeply"));
        }
        self.depth += 1;
        let r = f(self);
        self.depth -= 1;
        r
    }

    fn overflow(&self, start: usize) -> UnitError {
        self.error(start, self.pos.max(start + 1), "unit exponents overflow")
    }

    fn product(&mut self) -> Result<Unit, UnitError> {
        let mut acc = self.power()?;
        loop {
            let spaced = self.peek().is_some_and(char::is_whitespace);
            self.skip_ws();
            let start = self.pos;
            let div = match self.peek() {
                Some('*' | '·') => false,
                Some('/') => true,
                // A space between two factors multiplies.
                Some(c) if spaced && (c.is_alphabetic() || c == '(' || c == '°') => {
                    let rhs = self.power()?;
                    acc = Unit {
                        dim: acc.dim.mul(&rhs.dim).ok_or_else(|| self.overflow(start))?,
                        scale: acc.scale * rhs.scale,
                    };
                    continue;
                }
                _ => return Ok(acc),
            };
            self.bump();
            let rhs = self.power()?;
            let dim = if div {
                acc.dim.div(&rhs.dim)
            } else {
                acc.dim.mul(&rhs.dim)
            };
            acc = Unit {
                dim: dim.ok_or_else(|| self.overflow(start))?,
                scale: if div {
                    acc.scale / rhs.scale
                } else {
                    acc.scale * rhs.scale
                },
            };
        }
    }

    fn power(&mut self) -> Result<Unit, UnitError> {
        let base = self.atom()?;
        let before = self.pos;
        self.skip_ws();
        let start = self.pos;
        let e = match self.peek() {
            Some('^') => {
                self.bump();
                self.skip_ws();
                self.exponent_atom()?
            }
            Some('²') => {
                self.bump();
                Exponent::constant(Rational::int(2))
            }
            Some('³') => {
                self.bump();
                Exponent::constant(Rational::int(3))
            }
            _ => {
                // The space, if any, separates factors.
                self.pos = before;
                return Ok(base);
            }
        };
        let scale = match e.as_constant() {
            Some(c) => base.scale.powf(c.value()),
            None if base.scale == 1.0 => 1.0,
            None => {
                return Err(self.error(
                    start,
                    self.pos,
                    "a unit with a scale (like `mm` or `kN`) cannot have a parameter exponent",
                ))
            }
        };
        let dim = base.dim.pow(&e).ok_or_else(|| self.overflow(start))?;
        Ok(Unit { dim, scale })
    }

    /// `( inner )`, at the `(`: the inner form, nested one level deeper.
    fn parenthesised<T>(
        &mut self,
        inner: fn(&mut Self) -> Result<T, UnitError>,
    ) -> Result<T, UnitError> {
        self.bump();
        let v = self.nested(inner)?;
        self.skip_ws();
        if self.peek() != Some(')') {
            return Err(self.error_here("expected `)`"));
        }
        self.bump();
        Ok(v)
    }

    fn atom(&mut self) -> Result<Unit, UnitError> {
        self.skip_ws();
        let start = self.pos;
        match self.peek() {
            Some('(') => self.parenthesised(Self::product),
            Some('1') => {
                self.bump();
                if self.peek().is_some_and(|c| c.is_ascii_digit() || c == '.') {
                    return Err(self.error(
                        start,
                        self.pos + 1,
                        "a unit may contain the number 1 only",
                    ));
                }
                Ok(Unit {
                    dim: Dim::one(),
                    scale: 1.0,
                })
            }
            Some(c) if c.is_alphabetic() || c == '°' || c == 'µ' => {
                while self.peek().is_some_and(|c| {
                    c.is_alphabetic() || c.is_ascii_digit() || c == '_' || c == '°' || c == 'µ'
                }) {
                    self.bump();
                }
                let s = &self.text[start..self.pos];
                if let Some(d) = (self.names.symbol)(s) {
                    return Ok(Unit { dim: d, scale: 1.0 });
                }
                symbol(s).ok_or_else(|| {
                    let mut e = self.error(start, self.pos, format!("unknown unit `{s}`"));
                    e.help = Some(unknown_help(s));
                    e
                })
            }
            _ => Err(self.error_here("expected a unit")),
        }
    }

    /// An exponent after `^`: a number, a name, `-` either, or a parenthesised linear form.
    fn exponent_atom(&mut self) -> Result<Exponent, UnitError> {
        self.skip_ws();
        match self.peek() {
            Some('(') => self.parenthesised(Self::linear_sum),
            Some('-') => {
                self.bump();
                Ok(self.exponent_atom()?.neg())
            }
            _ => self.linear_primary(),
        }
    }

    fn linear_sum(&mut self) -> Result<Exponent, UnitError> {
        let mut acc = self.linear_product()?;
        loop {
            self.skip_ws();
            let start = self.pos;
            let neg = match self.peek() {
                Some('+') => false,
                Some('-') => true,
                _ => return Ok(acc),
            };
            self.bump();
            let rhs = self.linear_product()?;
            let rhs = if neg { rhs.neg() } else { rhs };
            acc = acc.add(&rhs).ok_or_else(|| self.overflow(start))?;
        }
    }

    fn linear_product(&mut self) -> Result<Exponent, UnitError> {
        let mut acc = self.linear_unary()?;
        loop {
            self.skip_ws();
            let start = self.pos;
            let div = match self.peek() {
                Some('*') => false,
                Some('/') => true,
                _ => return Ok(acc),
            };
            self.bump();
            let rhs = self.linear_unary()?;
            let rhs = if div {
                match rhs.as_constant() {
                    Some(c) if !c.is_zero() => {
                        Exponent::constant(c.recip().ok_or_else(|| self.overflow(start))?)
                    }
                    _ => {
                        return Err(self.error(
                            start,
                            self.pos,
                            "an exponent may be divided by a non-zero number only",
                        ))
                    }
                }
            } else {
                rhs
            };
            acc = acc.mul(&rhs).ok_or_else(|| {
                self.error(
                    start,
                    self.pos,
                    "an exponent must be linear: a product of two names is not",
                )
            })?;
        }
    }

    fn linear_unary(&mut self) -> Result<Exponent, UnitError> {
        self.skip_ws();
        match self.peek() {
            Some('-') => {
                self.bump();
                Ok(self.linear_unary()?.neg())
            }
            Some('(') => self.parenthesised(Self::linear_sum),
            _ => self.linear_primary(),
        }
    }

    fn linear_primary(&mut self) -> Result<Exponent, UnitError> {
        self.skip_ws();
        let start = self.pos;
        match self.peek() {
            Some(c) if c.is_ascii_digit() || c == '.' => {
                while self.peek().is_some_and(|c| c.is_ascii_digit() || c == '.') {
                    self.bump();
                }
                let s = &self.text[start..self.pos];
                let v: f64 = s
                    .parse()
                    .map_err(|_| self.error(start, self.pos, format!("malformed number `{s}`")))?;
                let r = Rational::approximate(v).ok_or_else(|| {
                    self.error(
                        start,
                        self.pos,
                        format!("exponent `{s}` is not a simple fraction"),
                    )
                })?;
                Ok(Exponent::constant(r))
            }
            Some(c) if c.is_ascii_alphabetic() || c == '_' => {
                while self
                    .peek()
                    .is_some_and(|c| c.is_ascii_alphanumeric() || c == '_')
                {
                    self.bump();
                }
                let s = &self.text[start..self.pos];
                (self.names.exponent)(s).map_err(|m| self.error(start, self.pos, m))
            }
            _ => Err(self.error_here("expected an exponent")),
        }
    }
}

fn unknown_help(s: &str) -> String {
    let known: Vec<&str> = SYMBOLS
        .iter()
        .map(|(n, _, _)| *n)
        .chain(OTHER_BASE.iter().map(|(n, _)| *n))
        .collect();
    // `s2`, `m3`: a symbol with its power written without `^`.
    let symbol = s.trim_end_matches(|c: char| c.is_ascii_digit());
    if symbol.len() < s.len() && known.contains(&symbol) {
        let power = &s[symbol.len()..];
        return format!("write a power with `^`: `{symbol}^{power}` (`{s}` is read as one symbol)");
    }
    if let Some(d) = crate::diag::did_you_mean(s, known.iter().copied()) {
        return d;
    }
    if s.len() > 1 && known.iter().any(|k| s.starts_with(k) || s.ends_with(k)) {
        return format!("join units with `*`, e.g. `N*m` (`{s}` is read as one symbol)");
    }
    "units are SI symbols (kg, m, s, N, Pa, J, W, rad, ...) joined by `*`, `/` and `^`".into()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn si(text: &str) -> Unit {
        parse_unit(text, &no_names()).unwrap_or_else(|e| panic!("{text}: {e:?}"))
    }

    fn same(a: &str, b: &str) {
        assert_eq!(si(a).dim, si(b).dim, "{a} vs {b}");
    }

    #[test]
    fn derived_units_are_their_base_units() {
        same("N", "kg*m/s^2");
        same("Pa", "N/m^2");
        same("J", "N*m");
        same("W", "J/s");
        same("kg·m²", "kg*m^2");
        same("N s/m", "N*s/m");
        same("kg m^2", "kg*m^2");
        same("N*s/m", "kg/s");
        same("N*m/rad", "J");
        same("", "1");
        same("m^-1", "1/m");
        same("m^(1/2)*m^0.5", "m");
        assert!(si("rad").dim.is_one());
    }

    #[test]
    fn scales_convert_to_si() {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
        assert!(close(si("km/h").scale, 1.0 / 3.6));
        assert!(close(si("kN/m").scale, 1e3));
        assert!(close(si("mm").scale, 1e-3));
        assert!(close(si("t").scale, 1e3));
        assert!(close(si("MPa").scale, 1e6));
        assert_eq!(si("kg*m^2").scale, 1.0);
        same("km/h", "m/s");
        same("bar", "Pa");
    }

    #[test]
    fn parameter_exponents() {
        let names = Names {
            symbol: &|_| None,
            exponent: &|n| match n {
                "beta" => Ok(Exponent::param(7, "beta")),
                _ => Err(format!("unknown `{n}`")),
            },
        };
        let u = parse_unit("N*(s/m)^beta", &names).unwrap();
        assert_eq!(u.dim.to_string(), "kg*m^(1-beta)*s^(-2+beta)");
        let v = parse_unit("kg/m*(m/s)^(2-beta)", &names).unwrap();
        assert_eq!(u.dim, v.dim);
        let e = parse_unit("m^(beta*beta)", &names).unwrap_err();
        assert!(e.message.contains("linear"), "{e:?}");
    }

    #[test]
    fn errors_point_into_the_string() {
        let e = parse_unit("N*mm*x", &no_names()).unwrap_err();
        assert_eq!(
            (e.start, e.end, e.message.as_str()),
            (5, 6, "unknown unit `x`")
        );
        let e = parse_unit("Nm", &no_names()).unwrap_err();
        assert!(e.help.unwrap().contains("N*m"));
        let e = parse_unit("m/s2", &no_names()).unwrap_err();
        assert_eq!(
            (e.start, e.end, e.message.as_str()),
            (2, 4, "unknown unit `s2`")
        );
        let help = e.help.unwrap();
        assert!(help.contains("`s^2`") && !help.contains("join"), "{help}");
        let e = parse_unit("m^", &no_names()).unwrap_err();
        assert!(e.message.starts_with("expected an exponent"));
        assert!(parse_unit("((((((((((((((((((m))))))))))))))))))", &no_names()).is_err());
    }

    #[test]
    fn named_dimensions_show_by_name() {
        assert_eq!(si("kg*m/s^2").dim.to_string(), "N");
        assert_eq!(si("N/m").dim.to_string(), "N/m");
        assert_eq!(si("J").dim.to_string(), "N*m");
        assert_eq!(si("kg").dim.to_string(), "kg");
        assert_eq!(si("1/s").dim.to_string(), "1/s");
        assert_eq!(si("kg*m^2/s").dim.to_string(), "N*m*s");
    }
}
