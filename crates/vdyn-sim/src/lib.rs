//! One scenario, one kernel: the simulation core of vdyn's dynamic-load study (Ha et al.
//! 2022, Sections 3 and 5). A model is given by value ([`vdyn_model::ModelAbi`], its
//! parameters a [`vdyn_model::ParamSet`]); nothing here knows studies, names of models or
//! files.
//!
//! - [`build_params`]: the spec defaults with [`Override`]s; [`check_rk4_step`]: the RK4
//!   step against the linearised model's eigenvalues; [`slowest`]: the slowest decay.
//! - [`simulate()`]: one run of any model on any [`RoadSource`] (an ISO 8608 road, a
//!   [`Sinusoid`], a [`CosineBump`]): start at the static equilibrium, fade the road in,
//!   discard a transient, hand every recorded step to a [`Recorder`]; divergence
//!   (non-finite state, a coordinate beyond the runaway bound) stops it with the time and
//!   coordinate named. The step loop is allocation-free.
//! - [`Scenario`]: one scenario as values (overrides, road realisation, speed, settings);
//!   [`batch`]: scenarios of one model in SIMD lanes, with the numbers of a lane alone.
//! - [`AxleMeter`]: per axle, the sum of its wheels' tire forces into
//!   [`vdyn_dlc::BatchStats`] against the static axle load: DLC = std(F)/F_static with a
//!   batch-means standard error, and the lift-off fraction; and every road-damage metric of
//!   the table [`METRICS`] (fourth-power-law load, dynamic road stress factor, 95th-percentile
//!   aggregate force) over the same forces. [`AxleTrace`]: time series.
//! - [`step_cost`]: the measured cost of one step (the study's time estimates).
#![warn(missing_docs)]

pub mod batch;
mod error;
mod meter;
mod metrics;
mod modal;
mod num;
mod overrides;
mod params;
mod probe;
mod scenario;
mod simulate;
mod source;
mod stability;
mod trace;
mod values;

pub use error::{ConfigError, SimError};
pub use meter::{AxleMeter, AxleResult, LaneMeter, Measured, Record};
pub use metrics::{
    gaussian_fourth_moment, metric, metric_bytes_per_sample, Measure, Metric, MetricValues, Scope,
    Setup, WheelAt, METRICS,
};
pub use modal::{slowest, Decay};
pub use num::{sig, Num};
pub use params::{
    build_params, has_param, no_duplicate_overrides, unusual_override, unusual_overrides, Override,
};
pub use probe::step_cost;
pub use scenario::Scenario;
pub use simulate::{
    ramp, simulate, Integrator, Recorder, RunStats, RunawayLimit, SimSettings, DEFAULT_RUNAWAY,
    DEFAULT_RUNAWAY_ANGLE,
};
pub use source::{model_offsets, CosineBump, RoadSource, Sinusoid};
pub use stability::{
    check_rk4_step, rk4_amplification, rk4_limit, rk4_max_step, round_step_below, StepLimit,
};
pub use trace::{static_outputs, trace, AxleTrace};
pub use values::{no_duplicates, non_negative, positive};
pub use vdyn_lanes::Isa;
