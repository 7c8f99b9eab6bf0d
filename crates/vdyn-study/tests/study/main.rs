//! The study's tests that run models by name, in one test binary: each binary that runs the
//! study instantiates its code for every model of its registry, so they share one.

mod common;
mod engine;
mod step_size;
mod transient;
mod uncertainty;
