//! Linear spring with optional bump (compression) and rebound stops (paper Eqs. A1-A2, 10).
//!
//! `F = k·δ` within the travel; beyond a stop the rate becomes `k_stop` and the force is
//! continuous: with `e = δ - δ_ride` the excursion from the static ride position,
//! `F = k·δ + (k_stop - k)·(max(0, e - stop_compression) - max(0, -e - stop_rebound))`.
//! Both travels are positive distances from the ride position. Branch-free (selects).
//!
//! The force is built as `k_stop·δ - (k_stop - k)·clamp(δ, δ_ride - r, δ_ride + c)` (two
//! choices, a product and a multiply-add; `k_stop·(δ - clamp)` when `k` is zero): with the
//! stops in order, `δ - clamp(δ, lo, hi) = max(0, δ - hi) - max(0, lo - δ)`. They are in
//! order because both travels are positive, a bound of the schema that every parameter
//! change checks (`lo = δ_ride - r < δ_ride < δ_ride + c = hi`, and so in floating point,
//! rounding being monotonic), so it is exact in real arithmetic. The potential keeps the
//! two excursions.

use super::{half_k_sq, simple, LawInput, LawOutput, Mode};
use vdyn_spec::laws::spring::{K, K_STOP, STOP_COMPRESSION, STOP_REBOUND};

use crate::ir::{Graph, Id};

pub(super) fn build(g: &mut Graph, i: &LawInput, mode: Mode) -> LawOutput {
    let k = i.arg(K);
    let linear = g.mul(k, i.delta);
    let elastic = half_k_sq(g, k, i.delta);
    let (force, potential) = match (mode, i.ride, i.opt(STOP_COMPRESSION)) {
        (Mode::Dynamic, Some(ride), Some(travel_c)) => {
            let travel_r = i.arg(STOP_REBOUND);
            let k_stop = i.arg(K_STOP);
            // e - c = δ - (δ_ride + c) and -e - r = (δ_ride - r) - δ: the stops' positions
            // are fixed (read from the cache).
            let zero = g.constant(0.0);
            let at_c = g.add(ride, travel_c);
            let over_c = g.sub(i.delta, at_c);
            let bump = g.max(over_c, zero);
            let at_r = g.sub(ride, travel_r);
            let over_r = g.sub(at_r, i.delta);
            let rebound = g.max(over_r, zero);
            let extra_rate = g.sub(k_stop, k);
            let force = stop_force(g, k, k_stop, i.delta, (at_r, at_c));
            let pb = half_k_sq(g, extra_rate, bump);
            let pr = half_k_sq(g, extra_rate, rebound);
            let stops = g.add(pb, pr);
            (force, g.add(elastic, stops))
        }
        _ => (linear, elastic),
    };
    simple(i.delta, force, potential)
}

/// `k·δ + (k_stop - k)·(max(0, δ - hi) - max(0, lo - δ))` for stops in order (`lo ≤ hi`) as
/// `k_stop·δ - (k_stop - k)·clamp(δ, lo, hi)`, or `k_stop·(δ - clamp(δ, lo, hi))` for `k = 0`.
fn stop_force(g: &mut Graph, k: Id, k_stop: Id, delta: Id, (lo, hi): (Id, Id)) -> Id {
    let below_hi = g.min(delta, hi);
    let clamped = g.max(below_hi, lo);
    if g.as_const(k) == Some(0.0) {
        let excess = g.sub(delta, clamped);
        return g.mul(k_stop, excess);
    }
    let extra_rate = g.sub(k_stop, k);
    let at_stop_rate = g.mul(k_stop, delta);
    let held = g.mul(extra_rate, clamped);
    g.sub(at_stop_rate, held)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::eval;
    use crate::ir::Leaf;

    /// The reference law: `k·δ + (k_stop - k)·(max(0, δ - hi) - max(0, lo - δ))`.
    fn reference(k: f64, k_stop: f64, d: f64, lo: f64, hi: f64) -> f64 {
        k * d + (k_stop - k) * ((d - hi).max(0.0) - (lo - d).max(0.0))
    }

    #[test]
    fn the_clamped_stop_force_is_the_two_excursions_and_fewer_choices() {
        for k in [0.0, 2.5e5] {
            let mut g = Graph::new();
            let d = g.leaf(Leaf::Coord(0));
            let (ks, lo, hi) = (
                g.leaf(Leaf::Param(1)),
                g.leaf(Leaf::Param(2)),
                g.leaf(Leaf::Param(3)),
            );
            let kk = if k == 0.0 {
                g.constant(0.0)
            } else {
                g.leaf(Leaf::Param(0))
            };
            let f = stop_force(&mut g, kk, ks, d, (lo, hi));
            // Two choices (the clamp), not two choices, two offsets and their difference.
            let nodes = g.reachable(&[f]);
            let choices = nodes
                .iter()
                .filter(|&&n| matches!(g.node(n), crate::ir::Node::Select(..)))
                .count();
            assert_eq!(choices, 2);
            let (k_stop, lo_v, hi_v) = (5.0e6, -0.08, 0.05);
            for i in -200..=200 {
                let dv = f64::from(i) * 1e-3;
                let leaf = |l: Leaf| match l {
                    Leaf::Coord(0) => dv,
                    Leaf::Param(0) => k,
                    Leaf::Param(1) => k_stop,
                    Leaf::Param(2) => lo_v,
                    Leaf::Param(3) => hi_v,
                    _ => unreachable!(),
                };
                let (got, want) = (eval(&g, f, &leaf), reference(k, k_stop, dv, lo_v, hi_v));
                assert!(
                    (got - want).abs() <= 1e-9 * (1.0 + want.abs()),
                    "δ = {dv}: {got} vs {want}"
                );
            }
        }
    }
}
