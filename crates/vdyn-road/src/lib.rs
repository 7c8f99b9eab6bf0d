//! ISO 8608:2016 random road profiles for vdyn.
//!
//! - [`RoadClass`]: classes A–H, their `Gd(n0)` and limits, waviness 2.
//! - [`RoadSpec`] → [`RoadSpec::generate`] → [`Road`]: two tracks ([`Profile`]) of the
//!   sinusoid sum `h(x) = Σ √(2·Gd(n_i)·Δn)·cos(2π n_i x + φ_i)` (paper Eq. 21), made by
//!   one inverse FFT per track, reproducible from a seed on every platform.
//! - [`RoadInput`]: the road as a [`vdyn_model::Model`] input, each channel delayed by its
//!   position behind the front axle; [`RoadInput::fill`] is allocation-free; [`fade_in`]
//!   fades it in at the start of a run.
//! - [`LaneRoads`]: the inputs of many runs read together in SIMD lanes, with the bits of
//!   the one-run look-up.
//! - [`spectrum`]: Welch PSD and co-spectrum estimates for checking profiles.
//!
//! ```
//! use vdyn_road::{RoadClass, RoadInput, RoadSpec};
//! use vdyn_model::Track;
//!
//! let road = RoadSpec::new(RoadClass::C, 7).generate()?;
//! let input = RoadInput::new(road, 20.0, vec![0.0, 4.2], vec![Track::Left, Track::Left])?;
//! let mut u = [0.0; 4];
//! input.fill(1.0, &mut u); // [h_front, h_rear, ḣ_front, ḣ_rear] at t = 1 s
//! # Ok::<(), vdyn_road::RoadError>(())
//! ```
#![warn(missing_docs)]

mod class;
mod coherence;
mod error;
mod fade;
mod fft;
mod generate;
mod input;
mod lanes;
mod profile;
mod spec;
pub mod spectrum;

pub use class::{gd, ParseRoadClassError, RoadClass, N0};
pub use coherence::{isotropic_coherence, x_k1};
pub use error::RoadError;
pub use fade::{fade_in, ramp};
pub use generate::{Road, LEFT_STREAM, RIGHT_STREAM};
pub use input::RoadInput;
pub use lanes::{FadedRoad, LaneRoads};
pub use profile::{Cursor, Profile};
pub use spec::{
    RoadSpec, Sampling, TrackModel, DEFAULT_DX, DEFAULT_LENGTH_M, DEFAULT_N_MAX, DEFAULT_N_MIN,
    MAX_SAMPLES,
};
