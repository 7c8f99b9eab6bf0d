//! The dimension check: every parameter's unit parses and is SI, every derived parameter's
//! expression has its declared unit, and every body field, point coordinate, joint field,
//! road offset, law argument and output has the unit it must have.

use std::collections::HashMap;

use crate::ast::{Element, Expr, JointKind, ParamValue, PointDef, SourceMap, Span, Spec};
use crate::diag::{Ctxt, Diagnostic};
use crate::joints::FieldRole;
use crate::laws::{Arg, EndsSyntax};

use super::dim::{Dim, Exponent};
use super::infer::{Env, Q};
use super::parse::{no_names, parse_unit, Names, Unit, UnitError};

fn err(cx: &mut Ctxt, span: Span, message: impl Into<String>) {
    cx.once_per_span(Diagnostic::error(span, message));
}

fn err_help(cx: &mut Ctxt, span: Span, message: impl Into<String>, help: Option<String>) {
    cx.once_per_span(Diagnostic::error(span, message).with_help_opt(help));
}

/// The dimensions the check found: what the plausibility warnings build on.
pub(crate) struct Dims {
    /// Each parameter's declared dimension (`None` when its unit is broken).
    pub params: Vec<Option<Dim>>,
    /// Each element's deflection dimension `D` (`None` when unknown).
    pub elements: Vec<Option<Dim>>,
}

fn si(text: &str) -> Dim {
    parse_unit(text, &no_names())
        .map(|u| u.dim)
        .unwrap_or_else(|e| unreachable!("`{text}` is an SI unit: {e:?}"))
}

/// The span of bytes `start..end` of a unit string written verbatim at `span` (quotes
/// included), or `span` itself when the source spells it otherwise.
fn unit_sub_span(sources: &SourceMap, span: Span, text: &str, start: usize, end: usize) -> Span {
    let written = sources
        .file(span.file)
        .and_then(|f| f.text.get(span.start..span.end))
        .unwrap_or("");
    let inner = written
        .strip_prefix(['"', '\''])
        .and_then(|w| w.strip_suffix(['"', '\'']));
    match inner.and_then(|i| i.find(text).filter(|_| !text.is_empty())) {
        Some(at) => {
            let base = span.start + 1 + at;
            Span {
                file: span.file,
                start: base + start,
                end: base + end.max(start + 1).min(text.len().max(start + 1)),
            }
        }
        None => span,
    }
}

/// A unit string as a message quotes it: whole when short, else its start and its length
/// (a 10 KB unit is not repeated in the error's header; the source line shows where).
fn shown(text: &str) -> String {
    const MOST: usize = 60;
    if text.chars().count() <= MOST {
        return text.to_string();
    }
    let start: String = text.chars().take(40).collect();
    format!("{start}… ({} characters)", text.chars().count())
}

fn unit_error(
    cx: &mut Ctxt,
    sources: &SourceMap,
    span: Span,
    text: &str,
    what: &str,
    e: UnitError,
) {
    cx.once_per_span(
        Diagnostic::error(
            unit_sub_span(sources, span, text, e.start, e.end),
            format!("unit `{}` of {what}: {}", shown(text), e.message),
        )
        .with_help_opt(e.help),
    );
}

/// The error for a unit that is not coherent SI (`km/h`, `mm`, `t`): vdyn reads every value
/// as SI, so the number would be silently wrong.
fn not_si(cx: &mut Ctxt, span: Span, text: &str, what: &str, unit: &Unit, value: Option<f64>) {
    let si_unit = unit.dim.to_string();
    let help = match value {
        Some(v) => format!(
            "vdyn reads every value in SI units: write `value = {}` with `unit = \"{si_unit}\"`",
            v * unit.scale
        ),
        None => format!(
            "vdyn computes in SI units: declare `{si_unit}` and convert in the expression (1 {text} = {} {si_unit})",
            unit.scale
        ),
    };
    cx.once_per_span(
        Diagnostic::error(
            span,
            format!(
                "unit `{}` of {what} is not an SI unit: 1 {} is {} {si_unit}",
                shown(text),
                shown(text),
                unit.scale
            ),
        )
        .with_help(help),
    );
}

/// Runs the check, recording every mismatch.
pub(crate) fn check(cx: &mut Ctxt, spec: &Spec) -> Dims {
    let params = param_dims(cx, spec);
    let mut dims = Dims {
        params,
        elements: vec![None; spec.elements.len()],
    };
    for (i, el) in spec.elements.iter().enumerate() {
        dims.elements[i] = deflection(cx, spec, &dims, el);
    }
    let env = Env {
        spec,
        params: &dims.params,
        elements: &dims.elements,
    };
    derived_params(cx, spec, &env);
    let (kg, m, inertia) = (si("kg"), si("m"), si("kg*m^2"));
    if let Some(Some(g)) = dims.params.get(spec.gravity) {
        let want = si("m/s^2");
        if *g != want {
            let p = &spec.params[spec.gravity];
            err(
                cx,
                p.unit_span,
                format!(
                    "the gravity parameter `{}` must be in {want}, got {g}",
                    p.name
                ),
            );
        }
    }
    for b in &spec.bodies {
        let of = |f: &str| format!("`{f}` of body `{}`", b.name);
        expect(cx, &env, &b.mass, &kg, &of("mass"));
        if let Some(j) = &b.pitch_inertia {
            expect(cx, &env, j, &inertia, &of("pitch_inertia"));
        }
        if let Some(j) = &b.roll_inertia {
            expect(cx, &env, j, &inertia, &of("roll_inertia"));
        }
    }
    for p in &spec.points {
        let of = |f: &str| format!("`{f}` of point `{}`", p.name);
        match &p.def {
            PointDef::OnBody { x, y, plus, .. } => {
                expect(cx, &env, x, &m, &of("x"));
                expect(cx, &env, y, &m, &of("y"));
                if let Some(plus) = plus {
                    expect(cx, &env, plus, &m, &of("plus"));
                }
            }
            PointDef::Expr(z) => expect(cx, &env, z, &m, &of("z")),
        }
    }
    for j in &spec.joints {
        joint(cx, &env, &j.name, &j.kind, &m);
    }
    for r in &spec.roads {
        expect(
            cx,
            &env,
            &r.offset,
            &m,
            &format!("`offset` of road `{}`", r.name),
        );
    }
    for (i, el) in spec.elements.iter().enumerate() {
        if let Some(d) = &dims.elements[i] {
            law_args(cx, &env, el, d);
        }
    }
    outputs(cx, spec, &env);
    solve_conditions(cx, spec, &env);
    dims
}

/// A `solve` condition may have any unit, but must have one (`trailer.pitch + l4` is an error).
fn solve_conditions(cx: &mut Ctxt, spec: &Spec, env: &Env) {
    for p in &spec.params {
        if let Some(e) = &p.solve {
            if let Err(m) = env.infer(&e.node) {
                err(
                    cx,
                    e.span,
                    format!("`solve` of parameter `{}`: {m}", p.name),
                );
            }
        }
    }
}

/// Declared dimensions of the parameters; unit errors reported.
fn param_dims(cx: &mut Ctxt, spec: &Spec) -> Vec<Option<Dim>> {
    let index: HashMap<&str, usize> = spec
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.as_str(), i))
        .collect();
    let exponent = |n: &str| -> Result<Exponent, String> {
        let i = *index
            .get(n)
            .ok_or_else(|| format!("exponent `{n}` is not a parameter"))?;
        let p = &spec.params[i];
        match parse_unit(&p.unit, &no_names()) {
            Ok(u) if u.dim.is_one() => Ok(Exponent::param(i, n)),
            _ => Err(format!(
                "exponent `{n}` must be a dimensionless parameter, but its unit is `{}`",
                p.unit
            )),
        }
    };
    let names = Names {
        symbol: &|_| None,
        exponent: &exponent,
    };
    let mut dims = Vec::with_capacity(spec.params.len());
    for p in &spec.params {
        let what = format!("parameter `{}`", p.name);
        match parse_unit(&p.unit, &names) {
            Ok(u) => {
                if u.scale != 1.0 {
                    let value = match p.value {
                        ParamValue::Value(v) => Some(v),
                        ParamValue::Derived(_) => None,
                    };
                    not_si(cx, p.unit_span, &p.unit, &what, &u, value);
                }
                dims.push(Some(u.dim));
            }
            Err(e) => {
                unit_error(cx, &spec.sources, p.unit_span, &p.unit, &what, e);
                dims.push(None);
            }
        }
    }
    dims
}

fn derived_params(cx: &mut Ctxt, spec: &Spec, env: &Env) {
    for (p, d) in spec.params.iter().zip(env.params) {
        let (ParamValue::Derived(e), Some(d)) = (&p.value, d) else {
            continue;
        };
        match env.infer(&e.node) {
            Ok(Q::Known(got)) if got != *d => err_help(
                cx,
                e.span,
                format!(
                    "parameter `{}` is declared in {}, but its expression `{}` is in {got}",
                    p.name,
                    declared(&p.unit, d),
                    e.text
                ),
                Some("correct the unit or the expression".into()),
            ),
            Ok(_) => {}
            Err(m) => err(cx, e.span, format!("parameter `{}`: {m}", p.name)),
        }
    }
}

/// A declared unit as shown: the dimension, and the text as written when it differs.
fn declared(text: &str, d: &Dim) -> String {
    let shown = d.to_string();
    if shown == text.trim() {
        shown
    } else if text.trim().is_empty() {
        format!("{shown} (an empty unit is dimensionless)")
    } else {
        format!("{shown} (`{text}`)")
    }
}

/// Records an error unless `e` is in `want` (a number takes any unit).
fn expect(cx: &mut Ctxt, env: &Env, e: &Expr, want: &Dim, what: &str) {
    match env.infer(&e.node) {
        Ok(Q::Known(got)) if got != *want => err(
            cx,
            e.span,
            format!("{what} must be in {want}, got {got} from `{}`", e.text),
        ),
        Ok(_) => {}
        Err(m) => err(cx, e.span, format!("{what}: {m}")),
    }
}

fn joint(cx: &mut Ctxt, env: &Env, name: &str, kind: &JointKind, m: &Dim) {
    let schema = kind.ty().schema();
    for (key, e) in kind.exprs() {
        let role = schema.fields.iter().find(|f| f.key == key).map(|f| f.role);
        if let Some(FieldRole::Length | FieldRole::Offset) = role {
            expect(cx, env, e, m, &format!("`{key}` of joint `{name}`"));
        }
    }
}

/// The unit `D` of an element's ends: both ends agree (a tire's road is in m).
fn deflection(cx: &mut Ctxt, spec: &Spec, dims: &Dims, el: &Element) -> Option<Dim> {
    let env = Env {
        spec,
        params: &dims.params,
        elements: &[],
    };
    let mut ends = Vec::with_capacity(2);
    for e in &el.ends {
        match env.infer(&e.node) {
            Ok(q) => ends.push(q),
            Err(m) => {
                err(cx, e.span, format!("end of element `{}`: {m}", el.name));
                return None;
            }
        }
    }
    if el.law.schema().ends == EndsSyntax::Tire {
        // The road is in m; the wheel is a height.
        let m = si("m");
        if let Q::Known(d) = &ends[1] {
            if *d != m {
                err(
                    cx,
                    el.ends[1].span,
                    format!(
                        "`wheel` of tire `{}` must be a height in m, got {d} from `{}`",
                        el.name, el.ends[1].text
                    ),
                );
                return None;
            }
        }
        return Some(m);
    }
    match (&ends[0], &ends[1]) {
        (Q::Known(a), Q::Known(b)) if a != b => {
            err(
                cx,
                el.ends[1].span,
                format!(
                    "the ends of element `{}` are in different units: `{}` is {a}, `{}` is {b}",
                    el.name, el.ends[0].text, el.ends[1].text
                ),
            );
            None
        }
        (Q::Known(d), _) | (_, Q::Known(d)) => Some(d.clone()),
        _ => None,
    }
}

fn law_args(cx: &mut Ctxt, env: &Env, el: &Element, d: &Dim) {
    let schema = el.law.schema();
    let given: HashMap<Arg, &Expr> = el.args.iter().map(|(a, e)| (*a, e)).collect();
    for (arg, expr) in &el.args {
        let a = arg.schema();
        let exponent = |n: &str| -> Result<Exponent, String> {
            let other = el
                .law
                .arg(n)
                .ok_or_else(|| format!("`{n}` is not an argument of law `{}`", schema.name))?;
            let e = given
                .get(&other)
                .ok_or_else(|| format!("argument `{n}` is not given"))?;
            env.linear(&e.node).ok_or_else(|| {
                format!(
                    "the unit of `{}` has the exponent `{n}`, so `{n}` must be a number or linear in parameters, got `{}`",
                    a.key, e.text
                )
            })
        };
        let symbol = |s: &str| (s == "D").then(|| d.clone());
        let names = Names {
            symbol: &symbol,
            exponent: &exponent,
        };
        let want = match parse_unit(a.unit, &names) {
            Ok(u) => u.dim,
            Err(e) => {
                err(
                    cx,
                    expr.span,
                    format!(
                        "argument `{}` of element `{}`: {}",
                        a.key, el.name, e.message
                    ),
                );
                continue;
            }
        };
        expect(
            cx,
            env,
            expr,
            &want,
            &format!("argument `{}` of {} `{}`", a.key, schema.name, el.name),
        );
    }
}

fn outputs(cx: &mut Ctxt, spec: &Spec, env: &Env) {
    for o in &spec.outputs {
        let what = format!("output `{}`", o.name);
        let unit = match parse_unit(&o.unit, &no_names()) {
            Ok(u) => u,
            Err(e) => {
                unit_error(cx, &spec.sources, o.unit_span, &o.unit, &what, e);
                continue;
            }
        };
        if unit.scale != 1.0 {
            not_si(cx, o.unit_span, &o.unit, &what, &unit, None);
            continue;
        }
        match env.infer(&o.expr.node) {
            Ok(Q::Known(got)) if got != unit.dim => err_help(
                cx,
                o.expr.span,
                format!(
                    "output `{}` is declared in {}, but `{}` is in {got}",
                    o.name,
                    declared(&o.unit, &unit.dim),
                    o.expr.text
                ),
                Some(format!(
                    "write `unit = \"{got}\"`, or correct the expression"
                )),
            ),
            Ok(_) => {}
            Err(m) => err(cx, o.expr.span, format!("{what}: {m}")),
        }
    }
}
