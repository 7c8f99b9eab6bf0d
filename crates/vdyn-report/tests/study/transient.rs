//! The default discarded transient covers at least 5 decay times of the slowest mode of
//! both semi-trailer variants (the trailer roll modes, ~4.5-4.8 s).

use vdyn_report::MIN_TRANSIENT_DECAYS;
use vdyn_study::{slowest_decay, AIR_MODEL, DEFAULT_TRANSIENT_S, LEAF_MODEL};

use crate::common::paper;

#[test]
fn default_transient_covers_five_decay_times() {
    for m in [LEAF_MODEL, AIR_MODEL] {
        let d = slowest_decay(&paper(), m, &[]).unwrap().expect("modes");
        println!(
            "{m}: slowest mode {:.3} Hz, zeta {:.4}, decay time {:.2} s ({}); transient {DEFAULT_TRANSIENT_S} s = {:.1} decay times",
            d.natural_hz, d.damping_ratio, d.tau_s, d.dominant, DEFAULT_TRANSIENT_S / d.tau_s
        );
        assert!(d.tau_s.is_finite() && d.tau_s > 0.0);
        assert!(DEFAULT_TRANSIENT_S >= MIN_TRANSIENT_DECAYS * d.tau_s);
    }
}
