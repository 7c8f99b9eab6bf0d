//! Scenarios in SIMD lanes: every RK4 scenario of a study runs through the lane runner of
//! `vdyn-lanes`, alone ([`run_one`]) or many at once ([`run_in_lanes`]), with the same numbers
//! either way: a lane's arithmetic never mixes with another's, and every lane type gives
//! the bits of the one-lane reference. DP45 runs stay scalar ([`crate::simulate()`]).
//!
//! A scenario is a lane [`Job`]: its parameters, the static equilibrium as start and as the
//! reference of the runaway bounds (coordinates by unit, rates only finite), its road faded
//! in, the transient steps unobserved, then every recorded step into its [`AxleMeter`].

use std::ops::ControlFlow;

use vdyn_lanes::{run_jobs, End, Isa, Job};
use vdyn_model::{ModelAbi, ParamSet};
use vdyn_road::{Cursor, RoadInput};

use crate::config::{parse_road, StudyConfig};
use crate::error::{ConfigError, SimError};
use crate::key::ScenarioKey;
use crate::meter::AxleMeter;
use crate::params::build_params;
use crate::record::ScenarioRecord;
use crate::simulate::{fade_in, state_error, RunawayLimit};
use crate::stability::check_rk4_step;

/// The ISO road of scenario `key` as an input of the model of `p`.
pub fn road_input(
    c: &StudyConfig,
    key: &ScenarioKey,
    p: &ParamSet,
) -> Result<RoadInput, ConfigError> {
    let class = parse_road(&key.road)?;
    let road = c.road_spec(class, key.seed).generate()?;
    Ok(RoadInput::for_model(road, key.speed_kmh / 3.6, p)?)
}

/// One RK4 scenario as a lane job: everything the lanes need, as values.
pub(crate) struct ScenarioJob<'k> {
    key: &'k ScenarioKey,
    model: &'static ModelAbi,
    /// The kernel values of the scenario's parameters.
    values: Vec<f64>,
    road: RoadInput,
    /// Where each road channel read last (the road is read in small time steps).
    cursors: Vec<Cursor>,
    ramp_s: f64,
    dt: f64,
    transient: u64,
    steps: u64,
    start: Vec<f64>,
    limits: Vec<f64>,
    runaway: RunawayLimit,
    meter: AxleMeter,
    /// The state past the runaway bounds, when the run left them.
    left: Option<Vec<f64>>,
}

impl<'k> ScenarioJob<'k> {
    /// Prepare scenario `key` of `c` for `model`: parameters with the overrides, the
    /// stability check of the step, the road, the meter.
    pub(crate) fn new(
        model: &'static ModelAbi,
        c: &StudyConfig,
        key: &'k ScenarioKey,
    ) -> Result<Self, SimError> {
        let overrides = c.overrides_of(key);
        let params = build_params(model, &overrides)?;
        check_rk4_step(&params, &overrides, c.dt_s)?;
        let s = c.sim_settings(key.speed_kmh)?;
        let road = road_input(c, key, &params)?;
        if road.channels() != model.n_road {
            return Err(SimError::Channels {
                road: road.channels(),
                model: model.n_road,
            });
        }
        let start = params.equilibrium().to_vec();
        if start.iter().any(|v| !v.is_finite()) {
            return Err(SimError::NoEquilibrium);
        }
        let mut limits = start.clone();
        let units = model.coordinate_units;
        for (i, l) in limits.iter_mut().enumerate() {
            *l = match units.get(i) {
                Some(u) => s.runaway_limit.for_unit(u),
                None => f64::INFINITY,
            };
        }
        let (transient, record) = (s.transient_steps(), s.record_steps());
        let meter = AxleMeter::new(&params, record, c.batches)?;
        Ok(ScenarioJob {
            key,
            model,
            values: params.values().to_vec(),
            cursors: road.cursors(),
            road,
            ramp_s: s.ramp_s,
            dt: s.dt,
            transient,
            steps: transient + record,
            start,
            limits,
            runaway: s.runaway_limit,
            meter,
            left: None,
        })
    }

    /// The scenario's record, or why it has none; `None` when it was aborted (it stays to
    /// be computed).
    fn finish(self, end: End, samples: u64) -> Option<Result<ScenarioRecord, SimError>> {
        Some(match end {
            End::Aborted => return None,
            End::Done | End::Stopped { .. } => self.meter.results().map(|axles| ScenarioRecord {
                key: self.key.clone(),
                samples,
                axles,
                refined: None,
            }),
            End::Left { k, .. } => {
                // Named like the scalar check names it.
                let x = self.left.as_deref().unwrap_or(&self.start);
                Err(state_error(
                    self.model.coordinates,
                    self.model.coordinate_units,
                    k as f64 * self.dt,
                    x,
                    &self.start,
                    self.runaway,
                ))
            }
            End::Mismatch(e) => Err(SimError::Abi(e.to_string())),
        })
    }
}

impl Job for ScenarioJob<'_> {
    fn values(&self) -> &[f64] {
        &self.values
    }
    fn start(&self) -> &[f64] {
        &self.start
    }
    fn dt(&self) -> f64 {
        self.dt
    }
    fn steps(&self) -> u64 {
        self.steps
    }
    fn observe_from(&self) -> u64 {
        self.transient + 1
    }
    fn reference(&self) -> &[f64] {
        &self.start
    }
    fn limits(&self) -> &[f64] {
        &self.limits
    }
    #[inline]
    fn input(&mut self, t: f64, u: &mut [f64]) {
        self.road.fill_with(t, u, &mut self.cursors);
        fade_in(self.model.n_road, self.ramp_s, t, u);
    }
    #[inline]
    fn observe(&mut self, _k: u64, _t: f64, _x: &[f64], _u: &[f64], y: &[f64]) -> ControlFlow<()> {
        self.meter.record_outputs(y);
        ControlFlow::Continue(())
    }
    fn observes_state(&self) -> bool {
        false
    }
    fn left(&mut self, _k: u64, x: &[f64]) {
        self.left = Some(x.to_vec());
    }
}

/// The record of scenario `key` of `c` from one RK4 run of `model` in a lane, or why it
/// has none.
pub(crate) fn run_one(
    model: &'static ModelAbi,
    c: &StudyConfig,
    key: &ScenarioKey,
    isa: Isa,
) -> Result<ScenarioRecord, SimError> {
    let mut out = None;
    run_in_lanes(
        model,
        c,
        &mut std::iter::once(key),
        isa,
        &mut |_, r| out = Some(r),
        &|| false,
    );
    // A scenario that cannot start is handed on at once, so the one key always has a result.
    out.unwrap_or(Err(SimError::NotRun))
}

/// Run the scenarios `keys` (all of `model`) of `c` in lanes, handing each record (or
/// error) to `done` as it ends. Keys are taken from the iterator as lanes free up, so the
/// iterator may be shared with other threads and stop early. A diverged scenario's error is
/// handed on as it is (the study engine classifies it, re-running with finer steps). Once
/// `abort` says yes (it is asked every few thousand steps), the running scenarios are
/// dropped unfinished: nothing is handed on for them.
pub fn run_in_lanes<'k>(
    model: &'static ModelAbi,
    c: &StudyConfig,
    keys: &mut dyn Iterator<Item = &'k ScenarioKey>,
    isa: Isa,
    done: &mut dyn FnMut(&'k ScenarioKey, Result<ScenarioRecord, SimError>),
    abort: &dyn Fn() -> bool,
) {
    let samples = |key: &ScenarioKey| c.record_steps(key.speed_kmh);
    // Scenarios that cannot start are reported at once; the rest become jobs.
    let done = std::cell::RefCell::new(done);
    let mut jobs = keys.filter_map(|key| match ScenarioJob::new(model, c, key) {
        Ok(job) => Some(job),
        Err(e) => {
            (done.borrow_mut())(key, Err(e));
            None
        }
    });
    let mut finish = |job: ScenarioJob<'k>, end| {
        let key = job.key;
        let n = samples(key);
        if let Some(r) = job.finish(end, n) {
            (done.borrow_mut())(key, r);
        }
    };
    run_jobs(model, isa, &mut jobs, &mut finish, abort);
}
