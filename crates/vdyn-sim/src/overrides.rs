//! A parameter override `name = value` (parsed, checked and applied in `params.rs`).

use serde::{Deserialize, Serialize};

/// A parameter override `name = value`, applied to every model that has the parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Override {
    /// Parameter name, as in the specs.
    pub name: String,
    /// New value, in the spec's unit.
    pub value: f64,
}
