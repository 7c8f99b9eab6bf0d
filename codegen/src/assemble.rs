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

use vdyn_spec::laws::Bound as ArgBound;
use vdyn_spec::{
    Body, Diagnostic, ElementQty, ExprNode, Func, JointKind, MathFunc, PointDef, Pose, Ref, Span,
    Spec,
};

use crate::calculus::{partial, time_derivative, NotDifferentiable};
use crate::ir::{Graph, Id, Leaf, Unary};
use crate::laws::{self, LawInput, Mode};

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
    /// `<= ceiling`, with the ceiling as a message writes it.
    AtMost(f64, &'static str),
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
            BoundRule::AtMost(ceiling, _) => (Comparison::AtMost, ceiling),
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
            BoundRule::AtMost(_, ceiling) => format!("at most {ceiling}"),
        }
    }
}

/// The least mass of a body: a gram. Below it no vehicle part exists, and the kernels'
/// divisions by it give numbers without meaning (a 1e-320 kg wheel: NaN at equilibrium).
pub const LEAST_MASS_KG: f64 = 1e-3;

/// The least pitch or roll inertia of a body: a gram-metre².
pub const LEAST_INERTIA_KG_M2: f64 = 1e-3;

impl Bound {
    fn new(what: String, value: Id, rule: BoundRule, span: Span) -> Self {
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

/// Stack of the thread assembly runs on: the lazily resolved kinematics recurse through the
/// spec's expressions, as deep as `vdyn_spec::limits::MAX_KINEMATIC_DEPTH` allows.
const ASSEMBLY_STACK_BYTES: usize = 256 << 20;

/// Assemble the equations of motion of a validated spec.
pub fn assemble(spec: &Spec) -> Result<System, Vec<Diagnostic>> {
    let run = || {
        let mut cx = Cx::new(spec);
        cx.collect_coordinates();
        let mut errors = Vec::new();
        let sys = cx.build(&mut errors);
        if errors.is_empty() {
            Ok(sys)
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

/// Why an expression could not be lowered.
enum Fail {
    /// A cycle in the kinematics (a point or pose defined through itself), at that entry.
    Cycle(Span),
    /// A `rate()`/`accel()` whose derivative is not available.
    Derivative(NotDifferentiable),
}

impl Fail {
    /// The diagnostic, at `at` unless the failure carries its own place.
    fn diagnostic(self, at: Span, what: &str) -> Diagnostic {
        match self {
            Fail::Cycle(span) => Diagnostic::error(
                span,
                "kinematics defined through itself (a cycle of points, joints and poses)",
            ),
            Fail::Derivative(NotDifferentiable(why)) => Diagnostic::error(
                at,
                format!("{what}: cannot take the time derivative: {why}"),
            ),
        }
    }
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

    fn collect_coordinates(&mut self) {
        for (b, body) in self.spec.bodies.iter().enumerate() {
            for &pose in &body.dofs {
                self.dof.insert((b, pose), self.coords.len());
                self.coords.push(Coordinate {
                    name: format!("{}.{}", body.name, pose_name(pose)),
                    unit: if pose == Pose::Z { "m" } else { "rad" },
                    span: body.span,
                });
            }
        }
        for (j, joint) in self.spec.joints.iter().enumerate() {
            if let Some((field, unit)) = joint.kind.ty().schema().coordinate {
                self.hinge.insert(j, self.coords.len());
                self.coords.push(Coordinate {
                    name: format!("{}.{field}", joint.name),
                    unit,
                    span: joint.span,
                });
            }
        }
        for (e, el) in self.spec.elements.iter().enumerate() {
            if el.law.schema().internal {
                self.internal.insert(e, self.coords.len());
                self.coords.push(Coordinate {
                    name: format!("{}.internal", el.name),
                    unit: "m",
                    span: el.span,
                });
            }
        }
    }

    fn coord(&mut self, k: usize) -> Id {
        self.g.leaf(Leaf::Coord(k as u32))
    }

    fn pose(&mut self, body: usize, pose: Pose) -> Result<Id, Fail> {
        match self.poses.get(&(body, pose)) {
            Some(Some(id)) => return Ok(*id),
            Some(None) => return Err(Fail::Cycle(self.spec.bodies[body].span)),
            None => {}
        }
        self.poses.insert((body, pose), None);
        let id = self.pose_uncached(body, pose)?;
        self.poses.insert((body, pose), Some(id));
        Ok(id)
    }

    fn pose_uncached(&mut self, body: usize, pose: Pose) -> Result<Id, Fail> {
        if let Some(&k) = self.dof.get(&(body, pose)) {
            return Ok(self.coord(k));
        }
        for (j, joint) in self.spec.joints.iter().enumerate() {
            match (&joint.kind, pose) {
                (
                    JointKind::Pin {
                        parent,
                        child,
                        x,
                        y,
                    },
                    Pose::Z,
                ) if *child == body => {
                    // The child's pin point follows the parent point: z + x·sin(pitch) + y·sin(roll) = z_parent.
                    let zp = self.point(*parent)?;
                    let offset = self.on_body_offset(body, &x.node, &y.node)?;
                    return Ok(self.g.sub(zp, offset));
                }
                (
                    JointKind::Beam {
                        body: b,
                        front,
                        rear,
                        ..
                    },
                    Pose::Z,
                ) if *b == body => {
                    let zf = self.point(*front)?;
                    let zr = self.point(*rear)?;
                    let s = self.g.add(zf, zr);
                    let half = self.g.constant(0.5);
                    return Ok(self.g.mul(half, s));
                }
                (
                    JointKind::Beam {
                        body: b,
                        front,
                        rear,
                        length,
                    },
                    Pose::Pitch,
                ) if *b == body => {
                    let zf = self.point(*front)?;
                    let zr = self.point(*rear)?;
                    let rise = self.g.sub(zr, zf);
                    let len = self.lower_params(&length.node);
                    let s = self.g.div(rise, len);
                    return Ok(self.g.unary(Unary::Asin, s));
                }
                (JointKind::Hinge { body: b, pivot, .. }, Pose::Z) if *b == body => {
                    return self.point(*pivot);
                }
                (
                    JointKind::Hinge {
                        body: b, parent, ..
                    },
                    Pose::Pitch,
                ) if *b == body => {
                    let base = self.pose(*parent, Pose::Pitch)?;
                    let angle = self.coord(self.hinge[&j]);
                    return Ok(self.g.add(base, angle));
                }
                (
                    JointKind::Hinge {
                        body: b, parent, ..
                    },
                    Pose::Roll,
                ) if *b == body => {
                    return self.pose(*parent, Pose::Roll);
                }
                _ => {}
            }
        }
        Ok(self.g.constant(0.0))
    }

    /// `x·sin(pitch) + y·sin(roll)` of a body.
    fn on_body_offset(&mut self, body: usize, x: &ExprNode, y: &ExprNode) -> Result<Id, Fail> {
        let x = self.lower_params(x);
        let y = self.lower_params(y);
        let pitch = self.pose(body, Pose::Pitch)?;
        let roll = self.pose(body, Pose::Roll)?;
        let sp = self.g.sin(pitch);
        let sr = self.g.sin(roll);
        let a = self.g.mul(x, sp);
        let b = self.g.mul(y, sr);
        Ok(self.g.add(a, b))
    }

    fn point(&mut self, p: usize) -> Result<Id, Fail> {
        match self.points.get(&p) {
            Some(Some(id)) => return Ok(*id),
            Some(None) => return Err(Fail::Cycle(self.spec.points[p].span)),
            None => {}
        }
        self.points.insert(p, None);
        let point = &self.spec.points[p];
        let id = match &point.def {
            PointDef::OnBody { body, x, y, plus } => {
                let z = self.pose(*body, Pose::Z)?;
                let off = self.on_body_offset(*body, &x.node, &y.node)?;
                let base = self.g.add(z, off);
                match plus {
                    Some(extra) => {
                        let e = self.lower(&extra.node)?;
                        self.g.add(base, e)
                    }
                    None => base,
                }
            }
            PointDef::Expr(e) => self.lower(&e.node)?,
        };
        self.points.insert(p, Some(id));
        self.hint(id, format!("z_{}", point.name));
        Ok(id)
    }

    /// Name a node for the emitted code (the first name given wins).
    fn hint(&mut self, id: Id, name: String) {
        self.hints.entry(id).or_insert(name);
    }

    /// Lower a parameter-only expression (validated by the spec).
    fn lower_params(&mut self, e: &ExprNode) -> Id {
        match self.lower(e) {
            Ok(id) => id,
            Err(_) => unreachable!("parameter expressions cannot refer to kinematics"),
        }
    }

    /// Lower an expression to IR. `rate()`/`accel()` use Vel/Acc leaves.
    fn lower(&mut self, e: &ExprNode) -> Result<Id, Fail> {
        Ok(match e {
            ExprNode::Num(v) => self.g.constant(*v),
            ExprNode::Ref(r) => self.lower_ref(*r)?,
            ExprNode::Neg(a) => {
                let a = self.lower(a)?;
                self.g.neg(a)
            }
            ExprNode::Bin(op, a, b) => {
                let a = self.lower(a)?;
                let b = self.lower(b)?;
                match op {
                    vdyn_spec::BinOp::Add => self.g.add(a, b),
                    vdyn_spec::BinOp::Sub => self.g.sub(a, b),
                    vdyn_spec::BinOp::Mul => self.g.mul(a, b),
                    vdyn_spec::BinOp::Div => self.g.div(a, b),
                    vdyn_spec::BinOp::Pow => self.g.powf(a, b),
                }
            }
            ExprNode::Call(f, args) => {
                let mut ids = Vec::with_capacity(args.len());
                for a in args {
                    ids.push(self.lower(a)?);
                }
                match f {
                    Func::Math(MathFunc::Unary(u)) => self.g.unary(*u, ids[0]),
                    Func::Math(MathFunc::Binary(b)) => b.expand(&mut self.g, ids[0], ids[1]),
                    Func::Rate => self.rate(ids[0]).map_err(Fail::Derivative)?,
                    Func::Accel => {
                        let r = self.rate(ids[0]).map_err(Fail::Derivative)?;
                        self.rate(r).map_err(Fail::Derivative)?
                    }
                }
            }
        })
    }

    fn lower_ref(&mut self, r: Ref) -> Result<Id, Fail> {
        Ok(match r {
            Ref::Time => self.g.leaf(Leaf::Time),
            Ref::Param(i) => self.g.leaf(Leaf::Param(i as u32)),
            Ref::Point(p) => self.point(p)?,
            Ref::Pose(b, pose) => self.pose(b, pose)?,
            Ref::JointCoord(j) => self.coord(self.hinge[&j]),
            Ref::Road(r) => self.g.leaf(Leaf::Road(r as u32)),
            // An element whose assembly failed has its error reported already.
            Ref::Element(e, ElementQty::Force) => self
                .element_force
                .get(&e)
                .copied()
                .unwrap_or_else(|| self.g.constant(0.0)),
            Ref::Element(e, ElementQty::Deflection) => self
                .element_deflection
                .get(&e)
                .copied()
                .unwrap_or_else(|| self.g.constant(0.0)),
            Ref::Element(e, ElementQty::Internal) => self.coord(self.internal[&e]),
        })
    }

    /// Total time derivative: coordinates advance to velocities, velocities to accelerations
    /// (replaced by the solved ones in outputs), roads to their rates. A road's acceleration
    /// and the accelerations' rates are not available: asking for them is an error.
    fn rate(&mut self, e: Id) -> Result<Id, NotDifferentiable> {
        let spec = self.spec;
        let coords = &self.coords;
        time_derivative(&mut self.g, e, &|g, l| {
            match l {
            Leaf::Coord(k) => Ok(Some(g.leaf(Leaf::Vel(k)))),
            Leaf::Vel(k) => Ok(Some(g.leaf(Leaf::Acc(k)))),
            Leaf::Road(r) => Ok(Some(g.leaf(Leaf::RoadRate(r)))),
            Leaf::Time => Ok(Some(g.constant(1.0))),
            Leaf::RoadRate(r) => Err(NotDifferentiable(format!(
                "it needs the acceleration of road `{}`, which is not an input (only its height and rate are)",
                spec.roads.get(r as usize).map_or("?", |r| r.name.as_str())
            ))),
            Leaf::Acc(k) => Err(NotDifferentiable(format!(
                "it needs the rate of the acceleration of `{}` (a third derivative), which is not computed",
                coords.get(k as usize).map_or("?", |c| c.name.as_str())
            ))),
            Leaf::Param(_) | Leaf::Ride(_) | Leaf::Level(_) => Ok(None),
        }
        })
    }

    /// The static residual over `[q, s]`: `forces` and each level's condition, with every
    /// solved parameter read as its unknown `Leaf::Level(k)` and every derived parameter that
    /// depends on one written out in terms of it, so that Newton's method sees (and
    /// differentiates) the whole dependence while the kernels keep reading parameters.
    fn with_levels(&mut self, forces: &[Id], levels: &[Level], derived: &[(usize, Id)]) -> Vec<Id> {
        if levels.is_empty() {
            return forces.to_vec();
        }
        let mut map = HashMap::new();
        for (k, l) in levels.iter().enumerate() {
            let unknown = self.g.leaf(Leaf::Level(k as u32));
            let scale = self.g.constant(l.scale);
            let value = self.g.mul(unknown, scale);
            map.insert(Leaf::Param(l.param as u32), value);
        }
        for &(j, id) in derived {
            let through = self.g.substitute(id, &map);
            if through != id {
                map.insert(Leaf::Param(j as u32), through);
            }
        }
        forces
            .iter()
            .chain(levels.iter().map(|l| &l.condition))
            .map(|&r| self.g.substitute(r, &map))
            .collect()
    }

    /// Generalized-force contributions `-f·∂gap/∂q_k` added into `q`.
    fn add_virtual_work(&mut self, q: &mut [Id], gap: Id, f: Id) -> Result<(), NotDifferentiable> {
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

    fn build(mut self, errors: &mut Vec<Diagnostic>) -> System {
        let n = self.coords.len();
        let spec = self.spec;
        let zero = self.g.constant(0.0);
        let mut forces = vec![zero; n];
        let mut static_forces = vec![zero; n];
        let mut ride = Vec::new();
        let mut element_deflections = Vec::new();
        let mut wheels = Vec::new();
        let mut axles: Vec<String> = Vec::new();
        // Inertias: (pose expression, the entry it comes from, inertia).
        let mut inertias: Vec<(Id, Span, Id)> = Vec::new();
        let mut positive = Vec::new();
        let mut potential = zero;

        let fail = |errors: &mut Vec<Diagnostic>, f: Fail, at: Span, what: &str| {
            errors.push(f.diagnostic(at, what));
        };

        // Gravity and body inertias.
        let gravity = self.g.leaf(Leaf::Param(spec.gravity as u32));
        for (b, body) in spec.bodies.iter().enumerate() {
            let Body {
                mass,
                pitch_inertia,
                roll_inertia,
                ..
            } = body;
            let m = self.lower_params(&mass.node);
            positive.push(Bound::new(
                format!("mass of body `{}`", body.name),
                m,
                BoundRule::AtLeast(LEAST_MASS_KG, "1 g (0.001 kg)"),
                body.span,
            ));
            let what = format!("body `{}`", body.name);
            let z = match self.pose(b, Pose::Z) {
                Ok(z) => z,
                Err(f) => {
                    fail(errors, f, body.span, &what);
                    continue;
                }
            };
            let weight = self.g.mul(m, gravity);
            let pg = self.g.mul(weight, z);
            potential = self.g.add(potential, pg);
            for q in [&mut forces, &mut static_forces] {
                if let Err(nd) = self.add_virtual_work(q, z, weight) {
                    fail(errors, Fail::Derivative(nd), body.span, &what);
                }
            }
            inertias.push((z, body.span, m));
            for (pose, inertia) in [(Pose::Pitch, pitch_inertia), (Pose::Roll, roll_inertia)] {
                if let Some(i) = inertia {
                    let ival = self.lower_params(&i.node);
                    positive.push(Bound::new(
                        format!("{} inertia of body `{}`", pose_name(pose), body.name),
                        ival,
                        BoundRule::AtLeast(LEAST_INERTIA_KG_M2, "1 g*m^2 (0.001 kg*m^2)"),
                        body.span,
                    ));
                    match self.pose(b, pose) {
                        Ok(p) => inertias.push((p, body.span, ival)),
                        Err(f) => fail(errors, f, body.span, &what),
                    }
                }
            }
        }

        // Elements.
        for (e, el) in spec.elements.iter().enumerate() {
            let what = format!("element `{}`", el.name);
            let ends = self.lower(&el.ends[0].node).and_then(|a| {
                let b = self.lower(&el.ends[1].node)?;
                Ok((a, b))
            });
            let rate = ends.and_then(|(a, b)| {
                let delta = self.g.sub(a, b);
                let rate = self.rate(delta).map_err(Fail::Derivative)?;
                Ok((delta, rate))
            });
            let (delta, rate) = match rate {
                Ok(dr) => dr,
                Err(f) => {
                    fail(errors, f, el.span, &what);
                    element_deflections.push(zero);
                    continue;
                }
            };
            let mut args: Vec<Option<Id>> = vec![None; el.law.schema().args.len()];
            for (arg, expr) in &el.args {
                let value = self.lower_params(&expr.node);
                args[arg.index] = Some(value);
                let what = format!("argument `{}` of element `{}`", arg.key(), el.name);
                match arg.schema().bound {
                    Some(ArgBound::Positive) => {
                        positive.push(Bound::new(what, value, BoundRule::Positive, expr.span))
                    }
                    Some(ArgBound::NonNegative) => {
                        positive.push(Bound::new(what, value, BoundRule::NonNegative, expr.span))
                    }
                    Some(ArgBound::Exponent) => {
                        let most = BoundRule::AtMost(vdyn_spec::laws::MAX_LAW_EXPONENT, "4");
                        positive.push(Bound::new(
                            what.clone(),
                            value,
                            BoundRule::Positive,
                            expr.span,
                        ));
                        positive.push(Bound::new(what, value, most, expr.span));
                    }
                    None => {}
                }
            }
            let internal = self.internal.get(&e).copied().map(|k| {
                let q = self.coord(k);
                let v = self.g.leaf(Leaf::Vel(k as u32));
                (q, v)
            });
            let ride_leaf = laws::needs_ride(el.law, &args).then(|| {
                let j = ride.len();
                ride.push((el.name.clone(), delta));
                self.g.leaf(Leaf::Ride(j as u32))
            });
            let input = LawInput {
                args: &args,
                delta,
                rate,
                internal,
                ride: ride_leaf,
            };
            let dynamic = laws::build(&mut self.g, el.law, &input, Mode::Dynamic);
            let static_rate = zero;
            let static_input = LawInput {
                rate: static_rate,
                ..input
            };
            let stat = laws::build(&mut self.g, el.law, &static_input, Mode::Static);
            potential = self.g.add(potential, dynamic.potential);
            for (q, work) in [
                (&mut forces, &dynamic.work),
                (&mut static_forces, &stat.work),
            ] {
                for &(gap, f) in work {
                    if let Err(nd) = self.add_virtual_work(q, gap, f) {
                        fail(errors, Fail::Derivative(nd), el.span, &what);
                    }
                }
            }
            if let (Some(m), Some((w, _))) = (dynamic.internal_inertia, internal) {
                inertias.push((w, el.span, m));
            }
            self.hint(delta, format!("d_{}", el.name));
            self.hint(rate, format!("r_{}", el.name));
            self.hint(dynamic.force, format!("f_{}", el.name));
            self.element_force.insert(e, dynamic.force);
            self.element_deflection.insert(e, delta);
            element_deflections.push(delta);
            if let (Some(road), Some(axle)) = (el.road, &el.axle) {
                if !axles.contains(axle) {
                    axles.push(axle.clone());
                }
                wheels.push(WheelDef {
                    name: el.name.clone(),
                    axle: axle.clone(),
                    road,
                    deflection: delta,
                    force_output: wheels.len(),
                    force: dynamic.force,
                });
            }
        }

        // Mass matrix, convective terms and kinetic energy.
        let mut kinetic = zero;
        let mut mass = vec![zero; n * n];
        let mut rhs = forces.clone();
        for &(pose, span, inertia) in &inertias {
            let jac: Result<Vec<Id>, _> = (0..n)
                .map(|k| partial(&mut self.g, pose, Leaf::Coord(k as u32)))
                .collect();
            let jac = match jac {
                Ok(jac) => jac,
                Err(nd) => {
                    fail(errors, Fail::Derivative(nd), span, "this entry's pose");
                    continue;
                }
            };
            let nz: Vec<usize> = (0..n)
                .filter(|&k| self.g.as_const(jac[k]) != Some(0.0))
                .collect();
            if nz.is_empty() {
                continue;
            }
            for &k in &nz {
                for &l in &nz {
                    let t = self.g.mul(jac[k], jac[l]);
                    let t = self.g.mul(inertia, t);
                    mass[k * n + l] = self.g.add(mass[k * n + l], t);
                }
            }
            // γ = d/dt(ṗ) at fixed rates.
            let pdot = {
                let terms: Vec<Id> = nz
                    .iter()
                    .map(|&k| {
                        let v = self.g.leaf(Leaf::Vel(k as u32));
                        self.g.mul(jac[k], v)
                    })
                    .collect();
                self.g.sum(terms)
            };
            let half = self.g.constant(0.5);
            let p2 = self.g.powi(pdot, 2);
            let ke = self.g.mul(inertia, p2);
            let ke = self.g.mul(half, ke);
            kinetic = self.g.add(kinetic, ke);
            let gamma = time_derivative(&mut self.g, pdot, &|g, l| {
                Ok(match l {
                    Leaf::Coord(k) => Some(g.leaf(Leaf::Vel(k))),
                    _ => None,
                })
            });
            let gamma = match gamma {
                Ok(gamma) => gamma,
                Err(nd) => {
                    fail(errors, Fail::Derivative(nd), span, "this entry's pose");
                    continue;
                }
            };
            if self.g.as_const(gamma) != Some(0.0) {
                let ig = self.g.mul(inertia, gamma);
                for &k in &nz {
                    let t = self.g.mul(jac[k], ig);
                    rhs[k] = self.g.sub(rhs[k], t);
                }
            }
        }

        // Statics at zero road input.
        let mut flat_road = HashMap::new();
        for r in 0..spec.roads.len() as u32 {
            flat_road.insert(Leaf::Road(r), zero);
            flat_road.insert(Leaf::RoadRate(r), zero);
        }
        let energy = self.g.add(kinetic, potential);
        for w in &mut wheels {
            w.deflection = self.g.substitute(w.deflection, &flat_road);
        }
        let static_residual: Vec<Id> = static_forces
            .iter()
            .map(|&f| self.g.substitute(f, &flat_road))
            .collect();

        let road_offsets = spec
            .roads
            .iter()
            .map(|r| self.lower_params(&r.offset.node))
            .collect();

        // Outputs: wheel forces, then the spec's outputs.
        let mut outputs: Vec<OutputDef> = wheels
            .iter()
            .map(|w| OutputDef {
                name: format!("{}.force", w.name),
                unit: "N".into(),
                value: w.force,
            })
            .collect();
        for out in &spec.outputs {
            match self.lower(&out.expr.node) {
                Ok(value) => outputs.push(OutputDef {
                    name: out.name.clone(),
                    unit: out.unit.clone(),
                    value,
                }),
                Err(f) => fail(errors, f, out.expr.span, &format!("output `{}`", out.name)),
            }
        }

        let derived: Vec<(usize, Id)> = spec
            .params
            .iter()
            .enumerate()
            .filter_map(|(i, p)| match &p.value {
                vdyn_spec::ParamValue::Derived(e) => Some((i, self.lower_params(&e.node))),
                vdyn_spec::ParamValue::Value(_) => None,
            })
            .collect();

        let mut levels = Vec::new();
        for (i, p) in spec.params.iter().enumerate() {
            let Some(e) = &p.solve else { continue };
            let start = match p.value {
                vdyn_spec::ParamValue::Value(v) => v,
                vdyn_spec::ParamValue::Derived(_) => 1.0,
            };
            match self.lower(&e.node) {
                // The statics hold at rest: a condition that moves with time has no static
                // solution (and the static residual has no time to read).
                Ok(c) if self.g.deps(c).on_time() => errors.push(
                    Diagnostic::error(
                        e.span,
                        format!(
                            "the `solve` condition of parameter `{}` depends on time `t` (directly or through a point it uses), but the statics hold at rest",
                            p.name
                        ),
                    )
                    .with_help("write the condition with parameters, points and coordinates that do not move with time"),
                ),
                Ok(c) => levels.push(Level {
                    param: i,
                    condition: self.g.substitute(c, &flat_road),
                    span: e.span,
                    scale: Level::scale_of(start),
                }),
                Err(f) => fail(
                    errors,
                    f,
                    e.span,
                    &format!("`solve` of parameter `{}`", p.name),
                ),
            }
        }
        let static_residual = self.with_levels(&static_residual, &levels, &derived);

        System {
            graph: self.g,
            coords: self.coords,
            mass,
            rhs,
            static_residual,
            levels,
            ride,
            road_offsets,
            wheels,
            axles,
            outputs,
            derived,
            element_deflections,
            energy,
            bounds: positive,
            hints: self.hints,
        }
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
