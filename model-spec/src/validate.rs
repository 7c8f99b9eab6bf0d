//! Stage 7: checks on the resolved spec that need values or the whole structure: positive
//! masses and inertias, finite parameter-only values, and the joint rules.

use crate::ast::*;
use crate::diag::Ctxt;
use crate::eval::eval;
use crate::items::RawSpec;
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
        .filter(|j| matches!(j.kind, JointKind::Hinge { .. }))
        .map(|j| (1, j.span));
    let internal = spec
        .elements
        .iter()
        .filter(|e| crate::laws::law(&e.law).is_some_and(|l| l.internal))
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
        let target = match &j.kind {
            JointKind::Pin { child, .. } => *child,
            JointKind::Beam { body, .. } | JointKind::Hinge { body, .. } => *body,
        };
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
        match &j.kind {
            JointKind::Pin { parent, child, .. } => {
                if body.dofs.contains(&Pose::Z) {
                    cx.error_help(
                        dof_span(raw, *child, Pose::Z).unwrap_or(j.span),
                        format!("body `{}` is the child of pin joint `{}`, so its heave is not a coordinate", body.name, j.name),
                        Some("remove \"z\" from its dofs".into()),
                    );
                }
                if on_body(spec, *parent) == Some(*child) {
                    cx.error(
                        j.span,
                        format!(
                            "pin joint `{}`: parent point `{}` is on the child body `{}`",
                            j.name, spec.points[*parent].name, body.name
                        ),
                    );
                }
            }
            JointKind::Beam {
                front,
                rear,
                length,
                ..
            } => {
                require_no_dofs(cx, raw, spec, target, j, "beam");
                if front == rear {
                    cx.error(
                        j.span,
                        format!("beam joint `{}` has the same point at both ends", j.name),
                    );
                }
                for end in [front, rear] {
                    if on_body(spec, *end) == Some(target) {
                        cx.error(
                            j.span,
                            format!(
                                "beam joint `{}`: end `{}` is on the beam body `{}` itself",
                                j.name, spec.points[*end].name, body.name
                            ),
                        );
                    }
                }
                positive(
                    cx,
                    length,
                    values,
                    &format!("length of beam joint `{}`", j.name),
                    "m",
                );
            }
            JointKind::Hinge { parent, pivot, .. } => {
                require_no_dofs(cx, raw, spec, target, j, "hinge");
                if *parent == target {
                    cx.error(
                        j.span,
                        format!(
                            "hinge joint `{}` makes body `{}` its own parent",
                            j.name, body.name
                        ),
                    );
                } else if let Some(on) = on_body(spec, *pivot).filter(|b| b != parent) {
                    cx.error(
                        j.span,
                        format!(
                            "hinge joint `{}`: pivot `{}` is on body `{}`, not on the parent `{}`",
                            j.name,
                            spec.points[*pivot].name,
                            spec.bodies[on].name,
                            spec.bodies[*parent].name
                        ),
                    );
                }
            }
        }
    }
    for (bi, b) in spec.bodies.iter().enumerate() {
        if b.dofs.is_empty() && positioned[bi].is_none() {
            cx.error_help(
                b.span,
                format!(
                    "body `{}` has no coordinates and no joint positions it",
                    b.name
                ),
                Some("give it dofs, or connect it with a pin, beam or hinge joint".into()),
            );
        }
    }
}

fn require_no_dofs(cx: &mut Ctxt, raw: &RawSpec, spec: &Spec, body: usize, j: &Joint, kind: &str) {
    if let Some((_, span)) = raw.bodies[body].dofs.first() {
        cx.error_help(
            *span,
            format!(
                "body `{}` is positioned by {kind} joint `{}`, so it has no coordinates of its own",
                spec.bodies[body].name, j.name
            ),
            Some("use `dofs = []`".into()),
        );
    }
}

fn dof_span(raw: &RawSpec, body: usize, pose: Pose) -> Option<Span> {
    raw.bodies[body]
        .dofs
        .iter()
        .find(|(p, _)| *p == pose)
        .map(|(_, s)| *s)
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
        if let JointKind::Pin { x, y, .. } = &j.kind {
            check(x, format!("`x` of joint `{}`", j.name));
            check(y, format!("`y` of joint `{}`", j.name));
        }
    }
    for r in &spec.roads {
        check(&r.offset, format!("offset of road `{}`", r.name));
    }
    for e in &spec.elements {
        for (k, a) in &e.args {
            check(a, format!("argument `{k}` of element `{}`", e.name));
        }
    }
}
