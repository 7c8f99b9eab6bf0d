//! Units: parsing unit strings, the dimension of every expression, the check of every
//! quantity against the unit it must have, and plausibility warnings.
//!
//! How units are checked (see `README.md`, "Units"):
//! - every unit string parses ([`parse`]) and is coherent SI (scale 1: `km/h`, `mm`, `t` are
//!   refused with the converted value, since vdyn reads every number as SI);
//! - a derived parameter's expression has its declared unit; a body's mass is in kg, its
//!   inertias in kg·m², point coordinates and joint lengths in m, and so on
//!   ([`check`]); law arguments have the units of their schema, written in the unit `D` of
//!   the element's deflection (so one spring law serves heights and angles);
//! - an exponent may be a dimensionless parameter (`N*(s/m)^beta`): dimensions carry
//!   exponents linear in such parameters, and two dimensions agree when they agree for
//!   every value of them (`kg/m` is not `N*(s/m)^beta`, unless `beta` is 2 by definition);
//! - angles in rad are dimensionless (SI), so `N*m/rad` is `N*m`.

mod check;
mod dim;
mod infer;
mod parse;
mod plausible;
mod show;

pub use crate::roles::Role;
pub(crate) use check::check;
pub use dim::{Dim, Exponent, Rational, BASE};
pub use parse::{no_names, parse_unit, Names, Unit, UnitError};
pub(crate) use plausible::warn;
pub use plausible::{show_number, show_significant, ERROR_FACTOR};

use crate::laws::Law;

/// Parses a law schema's unit string, with `D` in m and every argument of `law` allowed as
/// an exponent (a test of the schemas).
pub fn parse_schema_unit(text: &str, law: Law) -> Result<Dim, String> {
    let symbol = |s: &str| (s == "D").then(Dim::m);
    let exponent = |n: &str| {
        law.arg(n)
            .map(|a| Exponent::param(a.index, n))
            .ok_or_else(|| format!("`{n}` is not an argument of `{}`", law.name()))
    };
    let names = Names {
        symbol: &symbol,
        exponent: &exponent,
    };
    parse_unit(text, &names)
        .map(|u| u.dim)
        .map_err(|e| e.message)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_law_argument_unit_parses() {
        for &law in Law::ALL {
            for a in law.schema().args {
                parse_schema_unit(a.unit, law)
                    .unwrap_or_else(|e| panic!("{}.{}: {e}", law.name(), a.key));
            }
        }
    }
}
