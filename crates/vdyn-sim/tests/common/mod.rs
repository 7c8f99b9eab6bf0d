//! What the tests of the simulation core share.

use vdyn_road::{RoadClass, RoadSpec};

/// The road of the study's defaults (the ISO 8608 classification band 0.011–2.83 cycles/m,
/// 2000 m) of `class` and `seed`.
pub fn study_road(class: RoadClass, seed: u64) -> RoadSpec {
    RoadSpec {
        n_min: 0.011,
        n_max: 2.83,
        ..RoadSpec::new(class, seed)
    }
}
