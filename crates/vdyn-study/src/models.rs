//! The study's models by name, from any [`Registry`]: the one place where a run-time model
//! name meets compiled code.
//!
//! [`lookup`] dispatches a name once and returns a [`StudyModel`], the table of everything
//! the study does with that model, each entry a function monomorphised for the model's
//! kernel type (`M: LaneModel`). The hot loops stay inside those functions, so a study of a
//! user crate's models runs at the speed of a direct call; everything above this module
//! works with names and tables, never with kernel types.

use vdyn_lanes::Isa;
use vdyn_model::{LaneModel, ModelTask, ParamInfo, Registry};

use crate::batch;
use crate::config::StudyConfig;
use crate::error::{ConfigError, ScenarioError, SimError};
use crate::key::ScenarioKey;
use crate::meter::AxleResult;
use crate::modal::{slowest, Decay};
use crate::params::{build_params, has_param, Override};
use crate::probe::step_cost;
use crate::record::ScenarioRecord;
use crate::scenario::run_typed;
use crate::simulate::{Integrator, SimSettings};
use crate::stability::check_rk4_step;
use crate::trace::{trace_typed, AxleTrace};
use crate::variants::Variants;

/// Hands a study model's records (or errors) on as its scenarios end.
pub(crate) type Done<'a, 'k> = &'a mut dyn FnMut(&'k ScenarioKey, Result<ScenarioRecord, SimError>);

/// What the study does with one compiled model: functions monomorphised for its kernel.
#[derive(Clone, Copy)]
pub(crate) struct StudyModel {
    axles: fn() -> &'static [&'static str],
    doc: &'static str,
    content_hash: &'static str,
    has_param: fn(&str) -> bool,
    param_info: fn() -> &'static [ParamInfo],
    param_value: fn(&[Override], &str) -> Option<f64>,
    check_params: fn(&[Override]) -> Result<(), ConfigError>,
    check_rk4: fn(&StudyConfig, &[Override]) -> Result<(), ConfigError>,
    step_cost: fn(&StudyConfig, &SimSettings) -> Result<Option<f64>, ConfigError>,
    slowest: fn(&[Override]) -> Result<Option<Decay>, ConfigError>,
    run_one: fn(&StudyConfig, &ScenarioKey, Isa) -> Result<ScenarioRecord, SimError>,
    run_scalar: fn(&StudyConfig, &ScenarioKey) -> Result<Vec<AxleResult>, SimError>,
    #[allow(clippy::type_complexity)]
    run_lanes: for<'k> fn(
        &StudyConfig,
        &mut dyn Iterator<Item = &'k ScenarioKey>,
        Isa,
        Done<'_, 'k>,
        &dyn Fn() -> bool,
    ),
    trace: fn(&StudyConfig, &ScenarioKey, &[String], f64) -> Result<AxleTrace, SimError>,
}

impl StudyModel {
    /// The model's axle names.
    pub fn axles(&self) -> &'static [&'static str] {
        (self.axles)()
    }

    /// What the model is and assumes (its spec's `doc`).
    pub fn doc(&self) -> &'static str {
        self.doc
    }

    /// The model's identity by content (`vdyn_model::Model::CONTENT_HASH`).
    pub fn content_hash(&self) -> &'static str {
        self.content_hash
    }

    /// True when the model has a parameter called `name`.
    pub fn has_param(&self, name: &str) -> bool {
        (self.has_param)(name)
    }

    /// The model's parameters: names, units, sources, ranges.
    pub fn param_info(&self) -> &'static [ParamInfo] {
        (self.param_info)()
    }

    /// The value of parameter `name` with `overrides` applied (`None`: no such parameter,
    /// or the overrides are refused).
    pub fn param_value(&self, overrides: &[Override], name: &str) -> Option<f64> {
        (self.param_value)(overrides, name)
    }

    /// Check that the model accepts every override it has a parameter for.
    pub fn check_params(&self, overrides: &[Override]) -> Result<(), ConfigError> {
        (self.check_params)(overrides)
    }

    /// Check the RK4 step of `c` against the model's stability limit with `overrides`.
    pub fn check_rk4(&self, c: &StudyConfig, overrides: &[Override]) -> Result<(), ConfigError> {
        (self.check_rk4)(c, overrides)
    }

    /// The measured time of one step under `probe`, s; `None` when the probe run fails.
    pub fn step_cost(
        &self,
        c: &StudyConfig,
        probe: &SimSettings,
    ) -> Result<Option<f64>, ConfigError> {
        (self.step_cost)(c, probe)
    }

    /// The slowest decaying mode with `overrides`; `None` if the modal analysis fails.
    pub fn slowest_decay(&self, overrides: &[Override]) -> Result<Option<Decay>, ConfigError> {
        (self.slowest)(overrides)
    }

    /// The record of one RK4 scenario run in a lane of `isa`.
    pub fn run_one(
        &self,
        c: &StudyConfig,
        key: &ScenarioKey,
        isa: Isa,
    ) -> Result<ScenarioRecord, SimError> {
        (self.run_one)(c, key, isa)
    }

    /// The axle results of one scenario run scalar (DP45).
    pub fn run_scalar(
        &self,
        c: &StudyConfig,
        key: &ScenarioKey,
    ) -> Result<Vec<AxleResult>, SimError> {
        (self.run_scalar)(c, key)
    }

    /// Run `keys` in SIMD lanes ([`batch::run_in_lanes`]).
    pub fn run_lanes<'k>(
        &self,
        c: &StudyConfig,
        keys: &mut dyn Iterator<Item = &'k ScenarioKey>,
        isa: Isa,
        done: Done<'_, 'k>,
        abort: &dyn Fn() -> bool,
    ) {
        (self.run_lanes)(c, keys, isa, done, abort)
    }

    /// The dynamic tire force of `axles` over `window_s` after the transient.
    pub fn trace(
        &self,
        c: &StudyConfig,
        key: &ScenarioKey,
        axles: &[String],
        window_s: f64,
    ) -> Result<AxleTrace, SimError> {
        (self.trace)(c, key, axles, window_s)
    }
}

/// The [`ModelTask`] that builds a model's [`StudyModel`].
struct Table;

impl ModelTask for Table {
    type Output = StudyModel;

    fn run<M: LaneModel>(self) -> StudyModel {
        StudyModel {
            axles: M::axles,
            doc: M::DOC,
            content_hash: M::CONTENT_HASH,
            has_param: has_param::<M>,
            param_info: M::param_info,
            param_value: |o, name| M::get_param(&build_params::<M>(o).ok()?, name),
            check_params: |o| build_params::<M>(o).map(|_| ()),
            check_rk4: |c, overrides| {
                let p = build_params::<M>(overrides)?;
                check_rk4_step::<M>(&p, overrides, c.dt_s)
            },
            step_cost: |c, probe| {
                build_params::<M>(&c.overrides).map(|p| step_cost::<M>(&p, probe))
            },
            slowest: slowest::<M>,
            run_one: batch::run_one::<M>,
            run_scalar: run_typed::<M>,
            run_lanes: |c, keys, isa, done, abort| {
                batch::run_in_lanes::<M>(c, keys, isa, done, abort)
            },
            trace: trace_typed::<M>,
        }
    }
}

/// The model `name` of registry `R`, or [`ConfigError::UnknownModel`] listing its models.
pub(crate) fn lookup<R: Registry>(name: &str) -> Result<StudyModel, ConfigError> {
    R::dispatch(name, Table).ok_or_else(|| ConfigError::UnknownModel {
        name: name.to_string(),
        known: R::names().join(", "),
    })
}

impl Variants {
    /// Resolve the variants of `c` for its models, looked up in registry `R`.
    pub fn of<R: Registry>(c: &StudyConfig) -> Result<Self, ConfigError> {
        let tables = c
            .models
            .iter()
            .map(|m| Ok((m.as_str(), lookup::<R>(m)?)))
            .collect::<Result<Vec<_>, ConfigError>>()?;
        Ok(Variants::resolve(&c.variants, &c.models, |m, name| {
            tables.iter().any(|(n, t)| *n == m && t.has_param(name))
        }))
    }
}

/// Check that registry `R` has a model called `name`.
pub fn check_model<R: Registry>(name: &str) -> Result<(), ConfigError> {
    lookup::<R>(name).map(|_| ())
}

/// Axle names of model `model` of registry `R`.
pub fn model_axles<R: Registry>(model: &str) -> Result<Vec<String>, ConfigError> {
    Ok(lookup::<R>(model)?
        .axles()
        .iter()
        .map(|a| a.to_string())
        .collect())
}

/// What model `model` of registry `R` is and assumes (its spec's `doc`).
pub fn model_doc<R: Registry>(model: &str) -> Result<&'static str, ConfigError> {
    Ok(lookup::<R>(model)?.doc())
}

/// The slowest decaying mode of `model` with `overrides` applied, at its static
/// equilibrium; `None` if the modal analysis fails.
pub fn slowest_decay<R: Registry>(
    model: &str,
    overrides: &[Override],
) -> Result<Option<Decay>, ConfigError> {
    lookup::<R>(model)?.slowest_decay(overrides)
}

/// The dynamic tire force of `axles` in scenario `key` over the first `window_s` seconds
/// after the transient (at most one road period), for time-series plots.
pub fn axle_force_trace<R: Registry>(
    c: &StudyConfig,
    key: &ScenarioKey,
    axles: &[String],
    window_s: f64,
) -> Result<AxleTrace, ScenarioError> {
    let fail = |source| ScenarioError::new(key.clone(), source);
    let m = lookup::<R>(&key.model).map_err(|e| fail(e.into()))?;
    m.trace(c, key, axles, window_s).map_err(fail)
}

/// Simulate one scenario and measure the DLC of every axle. RK4 runs in a lane of the
/// widest SIMD instruction set (the same numbers as in any batch of a study); DP45 runs
/// scalar.
pub fn run_scenario<R: Registry>(
    c: &StudyConfig,
    key: &ScenarioKey,
) -> Result<ScenarioRecord, ScenarioError> {
    run_scenario_on::<R>(c, key, Isa::best())
}

/// [`run_scenario`] with the lanes of `isa` (every choice gives the same numbers).
pub fn run_scenario_on<R: Registry>(
    c: &StudyConfig,
    key: &ScenarioKey,
    isa: Isa,
) -> Result<ScenarioRecord, ScenarioError> {
    let fail = |source| ScenarioError::new(key.clone(), source);
    let m = lookup::<R>(&key.model).map_err(|e| fail(e.into()))?;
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
    Ok(ScenarioRecord {
        key: key.clone(),
        samples: c.record_steps(key.speed_kmh),
        axles: m.run_scalar(c, key)?,
        refined: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A registry of the quarter car alone.
    struct QuarterCar;

    impl Registry for QuarterCar {
        fn names() -> &'static [&'static str] {
            &["quarter_car"]
        }
        fn dispatch<T: ModelTask>(name: &str, task: T) -> Option<T::Output> {
            (name == "quarter_car").then(|| task.run::<vdyn_kernels::quarter_car::Kernel>())
        }
    }

    #[test]
    fn a_name_dispatches_once_to_its_table() {
        let Ok(m) = lookup::<QuarterCar>("quarter_car") else {
            panic!("the quarter car is in its registry");
        };
        assert_eq!(m.axles(), ["1"]);
        assert!(!m.has_param("no_such_parameter"));
        let Err(e) = lookup::<QuarterCar>("no_such") else {
            panic!("an unknown name is an error");
        };
        assert_eq!(
            e.to_string(),
            "unknown model `no_such` (compiled-in models: quarter_car)"
        );
    }
}
