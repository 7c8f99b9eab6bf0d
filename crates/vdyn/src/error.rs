//! Errors of the command line: each names what went wrong and where.

use std::path::PathBuf;

use thiserror::Error;
use vdyn_study::{ConfigError, ScenarioError, StudyError};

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
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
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
    /// A command-line value that clap cannot check.
    #[error("{0}")]
    Usage(String),
}

impl CliError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        CliError::Io {
            path: path.into(),
            source,
        }
    }
}
