//! The identity of one scenario: model, parameter variant, road class, speed, seed.

use std::fmt;

use serde::{Deserialize, Serialize};

use vdyn_sim::{Num, Override};

/// Identifies a scenario: model, the overrides of its parameter variant, road class, speed
/// and road seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScenarioKey {
    /// Model name.
    pub model: String,
    /// Road class letter.
    pub road: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Road seed.
    pub seed: u64,
    /// The overrides of the scenario's parameter variant that the model has, applied after
    /// the study's own ([`crate::StudyConfig::variants`]); empty for the nominal variant.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub overrides: Vec<Override>,
}

impl ScenarioKey {
    /// A stable text identity (used to match journal lines).
    pub fn id(&self) -> String {
        let mut id = format!(
            "{}/{}/{}/{}",
            self.model, self.road, self.speed_kmh, self.seed
        );
        for o in &self.overrides {
            id.push_str(&format!("/{}={}", o.name, o.value));
        }
        id
    }
}

impl fmt::Display for ScenarioKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "model {}, road {}, {} km/h, seed {}",
            self.model,
            self.road,
            Num(self.speed_kmh),
            self.seed
        )?;
        for o in &self.overrides {
            write!(f, ", {} = {}", o.name, Num(o.value))?;
        }
        Ok(())
    }
}
