//! Kernels generated at build time from every spec in `model-spec/specs/`.
//!
//! `build.rs` runs the generator over each `*.toml` there (parts in `specs/parts/` are
//! included by them, not compiled alone) and writes one module per model into `OUT_DIR`.
//! Each module exposes constants (`N_COORD`, `COORDINATES`, `OUTPUTS`, ...), a `Params`
//! struct, the allocation-free `derivatives` and `outputs` functions, the statics support
//! and a `Kernel` type implementing [`vdyn_model::Model`] and [`vdyn_model::LaneModel`].
//! [`MODELS`] lists every model's kernel ABI table ([`vdyn_model::ModelAbi`]): what the study
//! engine, the command and the tests run, compiled here once; [`with_model!`] dispatches a
//! run-time model name to generic code over the `Model` traits (tests of the generic kernels).
//! The index (`models.rs`) is written by `vdyn_codegen::Builder`.
//!
//! To read a generated kernel: `cargo run -p vdyn-codegen --bin vdyn-gen -- model-spec/specs/<model>.toml`.
//!
//! The crate is `no_std` without its default `std` feature.
#![cfg_attr(not(feature = "std"), no_std)]

include!(concat!(env!("OUT_DIR"), "/models.rs"));
