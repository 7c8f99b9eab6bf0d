//! Build-time numeric checks of a generated model at its default parameters.
//!
//! The generator evaluates its own IR: it finds the static equilibrium by Newton's method
//! (the same residual and Jacobian the kernel will use), and rejects a spec whose stiffness
//! matrix is singular (a coordinate with no stiffness path), whose mass matrix has a zero
//! pivot (a coordinate with no inertia), or in which a wheel is not pressed onto the road at
//! equilibrium. Each error names the coordinate or element and points at its spec entry; a
//! numeric failure (an overflow, an ill-conditioned stiffness matrix) names the parameter
//! behind it and points at its definition ([`diagnose`]).

mod diagnose;

use std::collections::HashMap;

use vdyn_model::statics::{newton_in, StaticsError, MAX_ITERATIONS};
use vdyn_spec::{Diagnostic, Spec};

use crate::eval::eval_memo;
use crate::ir::Leaf;
use crate::program::Program;

/// What the checks found at the default parameters.
#[derive(Clone, Debug)]
pub struct Checked {
    /// The static equilibrium coordinates.
    pub equilibrium: Vec<f64>,
    /// The value the statics found for each parameter they solve for (spec order).
    pub levels: Vec<f64>,
    /// Newton iterations it took.
    pub iterations: usize,
}

/// Run the checks.
pub fn check(spec: &Spec, prog: &Program) -> Result<Checked, Vec<Diagnostic>> {
    let params = spec.param_values();
    let bounds: Vec<Diagnostic> = prog
        .sys
        .bounds
        .iter()
        .filter_map(|b| {
            let v = crate::eval::eval(&prog.sys.graph, b.value, &|l| match l {
                Leaf::Param(i) => params[i as usize],
                _ => f64::NAN,
            });
            (!b.rule.holds(v)).then(|| {
                Diagnostic::error(
                    b.span,
                    format!("{}, got {}", b.message(), vdyn_spec::units::show_number(v)),
                )
            })
        })
        .collect();
    if !bounds.is_empty() {
        return Err(bounds);
    }
    let n = prog.sys.coords.len();
    // Static unknowns: the coordinates, then the parameters the statics solve for.
    let n_static = prog.sys.static_residual.len();
    let g = &prog.sys.graph;
    let at = |q: &[f64], params: &[f64]| {
        let q = q.to_vec();
        let params = params.to_vec();
        move |l: Leaf| match l {
            Leaf::Param(i) => params[i as usize],
            Leaf::Coord(k) => q[k as usize],
            Leaf::Level(k) => q[n + k as usize],
            _ => 0.0,
        }
    };
    // The kernels' Newton iteration (`vdyn_model::statics`), on the IR.
    let mut q = vec![0.0; n_static];
    for (k, l) in prog.sys.levels.iter().enumerate() {
        q[n + k] = params[l.param] / l.scale;
    }
    let (mut r, mut jac) = (vec![0.0; n_static], vec![0.0; n_static * n_static]);
    let mut memo = HashMap::new();
    let mut evaluations = 0;
    let solved = newton_in(&mut q[..], &mut r[..], &mut jac[..], |q, r, j| {
        evaluations += 1;
        memo.clear();
        let leaf = at(q, &params);
        for (v, &id) in r.iter_mut().zip(&prog.sys.static_residual) {
            *v = eval_memo(g, id, &leaf, &mut memo);
        }
        for (v, &id) in j.iter_mut().zip(&prog.static_jacobian) {
            *v = eval_memo(g, id, &leaf, &mut memo);
        }
    });
    let iterations = match solved {
        Ok(iterations) => iterations,
        Err(StaticsError::NotFinite) => {
            let when = if evaluations <= 1 {
                "at the free configuration".to_string()
            } else {
                format!("after {} Newton steps", evaluations - 1)
            };
            let bad = r.iter().chain(jac.iter()).position(|v| !v.is_finite());
            let (root, k, value) = match bad {
                Some(bad) if bad < n_static => (prog.sys.static_residual[bad], bad, r[bad]),
                Some(bad) => (
                    prog.static_jacobian[bad - n_static],
                    (bad - n_static) / n_static.max(1),
                    jac[bad - n_static],
                ),
                None => (prog.sys.static_residual[0], 0, f64::NAN),
            };
            return Err(vec![not_finite(
                spec, prog, &params, &memo, root, k, value, &when,
            )]);
        }
        Err(StaticsError::Singular { coordinate }) if coordinate >= n => {
            return Err(vec![level_singular(spec, prog, coordinate - n)]);
        }
        Err(StaticsError::Singular { coordinate }) => {
            let column = coordinate.min(n.saturating_sub(1));
            return Err(vec![singular(
                spec,
                prog,
                &params,
                &at(&q, &params),
                &memo,
                column,
            )]);
        }
        Err(StaticsError::NoConvergence { .. }) => {
            let worst = (0..n_static)
                .max_by(|&a, &b| r[a].abs().total_cmp(&r[b].abs()))
                .unwrap_or(0);
            let (span, on) = unknown(spec, prog, worst);
            return Err(vec![Diagnostic::error(
                span,
                format!(
                    "no static equilibrium found for model `{}` in {MAX_ITERATIONS} Newton steps: the largest remaining residual is {:e} on {on}",
                    spec.name, r[worst].abs()
                ),
            )
            .with_help("the statics are strongly nonlinear or have no solution: check the stiffnesses and travels of the elements on this coordinate")]);
        }
    };
    // The solved parameters and what is derived from them, as the kernels' refresh does.
    let mut params = params;
    for (k, l) in prog.sys.levels.iter().enumerate() {
        params[l.param] = q[n + k] * l.scale;
    }
    if !prog.sys.levels.is_empty() {
        for &(i, id) in &prog.sys.derived {
            let v = crate::eval::eval(g, id, &|l| match l {
                Leaf::Param(j) => params[j as usize],
                _ => f64::NAN,
            });
            params[i] = v;
        }
    }
    let leaf = at(&q, &params);
    let mut memo = HashMap::new();
    let mut errors = Vec::new();
    for (j, &d) in prog.pivots.iter().enumerate() {
        let v = eval_memo(g, d, &leaf, &mut memo);
        if v.is_nan() || v <= 0.0 || !v.is_finite() {
            let c = &prog.sys.coords[j];
            errors.push(
                Diagnostic::error(
                    c.span,
                    format!(
                        "coordinate `{}` has no inertia: mass-matrix pivot {v:e} at equilibrium",
                        c.name
                    ),
                )
                .with_help("give the body a mass or inertia for this coordinate"),
            );
        }
    }
    for (e, el) in spec.elements.iter().enumerate() {
        if el.law.schema().contact {
            let delta = eval_memo(g, prog.sys.element_deflections[e], &leaf, &mut memo);
            if delta.is_nan() || delta <= 0.0 {
                errors.push(Diagnostic::error(
                    el.span,
                    format!(
                        "wheel `{}` does not press on the road at static equilibrium ({} compression {delta:e} m)",
                        el.name,
                        el.law.name()
                    ),
                ));
            }
        }
    }
    q.truncate(n);
    if errors.is_empty() {
        Ok(Checked {
            equilibrium: q,
            levels: params_of(prog, &params),
            iterations,
        })
    } else {
        Err(errors)
    }
}

/// The error for a static force (or its Jacobian, `root`, on coordinate `k`) that is not
/// finite: located at the first parameter of the operation that overflows or divides by zero.
#[allow(clippy::too_many_arguments)]
fn not_finite(
    spec: &Spec,
    prog: &Program,
    params: &[f64],
    values: &HashMap<crate::ir::Id, f64>,
    root: crate::ir::Id,
    k: usize,
    value: f64,
    when: &str,
) -> Diagnostic {
    let (at, on) = unknown(spec, prog, k);
    let culprits = diagnose::non_finite_origin(&prog.sys.graph, root, values);
    let span = culprits
        .first()
        .and_then(|&i| spec.params.get(i as usize))
        .map_or(at, |p| p.span);
    let cause = if culprits.is_empty() {
        String::new()
    } else {
        format!(
            ": an operation on {} overflows or divides by zero",
            diagnose::describe_params(spec, params, &culprits)
        )
    };
    Diagnostic::error(
        span,
        // A coordinate's residual is its static (generalised) force.
        format!(
            "the static {} on {on} is {value} {when}{cause}",
            if k < prog.sys.coords.len() {
                "force"
            } else {
                "residual"
            }
        ),
    )
    .with_help(
        "check these values and their units: a value many orders of magnitude off makes the statics overflow",
    )
}

/// The error for a singular static stiffness matrix whose elimination failed at `column`:
/// either a coordinate with no stiffness path, or a stiffness lost in the rounding of a much
/// larger one (double precision cannot resolve them), then located at the parameter that
/// dominates the larger. `values` holds the Jacobian's nodes evaluated at `leaf`.
fn singular(
    spec: &Spec,
    prog: &Program,
    params: &[f64],
    leaf: &dyn Fn(Leaf) -> f64,
    values: &HashMap<crate::ir::Id, f64>,
    column: usize,
) -> Diagnostic {
    let c = &prog.sys.coords[column];
    let g = &prog.sys.graph;
    if let Some(lost) = diagnose::absorbed(g, &prog.static_jacobian, values) {
        let (small, big) = (lost.small_value.abs(), lost.big_value.abs());
        let detail = format!(
            "a stiffness of {small:e} is lost in the rounding of one of {big:e} ({:.0} orders of magnitude larger), so the static stiffness matrix is singular in double precision",
            big.log10() - small.log10()
        );
        let help = format!(
            "coordinate `{}` cannot be solved for; check the value and unit",
            c.name
        );
        if let Some((p, _)) = diagnose::dominant_param(g, lost.big, leaf, params) {
            return Diagnostic::error(
                spec.params[p as usize].span,
                format!(
                    "parameter {} makes the statics ill-conditioned: {detail}",
                    diagnose::describe_params(spec, params, &[p])
                ),
            )
            .with_help(help);
        }
        return Diagnostic::error(
            c.span,
            format!(
                "the statics are ill-conditioned at coordinate `{}`: {detail}",
                c.name
            ),
        )
        .with_help(help);
    }
    Diagnostic::error(
        c.span,
        format!(
            "coordinate `{}` has no stiffness path to the ground: the static stiffness matrix is singular",
            c.name
        ),
    )
    .with_help("connect it to the road through springs or tires, or remove the coordinate")
}

/// The span and a description of static unknown `k`: a coordinate, or after them a parameter
/// the statics solve for.
fn unknown(spec: &Spec, prog: &Program, k: usize) -> (vdyn_spec::Span, String) {
    let n = prog.sys.coords.len();
    match (
        prog.sys.coords.get(k),
        prog.sys.levels.get(k.saturating_sub(n)),
    ) {
        (Some(c), _) => (c.span, format!("coordinate `{}`", c.name)),
        (None, Some(l)) => (
            l.span,
            format!(
                "the `solve` condition of parameter `{}`",
                spec.params[l.param].name
            ),
        ),
        (None, None) => (spec.params[0].span, "the statics".into()),
    }
}

/// The solved parameters' values, in the order of the levels.
fn params_of(prog: &Program, params: &[f64]) -> Vec<f64> {
    prog.sys.levels.iter().map(|l| params[l.param]).collect()
}

/// The error for a `solve` condition the solved parameter cannot move (its column of the
/// static Jacobian is singular): the condition does not depend on the parameter, or another
/// condition already fixes the same thing.
fn level_singular(spec: &Spec, prog: &Program, k: usize) -> Diagnostic {
    let l = &prog.sys.levels[k];
    let name = &spec.params[l.param].name;
    Diagnostic::error(
        l.span,
        format!(
            "parameter `{name}` cannot satisfy its `solve` condition: with it the static stiffness matrix is singular"
        ),
    )
    .with_help(format!(
        "the condition must change when `{name}` changes, and no other condition may fix the same thing"
    ))
}
