//! How dimensions are shown in messages: as a named unit when one matches (`N`, `N/m`,
//! `Pa`, ...), else in base units with their exponents (`kg*m^(1-beta)*s^(-2+beta)`).

use std::fmt;
use std::sync::OnceLock;

use super::dim::{Dim, Rational, BASE};
use super::parse::{no_names, parse_unit};

/// The name a dimension is shown by, when it has one.
pub fn named(d: &Dim) -> Option<&'static str> {
    static NAMED: OnceLock<Vec<(&'static str, Dim)>> = OnceLock::new();
    let table = NAMED.get_or_init(|| {
        [
            "N", "Pa", "N*m", "W", "N/m", "N*s/m", "N*m*s", "kg*m^2", "m/s", "m/s^2", "kg/m",
            "kg/m^3", "m^2", "m^3", "Pa*s",
        ]
        .iter()
        .filter_map(|&n| parse_unit(n, &no_names()).ok().map(|u| (n, u.dim)))
        .collect()
    });
    table.iter().find(|(_, x)| x == d).map(|(n, _)| *n)
}

/// How dimensions are shown: as a named unit when one matches (`N`, `N/m`, `Pa`...), else
/// in base units (`kg*m^(1-beta)*s^(beta-2)`).
impl fmt::Display for Dim {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_one() {
            return f.write_str("1");
        }
        if let Some(name) = named(self) {
            return f.write_str(name);
        }
        let mut num = Vec::new();
        let mut den = Vec::new();
        for (i, e) in self.0.iter().enumerate() {
            if e.is_zero() {
                continue;
            }
            let negative = e.terms.is_empty() && e.constant.is_negative();
            let shown = if negative { e.neg() } else { e.clone() };
            let text = match shown.as_constant() {
                Some(c) if c == Rational::ONE => BASE[i].to_string(),
                Some(c) if c.is_integer() => format!("{}^{c}", BASE[i]),
                _ => format!("{}^({shown})", BASE[i]),
            };
            if negative {
                den.push(text);
            } else {
                num.push(text);
            }
        }
        let num = if num.is_empty() {
            "1".to_string()
        } else {
            num.join("*")
        };
        match den.len() {
            0 => f.write_str(&num),
            1 => write!(f, "{num}/{}", den[0]),
            _ => write!(f, "{num}/({})", den.join("*")),
        }
    }
}
