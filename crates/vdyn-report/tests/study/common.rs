//! The catalog of the study tests: every shipped model, by value (the study's code is
//! compiled once whatever the models).

use vdyn_study::Catalog;

/// The shipped models.
pub fn paper() -> Catalog {
    Catalog::new(vdyn_kernels::MODELS).expect("the shipped models have distinct names")
}
