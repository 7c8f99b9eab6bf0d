//! Generalized forces by virtual work: `Q_k = -Σ f·∂gap/∂q_k` over every (gap, force) pair
//! of the laws and every body's weight.
//!
//! The terms are collected first and summed by shared partials: the forces whose gap has the
//! same partial `p = ∂gap/∂q_k` (up to sign) are added before one product,
//! `Q_k = -Σ_p p·(Σ ±f)`. Exact in real arithmetic (distributivity), and one product per
//! distinct partial instead of one per term: through a pin, every force on the semi-trailer
//! reaches the tractor's pitch by the one partial `lk1·cos(pitch)`. The sums collect like
//! terms ([`Graph::signed_sum`]): equal and opposite forces cancel, weights come first.

use std::collections::HashMap;

use super::Cx;
use crate::calculus::{partial, NotDifferentiable};
use crate::ir::{Graph, Id, Leaf, Node};

/// The virtual-work terms `(∂gap/∂q_k, f)` on each coordinate, in the order they came.
pub(super) struct Terms(Vec<Vec<(Id, Id)>>);

impl Terms {
    /// The generalized forces, one per coordinate: each coordinate's terms grouped by their
    /// partial up to sign (groups and their forces in the order they came).
    pub fn sum(&self, g: &mut Graph) -> Vec<Id> {
        self.0
            .iter()
            .map(|terms| shared_partials(g, terms))
            .collect()
    }
}

/// `-Σ p·f` over `terms`, as `-Σ_p p·(Σ ±f)` (each sum a [`Graph::signed_sum`]).
fn shared_partials(g: &mut Graph, terms: &[(Id, Id)]) -> Id {
    let mut groups: Vec<(Id, Vec<(bool, Id)>)> = Vec::new();
    let mut group_of: HashMap<Id, usize> = HashMap::new();
    for &(d, f) in terms {
        let (base, negated) = unsigned(g, d);
        let i = *group_of.entry(base).or_insert_with(|| {
            groups.push((base, Vec::new()));
            groups.len() - 1
        });
        groups[i].1.push((negated, f));
    }
    let mut products: Vec<(bool, Id)> = Vec::new();
    for (p, forces) in groups {
        if g.as_const(p) == Some(1.0) {
            // A unit partial: the forces themselves are terms of the outer sum.
            products.extend(forces.into_iter().map(|(negated, f)| (!negated, f)));
        } else {
            let s = g.signed_sum(forces);
            products.push((true, g.mul(p, s)));
        }
    }
    g.signed_sum(products)
}

/// A partial as `(magnitude, negated)`: `-x` is `(x, true)`, a negative constant `c` is
/// `(|c|, true)`.
fn unsigned(g: &mut Graph, d: Id) -> (Id, bool) {
    match g.node(d) {
        Node::Neg(x) => (x, true),
        Node::Const(bits) if f64::from_bits(bits) < 0.0 => {
            (g.constant(-f64::from_bits(bits)), true)
        }
        _ => (d, false),
    }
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
            dynamic: Terms(vec![Vec::new(); n]),
            statics: Terms(vec![Vec::new(); n]),
        }
    }
}

impl Cx<'_> {
    /// The virtual-work terms `(∂gap/∂q_k, f)` of a force `f` on `gap`, added to `q`.
    pub(super) fn add_virtual_work(
        &mut self,
        q: &mut Terms,
        gap: Id,
        f: Id,
    ) -> Result<(), NotDifferentiable> {
        for (k, terms) in q.0.iter_mut().enumerate() {
            let d = partial(&mut self.g, gap, Leaf::Coord(k as u32))?;
            if self.g.as_const(d) == Some(0.0) {
                continue;
            }
            terms.push((d, f));
        }
        Ok(())
    }
}
