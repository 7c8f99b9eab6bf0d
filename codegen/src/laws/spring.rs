//! Linear spring with optional bump (compression) and rebound stops (paper Eqs. A1-A2, 10).
//!
//! `F = k·δ` within the travel; beyond a stop the rate becomes `k_stop` and the force is
//! continuous: with `e = δ - δ_ride` the excursion from the static ride position,
//! `F = k·δ + (k_stop - k)·(max(0, e - stop_compression) - max(0, -e - stop_rebound))`.
//! Both travels are positive distances from the ride position. Branch-free (selects).

use super::{half_k_sq, simple, LawInput, LawOutput, Mode};
use vdyn_spec::laws::spring::{K, K_STOP, STOP_COMPRESSION, STOP_REBOUND};

use crate::ir::Graph;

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
            let into_stops = g.sub(bump, rebound);
            let extra_rate = g.sub(k_stop, k);
            let extra = g.mul(extra_rate, into_stops);
            let pb = half_k_sq(g, extra_rate, bump);
            let pr = half_k_sq(g, extra_rate, rebound);
            let stops = g.add(pb, pr);
            (g.add(linear, extra), g.add(elastic, stops))
        }
        _ => (linear, elastic),
    };
    simple(i.delta, force, potential)
}
