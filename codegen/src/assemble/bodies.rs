//! Bodies: each body's weight (its virtual work and potential energy) and the inertias it
//! contributes to the mass matrix (mass on its heave, pitch and roll inertias on its angles),
//! with the bounds masses and inertias keep.

use vdyn_spec::{Body, Diagnostic, Pose};

use super::kinematics::Fail;
use super::{pose_name, Bound, BoundRule, Collected, Cx, Inertia};
use super::{LEAST_INERTIA_KG_M2, LEAST_MASS_KG};
use crate::ir::Leaf;

impl Cx<'_> {
    /// Gravity on every body and every body's inertias, into `c`.
    pub(super) fn bodies(&mut self, c: &mut Collected, errors: &mut Vec<Diagnostic>) {
        let spec = self.spec;
        let gravity = self.g.leaf(Leaf::Param(spec.gravity as u32));
        for (b, body) in spec.bodies.iter().enumerate() {
            let Body {
                mass,
                pitch_inertia,
                roll_inertia,
                ..
            } = body;
            let m = self.lower_params(&mass.node);
            c.bounds.push(Bound::new(
                format!("mass of body `{}`", body.name),
                m,
                BoundRule::AtLeast(LEAST_MASS_KG, "1 g (0.001 kg)"),
                body.span,
            ));
            let what = format!("body `{}`", body.name);
            let z = match self.pose(b, Pose::Z) {
                Ok(z) => z,
                Err(f) => {
                    errors.push(f.diagnostic(body.span, &what));
                    continue;
                }
            };
            let weight = self.g.mul(m, gravity);
            let pg = self.g.mul(weight, z);
            c.potential = self.g.add(c.potential, pg);
            for q in [&mut c.forces.dynamic, &mut c.forces.statics] {
                if let Err(nd) = self.add_virtual_work(q, z, weight) {
                    errors.push(Fail::Derivative(nd).diagnostic(body.span, &what));
                }
            }
            c.inertias.push(Inertia {
                pose: z,
                span: body.span,
                value: m,
            });
            for (pose, inertia) in [(Pose::Pitch, pitch_inertia), (Pose::Roll, roll_inertia)] {
                if let Some(i) = inertia {
                    let ival = self.lower_params(&i.node);
                    c.bounds.push(Bound::new(
                        format!("{} inertia of body `{}`", pose_name(pose), body.name),
                        ival,
                        BoundRule::AtLeast(LEAST_INERTIA_KG_M2, "1 g*m^2 (0.001 kg*m^2)"),
                        body.span,
                    ));
                    match self.pose(b, pose) {
                        Ok(p) => c.inertias.push(Inertia {
                            pose: p,
                            span: body.span,
                            value: ival,
                        }),
                        Err(f) => errors.push(f.diagnostic(body.span, &what)),
                    }
                }
            }
        }
    }
}
