//! GENSYS air spring (paper Eqs. 13-20) with its internal air-mass coordinate `w`.
//!
//! `F = preload + c_ez·δ + c_vz·(δ - w)` acts between the spring's ends; the air column in the
//! pipe, of equivalent mass `mass`, obeys `mass·ẅ = c_vz·(δ - w) - k_zb·|ẇ|^beta·sign(ẇ)`.
//! In virtual-work form: a preload plus `c_ez` on `δ`, `c_vz` on `δ - w`, and the orifice
//! damping on `w`; the internal coordinate gets kinetic energy `½·mass·ẇ²`. The preload is
//! the static load `(p0 - pa)·Ae` that the levelling valve sets (Eq. 13).
//!
//! The optional `c_lam` adds a linear loss `c_lam·ẇ` on the air column: the laminar
//! (Hagen-Poiseuille) pipe friction, which dominates GENSYS's turbulent `|ẇ|^beta` term at
//! small flow speeds, where the latter vanishes with its slope.

use super::{LawInput, LawOutput, Mode};
use vdyn_spec::laws::air_spring::{BETA, C_EZ, C_LAM, C_VZ, K_ZB, MASS, PRELOAD};

use crate::ir::{Graph, Unary};

pub(super) fn build(g: &mut Graph, i: &LawInput, mode: Mode) -> LawOutput {
    let (w, w_rate) = i
        .internal
        .expect("the air_spring schema declares an internal coordinate");
    let preload = i.arg(PRELOAD);
    let c_ez = i.arg(C_EZ);
    let c_vz = i.arg(C_VZ);
    let main = g.mul(c_ez, i.delta);
    let main = g.add(preload, main);
    let branch_gap = g.sub(i.delta, w);
    let branch = g.mul(c_vz, branch_gap);
    let force = g.add(main, branch);
    let orifice = match mode {
        Mode::Static => g.constant(0.0),
        Mode::Dynamic => {
            let speed = g.unary(Unary::Abs, w_rate);
            let mag = g.powf(speed, i.arg(BETA));
            let dir = g.unary(Unary::Sign, w_rate);
            let shaped = g.mul(mag, dir);
            let turbulent = g.mul(i.arg(K_ZB), shaped);
            match i.opt(C_LAM) {
                Some(c) => {
                    let laminar = g.mul(c, w_rate);
                    g.add(turbulent, laminar)
                }
                None => turbulent,
            }
        }
    };
    let pre = g.mul(preload, i.delta);
    let half = g.constant(0.5);
    let d2 = g.powi(i.delta, 2);
    let e = g.mul(c_ez, d2);
    let b2 = g.powi(branch_gap, 2);
    let v = g.mul(c_vz, b2);
    let quad = g.add(e, v);
    let quad = g.mul(half, quad);
    let potential = g.add(pre, quad);
    LawOutput {
        force,
        work: vec![(i.delta, main), (branch_gap, branch), (w, orifice)],
        internal_inertia: Some(i.arg(MASS)),
        potential,
    }
}
