//! The registry of the study tests: the paper's two vehicles and the quarter car only, so
//! that the test binary compiles the study's code for three models, not every shipped one.

use vdyn_kernels::{quarter_car, tractor_semitrailer_air as air, tractor_semitrailer_leaf as leaf};
use vdyn_model::{ModelTask, Registry};

/// The models the study tests use.
pub struct Paper;

impl Registry for Paper {
    fn names() -> &'static [&'static str] {
        &[leaf::NAME, air::NAME, quarter_car::NAME]
    }

    fn dispatch<T: ModelTask>(name: &str, task: T) -> Option<T::Output> {
        match name {
            leaf::NAME => Some(task.run::<leaf::Kernel>()),
            air::NAME => Some(task.run::<air::Kernel>()),
            quarter_car::NAME => Some(task.run::<quarter_car::Kernel>()),
            _ => None,
        }
    }
}
