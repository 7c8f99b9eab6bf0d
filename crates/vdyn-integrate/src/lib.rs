//! Allocation-free ODE integrators over vdyn's states.
//!
//! The state type is any [`State`]: `[f64; N]` for a model compiled into the program, or
//! `Vec<f64>` for a model known by value (`vdyn_model::ModelAbi`); the right-hand side is
//! `FnMut(t, &x, &mut dx)`. Each integrator makes its stage vectors at its first step and
//! reuses them, so no step allocates.
//!
//! - [`Rk4`] and [`integrate_fixed`]: classical fourth order, fixed step.
//! - [`DormandPrince45`]: adaptive 5(4) with FSAL and PI control; steps exactly to
//!   requested output times ([`DormandPrince45::advance_to`], [`DormandPrince45::solve_at`]).
//!
//! ```
//! use core::ops::ControlFlow;
//! use vdyn_integrate::{DormandPrince45, Options};
//!
//! // Harmonic oscillator x'' = -x, sampled every 0.1 s for one period.
//! let f = |_t: f64, x: &[f64; 2], dx: &mut [f64; 2]| *dx = [x[1], -x[0]];
//! let mut dp = DormandPrince45::new(Options::with_tolerances(1e-8, 1e-10))?;
//! let times = (0..=63).map(|k| k as f64 * 0.1);
//! let sol = dp.solve_at(f, 0.0, [1.0, 0.0], times, |_t, _x| ControlFlow::Continue(()))?;
//! assert!((sol.x[0] - 6.3_f64.cos()).abs() < 1e-7);
//! # Ok::<(), vdyn_integrate::IntegrateError>(())
//! ```
#![warn(missing_docs)]

mod dopri;
mod error;
mod ops;
mod options;
mod rk4;
mod state;
mod stats;

pub use dopri::DormandPrince45;
pub use error::IntegrateError;
pub use options::Options;
pub use rk4::{integrate_fixed, Rk4};
pub use state::State;
pub use stats::{Solution, Stats};
