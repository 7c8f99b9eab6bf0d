//! Stage 7: checks on the resolved spec that need values or the whole structure: positive
//! masses and inertias, finite parameter-only values, and the joint rules.

use crate::ast::*;
use crate::diag::Ctxt;
use crate::eval::eval;
use crate::items::{RawJoint, RawSpec};
use crate::joints::{FieldRole, JointType};
use crate::limits::{exceeded, MAX_COORDINATES};

/// Runs every check, recording all failures.
pub(crate) fn validate(cx: &mut Ctxt, raw: &RawSpec, spec: &Spec) {
    check_coordinate_count(cx, spec);
    let values = spec.param_values();
    check_params(cx, spec, &values);
    if cx.has_errors() {
        // Everything below evaluates with these values.
        return;
    }
    let g = values[spec.gravity];
    if g <= 0.0 || !g.is_finite() {
        cx.error(
            raw.gravity.span,
            format!(
                "gravity parameter `{}` must be positive, got {g}",
                spec.params[spec.gravity].name
            ),
        );
    }
    check_bodies(cx, raw, spec, &values);
    check_joints(cx, raw, spec, &values);
    check_finite(cx, spec, &values);
}

/// At most [`MAX_COORDINATES`]: reported at the entry that adds the first one past it.
fn check_coordinate_count(cx: &mut Ctxt, spec: &Spec) {
    let dofs = spec.bodies.iter().map(|b| (b.dofs.len(), b.span));
    let hinges = spec
        .joints
        .iter()
        .filter(|j| j.kind.ty().schema().coordinate.is_some())
        .map(|j| (1, j.span));
    let internal = spec
        .elements
        .iter()
        .filter(|e| e.law.schema().internal)
        .map(|e| (1, e.span));
    let mut total = 0;
    for (n, span) in dofs.chain(hinges).chain(internal) {
        total += n;
        if total > MAX_COORDINATES {
            cx.error_help(
                span,
                format!("the model has too many coordinates: {}", exceeded("coordinates", MAX_COORDINATES)),
                Some("the coordinates are the bodies' dofs, one per hinge joint and one per air spring; the generator's work grows with their square".into()),
            );
            return;
        }
    }
}

fn check_params(cx: &mut Ctxt, spec: &Spec, values: &[f64]) {
    for (p, v) in spec.params.iter().zip(values) {
        if let ParamValue::Derived(e) = &p.value {
            if !v.is_finite() {
                cx.error_help(
                    e.span,
                    format!(
                        "parameter `{}` evaluates to {v} with the default values",
                        p.name
                    ),
                    Some(format!(
                        "check `{}` for a division by zero or a root of a negative number",
                        e.text
                    )),
                );
            }
        }
    }
}

fn positive(cx: &mut Ctxt, e: &Expr, values: &[f64], what: &str, unit: &str) {
    let v = eval(&e.node, values);
    if !(v > 0.0 && v.is_finite()) {
        cx.error(e.span, format!("{what} must be positive, got {v} {unit}"));
    }
}

fn check_bodies(cx: &mut Ctxt, raw: &RawSpec, spec: &Spec, values: &[f64]) {
    for (b, rb) in spec.bodies.iter().zip(&raw.bodies) {
        let name = &b.name;
        positive(cx, &b.mass, values, &format!("mass of body `{name}`"), "kg");
        if let Some(j) = &b.pitch_inertia {
            positive(
                cx,
                j,
                values,
                &format!("pitch_inertia of body `{name}`"),
                "kg·m²",
            );
        }
        if let Some(j) = &b.roll_inertia {
            positive(
                cx,
                j,
                values,
                &format!("roll_inertia of body `{name}`"),
                "kg·m²",
            );
        }
        for (pose, span) in &rb.dofs {
            let (missing, coord, field) = match pose {
                Pose::Pitch => (b.pitch_inertia.is_none(), "pitch", "pitch_inertia"),
                Pose::Roll => (b.roll_inertia.is_none(), "roll", "roll_inertia"),
                Pose::Z => (false, "", ""),
            };
            if missing {
                cx.error_help(
                    *span,
                    format!("body `{name}` has a {coord} coordinate but no {field}"),
                    Some(format!("add `{field} = \"...\"` to body `{name}`")),
                );
            }
        }
    }
}

fn check_joints(cx: &mut Ctxt, raw: &RawSpec, spec: &Spec, values: &[f64]) {
    let mut positioned: Vec<Option<usize>> = vec![None; spec.bodies.len()];
    for (ji, j) in spec.joints.iter().enumerate() {
        let target = j.kind.target();
        let body = &spec.bodies[target];
        if let Some(first) = positioned[target] {
            cx.error_help(
                raw.joints[ji].span,
                format!(
                    "body `{}` is positioned by two joints, `{}` and `{}`",
                    body.name, spec.joints[first].name, j.name
                ),
                Some(format!(
                    "`{}` is at {}",
                    spec.joints[first].name,
                    spec.sources.location(spec.joints[first].span)
                )),
            );
        } else {
            positioned[target] = Some(ji);
        }
        check_joint_fields(cx, raw, spec, values, j, &raw.joints[ji]);
    }
    for (bi, b) in spec.bodies.iter().enumerate() {
        if b.dofs.is_empty() && positioned[bi].is_none() {
            cx.error_help(
                b.span,
                format!(
                    "body `{}` has no coordinates and no joint positions it",
                    b.name
                ),
                Some(format!(
                    "give it dofs, or connect it with a {} joint",
                    JointType::ALL
                        .iter()
                        .map(|k| k.name())
                        .collect::<Vec<_>>()
                        .join(", ")
                )),
            );
        }
    }
}

/// The rules of a joint's schema: the poses it sets are not the target's dofs, its points
/// are not on the target (and on the body their schema names), no point is given twice, no
/// other body is the target, lengths are positive.
fn check_joint_fields(
    cx: &mut Ctxt,
    raw: &RawSpec,
    spec: &Spec,
    values: &[f64],
    j: &Joint,
    rj: &RawJoint,
) {
    let schema = j.kind.ty().schema();
    let kind = schema.name;
    let target = j.kind.target();
    let body = &spec.bodies[target];
    let taken: Vec<(Pose, Span)> = raw.bodies[target]
        .dofs
        .iter()
        .filter(|(p, _)| schema.sets.contains(p))
        .copied()
        .collect();
    if let Some((_, span)) = taken.first() {
        if schema.sets.len() == 3 {
            cx.error_help(
                *span,
                format!(
                    "body `{}` is positioned by {kind} joint `{}`, so it has no coordinates of its own",
                    body.name, j.name
                ),
                Some("use `dofs = []`".into()),
            );
        } else {
            let poses: Vec<&str> = taken.iter().map(|(p, _)| pose_name(*p)).collect();
            cx.error_help(
                *span,
                format!(
                    "body `{}` is positioned by {kind} joint `{}`, which sets its {}: not a coordinate of its own",
                    body.name,
                    j.name,
                    poses.join(" and ")
                ),
                Some(format!(
                    "remove {} from its dofs",
                    poses
                        .iter()
                        .map(|p| format!("\"{p}\""))
                        .collect::<Vec<_>>()
                        .join(", ")
                )),
            );
        }
    }
    let mut points: Vec<(&str, usize)> = Vec::new();
    let mut bodies: Vec<(&str, usize)> = Vec::new();
    for (f, value) in &rj.fields {
        match f.role {
            FieldRole::Point { .. } => {
                points.extend(spec.point_index(&value.text).map(|p| (f.key, p)))
            }
            FieldRole::Body => bodies.extend(spec.body_index(&value.text).map(|b| (f.key, b))),
            FieldRole::Target | FieldRole::Length | FieldRole::Offset => {}
        }
    }
    for (i, &(key, p)) in points.iter().enumerate() {
        if let Some((first, _)) = points[..i].iter().find(|(_, q)| *q == p) {
            cx.error(
                j.span,
                format!(
                    "{kind} joint `{}` has point `{}` as both `{first}` and `{key}`",
                    j.name, spec.points[p].name
                ),
            );
            continue;
        }
        let on = on_body(spec, p);
        if on == Some(target) {
            cx.error(
                j.span,
                format!(
                    "{kind} joint `{}`: `{key}` point `{}` is on body `{}`, the body the joint positions",
                    j.name, spec.points[p].name, body.name
                ),
            );
            continue;
        }
        let must = schema
            .fields
            .iter()
            .find(|f| f.key == key)
            .and_then(|f| match f.role {
                FieldRole::Point { on } => on,
                _ => None,
            });
        let host = must.and_then(|m| bodies.iter().find(|(k, _)| *k == m));
        if let (Some(&(hk, h)), Some(on)) = (host, on) {
            if on != h && h != target {
                cx.error(
                    j.span,
                    format!(
                        "{kind} joint `{}`: {key} `{}` is on body `{}`, not on the {hk} `{}`",
                        j.name, spec.points[p].name, spec.bodies[on].name, spec.bodies[h].name
                    ),
                );
            }
        }
    }
    for &(key, b) in &bodies {
        if b == target {
            cx.error(
                j.span,
                format!(
                    "{kind} joint `{}` makes body `{}` its own {key}",
                    j.name, body.name
                ),
            );
        }
    }
    for (key, e) in j.kind.exprs() {
        let role = schema.fields.iter().find(|f| f.key == key).map(|f| f.role);
        if role == Some(FieldRole::Length) {
            positive(
                cx,
                e,
                values,
                &format!("{key} of {kind} joint `{}`", j.name),
                "m",
            );
        }
    }
}

fn pose_name(p: Pose) -> &'static str {
    match p {
        Pose::Z => "z",
        Pose::Pitch => "pitch",
        Pose::Roll => "roll",
    }
}

fn on_body(spec: &Spec, point: usize) -> Option<usize> {
    match &spec.points[point].def {
        PointDef::OnBody { body, .. } => Some(*body),
        PointDef::Expr(_) => None,
    }
}

/// Every parameter-only value must be finite with the default values.
fn check_finite(cx: &mut Ctxt, spec: &Spec, values: &[f64]) {
    let mut check = |e: &Expr, what: String| {
        let v = eval(&e.node, values);
        if !v.is_finite() {
            cx.error(
                e.span,
                format!("{what} evaluates to {v} with the default values"),
            );
        }
    };
    for p in &spec.points {
        if let PointDef::OnBody { x, y, .. } = &p.def {
            check(x, format!("`x` of point `{}`", p.name));
            check(y, format!("`y` of point `{}`", p.name));
        }
    }
    for j in &spec.joints {
        let schema = j.kind.ty().schema();
        for (key, e) in j.kind.exprs() {
            // Lengths are checked positive (which a non-finite value is not) above.
            if schema
                .fields
                .iter()
                .any(|f| f.key == key && f.role == FieldRole::Offset)
            {
                check(e, format!("`{key}` of joint `{}`", j.name));
            }
        }
    }
    for r in &spec.roads {
        check(&r.offset, format!("offset of road `{}`", r.name));
    }
    for e in &spec.elements {
        for (k, a) in &e.args {
            check(a, format!("argument `{}` of element `{}`", k.key(), e.name));
        }
    }
}
