//! One scenario as values: a model's overrides on one road realisation at one speed, with
//! the settings of its run. The study engine makes one per scenario key
//! (`StudyConfig::scenario`); everything here runs it for one model.

use vdyn_model::{ModelAbi, ParamSet};
use vdyn_road::{RoadInput, RoadSpec};

use crate::error::{ConfigError, SimError};
use crate::meter::{AxleMeter, Measured, Record};
use crate::params::{build_params, Override};
use crate::simulate::{simulate, Integrator, Recorder, RunStats, SimSettings};
use crate::stability::check_rk4_step;

/// Everything one run of one model needs, as values.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Parameter overrides, applied in order to the spec defaults.
    pub overrides: Vec<Override>,
    /// The road realisation (class, length, band, spacing, seed, tracks).
    pub road: RoadSpec,
    /// Forward speed, km/h.
    pub speed_kmh: f64,
    /// Step, integrator, fade-in, transient, record and runaway bounds (checked).
    pub settings: SimSettings,
    /// Batches per record for the batch-means standard error.
    pub batches: usize,
}

impl Scenario {
    /// The scenario's road as an input of the model of `p`.
    pub fn road_input(&self, p: &ParamSet) -> Result<RoadInput, ConfigError> {
        let road = self.road.generate()?;
        Ok(RoadInput::for_model(road, self.speed_kmh / 3.6, p)?)
    }

    /// Run the scenario with parameters `p` and any recorder (the recorded window is the
    /// record after the transient). An RK4 step beyond the stability limit of the
    /// linearised model is refused before integrating.
    pub fn run_with<O: Recorder + ?Sized>(
        &self,
        p: &ParamSet,
        recorder: &mut O,
    ) -> Result<RunStats, SimError> {
        if self.settings.integrator == Integrator::Rk4 {
            check_rk4_step(p, &self.overrides, self.settings.dt)?;
        }
        let road = self.road_input(p)?;
        simulate(p, &road, &self.settings, recorder)
    }

    /// What the scenario measures for `model`, run scalar (any integrator).
    pub fn run_scalar(&self, model: &'static ModelAbi) -> Result<Measured, SimError> {
        let p = build_params(model, &self.overrides)?;
        let s = &self.settings;
        let speed = self.speed_kmh / 3.6;
        let mut meter = AxleMeter::new(Record::new(
            &p,
            s.record_steps(),
            self.batches,
            speed,
            s.dt,
        )?);
        self.run_with(&p, &mut meter)?;
        meter.results()
    }
}
