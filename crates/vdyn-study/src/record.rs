//! Result records: one JSON line per finished scenario in `scenarios.jsonl`.

use serde::{Deserialize, Serialize};

use vdyn_sim::{AxleResult, MetricValues};

use crate::key::ScenarioKey;

/// The results of one finished scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScenarioRecord {
    /// The scenario.
    pub key: ScenarioKey,
    /// Recorded samples.
    pub samples: u64,
    /// Per axle, in the model's axle order.
    pub axles: Vec<AxleResult>,
    /// The vehicle's road-damage metrics by name (`vdyn_sim::METRICS` of the vehicle).
    #[serde(default, skip_serializing_if = "MetricValues::is_empty")]
    pub metrics: MetricValues,
    /// Set when the configured step passed a runaway bound and the scenario was recomputed
    /// with a finer step, which stayed in range: what happened, for the report.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refined: Option<String>,
}

impl ScenarioRecord {
    /// The results of axle `name`.
    pub fn axle(&self, name: &str) -> Option<&AxleResult> {
        self.axles.iter().find(|a| a.axle == name)
    }
}

/// A scenario that failed (it is not recomputed on resume: the same configuration fails
/// the same way).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FailureRecord {
    /// The scenario.
    pub key: ScenarioKey,
    /// What went wrong.
    pub error: String,
    /// True when the run left the model's range (a runaway bound was passed: the vehicle was
    /// thrown off the road), a physical outcome of the scenario rather than a numerical failure.
    #[serde(default)]
    pub out_of_range: bool,
}

/// One line of the journal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum JournalLine {
    /// A finished scenario.
    Done(ScenarioRecord),
    /// A failed scenario.
    Failed(FailureRecord),
}

impl JournalLine {
    /// The scenario of the line.
    pub fn key(&self) -> &ScenarioKey {
        match self {
            JournalLine::Done(r) => &r.key,
            JournalLine::Failed(f) => &f.key,
        }
    }
}

/// One line of the journal as stored: the fingerprint of the configuration that computed it
/// (`StudyConfig::fingerprint`), the content hash of the model that computed it, and the
/// line. A line whose fingerprint is not the study's own (copied from another study, or
/// written before fingerprints existed), or whose model hash is not the model's now (the
/// spec was edited), is never used.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JournalEntry {
    /// Fingerprint of the configuration that computed the line.
    #[serde(default)]
    pub config: Option<String>,
    /// The line format ([`crate::identity::JOURNAL_FORMAT`]; absent before version 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<u32>,
    /// Content hash of the model that computed the line (absent before format 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model_hash: Option<String>,
    /// The line.
    #[serde(flatten)]
    pub line: JournalLine,
}
