//! What a diverged scenario means: the vehicle left the model's range (a result), or the
//! integration was numerically unstable (a failure) — decided by re-running with finer steps.
//!
//! A divergence is *smooth* when a coordinate crossed its runaway bound at most twice over
//! within the last step, which vehicle motion does: at 1 ms, doubling a 0.5 rad bound in
//! one step takes 500 rad/s. It is a *blow-up* when the state jumped further (or became
//! non-finite): an integration instability, whatever the road. The scenario is re-run with
//! a four times finer RK4 step (DP45: tolerances a hundred times tighter), at most twice:
//!
//! - the first run that stays in range is the scenario's result, with a note (`refined`);
//! - two successive runs that both depart smoothly confirm that the vehicle left the
//!   model's range (on a rough road the moment is chaotic, so the times need not agree);
//! - anything else after the finest run is a numerical failure, with every attempt named
//!   and a finer step suggested.

use crate::models::Catalog;

use crate::config::StudyConfig;
use crate::key::ScenarioKey;
use crate::models::run_scenario;
use crate::record::{FailureRecord, JournalLine, ScenarioRecord};
use vdyn_sim::Integrator;
use vdyn_sim::SimError;
use vdyn_sim::{sig, Num};

/// Largest crossing of a runaway bound, in bounds, that counts as motion (see the module
/// documentation).
pub const SMOOTH_CROSSING: f64 = 2.0;

/// Refinements after the configured step (so at most three runs per scenario).
pub const REFINEMENTS: usize = 2;

/// How a run diverged.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Divergence {
    /// A coordinate crossed its bound as a vehicle can move: possibly the vehicle leaving
    /// the model's range.
    Smooth,
    /// The state jumped or became non-finite: an integration instability.
    BlowUp,
}

/// How `e` diverged; `None` when it is not a divergence (an invalid setting, statistics).
pub fn divergence(e: &SimError) -> Option<Divergence> {
    match e {
        SimError::Runaway {
            deviation, limit, ..
        } if *deviation <= SMOOTH_CROSSING * limit => Some(Divergence::Smooth),
        SimError::Runaway { .. } | SimError::NonFinite { .. } | SimError::Integrate(_) => {
            Some(Divergence::BlowUp)
        }
        _ => None,
    }
}

/// The configuration with the next finer step.
fn finer(c: &StudyConfig) -> StudyConfig {
    let mut f = c.clone();
    match c.integrator {
        Integrator::Rk4 => f.dt_s = c.dt_s / 4.0,
        Integrator::Dp45 { rtol, atol } => {
            f.integrator = Integrator::Dp45 {
                rtol: rtol / 100.0,
                atol: atol / 100.0,
            }
        }
    }
    f
}

/// `RK4, dt = 0.25 ms` or `DP45, rtol = 1e-8`.
pub fn step_label(c: &StudyConfig) -> String {
    match c.integrator {
        Integrator::Rk4 => format!("RK4, dt = {} ms", Num(c.dt_s * 1e3)),
        Integrator::Dp45 { rtol, .. } => format!("DP45, rtol = {rtol:e}"),
    }
}

/// One diverged run: its step and what happened.
struct Attempt {
    step: String,
    error: SimError,
    kind: Divergence,
}

impl std::fmt::Display for Attempt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.kind {
            Divergence::Smooth => write!(f, "with {}: {}", self.step, self.error),
            Divergence::BlowUp => match &self.error {
                SimError::Runaway {
                    t,
                    coordinate,
                    deviation,
                    limit,
                    unit,
                } => write!(
                    f,
                    "with {}: blew up at t = {t:.4} s ({coordinate} jumped to {} {unit} from its equilibrium within one step, past the bound {limit} {unit}: faster than any vehicle motion)",
                    self.step,
                    Num(sig(*deviation, 4))
                ),
                e => write!(f, "with {}: blew up ({e})", self.step),
            },
        }
    }
}

fn listed(attempts: &[Attempt]) -> String {
    attempts
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("; ")
}

/// Simulate scenario `key` of `c`, re-running a diverged run with finer steps, and classify
/// the outcome (see the module documentation) as its journal line.
pub fn run_and_classify(catalog: &Catalog, c: &StudyConfig, key: &ScenarioKey) -> JournalLine {
    classify(c, key, |cfg| {
        run_scenario(catalog, cfg, key).map_err(|e| *e.source)
    })
}

/// [`run_and_classify`] with any way `run` of running the scenario under a configuration.
fn classify(
    c: &StudyConfig,
    key: &ScenarioKey,
    mut run: impl FnMut(&StudyConfig) -> Result<ScenarioRecord, SimError>,
) -> JournalLine {
    let mut ladder = Ladder::new(c, key);
    loop {
        let result = run(ladder.config());
        match ladder.after(result) {
            Rung::Decided(line) => return line,
            Rung::Again(next) => ladder = *next,
        }
    }
}

/// A scenario on its ladder of finer steps: the configuration of its next run and the
/// divergences so far. Each run's result moves it on ([`Ladder::after`]), so the runs of
/// many scenarios can be made together (the study engine runs each rung's re-runs in
/// lanes) and decided exactly as one scenario alone.
pub(crate) struct Ladder<'k> {
    key: &'k ScenarioKey,
    cfg: StudyConfig,
    attempts: Vec<Attempt>,
}

/// What a run's result makes of a [`Ladder`].
pub(crate) enum Rung<'k> {
    /// The scenario's journal line.
    Decided(JournalLine),
    /// It runs again, with the ladder's next (finer) configuration.
    Again(Box<Ladder<'k>>),
}

impl<'k> Ladder<'k> {
    /// Scenario `key` before its first run, under `c`.
    pub(crate) fn new(c: &StudyConfig, key: &'k ScenarioKey) -> Self {
        Ladder {
            key,
            cfg: c.clone(),
            attempts: Vec::new(),
        }
    }

    /// The scenario.
    pub(crate) fn key(&self) -> &'k ScenarioKey {
        self.key
    }

    /// The configuration of its next run.
    pub(crate) fn config(&self) -> &StudyConfig {
        &self.cfg
    }

    /// Runs that diverged so far (the rung it stands on).
    pub(crate) fn rung(&self) -> usize {
        self.attempts.len()
    }

    /// The ladder after the result of a run with [`Ladder::config`].
    pub(crate) fn after(mut self, result: Result<ScenarioRecord, SimError>) -> Rung<'k> {
        let key = self.key;
        let failed = |error: String, out_of_range| {
            Rung::Decided(JournalLine::Failed(FailureRecord {
                key: key.clone(),
                error,
                out_of_range,
            }))
        };
        let error = match result {
            Ok(mut record) => {
                if !self.attempts.is_empty() {
                    record.refined = Some(format!(
                        "{}; with {} the run stays in range: this record",
                        listed(&self.attempts),
                        step_label(&self.cfg)
                    ));
                }
                return Rung::Decided(JournalLine::Done(record));
            }
            Err(e) => e,
        };
        let Some(kind) = divergence(&error) else {
            let text = if self.attempts.is_empty() {
                error.to_string()
            } else {
                format!(
                    "{}; with {}: {error}",
                    listed(&self.attempts),
                    step_label(&self.cfg)
                )
            };
            return failed(text, false);
        };
        self.attempts.push(Attempt {
            step: step_label(&self.cfg),
            error,
            kind,
        });
        let attempts = &self.attempts;
        if let [.., a, b] = attempts.as_slice() {
            if a.kind == Divergence::Smooth && b.kind == Divergence::Smooth {
                return failed(
                    format!(
                        "{} (confirmed {})",
                        attempts[0].error,
                        listed(&attempts[1..])
                    ),
                    true,
                );
            }
        }
        let next = finer(&self.cfg);
        if attempts.len() > REFINEMENTS {
            return failed(
                format!(
                    "numerically unstable, not the vehicle's motion: {}. Try a finer step than the finest tried: {}",
                    listed(attempts),
                    step_flags(&next)
                ),
                false,
            );
        }
        self.cfg = next;
        Rung::Again(Box::new(self))
    }
}

/// The command-line flags of the step of `c`.
fn step_flags(c: &StudyConfig) -> String {
    match c.integrator {
        Integrator::Rk4 => format!("--dt {}", Num(c.dt_s)),
        Integrator::Dp45 { rtol, atol } => format!("--rtol {rtol:e} --atol {atol:e}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn runaway(deviation: f64) -> SimError {
        SimError::Runaway {
            t: 1.0,
            coordinate: "tractor.pitch".into(),
            deviation,
            limit: 0.5,
            unit: "rad".into(),
        }
    }

    /// The journal line when the runs at 1 ms, 0.25 ms and 0.0625 ms give `outcomes` in turn
    /// (`None`: stays in range), and the steps that were run.
    fn ladder(outcomes: &[Option<SimError>]) -> (JournalLine, Vec<f64>) {
        let c = StudyConfig::default();
        let key = ScenarioKey {
            model: c.models[0].clone(),
            road: "F".into(),
            speed_kmh: 80.0,
            seed: 1,
            overrides: Vec::new(),
        };
        let mut steps = Vec::new();
        let line = classify(&c, &key, |cfg| {
            steps.push(cfg.dt_s);
            match outcomes[steps.len() - 1].clone() {
                Some(e) => Err(e),
                None => Ok(ScenarioRecord {
                    key: key.clone(),
                    samples: 1,
                    axles: Vec::new(),
                    metrics: Default::default(),
                    refined: None,
                }),
            }
        });
        (line, steps)
    }

    fn failure(line: &JournalLine) -> (&str, bool) {
        match line {
            JournalLine::Failed(f) => (f.error.as_str(), f.out_of_range),
            JournalLine::Done(_) => panic!("expected a failure, got a record"),
        }
    }

    #[test]
    fn the_ladder_of_finer_steps_decides() {
        // In range at once: the record, no note, one run.
        let (line, steps) = ladder(&[None]);
        assert!(matches!(line, JournalLine::Done(ref r) if r.refined.is_none()));
        assert_eq!(steps, [1e-3]);
        // Two smooth departures in a row: the vehicle left the model's range.
        let (line, steps) = ladder(&[Some(runaway(0.501)), Some(runaway(0.502))]);
        let (error, out_of_range) = failure(&line);
        assert!(
            out_of_range && error.contains("confirmed with RK4, dt = 0.25 ms"),
            "{error}"
        );
        assert_eq!(steps, [1e-3, 2.5e-4]);
        // A blow-up, then a smooth departure, then in range: the finest run's record.
        let (line, steps) = ladder(&[Some(runaway(300.0)), Some(runaway(0.5)), None]);
        let JournalLine::Done(r) = line else {
            panic!("expected the refined record")
        };
        let note = r.refined.unwrap();
        assert!(
            note.contains("blew up")
                && note.contains("with RK4, dt = 0.0625 ms the run stays in range"),
            "{note}"
        );
        assert_eq!(steps.len(), 3);
        // Blow-ups at every step: numerically unstable, with a finer step suggested.
        let blow = Some(runaway(1e6));
        let (line, steps) = ladder(&[blow.clone(), blow.clone(), blow]);
        let (error, out_of_range) = failure(&line);
        assert!(!out_of_range, "{error}");
        assert!(
            error.starts_with("numerically unstable") && error.contains("--dt 1.5625e-5"),
            "{error}"
        );
        assert_eq!(steps.len(), 3);
        // A smooth departure whose finer run blows up is not confirmed either.
        let (line, _) = ladder(&[Some(runaway(0.6)), Some(runaway(1e3)), Some(runaway(1e3))]);
        assert!(!failure(&line).1);
        // Not a divergence: a failure at once, not re-run.
        let (line, steps) = ladder(&[Some(SimError::NoEquilibrium)]);
        assert_eq!(
            failure(&line),
            ("the model has no finite static equilibrium", false)
        );
        assert_eq!(steps.len(), 1);
    }

    #[test]
    fn a_crossing_within_twice_the_bound_is_motion_beyond_is_a_blow_up() {
        assert_eq!(divergence(&runaway(0.501)), Some(Divergence::Smooth));
        assert_eq!(divergence(&runaway(1.0)), Some(Divergence::Smooth));
        assert_eq!(divergence(&runaway(1.01)), Some(Divergence::BlowUp));
        let nan = SimError::NonFinite {
            t: 0.003,
            component: "coordinate axle_5.z".into(),
        };
        assert_eq!(divergence(&nan), Some(Divergence::BlowUp));
        assert_eq!(divergence(&SimError::NoEquilibrium), None);
    }
}
