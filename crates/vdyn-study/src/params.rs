//! Parameter overrides: `--set name=value`, applied to every model that has the parameter.

use vdyn_model::Model;

use crate::config::{check_model, Override};
use crate::error::ConfigError;

/// The default parameters of `M` with every override that `M` has applied, in order.
/// Overrides of parameters `M` does not have are skipped (another model of the study has
/// them; [`check_overrides`] makes sure of that).
pub fn build_params<M: Model>(overrides: &[Override]) -> Result<M::Params, ConfigError> {
    let mut p = M::default_params();
    for o in overrides {
        if M::get_param(&p, &o.name).is_some() {
            M::set_param(&mut p, &o.name, o.value).map_err(|e| ConfigError::BadParam {
                model: M::NAME.to_string(),
                name: o.name.clone(),
                value: o.value,
                reason: e.to_string(),
            })?;
        }
    }
    Ok(p)
}

/// True when model `M` has a parameter called `name`.
pub fn has_param<M: Model>(name: &str) -> bool {
    M::get_param(&M::default_params(), name).is_some()
}

/// Check every override: each must name a parameter of at least one of `models`, and each
/// model must accept the values it has parameters for.
pub fn check_overrides(models: &[String], overrides: &[Override]) -> Result<(), ConfigError> {
    for o in overrides {
        let mut found = false;
        for m in models {
            check_model(m)?;
            found |=
                vdyn_kernels::with_model!(m.as_str(), |M| has_param::<M>(&o.name)).unwrap_or(false);
        }
        if !found {
            return Err(ConfigError::UnknownParam {
                name: o.name.clone(),
                models: models.join(", "),
            });
        }
    }
    for m in models {
        vdyn_kernels::with_model!(m.as_str(), |M| build_params::<M>(overrides).map(|_| ()))
            .unwrap_or(Ok(()))?;
    }
    Ok(())
}
