//! Errors: a failed scenario, a failed study.

use std::path::PathBuf;

use thiserror::Error;
use vdyn_sim::{ConfigError, SimError};

use crate::holder::Holder;
use crate::key::ScenarioKey;

/// A failed scenario: which one, and why.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{key}: {source}")]
pub struct ScenarioError {
    /// The scenario.
    pub key: ScenarioKey,
    /// What went wrong.
    pub source: Box<SimError>,
}

impl ScenarioError {
    /// Scenario `key` failed with `source`.
    pub fn new(key: ScenarioKey, source: SimError) -> Self {
        ScenarioError {
            key,
            source: Box::new(source),
        }
    }
}

/// Why a study could not run or write its results.
#[derive(Debug, Error)]
pub enum StudyError {
    /// The configuration is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The system error.
        source: std::io::Error,
    },
    /// A file could not be replaced; the previous version, if any, is unchanged.
    #[error(
        "cannot write {}: {source}; the previous version of the file, if any, is unchanged (free space or fix the permissions, then run the same command again: finished scenarios are kept)",
        path.display()
    )]
    Write {
        /// The file.
        path: PathBuf,
        /// The system error.
        source: std::io::Error,
    },
    /// Another run holds the study directory.
    #[error(
        "the study directory {} is in use by another vdyn run ({}); a second run into it, --fresh included, is refused. Wait for that run to end{}, or use another output directory",
        dir.display(),
        holder.as_ref().map_or_else(|| "it has not written its details yet".to_string(), ToString::to_string),
        holder.as_ref().map_or_else(String::new, |h| format!(" or stop it (kill {})", h.pid))
    )]
    Busy {
        /// The study directory.
        dir: PathBuf,
        /// Who holds it, when it could be read.
        holder: Option<Holder>,
    },
    /// The study directory's path names an existing file.
    #[error(
        "the study directory {} is an existing file, not a directory: give a directory path (created if missing), e.g. {}",
        path.display(),
        path.with_extension("study").display()
    )]
    NotADirectory {
        /// The path.
        path: PathBuf,
    },
    /// The output directory holds a study with a different configuration.
    #[error(
        "{} holds a study with a different configuration: `{setting}` was {stored}, this run asks for {requested}. Use --fresh to start over, or another output directory",
        dir.display()
    )]
    Mismatch {
        /// The study directory.
        dir: PathBuf,
        /// The first differing setting.
        setting: String,
        /// Its stored value (JSON).
        stored: String,
        /// Its requested value (JSON).
        requested: String,
    },
    /// A shard's model differs from the one the study's other runs computed with.
    #[error("{0}")]
    ModelChanged(Box<ModelChanged>),
    /// `study.json` exists but cannot be read as a study configuration.
    #[error("{} is not a valid study configuration ({reason}); use --fresh to start over", path.display())]
    BadStudyFile {
        /// The file.
        path: PathBuf,
        /// The parse error.
        reason: String,
    },
    /// The worker thread pool could not be built.
    #[error("cannot start {threads} worker threads: {reason}")]
    ThreadPool {
        /// Threads asked for.
        threads: usize,
        /// The reason.
        reason: String,
    },
}

impl StudyError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        StudyError::Io {
            path: path.into(),
            source,
        }
    }
}

/// A shard of a study whose model changed since the study recorded it
/// ([`StudyError::ModelChanged`]).
#[derive(Debug, Error)]
#[error(
    "{} holds a study whose model `{model}` had content hash {stored}; this build of it has {compiled} (its spec changed). Shard {shard} refuses to mix the two: run every shard with one build, or run the whole study once without --shard to recompute that model's scenarios",
    dir.display()
)]
pub struct ModelChanged {
    /// The study directory.
    pub dir: PathBuf,
    /// The shard, `K/N`.
    pub shard: String,
    /// The model.
    pub model: String,
    /// Its hash in `study.json`.
    pub stored: String,
    /// Its hash in this build.
    pub compiled: String,
}
