//! The mass matrix, the convective terms and the kinetic energy from the inertias:
//! `M_kl = Σ (I·∂p/∂q_k)·∂p/∂q_l` over every inertia `I` on a pose `p` (each entry's terms
//! summed with like terms collected, [`crate::ir::Graph::signed_sum`]), `ṗ = Σ_k ∂p/∂q_k·q̇_k`,
//! `γ_p = d/dt(ṗ)` at fixed rates, `T = Σ ½·I·ṗ²`; the right-hand side is `Q - Σ I·(∂p/∂q)·γ_p`.

use vdyn_spec::Diagnostic;

use super::kinematics::Fail;
use super::{Cx, Inertia};
use crate::calculus::{partial, time_derivative};
use crate::ir::{Id, Leaf};

/// The inertia side of the equations of motion.
pub(super) struct Inertial {
    /// Mass matrix, row-major `n × n`.
    pub mass: Vec<Id>,
    /// `Q - convective`, one per coordinate.
    pub rhs: Vec<Id>,
    /// Kinetic energy `T`.
    pub kinetic: Id,
}

impl Cx<'_> {
    /// The mass matrix, the right-hand sides `forces - convective` and the kinetic energy.
    pub(super) fn mass_matrix(
        &mut self,
        inertias: &[Inertia],
        forces: &[Id],
        errors: &mut Vec<Diagnostic>,
    ) -> Inertial {
        let n = self.coords.len();
        let zero = self.g.constant(0.0);
        let mut kinetic = zero;
        // The terms of each entry, summed at the end with like terms collected.
        let mut entries: Vec<Vec<(bool, Id)>> = vec![Vec::new(); n * n];
        let mut rhs = forces.to_vec();
        for &Inertia {
            pose,
            span,
            value: inertia,
        } in inertias
        {
            let fail = |nd| Fail::Derivative(nd).diagnostic(span, "this entry's pose");
            let jac: Result<Vec<Id>, _> = (0..n)
                .map(|k| partial(&mut self.g, pose, Leaf::Coord(k as u32)))
                .collect();
            let jac = match jac {
                Ok(jac) => jac,
                Err(nd) => {
                    errors.push(fail(nd));
                    continue;
                }
            };
            let nz: Vec<usize> = (0..n)
                .filter(|&k| self.g.as_const(jac[k]) != Some(0.0))
                .collect();
            if nz.is_empty() {
                continue;
            }
            // `I·J_k` once per coordinate, shared by its row; one product per pair `k ≤ l`,
            // the same node in both halves.
            let weighted: Vec<Id> = nz.iter().map(|&k| self.g.mul(inertia, jac[k])).collect();
            for (a, &k) in nz.iter().enumerate() {
                for &l in &nz[a..] {
                    let t = self.g.mul(weighted[a], jac[l]);
                    entries[k * n + l].push((false, t));
                    if l != k {
                        entries[l * n + k].push((false, t));
                    }
                }
            }
            // γ = d/dt(ṗ) at fixed rates.
            let pdot = {
                let terms: Vec<Id> = nz
                    .iter()
                    .map(|&k| {
                        let v = self.g.leaf(Leaf::Vel(k as u32));
                        self.g.mul(jac[k], v)
                    })
                    .collect();
                self.g.sum(terms)
            };
            let half = self.g.constant(0.5);
            let p2 = self.g.powi(pdot, 2);
            let ke = self.g.mul(inertia, p2);
            let ke = self.g.mul(half, ke);
            kinetic = self.g.add(kinetic, ke);
            let gamma = time_derivative(&mut self.g, pdot, &|g, l| {
                Ok(match l {
                    Leaf::Coord(k) => Some(g.leaf(Leaf::Vel(k))),
                    _ => None,
                })
            });
            let gamma = match gamma {
                Ok(gamma) => gamma,
                Err(nd) => {
                    errors.push(fail(nd));
                    continue;
                }
            };
            if self.g.as_const(gamma) != Some(0.0) {
                let ig = self.g.mul(inertia, gamma);
                for &k in &nz {
                    let t = self.g.mul(jac[k], ig);
                    rhs[k] = self.g.sub(rhs[k], t);
                }
            }
        }
        let mass = entries
            .into_iter()
            .map(|terms| self.g.signed_sum(terms))
            .collect();
        Inertial { mass, rhs, kinetic }
    }
}
