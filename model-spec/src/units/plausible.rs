//! Plausibility checks: a value whose unit is right but which lies outside the typical
//! range of its role (an axle mass of 0.6 "kg" is probably 0.6 t) is warned about; one off
//! by more than [`ERROR_FACTOR`] (three orders of magnitude: a wheel of 1e-320 kg, a spring
//! of 3 N/m) is an error, since no vehicle has it and its numbers would mean nothing. The
//! ranges are data, in `plausible.toml`.

use std::collections::{HashMap, HashSet};
use std::sync::OnceLock;

use serde::Deserialize;

use crate::ast::{Expr, ExprNode, PointDef, Ref, Span, Spec};
use crate::diag::{Ctxt, Diagnostic};
use crate::eval::eval;
use crate::joints::FieldRole;
use crate::laws::EndsSyntax;

use super::check::Dims;
use super::parse::{no_names, parse_unit};
use crate::roles::Role;

/// A value below `min / ERROR_FACTOR` or above `max · ERROR_FACTOR` of its role is an
/// error, not a warning.
pub const ERROR_FACTOR: f64 = 1000.0;

/// A number as a message shows it, to six significant digits: plain when it reads well,
/// else in exponent form (a subnormal 1e-320 is not printed as 320 zeros; -3.1950000000000003
/// is -3.195).
pub fn show_number(v: f64) -> String {
    show_significant(v, 6)
}

/// [`show_number`] to `digits` significant digits (at least one).
pub fn show_significant(v: f64, digits: usize) -> String {
    let a = v.abs();
    let v: f64 = format!("{v:.*e}", digits.max(1) - 1).parse().unwrap_or(v);
    if a == 0.0 || (1e-4..1e9).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// The typical range of one role.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Range {
    what: String,
    unit: String,
    min: f64,
    max: f64,
    /// Units a value may have been written in by mistake.
    slips: Vec<String>,
}

/// The table, or why it could not be read (a bug, caught by the tests).
fn ranges() -> &'static Result<HashMap<String, Range>, String> {
    static RANGES: OnceLock<Result<HashMap<String, Range>, String>> = OnceLock::new();
    RANGES.get_or_init(|| toml::from_str(include_str!("plausible.toml")).map_err(|e| e.to_string()))
}

/// Records a warning for every value outside its role's range, an error for one far
/// outside (see [`ERROR_FACTOR`]).
pub(crate) fn warn(cx: &mut Ctxt, spec: &Spec, values: &[f64], dims: &Dims) {
    let table = match ranges() {
        Ok(t) => t,
        Err(e) => {
            cx.warn(Diagnostic::unlocated(format!(
                "the plausibility ranges of vdyn-spec cannot be read, no value was checked: {e}"
            )));
            return;
        }
    };
    let mut w = Warner {
        cx,
        table,
        values,
        spec,
    };
    let wheels = wheel_bodies(spec);
    for (b, body) in spec.bodies.iter().enumerate() {
        let role = if wheels.contains(&b) {
            Role::UnsprungMass
        } else if body.dofs.is_empty() {
            Role::LinkMass
        } else {
            Role::SprungMass
        };
        let what = format!("mass of body `{}`", body.name);
        w.value(role, &body.mass, &what);
        let mass = eval(&body.mass.node, values);
        for (inertia, axis) in [(&body.pitch_inertia, "pitch"), (&body.roll_inertia, "roll")] {
            if let Some(j) = inertia {
                let r = (eval(&j.node, values) / mass).sqrt();
                let what = format!("the {axis} radius of gyration of body `{}`", body.name);
                w.check(Role::RadiusOfGyration, r, j.span, &what);
            }
        }
    }
    for p in &spec.points {
        if let PointDef::OnBody { x, y, .. } = &p.def {
            w.value(Role::Position, x, &format!("`x` of point `{}`", p.name));
            w.value(Role::Position, y, &format!("`y` of point `{}`", p.name));
        }
    }
    for j in &spec.joints {
        let schema = j.kind.ty().schema();
        for (key, e) in j.kind.exprs() {
            let role = match schema.fields.iter().find(|f| f.key == key).map(|f| f.role) {
                Some(FieldRole::Length) => Role::Length,
                Some(FieldRole::Offset) => Role::Position,
                _ => continue,
            };
            w.value(role, e, &format!("`{key}` of joint `{}`", j.name));
        }
    }
    for r in &spec.roads {
        w.value(
            Role::RoadOffset,
            &r.offset,
            &format!("offset of road `{}`", r.name),
        );
    }
    let metre = parse_unit("m", &no_names()).ok().map(|u| u.dim);
    for (el, d) in spec.elements.iter().zip(&dims.elements) {
        // The ranges are for translational elements.
        if d.as_ref() != metre.as_ref() {
            continue;
        }
        for (arg, e) in &el.args {
            if let Some(role) = arg.schema().role {
                let what = format!(
                    "argument `{}` of {} `{}`",
                    arg.key(),
                    el.law.name(),
                    el.name
                );
                w.value(role, e, &what);
            }
        }
    }
    let g = &spec.params[spec.gravity];
    let gv = values[spec.gravity];
    w.check(Role::Gravity, gv, g.span, &format!("gravity `{}`", g.name));
}

/// The bodies a tire's wheel point is on (directly, or through the points it is defined by).
fn wheel_bodies(spec: &Spec) -> HashSet<usize> {
    let mut out = HashSet::new();
    let mut seen = HashSet::new();
    let mut stack: Vec<&ExprNode> = spec
        .elements
        .iter()
        .filter(|e| e.law.schema().ends == EndsSyntax::Tire)
        .map(|e| &e.ends[1].node)
        .collect();
    while let Some(n) = stack.pop() {
        n.for_each_ref(&mut |r| match r {
            Ref::Pose(b, _) => {
                out.insert(b);
            }
            Ref::Point(p) if seen.insert(p) => match spec.points.get(p).map(|p| &p.def) {
                Some(PointDef::OnBody { body, .. }) => {
                    out.insert(*body);
                }
                Some(PointDef::Expr(z)) => stack.push(&z.node),
                None => {}
            },
            _ => {}
        });
    }
    out
}

struct Warner<'a, 'c> {
    cx: &'c mut Ctxt,
    table: &'a HashMap<String, Range>,
    values: &'a [f64],
    spec: &'a Spec,
}

impl Warner<'_, '_> {
    /// The value of a parameter-only expression at the default values. A value out of
    /// range in another file (a part) that comes from a given parameter out of range itself
    /// (a wheelbase of 5900 "m" flowing into a part's `x = "{x}"`) is reported at that
    /// parameter's line, the use named in the message.
    fn value(&mut self, role: Role, e: &Expr, what: &str) {
        let v = eval(&e.node, self.values);
        let Some(r) = self.table.get(role.key()) else {
            return self.check(role, v, e.span, what);
        };
        let outside = |x: f64| x.is_finite() && x != 0.0 && !(r.min..=r.max).contains(&x);
        let origin = outside(v)
            .then(|| self.origin(&e.node, &outside))
            .flatten()
            // Only into another file (a part): in the user's own file the use is their line.
            .filter(|&i| self.spec.params[i].span.file != e.span.file);
        match origin {
            Some(i) => {
                let p = &self.spec.params[i];
                let used = self.spec.sources.location(e.span);
                let what = format!(
                    "`{}` = {} {}, used as {what} ({used}),",
                    p.name,
                    show_number(self.values[i]),
                    p.unit
                );
                self.check(role, v, p.span, &what);
            }
            None => self.check(role, v, e.span, what),
        }
    }

    /// The given (literal) parameter behind `node`, through derived parameters, whose own
    /// value is `outside` the range: the one of largest magnitude, if any.
    fn origin(&self, node: &ExprNode, outside: &dyn Fn(f64) -> bool) -> Option<usize> {
        let mut seen = HashSet::new();
        let mut stack = vec![node];
        let mut best: Option<usize> = None;
        while let Some(n) = stack.pop() {
            n.for_each_ref(&mut |r| {
                let Ref::Param(i) = r else { return };
                if !seen.insert(i) {
                    return;
                }
                match &self.spec.params[i].value {
                    crate::ast::ParamValue::Derived(d) => stack.push(&d.node),
                    crate::ast::ParamValue::Value(x) => {
                        if outside(*x) && best.is_none_or(|b| x.abs() > self.values[b].abs()) {
                            best = Some(i);
                        }
                    }
                }
            });
        }
        best
    }

    /// Records a warning when `v` is outside the range of `role`, an error when it is off by
    /// more than [`ERROR_FACTOR`].
    fn check(&mut self, role: Role, v: f64, span: Span, what: &str) {
        let Some(r) = self.table.get(role.key()) else {
            self.cx.warn(Diagnostic::warning(
                span,
                format!(
                    "no plausibility range for {what} (role `{}`): a bug of vdyn-spec",
                    role.key()
                ),
            ));
            return;
        };
        if !v.is_finite() || v == 0.0 || (r.min..=r.max).contains(&v) {
            return;
        }
        let u = &r.unit;
        let far = v.abs() < r.min / ERROR_FACTOR || v.abs() > r.max * ERROR_FACTOR;
        let message = format!(
            "{what} is {} {u}, {} the typical {} to {} {u} of {}",
            show_number(v),
            if far {
                "more than a thousand times outside"
            } else {
                "outside"
            },
            show_number(r.min),
            show_number(r.max),
            r.what
        );
        let mut d = if far {
            Diagnostic::error(span, message)
        } else {
            Diagnostic::warning(span, message)
        };
        let slip = r.slips.iter().find_map(|s| {
            let scale = parse_unit(s, &no_names()).ok()?.scale;
            (r.min..=r.max)
                .contains(&(v * scale))
                .then_some((s, v * scale))
        });
        d.help = Some(match slip {
            Some((s, meant)) => format!(
                "probably written in {s}: {} {s} = {} {u}; vdyn reads values in SI units",
                show_number(v),
                show_number(meant)
            ),
            None if far => "check the value and its unit; no vehicle has it".into(),
            None => "check the value and its unit; this is a warning only".into(),
        });
        self.cx.once_per_span(d);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_show_short() {
        assert_eq!(show_number(1e-320), "1e-320");
        assert_eq!(show_number(313700.0), "313700");
        assert_eq!(show_number(0.0001), "0.0001");
        assert_eq!(show_number(2.5e12), "2.5e12");
        assert_eq!(show_number(0.0), "0");
        assert_eq!(show_number(-3.1950000000000003), "-3.195");
        assert_eq!(show_significant(0.2689402031996471, 3), "0.269");
        assert_eq!(show_significant(-0.0021349221221272363, 3), "-0.00213");
    }

    #[test]
    fn every_role_has_a_range_in_its_unit() {
        let table = ranges().as_ref().expect("plausible.toml parses");
        for role in Role::ALL {
            let r = table
                .get(role.key())
                .unwrap_or_else(|| panic!("no range for `{}`", role.key()));
            assert!(r.min < r.max, "{}", role.key());
            let unit = parse_unit(&r.unit, &no_names()).expect("SI unit");
            assert_eq!(unit.scale, 1.0, "{}", role.key());
            for s in &r.slips {
                let slip = parse_unit(s, &no_names()).expect("slip unit");
                assert_eq!(slip.dim, unit.dim, "{}: {s}", role.key());
                assert_ne!(slip.scale, 1.0, "{}: {s}", role.key());
            }
        }
        assert_eq!(table.len(), Role::ALL.len(), "a range without a role");
    }
}
