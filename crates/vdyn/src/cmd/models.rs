//! `vdyn models`: the compiled-in models and those of `--spec` files, read from their kernel
//! ABI tables.

use serde::Serialize;
use vdyn_model::ModelAbi;

use crate::catalog::SpecArgs;
use crate::cli::ModelsArgs;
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
    /// Operations per derivatives call.
    pub ops: usize,
    /// The model's identity by content (what a study keys its results on).
    pub content_hash: &'static str,
    /// Where it comes from: `compiled in`, or the spec file compiled by this command.
    pub source: String,
}

fn info(m: &ModelAbi, source: String) -> ModelInfo {
    ModelInfo {
        name: m.name,
        coordinates: m.n_coord,
        states: m.n_state,
        road_channels: m.n_road,
        wheels: m.wheels.len(),
        axles: m.axles.to_vec(),
        outputs: m.outputs.to_vec(),
        parameters: m.params.len(),
        ops: m.ops,
        content_hash: m.content_hash,
        source,
    }
}

/// Every model of the catalog of `specs`.
pub fn all(specs: &SpecArgs) -> Result<Vec<ModelInfo>, CliError> {
    let built = crate::catalog::with_specs(specs)?;
    Ok(built
        .catalog
        .models()
        .iter()
        .map(|m| {
            let source = match built.from_specs.iter().position(|s| std::ptr::eq(*s, *m)) {
                Some(i) => specs.specs[i].display().to_string(),
                None => "compiled in".to_string(),
            };
            info(m, source)
        })
        .collect())
}

/// Run `vdyn models`.
pub fn run(a: &ModelsArgs) -> Result<(), CliError> {
    let (json, models) = (a.json, all(&a.spec)?);
    if json {
        let text = serde_json::to_string_pretty(&models)
            .map_err(|e| CliError::Usage(format!("cannot encode JSON: {e}")))?;
        println!("{text}");
        return Ok(());
    }
    let width = models
        .iter()
        .map(|m| m.name.len())
        .max()
        .unwrap_or(5)
        .max(5);
    println!(
        "{:<width$} {:>11} {:>6} {:>6} {:>6} {:>7} {:>5} {:>16}  {:<11}  source",
        "model",
        "coordinates",
        "states",
        "roads",
        "wheels",
        "outputs",
        "ops",
        "content hash",
        "axles"
    );
    for m in &models {
        println!(
            "{:<width$} {:>11} {:>6} {:>6} {:>6} {:>7} {:>5} {:>16}  {:<11}  {}",
            m.name,
            m.coordinates,
            m.states,
            m.road_channels,
            m.wheels,
            m.outputs.len(),
            m.ops,
            m.content_hash,
            m.axles.join(","),
            m.source
        );
    }
    Ok(())
}
