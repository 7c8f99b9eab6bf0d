//! Independent scenarios in SIMD lanes.
//!
//! vdyn's generated kernels are generic over [`vdyn_model::Real`]; this crate supplies the
//! SIMD lane types to run them on (8 lanes of AVX-512F, 4 of AVX2, chosen when the program
//! runs, see [`dispatch`]), a lockstep [`rk4_step`], and a [`runner`] that integrates many
//! independent runs ([`Job`]s) of one model in lanes, refilling a lane as soon as its run
//! ends. Every lane type gives, lane by lane,
//! the bits of the portable [`vdyn_model::Lanes`] reference, so a scenario's result never
//! depends on the instruction set, the lane width or the scenarios that share its vector.
#![warn(missing_docs)]

pub mod dispatch;
mod rk4;
pub mod runner;
pub mod timing;
#[cfg(target_arch = "x86_64")]
mod x86;

pub use dispatch::{run, Isa, LaneTask};
pub use rk4::{rk4_step, Stage};
pub use runner::{run_jobs, End, Job};
