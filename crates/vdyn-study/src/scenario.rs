//! One scenario of a study: a model on one road realisation at one speed.

use std::fmt;

use serde::{Deserialize, Serialize};
use vdyn_model::Model;
use vdyn_road::RoadInput;

use crate::config::{check_model, parse_road, StudyConfig};
use crate::error::{ConfigError, ScenarioError, SimError};
use crate::meter::{AxleMeter, AxleResult};
use crate::params::build_params;
use crate::record::ScenarioRecord;
use crate::simulate::{simulate, Recorder, RunStats};

/// Identifies a scenario: model, road class, speed and road seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScenarioKey {
    /// Model name.
    pub model: String,
    /// Road class letter.
    pub road: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Road seed.
    pub seed: u64,
}

impl ScenarioKey {
    /// A stable text identity (used to match journal lines).
    pub fn id(&self) -> String {
        format!(
            "{}/{}/{}/{}",
            self.model, self.road, self.speed_kmh, self.seed
        )
    }
}

impl fmt::Display for ScenarioKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "model {}, road {}, {} km/h, seed {}",
            self.model, self.road, self.speed_kmh, self.seed
        )
    }
}

/// Every scenario of a configuration, in the canonical order: models, roads, speeds and
/// seeds as listed. Results are always reported in this order.
pub fn scenarios(c: &StudyConfig) -> Vec<ScenarioKey> {
    let mut out = Vec::new();
    for m in &c.models {
        for r in &c.roads {
            for &v in &c.speeds_kmh {
                for &seed in &c.seeds {
                    out.push(ScenarioKey {
                        model: m.clone(),
                        road: r.clone(),
                        speed_kmh: v,
                        seed,
                    });
                }
            }
        }
    }
    out
}

/// Axle names of a compiled-in model.
pub fn model_axles(model: &str) -> Result<Vec<String>, ConfigError> {
    check_model(model)?;
    Ok(vdyn_kernels::with_model!(model, |M| M::axles()
        .iter()
        .map(|a| a.to_string())
        .collect())
    .unwrap_or_default())
}

/// The ISO road of scenario `key` as an input of `M`.
pub fn road_input<M: Model>(
    c: &StudyConfig,
    key: &ScenarioKey,
    p: &M::Params,
) -> Result<RoadInput, ConfigError> {
    let class = parse_road(&key.road)?;
    let road = c.road_spec(class, key.seed).generate()?;
    Ok(RoadInput::for_model::<M>(road, key.speed_kmh / 3.6, p)?)
}

/// Run scenario `key` of configuration `c` with any recorder (the recorded window is the
/// configured record after the transient).
pub fn run_with<M: Model, O: Recorder<M> + ?Sized>(
    c: &StudyConfig,
    key: &ScenarioKey,
    p: &M::Params,
    recorder: &mut O,
) -> Result<RunStats, SimError> {
    let road = road_input::<M>(c, key, p)?;
    let s = c.sim_settings(key.speed_kmh)?;
    simulate::<M, _, _>(p, &road, &s, recorder)
}

fn run_typed<M: Model>(c: &StudyConfig, key: &ScenarioKey) -> Result<Vec<AxleResult>, SimError> {
    let p = build_params::<M>(&c.overrides)?;
    let mut meter = AxleMeter::new::<M>(&p, c.record_steps(key.speed_kmh), c.batches)?;
    run_with::<M, _>(c, key, &p, &mut meter)?;
    meter.results()
}

/// Simulate one scenario and measure the DLC of every axle.
pub fn run_scenario(c: &StudyConfig, key: &ScenarioKey) -> Result<ScenarioRecord, ScenarioError> {
    let fail = |source| ScenarioError::new(key.clone(), source);
    check_model(&key.model).map_err(|e| fail(e.into()))?;
    let axles = vdyn_kernels::with_model!(key.model.as_str(), |M| run_typed::<M>(c, key))
        .unwrap_or(Err(SimError::NoEquilibrium))
        .map_err(fail)?;
    Ok(ScenarioRecord {
        key: key.clone(),
        samples: c.record_steps(key.speed_kmh),
        axles,
        refined: None,
    })
}
