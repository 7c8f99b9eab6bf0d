//! Independent scenarios in SIMD lanes.
//!
//! A [`runner`] integrates many independent runs ([`Job`]s) of one model in lockstep RK4
//! lanes — 8 lanes of AVX-512F, 4 of AVX2 or one portable lane, chosen when the program runs
//! ([`Isa`], from `vdyn_model::isa`) — refilling a lane as soon as its run ends. The model
//! is a value (its kernel ABI table, `vdyn_model::ModelAbi`), so this crate is compiled
//! once for every model. Every lane type gives, lane by lane, the bits of the portable
//! [`vdyn_model::Lanes`] reference, so a scenario's result never depends on the instruction
//! set, the lane width or the scenarios that share its vector.
#![warn(missing_docs)]

pub mod eval;
pub mod runner;
pub mod timing;

pub use runner::{run_jobs, run_jobs_with, End, Job, ObserveLanes, Observer, PerJob, Shown};
pub use vdyn_model::isa::{run, Isa, LaneTask};
