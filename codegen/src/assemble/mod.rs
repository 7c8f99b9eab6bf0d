//! Spec → equations of motion: coordinates, kinematics, virtual work, mass matrix.
//!
//! The method is Lagrange's equations in independent coordinates. Every body's pose
//! (heave, pitch, roll) is an expression of the generalized coordinates `q`: its own
//! coordinate, a joint's elimination (pin, beam) or zero. Then
//! - generalized forces: `Q_k = -Σ_terms f·∂gap/∂q_k - Σ_bodies m·g·∂z/∂q_k` (virtual work);
//! - mass matrix: `M_kl = Σ_poses I·(∂p/∂q_k)(∂p/∂q_l)`;
//! - convective terms: `γ_p = Σ_k ∂ṗ/∂q_k·q̇_k` with `ṗ = Σ_k ∂p/∂q_k·q̇_k`;
//! - `M·q̈ = Q - Σ_poses I·(∂p/∂q)·γ_p`, solved by a symbolic sparse LDLᵀ ([`crate::mass`]).

use std::collections::HashMap;

use vdyn_spec::{Diagnostic, ParamValue, Pose, Span, Spec};

use crate::ir::{Graph, Id};

mod bodies;
mod elements;
mod kinematics;
mod mass_matrix;
mod statics;
mod system;
mod virtual_work;

pub use system::{
    Bound, BoundRule, Comparison, Coordinate, Level, OutputDef, System, WheelDef,
    LEAST_INERTIA_KG_M2, LEAST_MASS_KG,
};
use virtual_work::GeneralizedForces;

/// Stack of the thread assembly runs on: the lazily resolved kinematics recurse through the
/// spec's expressions, as deep as `vdyn_spec::limits::MAX_KINEMATIC_DEPTH` allows.
const ASSEMBLY_STACK_BYTES: usize = 256 << 20;

/// Assemble the equations of motion of a validated spec.
pub fn assemble(spec: &Spec) -> Result<System, Vec<Diagnostic>> {
    assemble_stages(spec).map(|stages| stages.system)
}

/// Assemble a validated spec and keep what each stage produced on the way (for tests and
/// reviews of one stage: kinematics, elements, generalized forces).
pub fn assemble_stages(spec: &Spec) -> Result<Stages, Vec<Diagnostic>> {
    let run = || {
        let mut cx = Cx::new(spec);
        cx.collect_coordinates();
        let mut errors = Vec::new();
        let stages = cx.build(&mut errors);
        if errors.is_empty() {
            Ok(stages)
        } else {
            Err(errors)
        }
    };
    std::thread::scope(|scope| {
        let worker = std::thread::Builder::new()
            .name("vdyn-assemble".into())
            .stack_size(ASSEMBLY_STACK_BYTES)
            .spawn_scoped(scope, run);
        match worker {
            Ok(handle) => handle
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
            // No thread to be had: assemble here, on the caller's stack.
            Err(_) => run(),
        }
    })
}

/// What the assembly produced, stage by stage.
pub struct Stages {
    /// The equations of motion.
    pub system: System,
    /// Every pose component and point height resolved, by name (`body.pitch`, a point's
    /// name), in coordinates.
    pub kinematics: Vec<(String, Id)>,
    /// Every element assembled, in spec order.
    pub elements: Vec<ElementTerms>,
    /// The generalized forces `Q` (before the convective terms), one per coordinate.
    pub forces: Vec<Id>,
}

/// One element as assembled: its kinematics and its law's virtual-work terms.
pub struct ElementTerms {
    /// The element's name.
    pub name: String,
    /// Deflection `δ` (first end minus second).
    pub deflection: Id,
    /// Its rate `δ̇`.
    pub rate: Id,
    /// The element's force.
    pub force: Id,
    /// Virtual-work terms `(gap, force)`: each contributes `-force·∂gap/∂q`.
    pub work: Vec<(Id, Id)>,
}

/// An inertia on a pose: a body's mass on its heave, an inertia on an angle, an air
/// column's mass on its internal coordinate.
#[derive(Clone, Copy)]
struct Inertia {
    /// The pose it moves with, in coordinates.
    pose: Id,
    /// The spec entry it comes from.
    span: Span,
    /// The inertia (parameters only).
    value: Id,
}

/// What the stages collect for the [`System`].
struct Collected {
    forces: GeneralizedForces,
    /// Gravitational and elastic potential energy.
    potential: Id,
    inertias: Vec<Inertia>,
    bounds: Vec<Bound>,
    ride: Vec<(String, Id)>,
    stop_gaps: Vec<[Id; 2]>,
    element_deflections: Vec<Id>,
    elements: Vec<ElementTerms>,
    wheels: Vec<WheelDef>,
    axles: Vec<String>,
}

/// Assembly context: lazily resolved kinematics with cycle detection.
struct Cx<'s> {
    spec: &'s Spec,
    g: Graph,
    coords: Vec<Coordinate>,
    /// Coordinate index of `(body, pose)` own dofs.
    dof: HashMap<(usize, Pose), usize>,
    /// Coordinate index of the coordinate each joint creates (a hinge's angle).
    hinge: HashMap<usize, usize>,
    /// Coordinate index of each element's internal coordinate.
    internal: HashMap<usize, usize>,
    poses: HashMap<(usize, Pose), Option<Id>>,
    points: HashMap<usize, Option<Id>>,
    element_force: HashMap<usize, Id>,
    element_deflection: HashMap<usize, Id>,
    hints: HashMap<Id, String>,
}

impl<'s> Cx<'s> {
    fn new(spec: &'s Spec) -> Self {
        Cx {
            spec,
            g: Graph::new(),
            coords: Vec::new(),
            dof: HashMap::new(),
            hinge: HashMap::new(),
            internal: HashMap::new(),
            poses: HashMap::new(),
            points: HashMap::new(),
            element_force: HashMap::new(),
            element_deflection: HashMap::new(),
            hints: HashMap::new(),
        }
    }

    /// The stages in order: bodies, elements, mass matrix, statics, outputs. The order is
    /// the order nodes are built in, so it fixes the ids (and the emitted code).
    fn build(mut self, errors: &mut Vec<Diagnostic>) -> Stages {
        let n = self.coords.len();
        let zero = self.g.constant(0.0);
        let mut c = Collected {
            forces: GeneralizedForces::new(n),
            potential: zero,
            inertias: Vec::new(),
            bounds: Vec::new(),
            ride: Vec::new(),
            stop_gaps: Vec::new(),
            element_deflections: Vec::new(),
            elements: Vec::new(),
            wheels: Vec::new(),
            axles: Vec::new(),
        };
        self.bodies(&mut c, errors);
        self.elements(&mut c, errors);
        let forces = c.forces.dynamic.sum(&mut self.g);
        let static_forces = c.forces.statics.sum(&mut self.g);
        let inertial = self.mass_matrix(&c.inertias, &forces, errors);

        // Statics at zero road input.
        let flat_road = self.flat_road();
        let energy = self.g.add(inertial.kinetic, c.potential);
        for w in &mut c.wheels {
            w.deflection = self.g.substitute(w.deflection, &flat_road);
        }
        let static_forces: Vec<Id> = static_forces
            .iter()
            .map(|&f| self.g.substitute(f, &flat_road))
            .collect();
        let road_offsets = self.road_offsets();
        let outputs = self.outputs(&c.wheels, errors);
        let derived = self.derived_params();
        let levels = self.levels(&flat_road, errors);
        let static_residual = self.with_levels(&static_forces, &levels, &derived);
        let kinematics = self.resolved_kinematics();

        let system = System {
            graph: self.g,
            coords: self.coords,
            mass: inertial.mass,
            rhs: inertial.rhs,
            static_residual,
            levels,
            ride: c.ride,
            stop_gaps: c.stop_gaps,
            road_offsets,
            wheels: c.wheels,
            axles: c.axles,
            outputs,
            derived,
            element_deflections: c.element_deflections,
            energy,
            bounds: c.bounds,
            hints: self.hints,
        };
        Stages {
            system,
            kinematics,
            elements: c.elements,
            forces,
        }
    }

    /// Each road channel's offset along the vehicle (parameters only).
    fn road_offsets(&mut self) -> Vec<Id> {
        let spec = self.spec;
        spec.roads
            .iter()
            .map(|r| self.lower_params(&r.offset.node))
            .collect()
    }

    /// The outputs: wheel forces, then the spec's outputs.
    fn outputs(&mut self, wheels: &[WheelDef], errors: &mut Vec<Diagnostic>) -> Vec<OutputDef> {
        let mut outputs: Vec<OutputDef> = wheels
            .iter()
            .map(|w| OutputDef {
                name: format!("{}.force", w.name),
                unit: "N".into(),
                value: w.force,
            })
            .collect();
        for out in &self.spec.outputs {
            match self.lower(&out.expr.node) {
                Ok(value) => outputs.push(OutputDef {
                    name: out.name.clone(),
                    unit: out.unit.clone(),
                    value,
                }),
                Err(f) => {
                    errors.push(f.diagnostic(out.expr.span, &format!("output `{}`", out.name)))
                }
            }
        }
        outputs
    }

    /// Derived-parameter expressions over parameter leaves, by parameter index.
    fn derived_params(&mut self) -> Vec<(usize, Id)> {
        let spec = self.spec;
        spec.params
            .iter()
            .enumerate()
            .filter_map(|(i, p)| match &p.value {
                ParamValue::Derived(e) => Some((i, self.lower_params(&e.node))),
                ParamValue::Value(_) => None,
            })
            .collect()
    }

    /// Every pose and point height the assembly resolved, in spec order.
    fn resolved_kinematics(&self) -> Vec<(String, Id)> {
        let spec = self.spec;
        let poses = spec.bodies.iter().enumerate().flat_map(|(b, body)| {
            [Pose::Z, Pose::Pitch, Pose::Roll]
                .into_iter()
                .filter_map(move |p| {
                    let id = (*self.poses.get(&(b, p))?)?;
                    Some((format!("{}.{}", body.name, pose_name(p)), id))
                })
        });
        let points = spec.points.iter().enumerate().filter_map(|(i, point)| {
            let id = (*self.points.get(&i)?)?;
            Some((point.name.clone(), id))
        });
        poses.chain(points).collect()
    }
}

/// The spec's name of a pose component.
pub fn pose_name(p: Pose) -> &'static str {
    match p {
        Pose::Z => "z",
        Pose::Pitch => "pitch",
        Pose::Roll => "roll",
    }
}
