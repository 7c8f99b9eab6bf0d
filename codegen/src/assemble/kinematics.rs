//! Kinematics: the generalized coordinates, every body's pose and every point's height as
//! expressions of them (joints eliminate pose components), and the lowering of spec
//! expressions (`rate()`, `accel()`) to IR. Resolved lazily, with cycle detection.

use vdyn_spec::{
    Diagnostic, ElementQty, ExprNode, Func, JointKind, MathFunc, PointDef, Pose, Ref, Span,
};

use super::{pose_name, Coordinate, Cx};
use crate::calculus::{time_derivative, NotDifferentiable};
use crate::ir::{Id, Leaf, Unary};

/// Why an expression could not be lowered.
pub(super) enum Fail {
    /// A cycle in the kinematics (a point or pose defined through itself), at that entry.
    Cycle(Span),
    /// A `rate()`/`accel()` whose derivative is not available.
    Derivative(NotDifferentiable),
}

impl Fail {
    /// The diagnostic, at `at` unless the failure carries its own place.
    pub(super) fn diagnostic(self, at: Span, what: &str) -> Diagnostic {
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

impl Cx<'_> {
    /// Every coordinate: the bodies' own, the joints', the elements' internal ones.
    pub(super) fn collect_coordinates(&mut self) {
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

    /// The leaf of coordinate `k`.
    pub(super) fn coord(&mut self, k: usize) -> Id {
        self.g.leaf(Leaf::Coord(k as u32))
    }

    /// A body's pose component in coordinates (resolved once).
    pub(super) fn pose(&mut self, body: usize, pose: Pose) -> Result<Id, Fail> {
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
        let (a, b) = self.on_body_offsets(body, x, y)?;
        Ok(self.g.add(a, b))
    }

    /// `(x·sin(pitch), y·sin(roll))` of a body.
    fn on_body_offsets(
        &mut self,
        body: usize,
        x: &ExprNode,
        y: &ExprNode,
    ) -> Result<(Id, Id), Fail> {
        let x = self.lower_params(x);
        let y = self.lower_params(y);
        let pitch = self.pose(body, Pose::Pitch)?;
        let roll = self.pose(body, Pose::Roll)?;
        let sp = self.g.sin(pitch);
        let sr = self.g.sin(roll);
        Ok((self.g.mul(x, sp), self.g.mul(y, sr)))
    }

    /// A point's height in coordinates (resolved once).
    pub(super) fn point(&mut self, p: usize) -> Result<Id, Fail> {
        match self.points.get(&p) {
            Some(Some(id)) => return Ok(*id),
            Some(None) => return Err(Fail::Cycle(self.spec.points[p].span)),
            None => {}
        }
        self.points.insert(p, None);
        let point = &self.spec.points[p];
        let id = match &point.def {
            PointDef::OnBody { body, x, y, plus } => {
                // (z + x·sin(pitch)) + y·sin(roll): a left and a right point at one `x`
                // share the first sum, and so do their rates.
                let z = self.pose(*body, Pose::Z)?;
                let (along, across) = self.on_body_offsets(*body, &x.node, &y.node)?;
                let base = self.g.add(z, along);
                let base = self.g.add(base, across);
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
    pub(super) fn hint(&mut self, id: Id, name: String) {
        self.hints.entry(id).or_insert(name);
    }

    /// Lower a parameter-only expression (validated by the spec).
    pub(super) fn lower_params(&mut self, e: &ExprNode) -> Id {
        match self.lower(e) {
            Ok(id) => id,
            Err(_) => unreachable!("parameter expressions cannot refer to kinematics"),
        }
    }

    /// Lower an expression to IR. `rate()`/`accel()` use Vel/Acc leaves.
    pub(super) fn lower(&mut self, e: &ExprNode) -> Result<Id, Fail> {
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
    pub(super) fn rate(&mut self, e: Id) -> Result<Id, NotDifferentiable> {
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
}
