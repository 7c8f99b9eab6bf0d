//! What assembly produces: the equations of motion as IR ([`System`]) and the metadata
//! around them (coordinates, bounds, outputs, wheels, levels).

use std::collections::HashMap;

use vdyn_spec::Span;

use crate::ir::{Graph, Id};

/// Metadata of one generalized coordinate.
#[derive(Clone, Debug)]
pub struct Coordinate {
    /// Name, e.g. `trailer.pitch`.
    pub name: String,
    /// Unit: `m` (heave, internal displacement) or `rad` (pitch, roll, a joint's angle).
    pub unit: &'static str,
    /// Where the spec declares it.
    pub span: Span,
}

/// A bound a parameter-only quantity must keep.
#[derive(Clone, Debug)]
pub struct Bound {
    /// What the quantity is, e.g. "mass of body `trailer`".
    pub what: String,
    /// Its value (parameters only).
    pub value: Id,
    /// The rule it keeps.
    pub rule: BoundRule,
    /// The spec entry it comes from.
    pub span: Span,
}

/// What a bounded quantity must be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BoundRule {
    /// `> 0`.
    Positive,
    /// `>= 0`.
    NonNegative,
    /// `>= floor`, with the floor as a message writes it.
    AtLeast(f64, &'static str),
    /// `<= ceiling` (a pure number: the message shows it as it is).
    AtMost(f64),
}

/// How a bounded value compares with its limit: `v > limit`, `v >= limit` or `v <= limit`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Comparison {
    /// `v > limit`.
    Above,
    /// `v >= limit`.
    AtLeast,
    /// `v <= limit`.
    AtMost,
}

impl Comparison {
    /// The operator as Rust and C write it.
    pub fn operator(self) -> &'static str {
        match self {
            Comparison::Above => ">",
            Comparison::AtLeast => ">=",
            Comparison::AtMost => "<=",
        }
    }
}

impl BoundRule {
    /// The comparison `v ⋈ limit` the rule holds by. Every backend prints this one
    /// comparison (negated, so that NaN breaks every rule).
    pub fn comparison(self) -> (Comparison, f64) {
        match self {
            BoundRule::Positive => (Comparison::Above, 0.0),
            BoundRule::NonNegative => (Comparison::AtLeast, 0.0),
            BoundRule::AtLeast(floor, _) => (Comparison::AtLeast, floor),
            BoundRule::AtMost(ceiling) => (Comparison::AtMost, ceiling),
        }
    }

    /// True when `v` keeps the rule (false for NaN).
    pub fn holds(self, v: f64) -> bool {
        match self.comparison() {
            (Comparison::Above, limit) => v > limit,
            (Comparison::AtLeast, limit) => v >= limit,
            (Comparison::AtMost, limit) => v <= limit,
        }
    }

    /// The rule as a message ends: "positive", "at least 1 g (0.001 kg)".
    pub fn text(self) -> String {
        match self {
            BoundRule::Positive => "positive".into(),
            BoundRule::NonNegative => "non-negative".into(),
            BoundRule::AtLeast(_, floor) => format!("at least {floor}"),
            BoundRule::AtMost(ceiling) => format!("at most {ceiling}"),
        }
    }
}

/// The least mass of a body: a gram. Below it no vehicle part exists, and the kernels'
/// divisions by it give numbers without meaning (a 1e-320 kg wheel: NaN at equilibrium).
pub const LEAST_MASS_KG: f64 = 1e-3;

/// The least pitch or roll inertia of a body: a gram-metre².
pub const LEAST_INERTIA_KG_M2: f64 = 1e-3;

impl Bound {
    pub(super) fn new(what: String, value: Id, rule: BoundRule, span: Span) -> Self {
        Bound {
            what,
            value,
            rule,
            span,
        }
    }

    /// The message when the bound is broken.
    pub fn message(&self) -> String {
        format!("{} must be {}", self.what, self.rule.text())
    }
}

/// One named output.
#[derive(Clone, Debug)]
pub struct OutputDef {
    /// Name.
    pub name: String,
    /// Unit.
    pub unit: String,
    /// Value (may contain `Leaf::Acc`, replaced by the solved accelerations at emission).
    pub value: Id,
}

/// A wheel: a tire element.
#[derive(Clone, Debug)]
pub struct WheelDef {
    /// Element name.
    pub name: String,
    /// Axle name.
    pub axle: String,
    /// Road channel index.
    pub road: usize,
    /// Its compression on a flat road at height zero (a function of `q` only).
    pub deflection: Id,
    /// Index of its force in the outputs.
    pub force_output: usize,
    /// Its force node.
    pub force: Id,
}

/// A parameter the statics solve for together with the coordinates (`solve` in the spec).
pub struct Level {
    /// Index of the parameter.
    pub param: usize,
    /// The condition the statics make zero, over coordinates and parameters (flat road).
    pub condition: Id,
    /// Span of the `solve` expression.
    pub span: vdyn_spec::Span,
    /// The unknown is the parameter over this scale (its spec value, 1 for zero), so that
    /// Newton's method sees a column of the size of the others: a pressure in Pa would
    /// otherwise be a column 1e-7 times the stiffnesses and look singular to the LU.
    pub scale: f64,
}

impl Level {
    /// The scale of a parameter whose spec value is `value`.
    pub fn scale_of(value: f64) -> f64 {
        if value == 0.0 || !value.is_finite() {
            1.0
        } else {
            value.abs()
        }
    }
}

/// The assembled equations of motion, as IR.
pub struct System {
    /// The DAG holding every expression below.
    pub graph: Graph,
    /// Generalized coordinates.
    pub coords: Vec<Coordinate>,
    /// Mass matrix, row-major `n × n`.
    pub mass: Vec<Id>,
    /// Right-hand sides `Q - convective`, one per coordinate.
    pub rhs: Vec<Id>,
    /// Static residual over the unknowns `[q, s]` (`s`: the [`Level`] parameters): the
    /// generalized forces of the static law forms at zero rates and road, then each level's
    /// condition. Without levels it is the `n` forces over `q`.
    pub static_residual: Vec<Id>,
    /// Parameters the statics solve for, in spec order (`Leaf::Level(k)` in the residual).
    pub levels: Vec<Level>,
    /// Ride deflections of stop-bearing elements, in terms of coordinates.
    pub ride: Vec<(String, Id)>,
    /// Each stop-bearing element's gaps, in the order of [`System::ride`]: to its bump
    /// stop (the compression travel less the excursion from the ride position) and to its
    /// rebound stop (the rebound travel plus the excursion); negative in contact.
    pub stop_gaps: Vec<[Id; 2]>,
    /// Road offsets (parameter expressions), one per road channel.
    pub road_offsets: Vec<Id>,
    /// Wheels in spec order.
    pub wheels: Vec<WheelDef>,
    /// Axle names in order of first appearance.
    pub axles: Vec<String>,
    /// Named outputs (wheel forces first, then the spec's outputs).
    pub outputs: Vec<OutputDef>,
    /// Derived-parameter expressions: `(param index, expression over Param leaves)`.
    pub derived: Vec<(usize, Id)>,
    /// Element deflections by element index.
    pub element_deflections: Vec<Id>,
    /// Total mechanical energy `T + V` (kinetic, gravitational and elastic).
    pub energy: Id,
    /// Bounds the parameters must keep to make sense (masses, inertias, law arguments).
    pub bounds: Vec<Bound>,
    /// Name hints for nodes, used as temporaries' names in the emitted code.
    pub hints: HashMap<Id, String>,
}
