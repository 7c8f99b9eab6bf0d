//! The identity of one scenario: model, road class, speed, seed.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::num::Num;

/// Identifies a scenario: model, road class, speed and road seed.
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
}

impl ScenarioKey {
    /// A stable text identity (used to match journal lines).
    pub fn id(&self) -> String {
        format!(
            "{}/{}/{}/{}",
            self.model, self.road, self.speed_kmh, self.seed
        )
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
        )
    }
}
