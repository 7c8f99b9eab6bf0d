//! Force-element laws, one file each. A law turns an element's deflection `δ` (compression
//! positive), its rate and its arguments into the element's force and the virtual-work terms
//! from which the generator derives generalized forces.
//!
//! Sign convention: a term `(gap, f)` contributes `-f·∂gap/∂q_k` to generalized force `k`, i.e.
//! `f` is the force that resists an increase of `gap` (the derivative of the element's
//! potential for conservative parts).

mod air_spring;
mod damper;
mod spring;
mod tire;

use vdyn_spec::laws::Arg;
use vdyn_spec::Law;

use crate::ir::{Graph, Id};

/// Which form of a law to build.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// The full law, as integrated.
    Dynamic,
    /// The smooth static form used to find the equilibrium: rates are zero, unilateral
    /// contacts are bilateral, travel stops are off. The equilibrium it finds is one of the
    /// dynamic law too whenever every tire is compressed and every spring is within its
    /// travel there, which the generator checks.
    Static,
}

/// What a law is given.
pub struct LawInput<'a> {
    /// Law arguments by [`Arg::index`] (parameter-only expressions), `None` when not given.
    pub args: &'a [Option<Id>],
    /// Deflection `δ` (m), compression positive.
    pub delta: Id,
    /// Its time rate.
    pub rate: Id,
    /// The element's internal coordinate and its rate, for laws that declare one.
    pub internal: Option<(Id, Id)>,
    /// The static ride deflection leaf, for laws measured from the ride position.
    pub ride: Option<Id>,
}

/// What a law produces.
pub struct LawOutput {
    /// The element's force (N), positive in compression.
    pub force: Id,
    /// Virtual-work terms `(gap, force)`.
    pub work: Vec<(Id, Id)>,
    /// Inertia of the internal coordinate, if any.
    pub internal_inertia: Option<Id>,
    /// Potential energy of the law's conservative part (J), whose derivative along each
    /// gap is that gap's force when every damping coefficient is zero.
    pub potential: Id,
}

impl LawInput<'_> {
    /// A required argument (the spec checked it is given).
    fn arg(&self, a: Arg) -> Id {
        self.opt(a)
            .unwrap_or_else(|| unreachable!("argument `{}` is required by its schema", a.key()))
    }

    /// An optional argument.
    fn opt(&self, a: Arg) -> Option<Id> {
        self.args.get(a.index).copied().flatten()
    }
}

/// True when the element is measured from the static ride position (its law has stops and
/// they are given), so it needs a ride slot.
pub fn needs_ride(law: Law, args: &[Option<Id>]) -> bool {
    law.schema()
        .stops
        .is_some_and(|s| args.get(s.compression.index).copied().flatten().is_some())
}

/// Build the element's law.
pub fn build(g: &mut Graph, law: Law, input: &LawInput, mode: Mode) -> LawOutput {
    match law {
        Law::Spring => spring::build(g, input, mode),
        Law::Damper => damper::build(g, input, mode),
        Law::Tire => tire::build(g, input, mode),
        Law::AirSpring => air_spring::build(g, input, mode),
    }
}

/// A single-term law output: the element's force is its only virtual-work term.
fn simple(delta: Id, force: Id, potential: Id) -> LawOutput {
    LawOutput {
        force,
        work: vec![(delta, force)],
        internal_inertia: None,
        potential,
    }
}

/// `½·k·x²`.
fn half_k_sq(g: &mut Graph, k: Id, x: Id) -> Id {
    let half = g.constant(0.5);
    let x2 = g.powi(x, 2);
    let kx2 = g.mul(k, x2);
    g.mul(half, kx2)
}
