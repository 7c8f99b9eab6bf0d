//! Build-time numeric checks of a generated model at its default parameters and at both
//! ends of every parameter `range`.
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

use vdyn_model::statics::{newton_levelled_in, StaticsError, MAX_ITERATIONS};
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

/// Run the checks at the default parameters, then at each end of every given parameter's
/// `range` (the others at their defaults): a range promises a model that runs anywhere in
/// it, so an end that breaks a bound, has no finite equilibrium or lifts a wheel is an error
/// at the range, with what fails there.
pub fn check(spec: &Spec, prog: &Program) -> Result<Checked, Vec<Diagnostic>> {
    let defaults = spec.param_values();
    let checked = check_at(spec, prog, defaults.clone())?;
    let show = vdyn_spec::units::show_number;
    let mut errors = Vec::new();
    for (i, p) in spec.params.iter().enumerate() {
        let given = p.solve.is_none() && matches!(p.value, vdyn_spec::ParamValue::Value(_));
        let Some(range) = p.range.filter(|_| given) else {
            continue;
        };
        for (end, v) in [("low", range.lo), ("high", range.hi)] {
            let mut params = defaults.clone();
            params[i] = v;
            rederive(prog, &mut params);
            let Err(found) = check_at(spec, prog, params) else {
                continue;
            };
            let first = &found[0];
            let at = first
                .location(&spec.sources)
                .map(|l| format!(" (at {l})"))
                .unwrap_or_default();
            errors.push(
                Diagnostic::error(
                    range.span,
                    format!(
                        "with `{}` at the {end} end of its range ({} {}) the model cannot run: {}{at}",
                        p.name,
                        show(v),
                        p.unit,
                        first.message
                    ),
                )
                .with_help(
                    "narrow the range to where the model runs, or fix what fails there; a study perturbs the parameter to both ends",
                ),
            );
        }
    }
    if errors.is_empty() {
        Ok(checked)
    } else {
        Err(errors)
    }
}

/// Run the checks at parameter values `params` (derived ones derived).
fn check_at(spec: &Spec, prog: &Program, params: Vec<f64>) -> Result<Checked, Vec<Diagnostic>> {
    let bounds = broken_bounds(prog, &params, "");
    if !bounds.is_empty() {
        return Err(bounds);
    }
    let n = prog.sys.coords.len();
    let n_static = prog.sys.static_residual.len();
    let g = &prog.sys.graph;
    let mut q = start(prog, &params);
    let (mut r, mut jac) = (vec![0.0; n_static], vec![0.0; n_static * n_static]);
    let mut memo = HashMap::new();
    let mut evaluations = 0;
    let solved = statics(
        prog,
        &params,
        &mut q,
        &mut r,
        &mut jac,
        &mut memo,
        &mut evaluations,
    );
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
                &at(n, &q, &params),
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
    let given = params.clone();
    let mut params = params;
    if !prog.sys.levels.is_empty() {
        rederive_levels(prog, &q, &mut params);
    }
    let leaf = at(n, &q, &params);
    let mut memo = HashMap::new();
    let mut errors = solved_out_of_range(spec, prog, &given, &params);
    if !prog.sys.levels.is_empty() {
        errors.extend(broken_bounds(
            prog,
            &params,
            " after the statics solved their parameters",
        ));
    }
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

/// The bounds `params` break, each an error at its spec entry (`when` ends the message).
fn broken_bounds(prog: &Program, params: &[f64], when: &str) -> Vec<Diagnostic> {
    prog.sys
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
                    format!(
                        "{}, got {}{when}",
                        b.message(),
                        vdyn_spec::units::show_number(v)
                    ),
                )
            })
        })
        .collect()
}

/// How the IR's leaves read at static unknowns `q` (the `n` coordinates, then the solved
/// parameters' unknowns) and parameter values `params`.
fn at(n: usize, q: &[f64], params: &[f64]) -> impl Fn(Leaf) -> f64 {
    let q = q.to_vec();
    let params = params.to_vec();
    move |l: Leaf| match l {
        Leaf::Param(i) => params[i as usize],
        Leaf::Coord(k) => q[k as usize],
        Leaf::Level(k) => q[n + k as usize],
        _ => 0.0,
    }
}

/// Where the statics start: the free configuration, each solved parameter at its value.
fn start(prog: &Program, params: &[f64]) -> Vec<f64> {
    let n = prog.sys.coords.len();
    let mut q = vec![0.0; prog.sys.static_residual.len()];
    for (k, l) in prog.sys.levels.iter().enumerate() {
        q[n + k] = params[l.param] / l.scale;
    }
    q
}

/// The kernels' Newton iteration (`vdyn_model::statics::newton_levelled`) on the IR, from `q`: iterations,
/// or why it failed (`r`, `jac` and `memo` then hold the last evaluation).
fn statics(
    prog: &Program,
    params: &[f64],
    q: &mut [f64],
    r: &mut [f64],
    jac: &mut [f64],
    memo: &mut HashMap<crate::ir::Id, f64>,
    evaluations: &mut usize,
) -> Result<usize, StaticsError> {
    let n = prog.sys.coords.len();
    let g = &prog.sys.graph;
    let mut start = vec![0.0; q.len()];
    newton_levelled_in(q, r, jac, n, &mut start, |q, r, j| {
        *evaluations += 1;
        memo.clear();
        let leaf = at(n, q, params);
        for (v, &id) in r.iter_mut().zip(&prog.sys.static_residual) {
            *v = eval_memo(g, id, &leaf, memo);
        }
        for (v, &id) in j.iter_mut().zip(&prog.static_jacobian) {
            *v = eval_memo(g, id, &leaf, memo);
        }
    })
}

/// Recompute the derived parameters from the others, in dependency order.
fn rederive(prog: &Program, params: &mut [f64]) {
    rederive_but(prog, params, None);
}

/// [`rederive`], keeping parameter `keep` (a derived one moved on purpose) as it is.
fn rederive_but(prog: &Program, params: &mut [f64], keep: Option<usize>) {
    for &(i, id) in &prog.sys.derived {
        if Some(i) == keep {
            continue;
        }
        let v = crate::eval::eval(&prog.sys.graph, id, &|l| match l {
            Leaf::Param(j) => params[j as usize],
            _ => f64::NAN,
        });
        params[i] = v;
    }
}

/// The solved parameters `params` (after the statics) outside their spec `range`, each an
/// error naming the value, the range and the given parameters that move it most (each
/// raised 1 % alone from `given`, the statics solved again): for a levelling valve set
/// beyond its spring's stroke, the pressure or load that should have been re-derived.
fn solved_out_of_range(
    spec: &Spec,
    prog: &Program,
    given: &[f64],
    params: &[f64],
) -> Vec<Diagnostic> {
    let show = vdyn_spec::units::show_number;
    let mut errors = Vec::new();
    for l in &prog.sys.levels {
        let p = &spec.params[l.param];
        let Some(range) = &p.range else { continue };
        let v = params[l.param];
        if (range.lo..=range.hi).contains(&v) {
            continue;
        }
        let mut drivers: Vec<(f64, &vdyn_spec::ast::Param)> = spec
            .params
            .iter()
            .enumerate()
            .filter(|(i, q)| q.solve.is_none() && given[*i] != 0.0 && *i != l.param)
            .filter_map(|(i, q)| {
                let mut moved = given.to_vec();
                moved[i] *= 1.01;
                rederive_but(prog, &mut moved, Some(i));
                let mut q0 = start(prog, &moved);
                let m = q0.len();
                let (mut r, mut jac) = (vec![0.0; m], vec![0.0; m * m]);
                let (mut memo, mut evaluations) = (HashMap::new(), 0);
                statics(
                    prog,
                    &moved,
                    &mut q0,
                    &mut r,
                    &mut jac,
                    &mut memo,
                    &mut evaluations,
                )
                .ok()?;
                let n = prog.sys.coords.len();
                let change =
                    q0[n + prog.sys.levels.iter().position(|x| x.param == l.param)?] * l.scale - v;
                (change.is_finite() && change != 0.0).then_some((change, q))
            })
            .collect();
        drivers.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()));
        let named: Vec<String> = drivers
            .iter()
            .take(3)
            .map(|(d, q)| {
                let sign = if *d > 0.0 { "+" } else { "" };
                let how = match &q.value {
                    vdyn_spec::ParamValue::Derived(e) => format!(" = {}", e.text),
                    vdyn_spec::ParamValue::Value(_) => String::new(),
                };
                format!(
                    "`{}`{how} ({sign}{} {} per 1 % more)",
                    q.name,
                    vdyn_spec::units::show_significant(*d, 3),
                    p.unit
                )
            })
            .collect();
        let mut d = Diagnostic::error(
            p.span,
            format!(
                "the statics solve `{}` = {} {}, outside its range [{}, {}] {}",
                p.name,
                vdyn_spec::units::show_significant(v, 3),
                p.unit,
                show(range.lo),
                show(range.hi),
                p.unit
            ),
        );
        if !named.is_empty() {
            d = d.with_help(format!(
                "it moves most with {}: re-derive the given values for this vehicle (for a levelling valve: the spring pressure for its number of springs and load)",
                named.join(", ")
            ));
        }
        errors.push(d);
    }
    errors
}

/// Write the solved parameters of static unknowns `q` into `params` and re-derive.
fn rederive_levels(prog: &Program, q: &[f64], params: &mut [f64]) {
    let n = prog.sys.coords.len();
    for (k, l) in prog.sys.levels.iter().enumerate() {
        params[l.param] = q[n + k] * l.scale;
    }
    rederive(prog, params);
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
