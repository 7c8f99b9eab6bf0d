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

use super::names::Namespace;
use crate::assemble::BoundRule;
use crate::ir::Id;
use crate::program::Program;

/// A generalized coordinate.
#[derive(Clone, Debug)]
pub struct CoordSlot {
    /// Name, e.g. `trailer.pitch`.
    pub name: String,
    /// Identifier, e.g. `trailer_pitch` (unique among the coordinates).
    pub ident: String,
    /// `m` or `rad`.
    pub unit: &'static str,
}

/// A road channel.
#[derive(Clone, Debug)]
pub struct RoadSlot {
    /// Name, as in the spec.
    pub name: String,
    /// Identifier (unique among the road channels).
    pub ident: String,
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
    /// Where the spec defines it (`path:line:col`: the output's entry, or the tire's for a
    /// wheel force), for messages; not part of the model's identity.
    pub defined_at: Option<String>,
}

/// A parameter.
#[derive(Clone, Debug)]
pub struct ParamSlot {
    /// Name, as in the spec.
    pub name: String,
    /// Field identifier in the values struct.
    pub ident: String,
    /// Unit, as written in the spec.
    pub unit: String,
    /// Where the value comes from.
    pub provenance: Provenance,
    /// The spec's note.
    pub note: String,
    /// Where the spec defines it (`path:line:col`), for messages; not part of the model's
    /// identity.
    pub defined_at: Option<String>,
    /// Default value; `None` for a derived parameter.
    pub default: Option<f64>,
    /// Plausible range `[lo, hi]` of the value (the spec's `range`), when given.
    pub range: Option<[f64; 2]>,
    /// True when the statics solve for it (the spec's `solve`; `default` is where they start).
    pub solved: bool,
}

/// The spec entry output `name` comes from: the spec's output of that name, or the tire
/// whose force it is (`<tire>.force`).
fn output_span(spec: &Spec, name: &str) -> Option<vdyn_spec::Span> {
    let own = spec.outputs.iter().find(|o| o.name == name).map(|o| o.span);
    own.or_else(|| {
        let tire = name.strip_suffix(".force")?;
        spec.elements
            .iter()
            .find(|e| e.name == tire)
            .map(|e| e.span)
    })
}

impl ParamSlot {
    /// True when a user may set it: neither derived nor solved by the statics.
    pub fn settable(&self) -> bool {
        self.default.is_some() && !self.solved
    }
}

/// A parameter the statics solve for (the spec's `solve`): unknown `N_COORD + k`.
#[derive(Clone, Debug)]
pub struct LevelSlot {
    /// Index of the parameter.
    pub param: usize,
    /// The parameter's field identifier.
    pub ident: String,
    /// The spec's value: where every static solve starts.
    pub start: f64,
    /// The unknown is the parameter over this scale (`assemble::Level::scale`).
    pub scale: f64,
    /// Where the statics must put it (the spec's `range`), when given, and the message when
    /// they do not: every backend refuses such a parameter set.
    pub range: Option<([f64; 2], String)>,
}

impl LevelSlot {
    /// The unknown's start value: the spec value over the scale.
    pub fn unknown_start(&self) -> f64 {
        self.start / self.scale
    }
}

/// A cache slot: a hoisted parameter-only node.
#[derive(Clone, Debug)]
pub struct CacheSlot {
    /// The node.
    pub node: Id,
    /// Field identifier in the values struct (`c_…`).
    pub ident: String,
    /// Its formula over parameter names, for documentation.
    pub formula: String,
}

/// A ride slot: the static deflection of an element measured from the ride position.
#[derive(Clone, Debug)]
pub struct RideSlot {
    /// Element name.
    pub element: String,
    /// Field identifier in the values struct (`ride_…`).
    pub ident: String,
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

/// A check a parameter set must pass: a value that must keep a rule (positive,
/// non-negative, at least a floor), and the message when it does not.
#[derive(Clone, Debug)]
pub struct BoundSlot {
    /// The message when the bound is broken.
    pub message: String,
    /// The rule.
    pub rule: BoundRule,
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
    /// Hoisted parameter-only work, by slot (filled when the functions are scheduled).
    pub cache: Vec<CacheSlot>,
    /// Elements measured from the static ride position (one ride slot each).
    pub ride: Vec<RideSlot>,
    /// Axle names in order of first appearance.
    pub axles: Vec<String>,
    /// Wheels.
    pub wheels: Vec<WheelSlot>,
    /// Parameter bounds, in the order of the bounds program's results.
    pub bounds: Vec<BoundSlot>,
    /// Parameters the statics solve for, in spec order.
    pub levels: Vec<LevelSlot>,
    /// The values struct's field names (parameters, ride, then cache slots).
    fields: Namespace,
}

impl Layout {
    /// The layout of a lowered spec; the cache is empty until [`Layout::name_cache`].
    pub fn new(spec: &Spec, prog: &Program) -> Self {
        let sys = &prog.sys;
        let mut coord_names = Namespace::new();
        let mut road_names = Namespace::new();
        let mut fields = Namespace::new();
        let params: Vec<ParamSlot> = spec
            .params
            .iter()
            .map(|p| ParamSlot {
                name: p.name.clone(),
                ident: fields.claim(&p.name),
                unit: p.unit.clone(),
                provenance: p.provenance,
                note: p.note.clone(),
                defined_at: spec.sources.located(p.span),
                default: match p.value {
                    ParamValue::Value(v) => Some(v),
                    ParamValue::Derived(_) => None,
                },
                range: p.range.map(|r| [r.lo, r.hi]),
                solved: p.solve.is_some(),
            })
            .collect();
        let levels = sys
            .levels
            .iter()
            .map(|l| {
                let p = &params[l.param];
                LevelSlot {
                    param: l.param,
                    ident: p.ident.clone(),
                    start: p.default.unwrap_or(f64::NAN),
                    scale: l.scale,
                    range: p.range.map(|r| {
                        let message = format!(
                            "the statics solve `{}` outside its range [{}, {}] {} (re-derive the values that decide it)",
                            p.name, r[0], r[1], p.unit
                        );
                        (r, message)
                    }),
                }
            })
            .collect();
        let ride = sys
            .ride
            .iter()
            .map(|(n, _)| RideSlot {
                element: n.clone(),
                ident: fields.claim(&format!("ride_{n}")),
            })
            .collect();
        Layout {
            name: spec.name.clone(),
            doc: spec.doc.clone(),
            coords: sys
                .coords
                .iter()
                .map(|c| CoordSlot {
                    name: c.name.clone(),
                    ident: coord_names.claim(&c.name),
                    unit: c.unit,
                })
                .collect(),
            roads: spec
                .roads
                .iter()
                .map(|r| RoadSlot {
                    name: r.name.clone(),
                    ident: road_names.claim(&r.name),
                    track: r.track,
                })
                .collect(),
            outputs: sys
                .outputs
                .iter()
                .map(|o| OutputSlot {
                    name: o.name.clone(),
                    unit: o.unit.clone(),
                    defined_at: output_span(spec, &o.name).and_then(|s| spec.sources.located(s)),
                })
                .collect(),
            params,
            cache: Vec::new(),
            ride,
            fields,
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
                    rule: b.rule,
                })
                .collect(),
            levels,
        }
    }

    /// Name the cache slots: each gets a `c_…` field spelled after its formula.
    pub fn name_cache(&mut self, slots: &[(Id, String, Option<String>)]) {
        self.cache = slots
            .iter()
            .enumerate()
            .map(|(k, (node, formula, short))| CacheSlot {
                node: *node,
                ident: self.fields.claim(&match short {
                    Some(s) => format!("c_{s}"),
                    None => format!("c{k}"),
                }),
                formula: formula.clone(),
            })
            .collect();
    }

    /// Number of coordinates.
    pub fn n_coord(&self) -> usize {
        self.coords.len()
    }

    /// Number of static unknowns: the coordinates, then the solved parameters.
    pub fn n_static(&self) -> usize {
        self.coords.len() + self.levels.len()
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

/// A layout of `n` coordinates `c0, c1, …` and nothing else, for unit tests of the passes.
#[cfg(test)]
pub fn test_layout(n: usize) -> Layout {
    Layout {
        name: "test".into(),
        doc: String::new(),
        coords: (0..n)
            .map(|k| CoordSlot {
                name: format!("c{k}"),
                ident: format!("c{k}"),
                unit: "m",
            })
            .collect(),
        roads: Vec::new(),
        outputs: Vec::new(),
        params: Vec::new(),
        cache: Vec::new(),
        ride: Vec::new(),
        axles: Vec::new(),
        wheels: Vec::new(),
        bounds: Vec::new(),
        levels: Vec::new(),
        fields: Namespace::new(),
    }
}
