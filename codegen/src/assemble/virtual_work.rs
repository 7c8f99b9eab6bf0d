//! Generalized forces by virtual work: `Q_k = -Σ f·∂gap/∂q_k` over every (gap, force) pair
//! of the laws and every body's weight.

use super::Cx;
use crate::calculus::{partial, NotDifferentiable};
use crate::ir::{Id, Leaf};

/// The generalized forces, one per coordinate, of the dynamic laws and of their static forms.
pub(super) struct GeneralizedForces {
    /// Of the dynamic laws.
    pub dynamic: Vec<Id>,
    /// Of the static law forms (zero rates).
    pub statics: Vec<Id>,
}

impl GeneralizedForces {
    /// Zero forces on `n` coordinates.
    pub fn zero(n: usize, zero: Id) -> Self {
        GeneralizedForces {
            dynamic: vec![zero; n],
            statics: vec![zero; n],
        }
    }
}

impl Cx<'_> {
    /// Generalized-force contributions `-f·∂gap/∂q_k` added into `q`.
    pub(super) fn add_virtual_work(
        &mut self,
        q: &mut [Id],
        gap: Id,
        f: Id,
    ) -> Result<(), NotDifferentiable> {
        for (k, qk) in q.iter_mut().enumerate() {
            let d = partial(&mut self.g, gap, Leaf::Coord(k as u32))?;
            if self.g.as_const(d) == Some(0.0) {
                continue;
            }
            let w = self.g.mul(f, d);
            *qk = self.g.sub(*qk, w);
        }
        Ok(())
    }
}
