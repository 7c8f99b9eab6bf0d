//! The study's tests that run models by name, in one test binary.

mod common;
mod engine;
mod spectral;
mod step_size;
mod transient;
mod uncertainty;
