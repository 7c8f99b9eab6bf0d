//! Choosing a compiled model by name at run time, without trait objects.
//!
//! A crate that compiles specs (with `vdyn_codegen::Builder`) gets a registry type, e.g.
//! `vdyn_kernels::Models`, implementing [`Registry`]: its model names and a dispatcher that
//! runs a [`ModelTask`] on the model of a given name. The task's code is generic over
//! `M: LaneModel` and monomorphised once per model, so a study engine generic over
//! `R: Registry` runs any crate's models at the speed of a direct call:
//!
//! ```
//! use vdyn_model::{LaneModel, ModelTask, Registry};
//!
//! /// The number of coordinates of a model.
//! struct Coordinates;
//! impl ModelTask for Coordinates {
//!     type Output = usize;
//!     fn run<M: LaneModel>(self) -> usize {
//!         M::N_COORD
//!     }
//! }
//!
//! fn sizes<R: Registry>() -> Vec<(&'static str, usize)> {
//!     R::names()
//!         .iter()
//!         .map(|&n| (n, R::dispatch(n, Coordinates).unwrap_or(0)))
//!         .collect()
//! }
//! # struct None_;
//! # impl Registry for None_ {
//! #     fn names() -> &'static [&'static str] { &[] }
//! #     fn dispatch<T: ModelTask>(_: &str, _: T) -> Option<T::Output> { None }
//! # }
//! # assert!(sizes::<None_>().is_empty());
//! ```

use crate::LaneModel;

/// Generic code to run on a model chosen at run time: [`Registry::dispatch`] calls
/// [`ModelTask::run`] with the model's `Kernel` type.
pub trait ModelTask {
    /// What the task returns.
    type Output;
    /// Runs the task on model `M`.
    fn run<M: LaneModel>(self) -> Self::Output;
}

/// A set of compiled models, chosen by name (implemented by the type `Builder` generates).
pub trait Registry {
    /// The names of every model, in the order the specs were compiled.
    fn names() -> &'static [&'static str];

    /// Runs `task` on the model called `name`; `None` when there is no such model.
    fn dispatch<T: ModelTask>(name: &str, task: T) -> Option<T::Output>;

    /// True when a model of that name is compiled in.
    fn contains(name: &str) -> bool {
        Self::names().contains(&name)
    }
}
