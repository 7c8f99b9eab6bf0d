//! Build-time numeric checks of a generated model at its default parameters.
//!
//! The generator evaluates its own IR: it finds the static equilibrium by Newton's method
//! (the same residual and Jacobian the kernel will use), and rejects a spec whose stiffness
//! matrix is singular (a coordinate with no stiffness path), whose mass matrix has a zero
//! pivot (a coordinate with no inertia), or in which a wheel is not pressed onto the road at
//! equilibrium. Each error names the coordinate or element and points at its spec entry.

use std::collections::HashMap;

use vdyn_spec::{Diagnostic, Spec};

use crate::eval::eval_memo;
use crate::ir::Leaf;
use crate::program::Program;

/// What the checks found at the default parameters.
#[derive(Clone, Debug)]
pub struct Checked {
    /// The static equilibrium coordinates.
    pub equilibrium: Vec<f64>,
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
            let ok = if b.strict { v > 0.0 } else { v >= 0.0 };
            (!ok).then(|| Diagnostic {
                span: Some(b.span),
                message: format!("{}, got {v}", b.message()),
                help: None,
            })
        })
        .collect();
    if !bounds.is_empty() {
        return Err(bounds);
    }
    let n = prog.sys.coords.len();
    let g = &prog.sys.graph;
    let at = |q: &[f64]| {
        let q = q.to_vec();
        let params = params.clone();
        move |l: Leaf| match l {
            Leaf::Param(i) => params[i as usize],
            Leaf::Coord(k) => q[k as usize],
            _ => 0.0,
        }
    };
    let mut q = vec![0.0; n];
    let mut iterations = 0;
    let mut converged = false;
    for iter in 1..=50 {
        iterations = iter;
        let leaf = at(&q);
        let mut memo = HashMap::new();
        let mut r: Vec<f64> = prog
            .sys
            .static_residual
            .iter()
            .map(|&id| eval_memo(g, id, &leaf, &mut memo))
            .collect();
        let mut jac: Vec<f64> = prog
            .static_jacobian
            .iter()
            .map(|&id| eval_memo(g, id, &leaf, &mut memo))
            .collect();
        if r.iter().chain(jac.iter()).any(|v| !v.is_finite()) {
            return Err(vec![Diagnostic {
                span: None,
                message: format!(
                    "the static forces of model `{}` are not finite at the free configuration; check parameters that divide",
                    spec.name
                ),
                help: None,
            }]);
        }
        if let Err(s) = vdyn_model::linalg::lu_solve_flat(&mut jac, &mut r) {
            let c = &prog.sys.coords[s.column.min(n.saturating_sub(1))];
            return Err(vec![Diagnostic {
                span: Some(c.span),
                message: format!(
                    "coordinate `{}` has no stiffness path to the ground: the static stiffness matrix is singular",
                    c.name
                ),
                help: Some(
                    "connect it to the road through springs or tires, or remove the coordinate".into(),
                ),
            }]);
        }
        let mut step = 0.0_f64;
        let mut size = 0.0_f64;
        for k in 0..n {
            q[k] -= r[k];
            step = step.max(r[k].abs());
            size = size.max(q[k].abs());
        }
        if step <= 1e-13 * (1.0 + size) {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(vec![Diagnostic {
            span: None,
            message: format!(
                "no static equilibrium found for model `{}` in 50 Newton steps",
                spec.name
            ),
            help: None,
        }]);
    }
    let leaf = at(&q);
    let mut memo = HashMap::new();
    let mut errors = Vec::new();
    for (j, &d) in prog.pivots.iter().enumerate() {
        let v = eval_memo(g, d, &leaf, &mut memo);
        if v.is_nan() || v <= 0.0 || !v.is_finite() {
            let c = &prog.sys.coords[j];
            errors.push(Diagnostic {
                span: Some(c.span),
                message: format!(
                    "coordinate `{}` has no inertia: mass-matrix pivot {v:e} at equilibrium",
                    c.name
                ),
                help: Some("give the body a mass or inertia for this coordinate".into()),
            });
        }
    }
    for (e, el) in spec.elements.iter().enumerate() {
        if el.law == "tire" {
            let delta = eval_memo(g, prog.sys.element_deflections[e], &leaf, &mut memo);
            if delta.is_nan() || delta <= 0.0 {
                errors.push(Diagnostic {
                    span: Some(el.span),
                    message: format!(
                        "wheel `{}` does not press on the road at static equilibrium (tire compression {delta:e} m)",
                        el.name
                    ),
                    help: None,
                });
            }
        }
    }
    if errors.is_empty() {
        Ok(Checked {
            equilibrium: q,
            iterations,
        })
    } else {
        Err(errors)
    }
}
