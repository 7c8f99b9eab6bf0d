//! Errors of the command line: each names what went wrong and where.

use std::path::PathBuf;

use thiserror::Error;
use vdyn_sim::ConfigError;
use vdyn_study::{ScenarioError, StudyError};

/// A failure of a `vdyn` command.
#[derive(Debug, Error)]
pub enum CliError {
    /// Invalid settings.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The study could not run or write.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// A simulation failed (diverged); the scenario is named.
    #[error("{0}")]
    Scenario(#[from] ScenarioError),
    /// An input file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The system error.
        source: std::io::Error,
    },
    /// An output file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The system error.
        source: std::io::Error,
    },
    /// A plot could not be drawn.
    #[error("cannot draw {}: {message}", path.display())]
    Plot {
        /// The plot file.
        path: PathBuf,
        /// The drawing error.
        message: String,
    },
    /// The measured-data file is malformed.
    #[error("measured data {}: line {line}: {message}", path.display())]
    Measured {
        /// The file.
        path: PathBuf,
        /// Line number (1-based; 0 for the whole file).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A spec file with errors: its located report (file, line, column), printed as it is.
    #[error("{0}")]
    Spec(String),
    /// A command-line value that clap cannot check.
    #[error("{0}")]
    Usage(String),
}
