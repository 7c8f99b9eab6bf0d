//! Scenarios in SIMD lanes: every RK4 scenario of a study runs through the lane runner of
//! `vdyn-lanes`, alone ([`run_one`]) or many at once ([`run_in_lanes`]), with the same numbers
//! either way: a lane's arithmetic never mixes with another's, and every lane type gives
//! the bits of the one-lane reference. DP45 runs stay scalar ([`crate::simulate()`]).
//!
//! A scenario is a lane [`Job`]: its parameters, the static equilibrium as start and as the
//! reference of the runaway bounds (coordinates by unit, rates only finite), its road faded
//! in, the transient steps unobserved, then every recorded step into its [`Record`], which
//! the runner's lanes fill in vectors ([`LaneMeter`]).

use std::time::Instant;

use vdyn_lanes::{run_jobs_with, End, Isa, Job, ObserveLanes, Observer, Shown};
use vdyn_model::{ModelAbi, ParamSet, Real};
use vdyn_road::{fade_in, Cursor, FadedRoad, RoadInput};

use crate::error::{ConfigError, SimError};
use crate::meter::{LaneMeter, Measured, Record};
use crate::params::build_params;
use crate::probe::PROBE_SPEED_M_S;
use crate::scenario::Scenario;
use crate::simulate::{state_error, RunawayLimit, SimSettings};
use crate::stability::check_rk4_step;

/// One RK4 scenario as a lane job: everything the lanes need, as values, and the caller's
/// tag `T` that names it when its results are handed on.
struct ScenarioJob<T> {
    tag: T,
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
    /// Its record: here before and after the run, in a lane of the meter during it.
    record: Option<Record>,
    /// The state past the runaway bounds, when the run left them.
    left: Option<Vec<f64>>,
}

/// What a lane job needs from its scenario before it runs.
struct Prepared {
    /// The kernel values of the scenario's parameters.
    values: Vec<f64>,
    road: RoadInput,
    start: Vec<f64>,
    limits: Vec<f64>,
    record: Record,
}

/// Scenario `sc` for `model`: parameters with the overrides, the stability check of the
/// step, the road, the runaway bounds, the meter.
fn prepare(model: &'static ModelAbi, sc: &Scenario) -> Result<Prepared, SimError> {
    let s = &sc.settings;
    let params = build_params(model, &sc.overrides)?;
    check_rk4_step(&params, &sc.overrides, s.dt)?;
    let road = sc.road_input(&params)?;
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
    let record = Record::new(
        &params,
        s.record_steps(),
        sc.batches,
        sc.speed_kmh / 3.6,
        s.dt,
    )?;
    Ok(Prepared {
        values: params.values().to_vec(),
        road,
        start,
        limits,
        record,
    })
}

impl<T> ScenarioJob<T> {
    /// Scenario `sc` of `model` as a lane job tagged `tag`, or why it cannot start.
    fn new(model: &'static ModelAbi, tag: T, sc: &Scenario) -> Result<Self, (T, SimError)> {
        match prepare(model, sc) {
            Ok(p) => Ok(Self::prepared(model, tag, p, &sc.settings)),
            Err(e) => Err((tag, e)),
        }
    }

    /// The job of a prepared scenario of `model` under settings `s`.
    fn prepared(model: &'static ModelAbi, tag: T, p: Prepared, s: &SimSettings) -> Self {
        let transient = s.transient_steps();
        ScenarioJob {
            tag,
            model,
            values: p.values,
            cursors: p.road.cursors(),
            road: p.road,
            ramp_s: s.ramp_s,
            dt: s.dt,
            transient,
            steps: transient + s.record_steps(),
            start: p.start,
            limits: p.limits,
            runaway: s.runaway_limit,
            record: Some(p.record),
            left: None,
        }
    }

    /// What the scenario measured, or why nothing; `None` when it was aborted (it
    /// stays to be computed).
    fn finish(mut self, end: End) -> Option<(T, Result<Measured, SimError>)> {
        let r = match end {
            End::Aborted => return None,
            End::Done | End::Stopped { .. } => match &mut self.record {
                Some(r) => r.results(),
                None => Err(SimError::NotRun),
            },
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
        };
        Some((self.tag, r))
    }
}

impl<T> Job for ScenarioJob<T> {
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
    fn road(&self) -> Option<FadedRoad<'_>> {
        Some(FadedRoad {
            input: &self.road,
            ramp_s: self.ramp_s,
        })
    }
    fn left(&mut self, _k: u64, x: &[f64]) {
        self.left = Some(x.to_vec());
    }
}

/// What one RK4 run of `model` in a lane measures in scenario `sc`, or why it measures
/// nothing.
pub fn run_one(model: &'static ModelAbi, sc: &Scenario, isa: Isa) -> Result<Measured, SimError> {
    let mut out = None;
    run_in_lanes(
        model,
        &mut std::iter::once(((), Ok(sc.clone()))),
        isa,
        &mut |(), r| out = Some(r),
        &|| false,
    );
    // A scenario that cannot start is handed on at once, so the one scenario always has a
    // result.
    out.unwrap_or(Err(SimError::NotRun))
}

/// Run the `scenarios` of `model` in lanes, each tagged by the caller (its key), handing
/// what each scenario measured (or its error) to `done` with its tag as it ends. Scenarios are
/// taken from the iterator as lanes free up, so the iterator may be shared with other
/// threads and stop early; a scenario the caller could not describe comes as its error. A
/// diverged scenario's error is handed on as it is (the study engine classifies it,
/// re-running with finer steps). Once `abort` says yes (it is asked every few thousand
/// steps), the running scenarios are dropped unfinished: nothing is handed on for them.
pub fn run_in_lanes<T>(
    model: &'static ModelAbi,
    scenarios: &mut dyn Iterator<Item = (T, Result<Scenario, ConfigError>)>,
    isa: Isa,
    done: &mut dyn FnMut(T, Result<Measured, SimError>),
    abort: &dyn Fn() -> bool,
) {
    // Scenarios that cannot start are reported at once; the rest become jobs.
    let done = std::cell::RefCell::new(done);
    let mut jobs = scenarios.filter_map(|(tag, sc)| {
        let job = match sc {
            Ok(sc) => ScenarioJob::new(model, tag, &sc),
            Err(e) => Err((tag, e.into())),
        };
        match job {
            Ok(job) => Some(job),
            Err((tag, e)) => {
                (done.borrow_mut())(tag, Err(e));
                None
            }
        }
    });
    let mut finish = |job: ScenarioJob<T>, end| {
        if let Some((tag, r)) = job.finish(end) {
            (done.borrow_mut())(tag, r);
        }
    };
    run_jobs_with(model, isa, &mut jobs, &Meters, &mut finish, abort);
}

/// The observer of scenario jobs: their records filled in a [`LaneMeter`].
struct Meters;

impl<T> Observer<ScenarioJob<T>> for Meters {
    type Lanes<R: Real> = LaneMeter<R>;
    fn lanes<R: Real>(&self, model: &ModelAbi) -> LaneMeter<R> {
        LaneMeter::new(model)
    }
}

impl<R: Real, T> ObserveLanes<R, ScenarioJob<T>> for LaneMeter<R> {
    fn enter(&mut self, lane: usize, job: &mut ScenarioJob<T>) {
        if let Some(r) = job.record.take() {
            LaneMeter::enter(self, lane, r);
        }
    }
    #[inline(always)]
    fn observe(&mut self, shown: &mut Shown<'_, R, ScenarioJob<T>>) {
        self.record(shown.y, shown.live);
    }
    fn leave(&mut self, lane: usize, job: &mut ScenarioJob<T>, _end: &End) {
        job.record = LaneMeter::leave(self, lane);
    }
}

/// The measured time of one step of one scenario of the model of `p` under the step of `run`
/// when the lanes of `isa` run such scenarios together (a study's RK4 runs, their meters
/// included): every lane a short run on a flat road, timed, the faster of two; s per step
/// and scenario. `None` when the probe run fails (the run itself then reports why).
pub fn lane_step_cost(p: &ParamSet, run: &SimSettings, isa: Isa) -> Option<f64> {
    const SAMPLES: u64 = 1000;
    let model = p.model();
    let (isa, _) = vdyn_lanes::runner::lane_fns(model, isa);
    let s = SimSettings {
        ramp_s: 0.0,
        transient_s: 0.0,
        record_s: SAMPLES as f64 * run.dt,
        ..*run
    };
    // A flat road (a profile is periodic: a few samples are every distance).
    let flat = || vdyn_road::Profile::new(0.0, 0.05, &[0.0; 64], &[0.0; 64]).ok();
    let road = vdyn_road::Road {
        left: flat()?,
        right: flat()?,
    };
    let input = RoadInput::for_model(road, PROBE_SPEED_M_S, p).ok()?;
    let job = || {
        let prepared = Prepared {
            values: p.values().to_vec(),
            road: input.clone(),
            start: p.equilibrium().to_vec(),
            limits: vec![f64::INFINITY; model.n_state],
            record: Record::new(p, s.record_steps(), 2, PROBE_SPEED_M_S, s.dt).ok()?,
        };
        Some(ScenarioJob::prepared(model, (), prepared, &s))
    };
    let probe = || {
        let jobs: Vec<ScenarioJob<()>> = (0..isa.lanes()).map(|_| job()).collect::<Option<_>>()?;
        let mut all_done = true;
        let t0 = Instant::now();
        run_jobs_with(
            model,
            isa,
            jobs.into_iter(),
            &Meters,
            |_, end| all_done &= end == End::Done,
            &|| false,
        );
        let wall = t0.elapsed().as_secs_f64();
        all_done.then(|| wall / (isa.lanes() as u64 * s.record_steps()) as f64)
    };
    Some(probe()?.min(probe()?))
}
