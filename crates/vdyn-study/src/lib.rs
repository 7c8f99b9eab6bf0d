//! The paper's dynamic-load study as a library (Ha et al. 2022, Sections 3 and 5), for the
//! models of any [`Catalog`] of models given by value ([`vdyn_model::ModelAbi`]):
//! `vdyn_kernels::MODELS` (the shipped specs), the list `vdyn_codegen::Builder` generates
//! for a crate's own specs, or models compiled while the program runs. Every entry point that
//! takes a model by name looks it up in the catalog it is given; nothing is generic over
//! models, so the engine is compiled once whatever the models.
//!
//! - [`StudyConfig`]: models × road classes × speeds × seeds and every numerical setting,
//!   the ΔDLC [`Pair`] (baseline and variant); [`StudyConfig::default`] is the paper's
//!   design. Stored as `study.json`.
//! - [`simulate()`]: one run of any model (a [`vdyn_model::ParamSet`]) on any [`RoadSource`] (an ISO 8608
//!   road, a [`Sinusoid`], a [`CosineBump`]): start at the static equilibrium, fade the road
//!   in, discard a transient, hand every recorded step to a [`Recorder`]; divergence
//!   (non-finite state, a coordinate beyond the runaway bound) stops it with the time and
//!   coordinate named. The step loop is allocation-free.
//! - [`AxleMeter`]: per axle, the sum of its wheels' tire forces into
//!   [`vdyn_dlc::BatchStats`] against the static axle load: DLC = std(F)/F_static with a
//!   batch-means standard error, and the lift-off fraction.
//! - [`StudyDir`]: the study directory, held exclusively by one run (a second run is
//!   refused, naming the holder), every file in it replaced atomically.
//! - [`engine::run`]: the missing scenarios in parallel (rayon), each appended to
//!   `scenarios.jsonl` with the configuration's fingerprint when done, so an interrupted
//!   study resumes; results re-read from the journal in canonical order, bit-identical
//!   whatever the thread count.
//! - [`delta_rows`] (paired ΔDLC, Eq. 24), [`dlc_rows`], [`write_tables`]: `dlc.csv`,
//!   `delta_dlc.csv`, `report.md`.
//! - [`spectral_study`] ([`Method::Spectral`]): the same rows from the models linearised
//!   at their equilibrium, in the frequency domain ([`vdyn_spectral`]); [`write_spectral_tables`]
//!   and, beside a time-domain study, [`write_tables_both`] with a per-cell comparison.
//! - [`Variants`]: parameter variants as a scenario dimension ([`StudyConfig::variants`],
//!   a [`grid`] of [`Sweep`]s); [`sensitivity_plan`], [`sensitivity_rows`] and
//!   [`write_sensitivity`]: every ranged parameter at both ends, the paired changes of ΔDLC
//!   and DLC, `sensitivity.csv`.
//!
//! ```no_run
//! use vdyn_study::{engine, write_tables, Catalog, StudyConfig, StudyDir};
//!
//! let catalog = Catalog::new(vdyn_kernels::MODELS)?;
//! let config = StudyConfig::default();
//! let dir = StudyDir::open("out")?;
//! let outcome = engine::run(&catalog, &dir, &config, &Default::default(), &engine::Quiet)?;
//! let tables = write_tables(&catalog, &dir, &outcome)?;
//! # Ok::<(), vdyn_study::StudyError>(())
//! ```
#![warn(missing_docs)]

pub mod atomic;
mod batch;
pub mod budget;
mod config;
pub mod csv;
mod delta;
mod dir;
pub mod engine;
mod error;
mod holder;
pub mod identity;
pub mod journal;
mod key;
pub mod lock;
mod meter;
mod modal;
mod models;
mod num;
mod output;
mod overrides;
mod params;
mod probe;
mod record;
pub mod report;
mod scenario;
mod sensitivity;
mod shard;
mod simulate;
mod source;
pub mod spectral;
pub mod spectral_report;
mod stability;
mod trace;
mod validate;
mod values;
mod variants;
mod verdict;

pub use config::{
    parse_road, scenarios, Pair, StudyConfig, Tracks, AIR_MODEL, BAND_N_MAX, BAND_N_MIN, DEFAULT_DT_S,
    DEFAULT_LENGTH_M, DEFAULT_RAMP_S, DEFAULT_TRANSIENT_S, LEAF_MODEL, VERSION,
};
pub use delta::{delta_rows, dlc_rows, pair_rows, uncertainty_method, Compared, DeltaRow, DlcRow};
pub use dir::{StudyDir, JOURNAL_FILE, STUDY_FILE};
pub use error::{ConfigError, ModelChanged, ScenarioError, SimError, StudyError};
pub use holder::Holder;
pub use key::ScenarioKey;
pub use lock::{LOCK_FILE, SHARDS_DIR};
pub use meter::{AxleMeter, AxleResult};
pub use modal::Decay;
pub use models::{
    axle_force_trace, check_model, model_axles, run_in_lanes, run_scenario, run_scenario_on,
    run_with, slowest_decay, Catalog, StudyModel,
};
pub use num::{sig, Num};
pub use output::{
    write_sensitivity, write_spectral_tables, write_tables, write_tables_both, SensitivityTables,
    Tables, MIN_TRANSIENT_DECAYS,
};
pub use params::{
    build_params, has_param, no_duplicate_overrides, unusual_override, unusual_overrides, Override,
};
pub use record::{FailureRecord, JournalLine, ScenarioRecord};
pub use scenario::Scenario;
pub use sensitivity::{
    plan as sensitivity_plan, sensitivity_csv, sensitivity_rows, EndChange, ParamRequest,
    Perturbed, Plan, SensitivityRow, SENSITIVITY_HEADER,
};
pub use shard::Shard;
pub use simulate::{
    ramp, simulate, Integrator, Recorder, RunStats, RunawayLimit, SimSettings, DEFAULT_RUNAWAY,
    DEFAULT_RUNAWAY_ANGLE,
};
pub use source::{model_offsets, CosineBump, RoadSource, Sinusoid};
pub use spectral::{spectral_study, Method, SpectralCell, SpectralOutcome};
pub use stability::{
    check_rk4_step, rk4_amplification, rk4_limit, rk4_max_step, round_step_below, StepLimit,
};
pub use trace::{static_outputs, AxleTrace};
pub use validate::{check_overrides, check_rk4_steps};
pub use variants::{grid, label as variant_label, Sweep, Variants};
pub use vdyn_lanes::Isa;
pub use verdict::{
    divergence, run_and_classify, step_label, Divergence, REFINEMENTS, SMOOTH_CROSSING,
};
