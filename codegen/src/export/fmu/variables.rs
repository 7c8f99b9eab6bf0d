//! The FMU's variables: one table from which both `modelDescription.xml` and the C glue are
//! written, so value references cannot disagree.
//!
//! Value references, in order: the parameters (spec order; derived ones are calculated
//! parameters), the Co-Simulation step, the inputs (road heights, then their rates), the
//! outputs, the states `x = [q, q̇]`, the accelerations `q̈`, then the road channels'
//! offsets (read-only). The rate `q̇ₖ` is `der(qₖ)` and itself a state, whose derivative is
//! `der(qₖ,2)`.

use std::collections::HashMap;

use vdyn_spec::Track;

use crate::kernel::layout::Layout;
use crate::kernel::KernelDesc;

/// Name of the Co-Simulation step parameter.
pub const STEP_NAME: &str = "cs.step";
/// Its default value (s): the study's RK4 step.
pub const STEP_DEFAULT: f64 = 1e-3;

/// What a variable is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A settable parameter (fixed after initialization).
    Param,
    /// A derived parameter.
    Calculated,
    /// The Co-Simulation step.
    Step,
    /// A road input.
    Input,
    /// A named output.
    Output,
    /// A state `x[k]`.
    State,
    /// An acceleration `q̈ₖ = dx[N_COORD + k]`.
    Acceleration,
    /// Where a road channel's contact sits behind the front axle's (a calculated parameter:
    /// a co-simulation feeds channel `k` the road at `s − road_offset_k`).
    RoadOffset,
}

impl Kind {
    /// What a variable of this kind is, as a message names it.
    pub fn what(self) -> &'static str {
        match self {
            Kind::Param => "parameter",
            Kind::Calculated => "derived or solved parameter",
            Kind::Step => "Co-Simulation step",
            Kind::Input => "road input",
            Kind::Output => "output",
            Kind::State => "coordinate (or its rate)",
            Kind::Acceleration => "acceleration",
            Kind::RoadOffset => "road offset",
        }
    }
}

/// One scalar variable.
#[derive(Clone, Debug)]
pub struct Var {
    /// Its name.
    pub name: String,
    /// What it is.
    pub kind: Kind,
    /// Its unit (may be empty).
    pub unit: String,
    /// Its description.
    pub description: String,
    /// Start value, for parameters and inputs.
    pub start: Option<f64>,
    /// Value reference of the state whose derivative this is.
    pub derivative_of: Option<usize>,
}

/// The variables of a model, indexed by value reference; offsets of each group.
pub struct Variables {
    /// Every variable; the value reference is the index.
    pub vars: Vec<Var>,
    /// First value reference of the step, inputs, outputs, states and accelerations.
    pub step: usize,
    /// First input.
    pub inputs: usize,
    /// First output.
    pub outputs: usize,
    /// First state.
    pub states: usize,
    /// First acceleration.
    pub accelerations: usize,
    /// First road offset.
    pub offsets: usize,
}

/// The unit of a rate of something in `unit`.
fn per_second(unit: &str, power: u32) -> String {
    match power {
        1 => format!("{unit}/s"),
        _ => format!("{unit}/s{power}"),
    }
}

/// Where the spec defines the parameter or output `name` of kind `kind` (`path:line:col`).
fn defined_at<'a>(lay: &'a Layout, kind: Kind, name: &str) -> Option<&'a str> {
    match kind {
        Kind::Param | Kind::Calculated => lay
            .params
            .iter()
            .find(|p| p.name == name)
            .and_then(|p| p.defined_at.as_deref()),
        Kind::Output => lay
            .outputs
            .iter()
            .find(|o| o.name == name)
            .and_then(|o| o.defined_at.as_deref()),
        _ => None,
    }
}

impl Variables {
    /// The variables of a model, or the name two of them would share.
    pub fn new(d: &KernelDesc) -> Result<Self, String> {
        let lay = &d.layout;
        let n = lay.n_coord();
        let mut vars = Vec::new();
        let var = |name: String, kind, unit: String, description: String| Var {
            name,
            kind,
            unit,
            description,
            start: None,
            derivative_of: None,
        };
        for p in &lay.params {
            let mut v = var(
                p.name.clone(),
                if p.settable() {
                    Kind::Param
                } else {
                    Kind::Calculated
                },
                p.unit.clone(),
                format!("{} ({})", p.note, p.provenance.as_str()),
            );
            // FMI: a calculated parameter (derived, or solved by the statics) has no start.
            v.start = if p.settable() { p.default } else { None };
            vars.push(v);
        }
        let step = vars.len();
        let mut s = var(
            STEP_NAME.into(),
            Kind::Step,
            "s".into(),
            "Co-Simulation: largest RK4 step inside a communication step".into(),
        );
        s.start = Some(STEP_DEFAULT);
        vars.push(s);
        let inputs = vars.len();
        for (prefix, unit, what) in [
            ("h_", "m", "road height"),
            ("hd_", "m/s", "rate of the road height"),
        ] {
            for r in &lay.roads {
                let mut v = var(
                    format!("{prefix}{}", r.ident),
                    Kind::Input,
                    unit.into(),
                    format!("{what} under channel {}", r.name),
                );
                v.start = Some(0.0);
                vars.push(v);
            }
        }
        let outputs = vars.len();
        for o in &lay.outputs {
            vars.push(var(
                o.name.clone(),
                Kind::Output,
                o.unit.clone(),
                format!("output {}", o.name),
            ));
        }
        let states = vars.len();
        for c in &lay.coords {
            vars.push(var(
                c.name.clone(),
                Kind::State,
                c.unit.into(),
                format!("coordinate {} (starts at the static equilibrium)", c.name),
            ));
        }
        for (k, c) in lay.coords.iter().enumerate() {
            let mut v = var(
                format!("der({})", c.name),
                Kind::State,
                per_second(c.unit, 1),
                format!("rate of {}", c.name),
            );
            v.derivative_of = Some(states + k);
            vars.push(v);
        }
        let accelerations = vars.len();
        for (k, c) in lay.coords.iter().enumerate() {
            let mut v = var(
                format!("der({},2)", c.name),
                Kind::Acceleration,
                per_second(c.unit, 2),
                format!("acceleration of {}", c.name),
            );
            v.derivative_of = Some(states + n + k);
            vars.push(v);
        }
        let offsets = vars.len();
        for r in &lay.roads {
            vars.push(var(
                format!("road_offset_{}", r.ident),
                Kind::RoadOffset,
                "m".into(),
                format!(
                    "distance of channel {}'s contact behind the front axle's, in the {} wheel \
                     path: h_{} is that path's road at s - road_offset_{} when the front axle \
                     is at s",
                    r.name,
                    match r.track {
                        Track::Left => "left",
                        Track::Right => "right",
                    },
                    r.ident,
                    r.ident
                ),
            ));
        }
        let mut seen: HashMap<&str, Kind> = HashMap::new();
        for v in &vars {
            if let Some(first) = seen.insert(v.name.as_str(), v.kind) {
                let at = |kind| {
                    defined_at(lay, kind, &v.name)
                        .map(|l| format!(" ({l})"))
                        .unwrap_or_default()
                };
                return Err(format!(
                    "two FMU variables would be named `{}`: the {}{} and the {}{} of that name (rename one in the spec)",
                    v.name,
                    first.what(),
                    at(first),
                    v.kind.what(),
                    at(v.kind)
                ));
            }
        }
        Ok(Variables {
            vars,
            step,
            inputs,
            outputs,
            states,
            accelerations,
            offsets,
        })
    }
}
