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

use std::collections::HashMap;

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
    /// Law arguments by key (parameter-only expressions).
    pub args: &'a HashMap<String, Id>,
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
    /// The argument `key`; the spec validated its presence against the law's schema.
    fn arg(&self, key: &str) -> Id {
        self.args[key]
    }

    fn opt(&self, key: &str) -> Option<Id> {
        self.args.get(key).copied()
    }
}

/// True when the element's law is measured from the static ride position (needs a ride slot).
pub fn needs_ride(law: &str, args: &HashMap<String, Id>) -> bool {
    law == "spring" && args.contains_key("stop_compression")
}

/// Build the law named `law` (validated by the spec against `vdyn_spec::laws::LAWS`).
pub fn build(g: &mut Graph, law: &str, input: &LawInput, mode: Mode) -> LawOutput {
    match law {
        "spring" => spring::build(g, input, mode),
        "damper" => damper::build(g, input, mode),
        "tire" => tire::build(g, input, mode),
        "air_spring" => air_spring::build(g, input, mode),
        other => unreachable!("law `{other}` passed spec validation but has no implementation"),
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
