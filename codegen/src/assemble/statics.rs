//! The statics: the static residual at zero rates on a flat road, and the parameters the
//! statics solve for (`solve`: levels) written into it.

use std::collections::HashMap;

use vdyn_spec::{Diagnostic, ParamValue};

use super::{Cx, Level};
use crate::ir::{Id, Leaf};

impl Cx<'_> {
    /// Every road channel's height and rate at zero: the flat road the statics stand on.
    pub(super) fn flat_road(&mut self) -> HashMap<Leaf, Id> {
        let zero = self.g.constant(0.0);
        let mut flat_road = HashMap::new();
        for r in 0..self.spec.roads.len() as u32 {
            flat_road.insert(Leaf::Road(r), zero);
            flat_road.insert(Leaf::RoadRate(r), zero);
        }
        flat_road
    }

    /// The parameters the statics solve for (`solve`), their conditions on the flat road.
    pub(super) fn levels(
        &mut self,
        flat_road: &HashMap<Leaf, Id>,
        errors: &mut Vec<Diagnostic>,
    ) -> Vec<Level> {
        let spec = self.spec;
        let mut levels = Vec::new();
        for (i, p) in spec.params.iter().enumerate() {
            let Some(e) = &p.solve else { continue };
            let start = match p.value {
                ParamValue::Value(v) => v,
                ParamValue::Derived(_) => 1.0,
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
                    condition: self.g.substitute(c, flat_road),
                    span: e.span,
                    scale: Level::scale_of(start),
                }),
                Err(f) => errors.push(f.diagnostic(e.span, &format!("`solve` of parameter `{}`", p.name))),
            }
        }
        levels
    }

    /// The static residual over `[q, s]`: `forces` and each level's condition, with every
    /// solved parameter read as its unknown `Leaf::Level(k)` and every derived parameter that
    /// depends on one written out in terms of it, so that Newton's method sees (and
    /// differentiates) the whole dependence while the kernels keep reading parameters.
    pub(super) fn with_levels(
        &mut self,
        forces: &[Id],
        levels: &[Level],
        derived: &[(usize, Id)],
    ) -> Vec<Id> {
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
}
