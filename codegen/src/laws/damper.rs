//! Linear viscous damper `F = c·δ̇` (paper Eq. A7).

use super::{simple, LawInput, LawOutput, Mode};
use vdyn_spec::laws::damper::C;

use crate::ir::Graph;

pub(super) fn build(g: &mut Graph, i: &LawInput, mode: Mode) -> LawOutput {
    let force = match mode {
        Mode::Dynamic => g.mul(i.arg(C), i.rate),
        Mode::Static => g.constant(0.0),
    };
    let zero = g.constant(0.0);
    simple(i.delta, force, zero)
}
