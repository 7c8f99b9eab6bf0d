//! Errors: an invalid setting, a failed simulation.

use thiserror::Error;

use crate::num::Num;

/// An invalid study or simulation setting. Every message names the setting.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ConfigError {
    /// A shard that is not `K/N` with `1 ≤ K ≤ N`, or a request a shard cannot honour.
    #[error("{0}")]
    BadShard(String),
    /// A model name that is not compiled in.
    #[error("unknown model `{name}` (compiled-in models: {known})")]
    UnknownModel {
        /// The name given.
        name: String,
        /// The compiled-in names, comma separated.
        known: String,
    },
    /// A road class name that is not A..H.
    #[error("unknown road class `{0}` (ISO 8608 classes are A to H)")]
    UnknownRoad(String),
    /// A parameter that none of the study's models has.
    #[error("unknown parameter `{name}`: none of the models ({models}) has it")]
    UnknownParam {
        /// Parameter name.
        name: String,
        /// The models searched, comma separated.
        models: String,
    },
    /// A model whose own spec defaults fail (a model compiled at run time; a compiled-in
    /// model's defaults are checked when it is built).
    #[error("model `{model}` cannot start from its spec defaults: {reason}")]
    BadDefaults {
        /// Model name.
        model: String,
        /// Why.
        reason: String,
    },
    /// A parameter override that a model refused.
    #[error("cannot set `{name}` = {value} in model `{model}` (spec default {default}): {reason}")]
    BadParam {
        /// Model name.
        model: String,
        /// Parameter name.
        name: String,
        /// Requested value, with the spec's unit.
        value: String,
        /// The spec default, with its unit.
        default: String,
        /// Why the model refused it.
        reason: String,
    },
    /// An RK4 step beyond the stability limit of the linearised model.
    #[error(
        "RK4 with dt = {} s is unstable for model `{model}`: its fastest mode ({mode}) needs dt ≤ {} s (RK4's stability limit |1 + z + z²/2 + z³/6 + z⁴/24| ≤ 1, z = λ·dt, at the static equilibrium){}. Use --dt {} or smaller{hint}",
        Num(*dt),
        Num(*max_step_s),
        if *unstable_modes > 1 { format!("; {unstable_modes} modes are unstable at this step") } else { String::new() },
        Num(*suggested_s)
    )]
    UnstableStep {
        /// Model name.
        model: String,
        /// The step asked for, s.
        dt: f64,
        /// The largest stable step, s.
        max_step_s: f64,
        /// The mode that sets it: dominant coordinates, frequency, damping.
        mode: String,
        /// How many modes the step integrates unstably.
        unstable_modes: usize,
        /// A round step with a margin below the limit, s.
        suggested_s: f64,
        /// What else to check (suspicious overrides, the limit with the spec defaults).
        hint: String,
    },
    /// The run needs more memory or time than it may use (the message gives the estimate).
    #[error("{0}")]
    OverBudget(String),
    /// A `name=value` override that does not parse.
    #[error("bad parameter override `{0}`: expected name=value with a finite number")]
    BadOverride(String),
    /// A `name=v1,v2,...` sweep that does not parse or repeats a parameter.
    #[error("bad parameter sweep {0}")]
    BadSweep(String),
    /// A `--param NAME[=LO,HI]` of a sensitivity that does not parse.
    #[error("bad sensitivity parameter {0}")]
    BadParamRange(String),
    /// A value that must be finite and positive is not.
    #[error("{what} must be positive, got {value}")]
    NotPositive {
        /// What the value is (with its unit).
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A value that must be finite and non-negative is not.
    #[error("{what} must be zero or positive, got {value}")]
    Negative {
        /// What the value is (with its unit).
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A list that must not be empty is.
    #[error("the list of {0} is empty")]
    Empty(&'static str),
    /// A list holds the same entry twice.
    #[error("{what} `{value}` is listed twice")]
    Duplicate {
        /// What the list holds.
        what: &'static str,
        /// The repeated entry.
        value: String,
    },
    /// Two settings contradict each other.
    #[error("{0}")]
    Inconsistent(String),
    /// The road specification is invalid.
    #[error("invalid road: {0}")]
    Road(#[from] vdyn_road::RoadError),
    /// The integrator settings are invalid.
    #[error("invalid integrator setting: {0}")]
    Integrator(#[from] vdyn_integrate::IntegrateError),
}

/// Why one simulation run failed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    /// The model has no finite static equilibrium with these parameters.
    #[error("the model has no finite static equilibrium")]
    NoEquilibrium,
    /// The lane runner ended without a result for the scenario (it was stopped before the
    /// scenario ran).
    #[error("the run ended without a result (it was stopped before the scenario ran)")]
    NotRun,
    /// A buffer handed to the model's kernel ABI did not have the model's size.
    #[error("kernel ABI: {0}")]
    Abi(String),
    /// The road source gave a value that is not finite (at time `t`).
    #[error("at t = {t} s: {message}")]
    Input {
        /// Time, s.
        t: f64,
        /// Which input and its value.
        message: String,
    },
    /// The road source fills a different number of channels than the model has.
    #[error("the road has {road} channels but the model has {model}")]
    Channels {
        /// Channels of the road source.
        road: usize,
        /// Road channels of the model.
        model: usize,
    },
    /// A state component became NaN or infinite.
    #[error("diverged at t = {t:.4} s: {component} is not finite")]
    NonFinite {
        /// Model time, s.
        t: f64,
        /// The state component.
        component: String,
    },
    /// A coordinate moved further from the equilibrium than the runaway bound: the vehicle
    /// left the range in which the model holds (thrown off the road, or angles beyond the
    /// small-angle kinematics).
    #[error(
        "left the model's range at t = {t:.4} s: {coordinate} is {deviation:.3} {unit} from its equilibrium, beyond the bound {limit} {unit} (--runaway, --runaway-angle)"
    )]
    Runaway {
        /// Model time, s.
        t: f64,
        /// The coordinate.
        coordinate: String,
        /// Its distance from the equilibrium (m or rad).
        deviation: f64,
        /// The bound.
        limit: f64,
        /// Unit of the coordinate, `m` or `rad`.
        unit: String,
    },
    /// A recorded quantity is not finite although the state is.
    #[error("non-finite result: {0}")]
    NonFiniteResult(String),
    /// The integrator stopped.
    #[error("integration failed: {0}")]
    Integrate(#[from] vdyn_integrate::IntegrateError),
    /// The DLC statistics could not be formed.
    #[error("DLC statistics: {0}")]
    Dlc(#[from] vdyn_dlc::DlcError),
    /// The settings or the road are invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
}
