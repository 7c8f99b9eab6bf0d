//! Parameter overrides: `--set name=value`, applied to every model that has the parameter.

use vdyn_model::statics::StaticsError;
use vdyn_model::{ModelAbi, ParamError, ParamSet};

use crate::error::ConfigError;
use crate::num::{sig, Num};

pub use crate::overrides::Override;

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

/// The spec defaults of `model` with every override that it has applied, in order.
/// Overrides of parameters the model does not have are skipped (another model of the study
/// has them; [`check_overrides`] makes sure of that).
pub fn build_params(
    model: &'static ModelAbi,
    overrides: &[Override],
) -> Result<ParamSet, ConfigError> {
    let mut p = defaults(model)?;
    for o in overrides {
        if p.get(&o.name).is_some() {
            p.set(&o.name, o.value).map_err(|e| ConfigError::BadParam {
                model: model.name.to_string(),
                name: o.name.clone(),
                value: with_unit(o.value, unit(model, &o.name)),
                default: default_value(model, &o.name)
                    .map(|d| with_unit(d, unit(model, &o.name)))
                    .unwrap_or_default(),
                reason: refusal(model, &e),
            })?;
        }
    }
    Ok(p)
}

/// The spec defaults of `model`.
pub fn defaults(model: &'static ModelAbi) -> Result<ParamSet, ConfigError> {
    ParamSet::new(model).map_err(|e| ConfigError::BadDefaults {
        model: model.name.to_string(),
        reason: refusal(model, &e),
    })
}

/// The spec default of parameter `name` of `model`.
fn default_value(model: &'static ModelAbi, name: &str) -> Option<f64> {
    ParamSet::new(model).ok()?.get(name)
}

/// A value as a message shows it: `1e6 N/m`; a dimensionless one (unit `1` or none) alone.
fn with_unit(v: f64, unit: &str) -> String {
    match unit {
        "" | "1" => Num(v).to_string(),
        _ => format!("{} {unit}", Num(v)),
    }
}

/// The spec's unit of parameter `name` of `model` (empty when it has none).
fn unit(model: &ModelAbi, name: &str) -> &'static str {
    model.param(name).map_or("", |i| i.unit)
}

/// Why `model` refused a value, with coordinates named rather than numbered.
fn refusal(model: &ModelAbi, e: &ParamError) -> String {
    match e {
        ParamError::Statics(StaticsError::Singular { coordinate }) => format!(
            "with it the statics fail: the stiffness matrix is singular where the elimination reached coordinate `{}` (with this value some coordinate has no usable stiffness path to the ground: a zero rate, or a rate so far from the others that they vanish beside it)",
            model.coordinates.get(*coordinate).copied().unwrap_or("?")
        ),
        ParamError::Statics(StaticsError::NotFinite) => {
            "with it the statics fail: the static forces overflow (they are not finite)".into()
        }
        ParamError::Statics(s) => format!("with it the statics fail: {s}"),
        e => e.to_string(),
    }
}

/// How far an override is from the spec default when it is suspicious (at least 100 times
/// larger or smaller, or of the other sign): `` `mA_t` = 0.75 kg is 0.001 × its spec default
/// 750 kg``. A unit slip (tonnes for kilograms, kN for N) shows this way.
pub fn unusual_override(model: &'static ModelAbi, o: &Override) -> Option<String> {
    let default = default_value(model, &o.name)?;
    let ratio = o.value / default;
    if default == 0.0 || !ratio.is_finite() || (0.01..=100.0).contains(&ratio) {
        return None;
    }
    let unit = unit(model, &o.name);
    Some(format!(
        "`{}` = {} {unit} is {} × its spec default {} {unit}",
        o.name,
        Num(o.value),
        Num(sig(ratio, 3)),
        Num(default)
    ))
}

/// [`unusual_override`] of every override `model` has.
pub fn unusual_overrides(model: &'static ModelAbi, overrides: &[Override]) -> Vec<String> {
    overrides
        .iter()
        .filter_map(|o| unusual_override(model, o))
        .collect()
}

/// True when `model` has a parameter called `name`.
pub fn has_param(model: &ModelAbi, name: &str) -> bool {
    model.param_index(name).is_some()
}

/// `Ok(())` when no parameter is overridden twice (two values for one parameter would
/// silently keep the last).
pub fn no_duplicate_overrides(overrides: &[Override]) -> Result<(), ConfigError> {
    let names: Vec<&str> = overrides.iter().map(|o| o.name.as_str()).collect();
    crate::values::no_duplicates("parameter override", &names)
}
