//! The simulation core: one run of any model (a [`ParamSet`]) on any [`RoadSource`].
//!
//! The run starts at the static equilibrium `p.equilibrium()` at `t = 0` with the road faded in over `ramp_s`
//! (heights times `r(t) = ½(1 − cos(πt/ramp_s))`, rates `r·ḣ + ṙ·h`), integrates with a
//! fixed step (RK4) or to a fixed sample grid (DP45), discards `transient_s`, then hands
//! every step of the next `record_s` to a [`Recorder`]. After every step the state is
//! checked: a non-finite component or a coordinate further than `runaway_limit` from the
//! equilibrium stops the run with the time and the coordinate named. The step loop does
//! not allocate.

use serde::{Deserialize, Serialize};
use std::cell::Cell;
use vdyn_integrate::{DormandPrince45, IntegrateError, Options, Rk4};

use vdyn_model::abi::CallError;
use vdyn_model::{ModelAbi, ParamSet};
use vdyn_road::fade_in;
pub use vdyn_road::ramp;

use crate::error::{ConfigError, SimError};
use crate::num::Num;
use crate::source::RoadSource;
use crate::values::{non_negative, positive};

/// Default runaway bound on a length coordinate's distance from equilibrium (m). Coordinates
/// are absolute, and on the roughest roads the whole vehicle follows long road undulations by
/// decimetres, so the bound is wide: it catches a vehicle thrown off the road, not a rough ride.
pub const DEFAULT_RUNAWAY: f64 = 5.0;
/// Default runaway bound on an angle coordinate's distance from equilibrium (rad): the
/// kinematics use `sin` of body angles and treat the tire contact as vertical, a reading that
/// holds to about 4 % at 0.5 rad and not beyond.
pub const DEFAULT_RUNAWAY_ANGLE: f64 = 0.5;

/// Most steps of one run: step times `k·dt` are exact up to 2^53.
pub const MAX_STEPS: f64 = 9_007_199_254_740_992.0;

/// The time integrator.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Classical RK4 with the fixed step `dt`.
    #[default]
    Rk4,
    /// Adaptive Dormand–Prince 5(4), landing on every multiple of `dt`.
    Dp45 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (m, rad, m/s, rad/s).
        atol: f64,
    },
}

/// Timing of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimSettings {
    /// Step (RK4) or sample interval (DP45), s.
    pub dt: f64,
    /// Integrator.
    pub integrator: Integrator,
    /// Fade-in time of the road, s (0: none).
    pub ramp_s: f64,
    /// Discarded time from the start, s.
    pub transient_s: f64,
    /// Recorded time after the transient, s.
    pub record_s: f64,
    /// Runaway bounds on the coordinates' distance from equilibrium.
    pub runaway_limit: RunawayLimit,
}

/// How far a coordinate may move from the static equilibrium before the run is stopped as
/// having left the model's range.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunawayLimit {
    /// Bound for coordinates in metres.
    pub length_m: f64,
    /// Bound for coordinates in radians.
    pub angle_rad: f64,
}

impl Default for RunawayLimit {
    fn default() -> Self {
        RunawayLimit {
            length_m: DEFAULT_RUNAWAY,
            angle_rad: DEFAULT_RUNAWAY_ANGLE,
        }
    }
}

impl RunawayLimit {
    /// Check that both bounds are positive.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("runaway bound (--runaway, m)", self.length_m)?;
        positive("runaway bound (--runaway-angle, rad)", self.angle_rad)?;
        Ok(())
    }

    /// The bound for a coordinate of unit `unit` (`m` or `rad`).
    pub(crate) fn for_unit(&self, unit: &str) -> f64 {
        if unit == "rad" {
            self.angle_rad
        } else {
            self.length_m
        }
    }
}

impl SimSettings {
    /// Check the settings that do not depend on the record: step, fade-in, transient,
    /// runaway bounds, DP45 tolerances.
    pub fn validate_timing(&self) -> Result<(), ConfigError> {
        positive("time step (--dt, s)", self.dt)?;
        non_negative("road fade-in (--ramp, s)", self.ramp_s)?;
        non_negative("discarded transient (--transient, s)", self.transient_s)?;
        self.runaway_limit.validate()?;
        if let Integrator::Dp45 { rtol, atol } = self.integrator {
            Options::with_tolerances(rtol, atol)
                .validate()
                .map_err(|e| {
                    ConfigError::Inconsistent(format!(
                        "DP45 tolerances --rtol {} --atol {}: {e} (both must be positive, e.g. --rtol 1e-6 --atol 1e-9)",
                        Num(rtol),
                        Num(atol)
                    ))
                })?;
        }
        Ok(())
    }

    /// Check the settings.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.validate_timing()?;
        positive("recorded time (s)", self.record_s)?;
        let steps = (self.transient_s + self.record_s) / self.dt;
        if steps > MAX_STEPS {
            return Err(ConfigError::Inconsistent(format!(
                "{} s of transient and record at dt = {} s make {} steps, more than a run can count exactly (2^53 ≈ 9e15): use a larger step or a shorter run",
                Num(self.transient_s),
                Num(self.dt),
                Num(steps)
            )));
        }
        if self.record_steps() == 0 {
            return Err(ConfigError::Inconsistent(format!(
                "the recorded time {} s is shorter than one step {} s: use a longer road or a smaller --dt",
                Num(self.record_s),
                Num(self.dt)
            )));
        }
        Ok(())
    }

    /// Steps in the discarded transient.
    pub fn transient_steps(&self) -> u64 {
        (self.transient_s / self.dt).round() as u64
    }

    /// Recorded steps.
    pub fn record_steps(&self) -> u64 {
        (self.record_s / self.dt).round() as u64
    }
}

/// Receives every recorded step.
pub trait Recorder {
    /// One recorded step: time, state, road input and outputs at that time (the model's
    /// buffers: `n_state`, `2·n_road`, `n_output` values). Must not allocate in steady
    /// operation.
    fn record(&mut self, t: f64, x: &[f64], u: &[f64], y: &[f64]);
}

/// Work done by a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunStats {
    /// Sample intervals integrated (transient and record).
    pub steps: u64,
    /// Recorded samples.
    pub samples: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
}

/// The road input with fade-in, cached for the last time asked (RK4 asks twice at the
/// midpoint, and the outputs ask at the end of the step).
struct Drive<'a, R: ?Sized> {
    road: &'a R,
    n_road: usize,
    ramp_s: f64,
    t: f64,
    u: Vec<f64>,
}

impl<R: RoadSource + ?Sized> Drive<'_, R> {
    #[inline]
    fn input(&mut self, t: f64) -> &[f64] {
        if t.to_bits() != self.t.to_bits() {
            self.t = t;
            self.road.fill(t, &mut self.u);
            fade_in(self.n_road, self.ramp_s, t, &mut self.u);
        }
        &self.u
    }
}

/// The state check after every step.
#[inline]
fn check(
    model: &ModelAbi,
    t: f64,
    x: &[f64],
    x_eq: &[f64],
    limit: RunawayLimit,
) -> Result<(), SimError> {
    let mut inside = true;
    for ((a, b), unit) in x.iter().zip(x_eq).zip(model.coordinate_units) {
        // `!(d <= bound)` also catches NaN.
        inside &= (a - b).abs() <= limit.for_unit(unit);
    }
    for v in x.get(model.n_coord..).unwrap_or_default() {
        inside &= v.is_finite();
    }
    if inside {
        return Ok(());
    }
    Err(state_error(
        model.coordinates,
        model.coordinate_units,
        t,
        x,
        x_eq,
        limit,
    ))
}

/// Why the state `x` at `t` fails the check: the first non-finite component, or the
/// coordinate furthest beyond its bound relative to the bound (coordinates named by `names`,
/// in `units`).
#[cold]
pub(crate) fn state_error(
    names: &[&str],
    units: &[&str],
    t: f64,
    x: &[f64],
    x_eq: &[f64],
    limit: RunawayLimit,
) -> SimError {
    let n_coord = names.len().max(1);
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        let n = names.get(i % n_coord).copied().unwrap_or("?");
        let component = if i < n_coord {
            format!("coordinate {n}")
        } else {
            format!("rate of {n}")
        };
        return SimError::NonFinite { t, component };
    }
    // The coordinate furthest beyond its bound, relative to the bound.
    let (i, ratio) = x
        .iter()
        .zip(x_eq)
        .zip(units)
        .map(|((a, b), u)| (a - b).abs() / limit.for_unit(u))
        .enumerate()
        .fold((0, 0.0), |acc, (i, r)| if r > acc.1 { (i, r) } else { acc });
    let unit = units.get(i).copied().unwrap_or("m");
    SimError::Runaway {
        t,
        coordinate: names.get(i).copied().unwrap_or("?").to_string(),
        deviation: ratio * limit.for_unit(unit),
        limit: limit.for_unit(unit),
        unit: unit.to_string(),
    }
}

/// The integrator of a run, with its stage vectors.
enum Stepper {
    Rk4(Rk4<Vec<f64>>),
    Dp45(Box<DormandPrince45<Vec<f64>>>),
}

/// `dx = f(t, x, u)` of `model`; a call refused (a road input that is not finite; the
/// buffers are the model's own) leaves NaN in `dx` and, for the first one, its time and
/// reason in `refused`, which the step loop reports when the step needed it (an RK4 step
/// always does; an adaptive step only when it fails).
#[inline]
fn derivatives(
    model: &ModelAbi,
    t: f64,
    x: &[f64],
    u: &[f64],
    v: &[f64],
    dx: &mut [f64],
    refused: &Cell<Option<(f64, CallError)>>,
) {
    if let Err(e) = model.derivatives(t, x, u, v, dx) {
        dx.fill(f64::NAN);
        // The first refusal is the one to report (an adaptive step retries shorter).
        if refused.get().is_none() {
            refused.set(Some((t, e)));
        }
    }
}

/// The error of a refused call.
#[cold]
fn refusal(t: f64, e: CallError) -> SimError {
    match e {
        CallError::Size(e) => SimError::Abi(e.to_string()),
        e => SimError::Input {
            t,
            message: e.to_string(),
        },
    }
}

/// Simulate the model of `p` on `road`: see the module documentation. Returns the work
/// done; the recorder holds the results.
pub fn simulate<R, O>(
    p: &ParamSet,
    road: &R,
    s: &SimSettings,
    recorder: &mut O,
) -> Result<RunStats, SimError>
where
    R: RoadSource + ?Sized,
    O: Recorder + ?Sized,
{
    s.validate()?;
    let model = p.model();
    if road.channels() != model.n_road {
        return Err(SimError::Channels {
            road: road.channels(),
            model: model.n_road,
        });
    }
    let x_eq = p.equilibrium();
    if x_eq.iter().any(|v| !v.is_finite()) {
        return Err(SimError::NoEquilibrium);
    }
    let mut stepper = match s.integrator {
        Integrator::Rk4 => Stepper::Rk4(Rk4::new()),
        Integrator::Dp45 { rtol, atol } => Stepper::Dp45(Box::new(DormandPrince45::new(
            Options::with_tolerances(rtol, atol),
        )?)),
    };
    let mut drive = Drive {
        road,
        n_road: model.n_road,
        ramp_s: s.ramp_s,
        t: f64::NAN,
        u: vec![0.0; model.n_input()],
    };
    let (k0, n) = (s.transient_steps(), s.record_steps());
    let dt = s.dt;
    let v = p.values();
    let mut x = x_eq.to_vec();
    let mut y = vec![0.0; model.n_output];
    let mut stats = RunStats::default();
    let mut t_dp = 0.0;
    let refused = Cell::new(None);
    for k in 1..=k0 + n {
        let t = k as f64 * dt;
        match &mut stepper {
            Stepper::Rk4(rk) => {
                rk.step(
                    |t, x, dx| derivatives(model, t, x, drive.input(t), v, dx, &refused),
                    (k - 1) as f64 * dt,
                    &mut x,
                    dt,
                );
                stats.rhs_evals += 4;
            }
            Stepper::Dp45(dp) => {
                let st = dp
                    .advance_to(
                        |t, x, dx| derivatives(model, t, x, drive.input(t), v, dx, &refused),
                        &mut t_dp,
                        &mut x,
                        t,
                    )
                    .map_err(|e| match refused.take() {
                        Some((t, r)) => refusal(t, r),
                        None => integrate_error(model, e, &x, x_eq, s.runaway_limit),
                    })?;
                // An accepted step used no refused evaluation: those were of rejected
                // trials or of the starting step's probe (which looks far ahead).
                refused.set(None);
                stats.rhs_evals += st.rhs_evals;
            }
        }
        stats.steps += 1;
        if let Some((t, r)) = refused.take() {
            return Err(refusal(t, r));
        }
        check(model, t, &x, x_eq, s.runaway_limit)?;
        if k > k0 {
            let u = drive.input(t);
            if let Err(e) = model.outputs(t, &x, u, v, &mut y) {
                return Err(refusal(t, e));
            }
            recorder.record(t, &x, u, &y);
            stats.samples += 1;
        }
    }
    Ok(stats)
}

/// An integrator failure, named by the state where it happened when that is informative.
fn integrate_error(
    model: &ModelAbi,
    e: IntegrateError,
    x: &[f64],
    x_eq: &[f64],
    limit: RunawayLimit,
) -> SimError {
    match e {
        IntegrateError::NonFiniteState { t, .. }
        | IntegrateError::NonFiniteDerivative { t, .. } => match check(model, t, x, x_eq, limit) {
            Err(err) => err,
            Ok(()) => SimError::Integrate(e),
        },
        _ => SimError::Integrate(e),
    }
}
