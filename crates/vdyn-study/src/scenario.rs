//! One scenario of a study: a model on one road realisation at one speed.

use vdyn_model::{ModelAbi, ParamSet};

use crate::batch::road_input;
use crate::config::StudyConfig;
use crate::error::SimError;
use crate::key::ScenarioKey;
use crate::meter::{AxleMeter, AxleResult};
use crate::params::build_params;
use crate::simulate::{simulate, Integrator, Recorder, RunStats};
use crate::stability::check_rk4_step;
use crate::variants::Variants;

/// Every scenario of a configuration with its `variants`, in the canonical order: models,
/// variants, roads, speeds and seeds as listed (a variant that repeats an earlier one for a
/// model is left out for it). Results are always reported in this order.
pub fn scenarios(c: &StudyConfig, variants: &Variants) -> Vec<ScenarioKey> {
    let mut out = Vec::new();
    for m in &c.models {
        for k in 0..variants.len() {
            if variants.repeats(m, k) {
                continue;
            }
            for r in &c.roads {
                for &v in &c.speeds_kmh {
                    for &seed in &c.seeds {
                        out.push(ScenarioKey {
                            model: m.clone(),
                            road: r.clone(),
                            speed_kmh: v,
                            seed,
                            overrides: variants.of_model(m, k).to_vec(),
                        });
                    }
                }
            }
        }
    }
    out
}

/// Run scenario `key` of configuration `c` with any recorder (the recorded window is the
/// configured record after the transient). An RK4 step beyond the stability limit of the
/// linearised model is refused before integrating.
pub fn run_with<O: Recorder + ?Sized>(
    c: &StudyConfig,
    key: &ScenarioKey,
    p: &ParamSet,
    recorder: &mut O,
) -> Result<RunStats, SimError> {
    if c.integrator == Integrator::Rk4 {
        check_rk4_step(p, &c.overrides_of(key), c.dt_s)?;
    }
    let road = road_input(c, key, p)?;
    let s = c.sim_settings(key.speed_kmh)?;
    simulate(p, &road, &s, recorder)
}

/// The axle results of scenario `key` of `c` for `model`, run scalar (any integrator).
pub(crate) fn run_scalar(
    model: &'static ModelAbi,
    c: &StudyConfig,
    key: &ScenarioKey,
) -> Result<Vec<AxleResult>, SimError> {
    let p = build_params(model, &c.overrides_of(key))?;
    let mut meter = AxleMeter::new(&p, c.record_steps(key.speed_kmh), c.batches)?;
    run_with(c, key, &p, &mut meter)?;
    meter.results()
}
