//! `vdyn models`: the compiled-in models.

use serde::Serialize;
use vdyn_model::Model;

use crate::error::CliError;

/// What `vdyn models --json` prints for each model.
#[derive(Debug, Serialize)]
pub struct ModelInfo {
    /// Model name.
    pub name: &'static str,
    /// Generalized coordinates.
    pub coordinates: usize,
    /// State components (`2 × coordinates`).
    pub states: usize,
    /// Road channels.
    pub road_channels: usize,
    /// Wheels (tire elements).
    pub wheels: usize,
    /// Axle names, front to rear.
    pub axles: Vec<&'static str>,
    /// Named outputs.
    pub outputs: Vec<&'static str>,
    /// Parameters (set and derived).
    pub parameters: usize,
}

fn info<M: Model>() -> ModelInfo {
    ModelInfo {
        name: M::NAME,
        coordinates: M::N_COORD,
        states: M::N_STATE,
        road_channels: M::N_ROAD,
        wheels: M::wheels().len(),
        axles: M::axles().to_vec(),
        outputs: M::output_names().to_vec(),
        parameters: M::param_info().len(),
    }
}

/// Every compiled-in model.
pub fn all() -> Vec<ModelInfo> {
    vdyn_kernels::MODEL_NAMES
        .iter()
        .filter_map(|&n| vdyn_kernels::with_model!(n, |M| info::<M>()))
        .collect()
}

/// Run `vdyn models`.
pub fn run(json: bool) -> Result<(), CliError> {
    let models = all();
    if json {
        let text = serde_json::to_string_pretty(&models)
            .map_err(|e| CliError::Usage(format!("cannot encode JSON: {e}")))?;
        println!("{text}");
        return Ok(());
    }
    println!(
        "{:<32} {:>11} {:>6} {:>6} {:>6} {:>7}  axles",
        "model", "coordinates", "states", "roads", "wheels", "outputs"
    );
    for m in &models {
        println!(
            "{:<32} {:>11} {:>6} {:>6} {:>6} {:>7}  {}",
            m.name,
            m.coordinates,
            m.states,
            m.road_channels,
            m.wheels,
            m.outputs.len(),
            m.axles.join(",")
        );
    }
    Ok(())
}
