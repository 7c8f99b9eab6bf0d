//! Generalized forces by virtual work: `Q_k = -Σ f·∂gap/∂q_k` over every (gap, force) pair
//! of the laws and every body's weight.
//!
//! The varying forces on gaps with the same partials on two or more coordinates (up to one
//! sign for all of them: a damper, an air spring and its stops between the same two seats)
//! are added first, into one resultant per set of partials, which then enters each
//! coordinate once. Each coordinate's terms are
//! summed by shared partials: the resultants whose gap has the same partial
//! `p = ∂gap/∂q_k` (up to sign) are added before one product, `Q_k = -Σ_p p·(Σ ±f)`. Exact
//! in real arithmetic (distributivity), one sum per resultant instead of one per coordinate
//! it reaches, and one product per distinct partial instead of one per term: through a
//! pin, every force on the semi-trailer reaches the tractor's pitch by the one partial
//! `lk1·cos(pitch)`. The sums collect like terms ([`Graph::signed_sum`]): equal and opposite
//! forces cancel, weights come first.

use std::collections::HashMap;

use super::Cx;
use crate::calculus::{partial, NotDifferentiable};
use crate::ir::{Graph, Id, Leaf};

/// The virtual-work terms: each force with the nonzero partials `(k, ∂gap/∂q_k)` of its
/// gap, in the order they came, on `n` coordinates.
pub(super) struct Terms {
    n: usize,
    works: Vec<(Vec<(usize, Id)>, Id)>,
}

impl Terms {
    /// The generalized forces, one per coordinate: the forces summed into one resultant per
    /// set of partials (up to sign), then each coordinate's terms grouped by their partial
    /// up to sign (groups and their forces in the order they came).
    pub fn sum(&self, g: &mut Graph) -> Vec<Id> {
        // Resultants by the partials' magnitudes and their signs relative to the first's.
        // The partials of the group's first gap, and each force with its sign against them.
        type Resultant<'a> = (&'a [(usize, Id)], Vec<(bool, Id)>);
        let mut resultants: Vec<Resultant> = Vec::new();
        let mut index: HashMap<Vec<(usize, Id, bool)>, usize> = HashMap::new();
        for (partials, f) in &self.works {
            let signed: Vec<(usize, Id, bool)> = partials
                .iter()
                .map(|&(k, d)| {
                    let (base, negated) = g.unsigned(d);
                    (k, base, negated)
                })
                .collect();
            let first = signed.first().is_some_and(|t| t.2);
            let mut key: Vec<(usize, Id, bool)> =
                signed.iter().map(|&(k, b, n)| (k, b, n != first)).collect();
            // A force on one coordinate, or a parameter-only one (a weight, hoisted), stays
            // a term of its own: no sum would be shared, and its partial may splice it.
            if partials.len() < 2 || g.deps(*f).params_only() {
                key.push((usize::MAX, *f, false));
            }
            let i = *index.entry(key).or_insert_with(|| {
                resultants.push((partials, Vec::new()));
                resultants.len() - 1
            });
            // Negated when this gap's first partial has the other sign than the group's.
            let group_first = resultants[i]
                .0
                .first()
                .is_some_and(|&(_, d)| g.unsigned(d).1);
            resultants[i].1.push((first != group_first, *f));
        }
        let mut terms: Vec<Vec<(Id, Id)>> = vec![Vec::new(); self.n];
        for (partials, forces) in resultants {
            let f = match forces[..] {
                [(false, f)] => f,
                _ => g.signed_sum(forces),
            };
            for &(k, d) in partials {
                terms[k].push((d, f));
            }
        }
        // Fewest terms first, so that a coordinate reached by many forces (through a joint)
        // reuses the sums of those reached by few (`Graph::signed_sum`).
        let mut by_size: Vec<usize> = (0..self.n).collect();
        by_size.sort_by_key(|&k| terms[k].len());
        let mut q = vec![g.constant(0.0); self.n];
        for k in by_size {
            q[k] = shared_partials(g, &terms[k]);
        }
        q
    }
}

/// `-Σ p·f` over `terms`, as `-Σ_p p·(Σ ±f)` ([`Graph::signed_dot`]).
fn shared_partials(g: &mut Graph, terms: &[(Id, Id)]) -> Id {
    g.signed_dot(terms.iter().map(|&(d, f)| (true, d, f)))
}

/// The generalized forces of the dynamic laws and of their static forms, as terms.
pub(super) struct GeneralizedForces {
    /// Of the dynamic laws.
    pub dynamic: Terms,
    /// Of the static law forms (zero rates).
    pub statics: Terms,
}

impl GeneralizedForces {
    /// No forces on `n` coordinates.
    pub fn new(n: usize) -> Self {
        GeneralizedForces {
            dynamic: Terms {
                n,
                works: Vec::new(),
            },
            statics: Terms {
                n,
                works: Vec::new(),
            },
        }
    }
}

impl Cx<'_> {
    /// The virtual work of a force `f` on `gap`, added to `q`.
    pub(super) fn add_virtual_work(
        &mut self,
        q: &mut Terms,
        gap: Id,
        f: Id,
    ) -> Result<(), NotDifferentiable> {
        let mut partials = Vec::new();
        for k in 0..q.n {
            let d = partial(&mut self.g, gap, Leaf::Coord(k as u32))?;
            if self.g.as_const(d) != Some(0.0) {
                partials.push((k, d));
            }
        }
        q.works.push((partials, f));
        Ok(())
    }
}
