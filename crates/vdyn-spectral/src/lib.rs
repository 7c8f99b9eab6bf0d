//! Spectral DLC of vdyn models: the linear regime of the road study computed in the
//! frequency domain (Cebon, *Handbook of Vehicle-Road Interaction*, 1999).
//!
//! - [`LinearModel`]: a model (any [`vdyn_model::ModelAbi`], through its [`ParamSet`])
//!   linearised at its static equilibrium ([`vdyn_analysis::state_space`]); a state whose
//!   column is not smooth there (the air columns' orifice law `K·|ẇ|^β`, of zero slope at
//!   rest) is found by comparing slopes at two steps and **statistically linearised**:
//!   replaced by its Gaussian expectation `E[∂f/∂x_k]` (Roberts & Spanos).
//! - [`RoadSpectrum`]: the ISO 8608 road a [`vdyn_road::RoadSpec`] generates, as a PSD over
//!   the band of its sinusoids, with the tracks' coherence.
//! - [`SpectralModel::cell`]: at a speed and road, the transfer from every road channel
//!   (delayed by its offset) to every axle's tyre force, integrated against the road PSD
//!   over a [`Grid`]; the linearised states' rms iterated with their equivalent slopes to a
//!   fixed point; the DLC and the Gaussian lift-off probability per axle.
//!
//! Tyre lift-off and travel stops stay linear: the Gaussian probabilities of lift-off and of
//! contact with a travel stop (each stop's excursion from the ride position against its
//! gaps, [`StopSpectrum`]) say how often the linear answer is outside its assumption
//! ([`LIFTOFF_FLAG`], [`STOP_CONTACT_FLAG`]).
//!
//! [`ParamSet`]: vdyn_model::ParamSet
#![warn(missing_docs)]

mod error;
mod gauss;
mod grid;
mod linear;
mod model;
mod resolvent;
mod response;
mod solve;

pub use error::SpectralError;
pub use gauss::{normal_cdf, normal_rule, NORMAL_NODES};
pub use grid::Grid;
pub use linear::{LinearModel, LINEAR_STEP};
pub use model::{
    road_rate_rms, AxleSpectrum, CellSpectrum, Equivalent, SpectralModel, StopSpectrum,
    FIXED_POINT_TOL, LIFTOFF_FLAG, MAX_ITERATIONS, STOP_CONTACT_FLAG,
};
pub use resolvent::{Resolvent, MODAL_CONDITION};
pub use response::{Change, Changing, Inputs, Response, RoadSpectrum, Sweep};
pub use solve::lu_solve;
