//! The mass matrix, the convective terms and the kinetic energy from the inertias:
//! `M_kl = Σ (I·∂p/∂q_k)·∂p/∂q_l` over every inertia `I` on a pose `p`, `ṗ = dp/dt`,
//! `γ_p = d/dt(ṗ)` at fixed rates, `T = Σ ½·I·ṗ²`; the right-hand side is
//! `Q - Σ I·(∂p/∂q)·γ_p`.
//!
//! A pose that is a function of one argument, `p = f(u)` (a walking beam's `asin`), has the
//! partials `f'(u)·∂u/∂q_k`: its terms are written with the factor once,
//! `(I·f'²)·(∂u/∂q_k·∂u/∂q_l)` and `∂u/∂q_k·(I·f'·γ_p)`. An entry's terms with the same
//! product of partials up to sign (the left and right beams on one axle pair) are added
//! before one product, `P·(Σ ±I·f'²)`; the rest as `(I·J_k)·J_l` with `I·J_k` once per
//! row. The rate `ṗ` is the pose's own time derivative, so it shares the element rates'
//! nodes (`f'(u)·u̇`). Each entry's sum collects like terms ([`crate::ir::Graph::signed_sum`]).
//! All of it exact in real arithmetic (distributivity and the chain rule).

use std::collections::HashSet;

use vdyn_spec::Diagnostic;

use super::kinematics::Fail;
use super::{Cx, Inertia};
use crate::calculus::{partial, time_derivative, NotDifferentiable};
use crate::ir::{Graph, Id, Leaf, Node};

/// The inertia side of the equations of motion.
pub(super) struct Inertial {
    /// Mass matrix, row-major `n × n`.
    pub mass: Vec<Id>,
    /// `Q - convective`, one per coordinate.
    pub rhs: Vec<Id>,
    /// Kinetic energy `T`.
    pub kinetic: Id,
}

/// One inertia's share of the mass matrix: its weight `I·f'²` and the partials `∂u/∂q_k`
/// of the pose's argument (`f' = 1`, `u = p` for a pose that is no function of one argument).
struct Share {
    weight: Id,
    inner: Vec<(usize, Id)>,
}

impl Cx<'_> {
    /// The pose's partials as `(f', [(k, ∂u/∂q_k)])`, nonzero partials only.
    fn factored_partials(&mut self, pose: Id) -> Result<(Id, Vec<(usize, Id)>), NotDifferentiable> {
        let n = self.coords.len();
        let (scale, arg) = match self.g.node(pose) {
            Node::Unary(f, u) => (f.derivative(&mut self.g, u, pose), u),
            _ => (self.g.constant(1.0), pose),
        };
        let mut inner = Vec::new();
        for k in 0..n {
            let d = partial(&mut self.g, arg, Leaf::Coord(k as u32))?;
            if self.g.as_const(d) != Some(0.0) {
                inner.push((k, d));
            }
        }
        Ok((scale, inner))
    }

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
        let mut shares = Vec::with_capacity(inertias.len());
        // The convective terms `(∂u/∂q_k, I·f'·γ)` of each coordinate, subtracted from its
        // force at the end in one sum by shared partials, like terms collected (the left
        // and right beams' cancel).
        let mut convective: Vec<Vec<(bool, Id, Id)>> = vec![Vec::new(); n];
        let mut accelerated: Vec<Accelerated> = Vec::new();
        for &Inertia {
            pose,
            span,
            value: inertia,
        } in inertias
        {
            let fail = |nd| Fail::Derivative(nd).diagnostic(span, "this entry's pose");
            let (scale, inner) = match self.factored_partials(pose) {
                Ok(p) if p.1.is_empty() => continue,
                Ok(p) => p,
                Err(nd) => {
                    errors.push(fail(nd));
                    continue;
                }
            };
            // ṗ = dp/dt and γ = d/dt(ṗ) at fixed rates.
            let at_fixed_rates = |g: &mut Graph, l| {
                Ok(match l {
                    Leaf::Coord(k) => Some(g.leaf(Leaf::Vel(k))),
                    _ => None,
                })
            };
            let pdot = time_derivative(&mut self.g, pose, &at_fixed_rates);
            let gamma = pdot.and_then(|pd| {
                time_derivative(&mut self.g, pd, &at_fixed_rates).map(|gm| (pd, gm))
            });
            let (pdot, gamma) = match gamma {
                Ok(pg) => pg,
                Err(nd) => {
                    errors.push(fail(nd));
                    continue;
                }
            };
            let half = self.g.constant(0.5);
            let p2 = self.g.powi(pdot, 2);
            let ke = self.g.mul(inertia, p2);
            let ke = self.g.mul(half, ke);
            kinetic = self.g.add(kinetic, ke);
            if self.g.as_const(gamma) != Some(0.0) {
                // I·J_k·γ = ∂u/∂q_k·(I·f'·γ).
                let ig = self.g.mul(inertia, gamma);
                let product = self.g.mul(scale, ig);
                accelerated.push(Accelerated {
                    inner: inner.clone(),
                    scale,
                    inertia,
                    gamma,
                    product,
                });
            }
            let s2 = self.g.powi(scale, 2);
            shares.push(Share {
                weight: self.g.mul(inertia, s2),
                inner,
            });
        }
        self.convective_terms(&accelerated, &mut convective);
        let mass = self.mass_entries(&shares, n);
        let rhs = forces
            .iter()
            .zip(convective)
            .map(|(&q, c)| {
                let c = self.g.signed_dot(c);
                self.g.add(q, c)
            })
            .collect();
        Inertial { mass, rhs, kinetic }
    }

    /// The convective terms `(∂u/∂q_k, I·f'·γ)` of every inertia with a nonzero `γ`. A pose's
    /// own partials (`f' = 1`) with a fixed inertia enter by the terms of `γ`, `Σ ±I·γ_j`,
    /// when one of those terms' varying monomials is also another such inertia's, so that
    /// bodies on one joint gather by their monomials (distributivity: the semi-trailer's frame
    /// and its rockers); the others as one product `I·f'·γ`.
    fn convective_terms(
        &mut self,
        accelerated: &[Accelerated],
        convective: &mut [Vec<(bool, Id, Id)>],
    ) {
        let g = &mut self.g;
        let terms: Vec<Option<Vec<(bool, Id)>>> = accelerated
            .iter()
            .map(|a| {
                (g.as_const(a.scale) == Some(1.0) && g.deps(a.inertia).fixed())
                    .then(|| g.sum_terms(a.gamma))
            })
            .collect();
        let mut monomials: Vec<HashSet<Id>> = vec![HashSet::new(); terms.len()];
        for (t, m) in terms.iter().zip(&mut monomials) {
            for &(_, x) in t.iter().flatten() {
                let v = g.coefficient_and_monomial(x).1;
                if !g.deps(v).fixed() {
                    m.insert(v);
                }
            }
        }
        for (i, a) in accelerated.iter().enumerate() {
            let shared = monomials[i].iter().any(|v| {
                monomials
                    .iter()
                    .enumerate()
                    .any(|(j, m)| j != i && m.contains(v))
            });
            let products: Vec<(bool, Id)> = match &terms[i] {
                Some(t) if shared => t
                    .iter()
                    .map(|&(negated, t)| (negated, g.mul(a.inertia, t)))
                    .collect(),
                _ => vec![(false, a.product)],
            };
            for (negated, ig) in products {
                for &(k, d) in &a.inner {
                    convective[k].push((!negated, d, ig));
                }
            }
        }
    }

    /// `M_kl = Σ w·J_k·J_l` over the shares: the terms whose product `J_k·J_l` (up to sign)
    /// more than one share has, as `P·(Σ ±w)`; the others as `(w·J_k)·J_l`, `w·J_k` once
    /// per row and one product per pair `k ≤ l`, the same node in both halves.
    fn mass_entries(&mut self, shares: &[Share], n: usize) -> Vec<Id> {
        let mut terms: Vec<Vec<EntryTerm>> = vec![Vec::new(); n * n];
        for (share, s) in shares.iter().enumerate() {
            for (a, &(k, dk)) in s.inner.iter().enumerate() {
                for (b, &(l, dl)) in s.inner.iter().enumerate().skip(a) {
                    let p = self.g.mul(dk, dl);
                    let (product, negated) = match self.g.node(p) {
                        Node::Neg(x) => (x, true),
                        _ => (p, false),
                    };
                    terms[k * n + l].push(EntryTerm {
                        share,
                        a,
                        b,
                        product,
                        negated,
                    });
                }
            }
        }
        let weighted: Vec<Vec<Id>> = shares
            .iter()
            .map(|s| {
                s.inner
                    .iter()
                    .map(|&(_, d)| self.g.mul(s.weight, d))
                    .collect()
            })
            .collect();
        let mut mass = vec![self.g.constant(0.0); n * n];
        for k in 0..n {
            for l in k..n {
                let entry = &terms[k * n + l];
                // The terms with one product up to sign, each group `P·(Σ ±w)` (or the one
                // term's `(w·J_k)·J_l`), and `P` split as `±c·v`: its fixed factor `c` and its
                // varying monomial `v`.
                let mut groups: Vec<Group> = Vec::new();
                for members in groups_by(entry, |t| t.product) {
                    let term = entry[members[0]];
                    let ws: Vec<(bool, Id)> = members
                        .iter()
                        .map(|&u| (entry[u].negated, shares[entry[u].share].weight))
                        .collect();
                    let weight = self.g.signed_sum(ws);
                    let value = if let [_] = members[..] {
                        let d = shares[term.share].inner[term.b].1;
                        self.g.mul(weighted[term.share][term.a], d)
                    } else {
                        self.g.mul(term.product, weight)
                    };
                    let inner = &shares[term.share].inner;
                    let (ck, vk) = self.g.coefficient_and_monomial(inner[term.a].1);
                    let (cl, vl) = self.g.coefficient_and_monomial(inner[term.b].1);
                    let v = self.g.mul(vk, vl);
                    let (monomial, v_negated) = self.g.unsigned(v);
                    let coefficient = self.g.mul(ck, cl);
                    groups.push(Group {
                        value,
                        monomial,
                        // P = ±(ck·cl)·monomial, the sign of the first term's J_k·J_l
                        // against P and of its monomial.
                        scale: (term.negated != v_negated, coefficient),
                        weight,
                    });
                }
                // Groups with one monomial: `v·Σ ±(c·Σ ±w)`, the fixed factors summed
                // beside it (the semi-trailer's frame and its rockers on both pitches:
                // `cos φ1·cos φ2` once).
                let mut sum: Vec<(bool, Id)> = Vec::new();
                for same in groups_by(&groups, |g| g.monomial) {
                    let value = if let [one] = same[..] {
                        groups[one].value
                    } else {
                        let cs: Vec<(bool, Id)> = same
                            .iter()
                            .map(|&j| {
                                let (negated, c) = groups[j].scale;
                                (negated, self.g.mul(c, groups[j].weight))
                            })
                            .collect();
                        let c = self.g.signed_sum(cs);
                        self.g.mul(groups[same[0]].monomial, c)
                    };
                    sum.push((false, value));
                }
                let e = self.g.signed_sum(sum);
                mass[k * n + l] = e;
                mass[l * n + k] = e;
            }
        }
        mass
    }
}

/// An inertia whose pose accelerates at fixed rates: its partials `(k, ∂u/∂q_k)`, `f'`, the
/// inertia, `γ` and `I·f'·γ`.
struct Accelerated {
    inner: Vec<(usize, Id)>,
    scale: Id,
    inertia: Id,
    gamma: Id,
    product: Id,
}

/// The positions of `items` grouped by `key`, each group in order and the groups in the order
/// of their first item.
fn groups_by<T, K: PartialEq>(items: &[T], key: impl Fn(&T) -> K) -> Vec<Vec<usize>> {
    let mut groups: Vec<(K, Vec<usize>)> = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let k = key(item);
        match groups.iter_mut().find(|(g, _)| *g == k) {
            Some((_, members)) => members.push(i),
            None => groups.push((k, vec![i])),
        }
    }
    groups.into_iter().map(|(_, members)| members).collect()
}

/// The terms of an entry with one product `P` of partials up to sign: their value, `P`'s
/// varying monomial `v` and the fixed factor `(negated, c)` with `P = ±c·v`, and `Σ ±w`.
struct Group {
    value: Id,
    monomial: Id,
    scale: (bool, Id),
    weight: Id,
}

/// A term `w·J_k·J_l` of entry `(k, l)`: the share, the positions `a`, `b` of `k`, `l` in its
/// partials, and the product `J_k·J_l` as magnitude and sign.
#[derive(Clone, Copy)]
struct EntryTerm {
    share: usize,
    a: usize,
    b: usize,
    product: Id,
    negated: bool,
}
