//! Elastic and damping elements: each element's deflection and rate from its ends, its law
//! (`crate::laws`) in the dynamic and the static form, their virtual work, the element's
//! potential energy, an internal coordinate's inertia, its wheel (a tyre on a road), and the
//! bounds of its arguments.

use vdyn_spec::laws::Bound as ArgBound;
use vdyn_spec::{Diagnostic, Element};

use super::kinematics::Fail;
use super::{Bound, BoundRule, Collected, Cx, ElementTerms, Inertia, WheelDef};
use crate::ir::{Id, Leaf};
use crate::laws::{self, LawInput, Mode};

impl Cx<'_> {
    /// Every element of the spec, in order, into `c`.
    pub(super) fn elements(&mut self, c: &mut Collected, errors: &mut Vec<Diagnostic>) {
        for (e, el) in self.spec.elements.iter().enumerate() {
            self.element(e, el, c, errors);
        }
    }

    fn element(&mut self, e: usize, el: &Element, c: &mut Collected, errors: &mut Vec<Diagnostic>) {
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
                errors.push(f.diagnostic(el.span, &what));
                let zero = self.g.constant(0.0);
                c.element_deflections.push(zero);
                return;
            }
        };
        let args = self.element_args(el, &mut c.bounds);
        let internal = self.internal.get(&e).copied().map(|k| {
            let q = self.coord(k);
            let v = self.g.leaf(Leaf::Vel(k as u32));
            (q, v)
        });
        let ride_leaf = laws::needs_ride(el.law, &args).then(|| {
            let j = c.ride.len();
            c.ride.push((el.name.clone(), delta));
            self.g.leaf(Leaf::Ride(j as u32))
        });
        if let (Some(ride), Some(stops)) = (ride_leaf, el.law.schema().stops) {
            let travel = |a: vdyn_spec::laws::Arg| {
                args[a.index].unwrap_or_else(|| unreachable!("a law's stops are all or none"))
            };
            let excursion = self.g.sub(delta, ride);
            let bump = self.g.sub(travel(stops.compression), excursion);
            let rebound = self.g.add(travel(stops.rebound), excursion);
            c.stop_gaps.push([bump, rebound]);
        }
        let input = LawInput {
            args: &args,
            delta,
            rate,
            internal,
            ride: ride_leaf,
        };
        let dynamic = laws::build(&mut self.g, el.law, &input, Mode::Dynamic);
        let static_input = LawInput {
            rate: self.g.constant(0.0),
            ..input
        };
        let stat = laws::build(&mut self.g, el.law, &static_input, Mode::Static);
        c.potential = self.g.add(c.potential, dynamic.potential);
        for (q, work) in [
            (&mut c.forces.dynamic, &dynamic.work),
            (&mut c.forces.statics, &stat.work),
        ] {
            for &(gap, f) in work {
                if let Err(nd) = self.add_virtual_work(q, gap, f) {
                    errors.push(Fail::Derivative(nd).diagnostic(el.span, &what));
                }
            }
        }
        if let (Some(m), Some((w, _))) = (dynamic.internal_inertia, internal) {
            c.inertias.push(Inertia {
                pose: w,
                span: el.span,
                value: m,
            });
        }
        self.hint(delta, format!("d_{}", el.name));
        self.hint(rate, format!("r_{}", el.name));
        self.hint(dynamic.force, format!("f_{}", el.name));
        self.element_force.insert(e, dynamic.force);
        self.element_deflection.insert(e, delta);
        c.element_deflections.push(delta);
        c.elements.push(ElementTerms {
            name: el.name.clone(),
            deflection: delta,
            rate,
            force: dynamic.force,
            work: dynamic.work.clone(),
        });
        if let (Some(road), Some(axle)) = (el.road, &el.axle) {
            if !c.axles.contains(axle) {
                c.axles.push(axle.clone());
            }
            c.wheels.push(WheelDef {
                name: el.name.clone(),
                axle: axle.clone(),
                road,
                deflection: delta,
                force_output: c.wheels.len(),
                force: dynamic.force,
            });
        }
    }

    /// An element's law arguments by schema index, each bound its schema gives recorded.
    fn element_args(&mut self, el: &Element, bounds: &mut Vec<Bound>) -> Vec<Option<Id>> {
        let mut args: Vec<Option<Id>> = vec![None; el.law.schema().args.len()];
        for (arg, expr) in &el.args {
            let value = self.lower_params(&expr.node);
            args[arg.index] = Some(value);
            let what = format!("argument `{}` of element `{}`", arg.key(), el.name);
            let rule = match arg.schema().bound {
                Some(ArgBound::Positive) => BoundRule::Positive,
                Some(ArgBound::NonNegative) => BoundRule::NonNegative,
                Some(ArgBound::Exponent) => {
                    // `(0, MAX_LAW_EXPONENT]`: two bounds.
                    let most = BoundRule::AtMost(vdyn_spec::laws::MAX_LAW_EXPONENT);
                    bounds.push(Bound::new(
                        what.clone(),
                        value,
                        BoundRule::Positive,
                        expr.span,
                    ));
                    most
                }
                None => continue,
            };
            bounds.push(Bound::new(what, value, rule, expr.span));
        }
        args
    }
}
