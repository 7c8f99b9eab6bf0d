//! The paper's dynamic-load study engine (Ha et al. 2022, Sections 3 and 5), for the models
//! of any [`Catalog`] of models given by value ([`vdyn_model::ModelAbi`]):
//! `vdyn_kernels::MODELS` (the shipped specs), the list `vdyn_codegen::Builder` generates
//! for a crate's own specs, or models compiled while the program runs. Every entry point that
//! takes a model by name looks it up in the catalog it is given; nothing is generic over
//! models, so the engine is compiled once whatever the models. One scenario of one kernel
//! is `vdyn-sim`'s; the tables and `report.md` are `vdyn-report`'s.
//!
//! - [`StudyConfig`]: models × road classes × speeds × seeds and every numerical setting,
//!   the ΔDLC [`Pair`] (baseline and variant); [`StudyConfig::default`] is the paper's
//!   design. Stored as `study.json`. [`scenarios`]: its keys in the canonical order;
//!   [`StudyConfig::scenario`]: a key as a [`vdyn_sim::Scenario`].
//! - [`StudyDir`]: the study directory, held exclusively by one run (a second run is
//!   refused, naming the holder), every file in it replaced atomically.
//! - [`engine::run`]: the missing scenarios in parallel (rayon), each appended to
//!   `scenarios.jsonl` with the configuration's fingerprint when done, so an interrupted
//!   study resumes; results re-read from the journal in canonical order, bit-identical
//!   whatever the thread count.
//! - [`delta_rows`] (paired ΔDLC, Eq. 24), [`dlc_rows`], [`metric_rows`] (the road-damage
//!   metrics of `vdyn_sim::METRICS`): the rows of the tables.
//! - [`spectral_study`] ([`Method::Spectral`]): the same rows from the models linearised
//!   at their equilibrium, in the frequency domain ([`vdyn_spectral`]), with the metrics'
//!   Gaussian estimates ([`gaussian_metrics`]).
//! - [`Variants`]: parameter variants as a scenario dimension ([`StudyConfig::variants`],
//!   a [`grid`] of [`Sweep`]s); [`sensitivity_plan`], [`sensitivity_rows`]: every ranged
//!   parameter at both ends, the paired changes of ΔDLC and DLC.
//!
//! ```no_run
//! use vdyn_study::{engine, Catalog, StudyConfig, StudyDir};
//!
//! let catalog = Catalog::new(vdyn_kernels::MODELS)?;
//! let config = StudyConfig::default();
//! let dir = StudyDir::open("out")?;
//! let outcome = engine::run(&catalog, &dir, &config, &Default::default(), &engine::Quiet)?;
//! // The tables and report.md: vdyn_report::write_tables(&catalog, &dir, &outcome)?
//! # Ok::<(), vdyn_study::StudyError>(())
//! ```
#![warn(missing_docs)]

pub mod atomic;
pub mod budget;
mod config;
mod delta;
mod dir;
pub mod engine;
mod error;
mod holder;
pub mod identity;
pub mod journal;
mod key;
pub mod lock;
mod metric_rows;
mod models;
mod record;
mod sensitivity;
mod shard;
pub mod spectral;
mod validate;
mod variants;
mod verdict;

pub use config::{
    parse_road, scenarios, Pair, StudyConfig, Tracks, AIR_MODEL, BAND_N_MAX, BAND_N_MIN,
    DEFAULT_DT_S, DEFAULT_LENGTH_M, DEFAULT_RAMP_S, DEFAULT_TRANSIENT_S, LEAF_MODEL, VERSION,
};
pub use delta::{delta_rows, dlc_rows, pair_rows, uncertainty_method, Compared, DeltaRow, DlcRow};
pub use dir::{StudyDir, JOURNAL_FILE, STUDY_FILE};
pub use error::{ModelChanged, ScenarioError, StudyError};
pub use holder::Holder;
pub use key::ScenarioKey;
pub use lock::{LOCK_FILE, SHARDS_DIR};
pub use metric_rows::{gaussian_metrics, metric_rows, MetricRow};
pub use models::{
    axle_force_trace, check_model, model_axles, model_doc, run_in_lanes, run_scenario,
    run_scenario_on, run_with, slowest_decay, Catalog, StudyModel,
};
pub use record::{FailureRecord, JournalLine, ScenarioRecord};
pub use sensitivity::{
    plan as sensitivity_plan, sensitivity_csv, sensitivity_rows, EndChange, ParamRequest,
    Perturbed, Plan, SensitivityRow, SENSITIVITY_HEADER,
};
pub use shard::Shard;
pub use spectral::{spectral_study, Method, SpectralCell, SpectralOutcome};
pub use validate::{check_overrides, check_rk4_steps};
pub use variants::{grid, label as variant_label, Sweep, Variants};
pub use verdict::{
    divergence, run_and_classify, step_label, Divergence, REFINEMENTS, SMOOTH_CROSSING,
};
