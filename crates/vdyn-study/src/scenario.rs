//! One scenario of a study: a model on one road realisation at one speed.

use vdyn_lanes::Isa;
use vdyn_model::Model;

use crate::batch::{self, road_input};
use crate::config::StudyConfig;
use crate::error::{ScenarioError, SimError};
use crate::key::ScenarioKey;
use crate::meter::{AxleMeter, AxleResult};
use crate::models::check_model;
use crate::params::build_params;
use crate::record::ScenarioRecord;
use crate::simulate::{simulate, Integrator, Recorder, RunStats};
use crate::stability::check_rk4_step;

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

/// Run scenario `key` of configuration `c` with any recorder (the recorded window is the
/// configured record after the transient). An RK4 step beyond the stability limit of the
/// linearised model is refused before integrating.
pub fn run_with<M: Model, O: Recorder<M> + ?Sized>(
    c: &StudyConfig,
    key: &ScenarioKey,
    p: &M::Params,
    recorder: &mut O,
) -> Result<RunStats, SimError> {
    if c.integrator == Integrator::Rk4 {
        check_rk4_step::<M>(p, &c.overrides, c.dt_s)?;
    }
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

/// Simulate one scenario and measure the DLC of every axle. RK4 runs in a lane of the
/// widest SIMD instruction set (the same numbers as in any batch of a study); DP45 runs
/// scalar.
pub fn run_scenario(c: &StudyConfig, key: &ScenarioKey) -> Result<ScenarioRecord, ScenarioError> {
    run_scenario_on(c, key, Isa::best())
}

/// [`run_scenario`] with the lanes of `isa` (every choice gives the same numbers).
pub fn run_scenario_on(
    c: &StudyConfig,
    key: &ScenarioKey,
    isa: Isa,
) -> Result<ScenarioRecord, ScenarioError> {
    let fail = |source| ScenarioError::new(key.clone(), source);
    check_model(&key.model).map_err(|e| fail(e.into()))?;
    if c.integrator == Integrator::Rk4 {
        return vdyn_kernels::with_model!(key.model.as_str(), |M| batch::run_one::<M>(c, key, isa))
            .unwrap_or(Err(SimError::NoEquilibrium))
            .map_err(fail);
    }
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
