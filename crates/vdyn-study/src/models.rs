//! Look-ups of the compiled-in models by name: whether a name is known, its axles. The
//! only place (with the typed dispatch of [`vdyn_kernels::with_model!`] in the callers)
//! where a run-time model name meets the model list.

use vdyn_model::Model;

use crate::error::ConfigError;

/// Check that a model name is compiled in.
pub fn check_model(name: &str) -> Result<(), ConfigError> {
    if vdyn_kernels::MODEL_NAMES.contains(&name) {
        Ok(())
    } else {
        Err(ConfigError::UnknownModel {
            name: name.to_string(),
            known: vdyn_kernels::MODEL_NAMES.join(", "),
        })
    }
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
