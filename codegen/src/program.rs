//! From assembled equations to the kernel functions' roots: the mass-matrix solve, outputs
//! with accelerations substituted, and the static Jacobian.

use std::collections::HashMap;

use crate::assemble::System;
use crate::calculus::partial;
use crate::ir::{Id, Leaf};
use crate::mass;

/// Every root the emitted module computes, over one graph (inside `sys`).
pub struct Program {
    /// The equations.
    pub sys: System,
    /// Accelerations `q̈_k`.
    pub accel: Vec<Id>,
    /// Output values with `Leaf::Acc` replaced by `accel`.
    pub outputs: Vec<Id>,
    /// Static Jacobian `∂r_k/∂u_l` over the static unknowns `u = [q, s]`, row-major.
    pub static_jacobian: Vec<Id>,
    /// Mass-matrix pivots `D_j` (for the build-time inertia check).
    pub pivots: Vec<Id>,
}

/// Solve for the accelerations and derive the remaining roots.
pub fn lower(mut sys: System) -> Program {
    let n = sys.coords.len();
    let g = &mut sys.graph;
    let (accel, pivots) = mass::accelerations(g, &sys.mass, &sys.rhs, n);
    let names: Vec<String> = sys.coords.iter().map(|c| format!("a_{}", c.name)).collect();
    for (k, &a) in accel.iter().enumerate() {
        sys.hints.entry(a).or_insert_with(|| names[k].clone());
    }
    let acc_map: HashMap<Leaf, Id> = (0..n).map(|k| (Leaf::Acc(k as u32), accel[k])).collect();
    let outputs: Vec<Id> = sys
        .outputs
        .iter()
        .map(|o| g.substitute(o.value, &acc_map))
        .collect();
    // Cheaper kernels: divisions by parameter-only values become cached reciprocals.
    let roots: Vec<Id> = accel.iter().chain(&outputs).copied().collect();
    let rewritten = crate::rewrite::reciprocals(g, &roots, &mut sys.hints);
    let rewritten = crate::rewrite::negated_roots(g, &rewritten, &mut sys.hints);
    let (accel, outputs) = (rewritten[..n].to_vec(), rewritten[n..].to_vec());
    // Over the static unknowns `[q, s]`: the coordinates, then the levels' parameters.
    let n_static = sys.static_residual.len();
    let unknown = |l: usize| {
        if l < n {
            Leaf::Coord(l as u32)
        } else {
            Leaf::Level((l - n) as u32)
        }
    };
    let mut static_jacobian = Vec::with_capacity(n_static * n_static);
    for k in 0..n_static {
        for l in 0..n_static {
            let d = partial(g, sys.static_residual[k], unknown(l))
                .unwrap_or_else(|_| unreachable!("static forces are differentiable in q"));
            static_jacobian.push(d);
        }
    }
    Program {
        pivots,
        sys,
        accel,
        outputs,
        static_jacobian,
    }
}
