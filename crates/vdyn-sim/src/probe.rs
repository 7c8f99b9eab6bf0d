//! The measured cost of one integration step of a model: a short run on a flat road, timed
//! (the time estimates of the study engine's budget).

use std::time::Instant;

use vdyn_model::ParamSet;

use crate::meter::{AxleMeter, Record};
use crate::simulate::{simulate, SimSettings};
use crate::source::RoadSource;

/// Samples of one step-cost measurement.
const PROBE_SAMPLES: f64 = 1000.0;

/// The speed the probe's meter is made for, m/s (80 km/h): the cost of a step does not
/// depend on it, only the length of the aggregate force's delay lines does.
pub(crate) const PROBE_SPEED_M_S: f64 = 80.0 / 3.6;

/// The measured time of one sample of `M` with parameters `p` under the integrator and
/// step of `run`, s; `None` when the probe run fails (the run itself then reports why).
pub fn step_cost(p: &ParamSet, run: &SimSettings) -> Option<f64> {
    let s = SimSettings {
        ramp_s: 0.0,
        transient_s: 0.0,
        record_s: PROBE_SAMPLES * run.dt,
        ..*run
    };
    let road = Flat(p.model().n_road);
    let probe = || {
        let mut meter =
            AxleMeter::new(Record::new(p, s.record_steps(), 2, PROBE_SPEED_M_S, s.dt).ok()?);
        let t0 = Instant::now();
        let stats = simulate(p, &road, &s, &mut meter).ok()?;
        Some(t0.elapsed().as_secs_f64() / stats.steps.max(1) as f64)
    };
    Some(probe()?.min(probe()?))
}

/// A flat road of `n` channels.
struct Flat(usize);

impl RoadSource for Flat {
    fn channels(&self) -> usize {
        self.0
    }

    fn fill(&self, _t: f64, u: &mut [f64]) {
        u.fill(0.0);
    }
}
