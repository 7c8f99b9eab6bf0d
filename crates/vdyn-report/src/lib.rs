//! The study's tables and report: what a finished study (or its spectral twin) writes into
//! its directory. The rows come from `vdyn-study` ([`vdyn_study::dlc_rows`],
//! [`vdyn_study::delta_rows`], the spectral method's cells); everything here formats them.
//!
//! - [`write_tables`]: `dlc.csv`, `delta_dlc.csv`, `report.md` of a time-domain study;
//!   [`write_spectral_tables`], and beside a time-domain study [`write_tables_both`] with a
//!   per-cell comparison; [`write_sensitivity`]: `sensitivity.csv` and its report.
//! - [`csv`]: the CSV text; [`report`]: `report.md`; [`spectral_report`]: its spectral
//!   sections and the comparison of both methods.
//!
//! ```no_run
//! use vdyn_study::{engine, Catalog, StudyConfig, StudyDir};
//!
//! let catalog = Catalog::new(vdyn_kernels::MODELS)?;
//! let dir = StudyDir::open("out")?;
//! let outcome = engine::run(&catalog, &dir, &StudyConfig::default(), &Default::default(), &engine::Quiet)?;
//! let tables = vdyn_report::write_tables(&catalog, &dir, &outcome)?;
//! # Ok::<(), vdyn_study::StudyError>(())
//! ```
#![warn(missing_docs)]

pub mod csv;
mod output;
pub mod report;
pub mod spectral_report;

pub use output::{
    write_sensitivity, write_spectral_tables, write_tables, write_tables_both, SensitivityTables,
    Tables, MIN_TRANSIENT_DECAYS,
};
