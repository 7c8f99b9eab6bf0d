//! The study's models by name, from a [`Catalog`] of models given by value
//! ([`ModelAbi`]): compiled into the program, or compiled while it runs.
//!
//! [`Catalog::get`] finds a name once and returns a [`StudyModel`]: everything the study does
//! with that model, through the model's kernel ABI. Nothing here, or above, is generic over
//! models: the engine, the probes and the reports are compiled once whatever the models.

use vdyn_lanes::Isa;
use vdyn_model::{ModelAbi, ParamInfo, ParamSet};
use vdyn_sim::{
    batch, build_params, check_rk4_step, has_param, slowest, step_cost, AxleTrace, ConfigError,
    Decay, Integrator, Measured, Override, Recorder, RunStats, SimError, SimSettings,
};

use crate::config::StudyConfig;
use crate::error::ScenarioError;
use crate::key::ScenarioKey;
use crate::record::ScenarioRecord;
use crate::variants::Variants;

/// Hands a study model's records (or errors) on as its scenarios end.
pub(crate) type Done<'a, 'k> = &'a mut dyn FnMut(&'k ScenarioKey, Result<ScenarioRecord, SimError>);

/// The models a study can name, each given by value. Names are unique.
#[derive(Clone, Debug, Default)]
pub struct Catalog {
    models: Vec<&'static ModelAbi>,
}

impl Catalog {
    /// A catalog of `models`; a name given twice is refused.
    pub fn new(models: impl IntoIterator<Item = &'static ModelAbi>) -> Result<Self, ConfigError> {
        let mut c = Catalog::default();
        for m in models {
            c.add(m)?;
        }
        Ok(c)
    }

    /// Add `model`; refused when the catalog has a model of that name.
    pub fn add(&mut self, model: &'static ModelAbi) -> Result<(), ConfigError> {
        if self.models.iter().any(|m| m.name == model.name) {
            return Err(ConfigError::Duplicate {
                what: "model",
                value: model.name.to_string(),
            });
        }
        self.models.push(model);
        Ok(())
    }

    /// Add `model`, replacing a model of the same name (a spec compiled while the program
    /// runs over the compiled-in model it edits).
    pub fn replace(&mut self, model: &'static ModelAbi) {
        match self.models.iter_mut().find(|m| m.name == model.name) {
            Some(m) => *m = model,
            None => self.models.push(model),
        }
    }

    /// The models, in the order they were added.
    pub fn models(&self) -> &[&'static ModelAbi] {
        &self.models
    }

    /// The model called `name`, or [`ConfigError::UnknownModel`] listing the catalog.
    pub fn get(&self, name: &str) -> Result<StudyModel, ConfigError> {
        match self.models.iter().find(|m| m.name == name) {
            Some(&m) => Ok(StudyModel(m)),
            None => Err(ConfigError::UnknownModel {
                name: name.to_string(),
                known: self
                    .models
                    .iter()
                    .map(|m| m.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            }),
        }
    }
}

/// What the study does with one model, through its kernel ABI.
#[derive(Clone, Copy, Debug)]
pub struct StudyModel(pub &'static ModelAbi);

impl StudyModel {
    /// The model's axle names.
    pub fn axles(&self) -> &'static [&'static str] {
        self.0.axles
    }

    /// What the model is and assumes (its spec's `doc`).
    pub fn doc(&self) -> &'static str {
        self.0.doc
    }

    /// The model's identity by content ([`ModelAbi::content_hash`]).
    pub fn content_hash(&self) -> &'static str {
        self.0.content_hash
    }

    /// True when the model has a parameter called `name`.
    pub fn has_param(&self, name: &str) -> bool {
        has_param(self.0, name)
    }

    /// The model's parameters: names, units, sources, ranges.
    pub fn param_info(&self) -> &'static [ParamInfo] {
        self.0.params
    }

    /// The value of parameter `name` with `overrides` applied (`None`: no such parameter,
    /// or the overrides are refused).
    pub fn param_value(&self, overrides: &[Override], name: &str) -> Option<f64> {
        build_params(self.0, overrides).ok()?.get(name)
    }

    /// Check that the model accepts every override it has a parameter for.
    pub fn check_params(&self, overrides: &[Override]) -> Result<(), ConfigError> {
        build_params(self.0, overrides).map(|_| ())
    }

    /// Check the RK4 step of `c` against the model's stability limit with `overrides`.
    pub fn check_rk4(&self, c: &StudyConfig, overrides: &[Override]) -> Result<(), ConfigError> {
        check_rk4_step(&build_params(self.0, overrides)?, overrides, c.dt_s)
    }

    /// The measured time of one step of one scenario under `probe` as the study runs it, s:
    /// RK4 in full lanes of the widest instruction set (per scenario), DP45 alone; `None`
    /// when the probe run fails.
    pub fn step_cost(
        &self,
        c: &StudyConfig,
        probe: &SimSettings,
    ) -> Result<Option<f64>, ConfigError> {
        let p = build_params(self.0, &c.overrides)?;
        Ok(match probe.integrator {
            Integrator::Rk4 => batch::lane_step_cost(&p, probe, Isa::best()),
            Integrator::Dp45 { .. } => step_cost(&p, probe),
        })
    }

    /// The slowest decaying mode with `overrides`; `None` if the modal analysis fails.
    pub fn slowest_decay(&self, overrides: &[Override]) -> Result<Option<Decay>, ConfigError> {
        slowest(self.0, overrides)
    }

    /// The record of one RK4 scenario run in a lane of `isa`.
    pub fn run_one(
        &self,
        c: &StudyConfig,
        key: &ScenarioKey,
        isa: Isa,
    ) -> Result<ScenarioRecord, SimError> {
        let measured = batch::run_one(self.0, &c.scenario(key)?, isa)?;
        Ok(record(c, key, measured))
    }

    /// What one scenario run scalar (DP45) measures.
    pub fn run_scalar(&self, c: &StudyConfig, key: &ScenarioKey) -> Result<Measured, SimError> {
        c.scenario(key)?.run_scalar(self.0)
    }

    /// Run `keys` in SIMD lanes ([`batch::run_in_lanes`]).
    pub(crate) fn run_lanes<'k>(
        &self,
        c: &StudyConfig,
        keys: &mut dyn Iterator<Item = &'k ScenarioKey>,
        isa: Isa,
        done: Done<'_, 'k>,
        abort: &dyn Fn() -> bool,
    ) {
        run_in_lanes(self.0, c, keys, isa, done, abort)
    }

    /// The dynamic tire force of `axles` over `window_s` after the transient.
    pub fn trace(
        &self,
        c: &StudyConfig,
        key: &ScenarioKey,
        axles: &[String],
        window_s: f64,
    ) -> Result<AxleTrace, SimError> {
        vdyn_sim::trace(self.0, &c.scenario(key)?, axles, window_s)
    }
}

impl Variants {
    /// Resolve the variants of `c` for its models, looked up in `catalog`.
    pub fn of(catalog: &Catalog, c: &StudyConfig) -> Result<Self, ConfigError> {
        let tables = c
            .models
            .iter()
            .map(|m| Ok((m.as_str(), catalog.get(m)?)))
            .collect::<Result<Vec<_>, ConfigError>>()?;
        Ok(Variants::resolve(&c.variants, &c.models, |m, name| {
            tables.iter().any(|(n, t)| *n == m && t.has_param(name))
        }))
    }
}

/// Check that `catalog` has a model called `name`.
pub fn check_model(catalog: &Catalog, name: &str) -> Result<(), ConfigError> {
    catalog.get(name).map(|_| ())
}

/// Axle names of model `model` of `catalog`.
pub fn model_axles(catalog: &Catalog, model: &str) -> Result<Vec<String>, ConfigError> {
    Ok(catalog
        .get(model)?
        .axles()
        .iter()
        .map(|a| a.to_string())
        .collect())
}

/// What model `model` of `catalog` is and assumes (its spec's `doc`).
pub fn model_doc(catalog: &Catalog, model: &str) -> Result<&'static str, ConfigError> {
    Ok(catalog.get(model)?.doc())
}

/// The slowest decaying mode of `model` with `overrides` applied, at its static
/// equilibrium; `None` if the modal analysis fails.
pub fn slowest_decay(
    catalog: &Catalog,
    model: &str,
    overrides: &[Override],
) -> Result<Option<Decay>, ConfigError> {
    catalog.get(model)?.slowest_decay(overrides)
}

/// The dynamic tire force of `axles` in scenario `key` over the first `window_s` seconds
/// after the transient (at most one road period), for time-series plots.
pub fn axle_force_trace(
    catalog: &Catalog,
    c: &StudyConfig,
    key: &ScenarioKey,
    axles: &[String],
    window_s: f64,
) -> Result<AxleTrace, ScenarioError> {
    let fail = |source| ScenarioError::new(key.clone(), source);
    let m = catalog.get(&key.model).map_err(|e| fail(e.into()))?;
    m.trace(c, key, axles, window_s).map_err(fail)
}

/// Simulate one scenario and measure the DLC of every axle. RK4 runs in a lane of the
/// widest SIMD instruction set (the same numbers as in any batch of a study); DP45 runs
/// scalar.
pub fn run_scenario(
    catalog: &Catalog,
    c: &StudyConfig,
    key: &ScenarioKey,
) -> Result<ScenarioRecord, ScenarioError> {
    run_scenario_on(catalog, c, key, Isa::best())
}

/// [`run_scenario`] with the lanes of `isa` (every choice gives the same numbers).
pub fn run_scenario_on(
    catalog: &Catalog,
    c: &StudyConfig,
    key: &ScenarioKey,
    isa: Isa,
) -> Result<ScenarioRecord, ScenarioError> {
    let fail = |source| ScenarioError::new(key.clone(), source);
    let m = catalog.get(&key.model).map_err(|e| fail(e.into()))?;
    run_model(&m, c, key, isa).map_err(fail)
}

/// One scenario of model `m` (see [`run_scenario`]).
pub(crate) fn run_model(
    m: &StudyModel,
    c: &StudyConfig,
    key: &ScenarioKey,
    isa: Isa,
) -> Result<ScenarioRecord, SimError> {
    if c.integrator == Integrator::Rk4 {
        return m.run_one(c, key, isa);
    }
    Ok(record(c, key, m.run_scalar(c, key)?))
}

/// The record of scenario `key` of `c` with what it `measured`.
fn record(c: &StudyConfig, key: &ScenarioKey, measured: Measured) -> ScenarioRecord {
    ScenarioRecord {
        key: key.clone(),
        samples: c.record_steps(key.speed_kmh),
        axles: measured.axles,
        metrics: measured.metrics,
        refined: None,
    }
}

/// Run scenario `key` of configuration `c` with parameters `p` and any recorder
/// ([`crate::Scenario::run_with`]).
pub fn run_with<O: Recorder + ?Sized>(
    c: &StudyConfig,
    key: &ScenarioKey,
    p: &ParamSet,
    recorder: &mut O,
) -> Result<RunStats, SimError> {
    c.scenario(key)?.run_with(p, recorder)
}

/// Run the scenarios `keys` (all of `model`) of `c` in lanes, handing each record (or
/// error) to `done` as it ends ([`batch::run_in_lanes`]: keys are taken as lanes free up,
/// so the iterator may be shared with other threads and stop early; nothing is handed on
/// for the scenarios running when `abort` says yes).
pub fn run_in_lanes<'k>(
    model: &'static ModelAbi,
    c: &StudyConfig,
    keys: &mut dyn Iterator<Item = &'k ScenarioKey>,
    isa: Isa,
    done: Done<'_, 'k>,
    abort: &dyn Fn() -> bool,
) {
    let mut scenarios = keys.map(|key| (key, c.scenario(key)));
    batch::run_in_lanes(
        model,
        &mut scenarios,
        isa,
        &mut |key, r| done(key, r.map(|m| record(c, key, m))),
        abort,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_is_found_once_in_its_catalog() {
        let Ok(catalog) = Catalog::new([&vdyn_kernels::quarter_car::ABI]) else {
            panic!("one model is a catalog");
        };
        let Ok(m) = &catalog.get("quarter_car") else {
            panic!("the quarter car is in its catalog");
        };
        assert_eq!(m.axles(), ["1"]);
        assert!(!m.has_param("no_such_parameter"));
        let Err(e) = &catalog.get("no_such") else {
            panic!("an unknown name is an error");
        };
        assert_eq!(
            e.to_string(),
            "unknown model `no_such` (compiled-in models: quarter_car)"
        );
        let mut twice = catalog.clone();
        assert!(twice.add(&vdyn_kernels::quarter_car::ABI).is_err());
    }
}
