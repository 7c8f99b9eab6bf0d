//! Point-contact tire on a road channel with lift-off (paper Eq. A13, plus optional damping).
//!
//! `δ = h - ξ_w` is the tire's compression from its free radius (road height minus wheel
//! centre height, both from the free-length reference). The contact force is
//! `F = max(0, k·δ + c·δ̇)`: the wheel leaves the road when the spring-damper would pull.
//! The static form is the bilateral `k·δ`.

use super::{half_k_sq, simple, LawInput, LawOutput, Mode};
use vdyn_spec::laws::tire::{C, K};

use crate::ir::Graph;

pub(super) fn build(g: &mut Graph, i: &LawInput, mode: Mode) -> LawOutput {
    let spring = g.mul(i.arg(K), i.delta);
    let zero = g.constant(0.0);
    let compression = g.max(i.delta, zero);
    let potential = half_k_sq(g, i.arg(K), compression);
    let force = match mode {
        Mode::Static => spring,
        Mode::Dynamic => {
            let push = match i.opt(C) {
                Some(c) => {
                    let damping = g.mul(c, i.rate);
                    g.add(spring, damping)
                }
                None => spring,
            };
            g.max(push, zero)
        }
    };
    simple(i.delta, force, potential)
}
