//! The C names of one model: every public symbol starts with the model's name (functions and
//! types in lower case, constants in upper case), so several models link into one program.

use crate::kernel::names::{sanitize, Namespace};
use crate::kernel::Layout;

/// The names of one model's C symbols.
#[derive(Clone, Debug)]
pub struct Names {
    /// Lower-case prefix of functions and types (`quarter_car`).
    pub lower: String,
    /// Upper-case prefix of constants (`QUARTER_CAR`).
    pub upper: String,
    /// Index constant of each coordinate in the state (`QUARTER_CAR_Q_SPRUNG_Z`).
    pub coords: Vec<String>,
    /// Index constant of each coordinate's rate in the state (`QUARTER_CAR_V_SPRUNG_Z`).
    pub rates: Vec<String>,
    /// Index constant of each road height in the input (`QUARTER_CAR_H_ROAD`).
    pub heights: Vec<String>,
    /// Index constant of each road rate in the input (`QUARTER_CAR_HD_ROAD`).
    pub road_rates: Vec<String>,
    /// Index constant of each output (`QUARTER_CAR_Y_TIRE_FORCE`).
    pub outputs: Vec<String>,
    /// Index constant of each parameter (`QUARTER_CAR_P_MS`).
    pub params: Vec<String>,
}

/// One group of constants: upper-case, prefixed, unique within the group.
fn group<'a>(upper: &str, tag: &str, names: impl Iterator<Item = &'a str>) -> Vec<String> {
    let mut ns = Namespace::new();
    names
        .map(|n| {
            ns.claim(&format!(
                "{upper}_{tag}_{}",
                sanitize(n).to_ascii_uppercase()
            ))
        })
        .collect()
}

impl Names {
    /// The names of a model.
    pub fn new(layout: &Layout) -> Self {
        let mut lower = sanitize(&layout.name).to_ascii_lowercase();
        if !lower.starts_with(|c: char| c.is_ascii_alphabetic()) {
            lower.insert(0, 'm');
        }
        let upper = lower.to_ascii_uppercase();
        let coord = || layout.coords.iter().map(|c| c.ident.as_str());
        let road = || layout.roads.iter().map(|r| r.ident.as_str());
        Names {
            coords: group(&upper, "Q", coord()),
            rates: group(&upper, "V", coord()),
            heights: group(&upper, "H", road()),
            road_rates: group(&upper, "HD", road()),
            outputs: group(&upper, "Y", layout.outputs.iter().map(|o| o.name.as_str())),
            params: group(&upper, "P", layout.params.iter().map(|p| p.name.as_str())),
            lower,
            upper,
        }
    }

    /// A public function or type: `quarter_car_<what>`.
    pub fn func(&self, what: &str) -> String {
        format!("{}_{what}", self.lower)
    }

    /// A file-local helper of the source file: `quarter_car_<what>` (declared `static`).
    pub fn helper(&self, what: &str) -> String {
        self.func(what)
    }

    /// A constant: `QUARTER_CAR_<WHAT>`.
    pub fn constant(&self, what: &str) -> String {
        format!("{}_{what}", self.upper)
    }
}
