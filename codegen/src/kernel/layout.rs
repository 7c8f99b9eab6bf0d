//! The data layout every backend shares: what the state, input, output, parameter, cache and
//! ride vectors hold, in which order, with names, units and documentation.
//!
//! - state `x = [q, q̇]`: the generalized coordinates, then their rates;
//! - input `u = [h, ḣ]`: one road height per road channel, then the heights' rates;
//! - outputs `y`: every wheel's tire force, then the spec's outputs;
//! - parameters in spec order (set ones with defaults, derived ones computed);
//! - cache: parameter-only nodes hoisted out of the kernels, filled when parameters change;
//! - ride: static deflections of elements whose law is measured from the ride position.

use vdyn_spec::{ParamValue, Provenance, Spec, Track};

use crate::program::Program;

/// A generalized coordinate.
#[derive(Clone, Debug)]
pub struct CoordSlot {
    /// Name, e.g. `trailer.pitch`.
    pub name: String,
    /// `m` or `rad`.
    pub unit: &'static str,
}

/// A road channel.
#[derive(Clone, Debug)]
pub struct RoadSlot {
    /// Name, as in the spec.
    pub name: String,
    /// The wheel path it runs in.
    pub track: Track,
}

/// A named output.
#[derive(Clone, Debug)]
pub struct OutputSlot {
    /// Name.
    pub name: String,
    /// Unit, as written in the spec.
    pub unit: String,
}

/// A parameter.
#[derive(Clone, Debug)]
pub struct ParamSlot {
    /// Name, as in the spec.
    pub name: String,
    /// Unit, as written in the spec.
    pub unit: String,
    /// Where the value comes from.
    pub provenance: Provenance,
    /// The spec's note.
    pub note: String,
    /// Default value; `None` for a derived parameter.
    pub default: Option<f64>,
}

/// A wheel (tire element).
#[derive(Clone, Debug)]
pub struct WheelSlot {
    /// Element name.
    pub name: String,
    /// Axle name.
    pub axle: String,
    /// Road channel index.
    pub road: usize,
    /// Output index of its force.
    pub force_output: usize,
}

/// A check a parameter set must pass: a value that must be positive (strict) or
/// non-negative, and the message when it is not.
#[derive(Clone, Debug)]
pub struct BoundSlot {
    /// The message when the bound is broken.
    pub message: String,
    /// `> 0` when true, `>= 0` otherwise.
    pub strict: bool,
}

/// The layout of one model.
#[derive(Clone, Debug)]
pub struct Layout {
    /// Model name.
    pub name: String,
    /// The spec's description.
    pub doc: String,
    /// Generalized coordinates.
    pub coords: Vec<CoordSlot>,
    /// Road channels.
    pub roads: Vec<RoadSlot>,
    /// Outputs.
    pub outputs: Vec<OutputSlot>,
    /// Parameters, in spec order.
    pub params: Vec<ParamSlot>,
    /// Elements measured from the static ride position (one ride slot each).
    pub ride: Vec<String>,
    /// Axle names in order of first appearance.
    pub axles: Vec<String>,
    /// Wheels.
    pub wheels: Vec<WheelSlot>,
    /// Parameter bounds, in the order of the bounds program's results.
    pub bounds: Vec<BoundSlot>,
}

impl Layout {
    /// The layout of a lowered spec.
    pub fn new(spec: &Spec, prog: &Program) -> Self {
        let sys = &prog.sys;
        Layout {
            name: spec.name.clone(),
            doc: spec.doc.clone(),
            coords: sys
                .coords
                .iter()
                .map(|c| CoordSlot {
                    name: c.name.clone(),
                    unit: c.unit,
                })
                .collect(),
            roads: spec
                .roads
                .iter()
                .map(|r| RoadSlot {
                    name: r.name.clone(),
                    track: r.track,
                })
                .collect(),
            outputs: sys
                .outputs
                .iter()
                .map(|o| OutputSlot {
                    name: o.name.clone(),
                    unit: o.unit.clone(),
                })
                .collect(),
            params: spec
                .params
                .iter()
                .map(|p| ParamSlot {
                    name: p.name.clone(),
                    unit: p.unit.clone(),
                    provenance: p.provenance,
                    note: p.note.clone(),
                    default: match p.value {
                        ParamValue::Value(v) => Some(v),
                        ParamValue::Derived(_) => None,
                    },
                })
                .collect(),
            ride: sys.ride.iter().map(|(n, _)| n.clone()).collect(),
            axles: sys.axles.clone(),
            wheels: sys
                .wheels
                .iter()
                .map(|w| WheelSlot {
                    name: w.name.clone(),
                    axle: w.axle.clone(),
                    road: w.road,
                    force_output: w.force_output,
                })
                .collect(),
            bounds: sys
                .bounds
                .iter()
                .map(|b| BoundSlot {
                    message: b.message(),
                    strict: b.strict,
                })
                .collect(),
        }
    }

    /// Number of coordinates.
    pub fn n_coord(&self) -> usize {
        self.coords.len()
    }

    /// Number of state components.
    pub fn n_state(&self) -> usize {
        2 * self.coords.len()
    }

    /// Number of road channels.
    pub fn n_road(&self) -> usize {
        self.roads.len()
    }

    /// Number of input components.
    pub fn n_input(&self) -> usize {
        2 * self.roads.len()
    }
}
