//! Parameter overrides: `--set name=value`, applied to every model that has the parameter.

use serde::{Deserialize, Serialize};
use vdyn_model::Model;

use crate::error::ConfigError;
use crate::models::check_model;
use crate::num::{sig, Num};

/// A parameter override `name = value`, applied to every model that has the parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Override {
    /// Parameter name, as in the specs.
    pub name: String,
    /// New value, in the spec's unit.
    pub value: f64,
}

impl std::str::FromStr for Override {
    type Err = ConfigError;

    /// Parses `name=value`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || ConfigError::BadOverride(s.to_string());
        let (name, value) = s.split_once('=').ok_or_else(bad)?;
        let name = name.trim();
        let value: f64 = value.trim().parse().map_err(|_| bad())?;
        if name.is_empty() || !value.is_finite() {
            return Err(bad());
        }
        Ok(Override {
            name: name.to_string(),
            value,
        })
    }
}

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

/// How far an override is from the spec default when it is suspicious (at least 100 times
/// larger or smaller, or of the other sign): `` `mA_t` = 0.75 kg is 0.001 × its spec default
/// 750 kg``. A unit slip (tonnes for kilograms, kN for N) shows this way.
pub fn unusual_override<M: Model>(o: &Override) -> Option<String> {
    let default = M::get_param(&M::default_params(), &o.name)?;
    let ratio = o.value / default;
    if default == 0.0 || !ratio.is_finite() || (0.01..=100.0).contains(&ratio) {
        return None;
    }
    let unit = M::param_info()
        .iter()
        .find(|i| i.name == o.name)
        .map_or("", |i| i.unit);
    Some(format!(
        "`{}` = {} {unit} is {} × its spec default {} {unit}",
        o.name,
        Num(o.value),
        Num(sig(ratio, 3)),
        Num(default)
    ))
}

/// [`unusual_override`] of every override `M` has.
pub fn unusual_overrides<M: Model>(overrides: &[Override]) -> Vec<String> {
    overrides.iter().filter_map(unusual_override::<M>).collect()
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
