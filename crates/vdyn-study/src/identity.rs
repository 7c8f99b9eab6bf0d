//! Which model computed a result: every model of a study by its content hash.
//!
//! A model's name says which spec it came from; its content hash (generated with the
//! kernel, `vdyn_model::Model::CONTENT_HASH`) says what it computes. A journal line carries
//! the hash of the model that computed it, and `study.json` the hashes of the study's
//! models, so a study resumed after a spec edit recomputes exactly the edited model's
//! scenarios and reuses the others'.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::config::StudyConfig;

/// The version of the journal line format; lines of another format are not used (their
/// scenarios are computed again). 2: each line carries its model's content hash; 3: and
/// the road-damage metrics of every axle and of the vehicle (`vdyn_sim::METRICS`).
pub const JOURNAL_FORMAT: u32 = 3;

/// Every model of a study by name, with its content hash.
pub type ModelHashes = BTreeMap<String, String>;

/// `study.json`: the configuration and the content hashes of its models.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StoredStudy {
    /// The configuration.
    #[serde(flatten)]
    pub config: StudyConfig,
    /// The content hash of every model, by name (empty in a study written before
    /// models carried one).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub model_hashes: ModelHashes,
}

/// The models whose hash in `stored` differs from `current` (or is missing there), with
/// both hashes (`None`: not stored), in name order.
pub fn changed_models(
    stored: &ModelHashes,
    current: &ModelHashes,
) -> Vec<(String, Option<String>, String)> {
    current
        .iter()
        .filter(|(name, hash)| stored.get(*name) != Some(hash))
        .map(|(name, hash)| (name.clone(), stored.get(name).cloned(), hash.clone()))
        .collect()
}
