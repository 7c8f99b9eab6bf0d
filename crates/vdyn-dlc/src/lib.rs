//! Dynamic load coefficient (DLC) statistics for vdyn.
//!
//! - [`LoadStats`]: streaming (Welford) mean, standard deviation, RMS of `F − F_static`,
//!   min, max and lift-off fraction of one force channel.
//! - DLC: `std(F)/F_static` ([`LoadStats::dlc`], Sweatman/Cebon) is what vdyn reports; the
//!   paper's `rms(F − F_static)/F_static` (Eqs 22–23) is [`LoadStats::dlc_rms`]. They agree
//!   while the mean force is the static load, and differ when it is not (lift-off).
//! - [`LaneLoad`]: the same statistics in SIMD lanes, one record per lane.
//! - [`BatchStats`]: a record in contiguous batches ([`DEFAULT_BATCHES`] = 20), giving the
//!   DLC with a batch-means standard error as an [`Estimate`].
//! - [`delta_dlc_pct`] (Eq. 24), and [`paired_delta`] for its standard error from paired
//!   batch (or seed) values; [`mean_estimate`] and [`combine`] pool independent records.
//!
//! Axle DLC uses the sum of the axle's wheel forces and the axle's static load: push the sum.
//!
//! ```
//! use vdyn_dlc::{BatchStats, DEFAULT_BATCHES};
//!
//! let f_static = 50_000.0;
//! let n = 100_000;
//! let mut s = BatchStats::for_record(f_static, n, DEFAULT_BATCHES)?;
//! for k in 0..n {
//!     s.push(f_static + 2_000.0 * (k as f64 * 0.0123).sin());
//! }
//! let dlc = s.dlc()?; // ≈ 2000/√2/50000 = 0.0283
//! assert!((dlc.value - 0.028284).abs() < 1e-4);
//! # Ok::<(), vdyn_dlc::DlcError>(())
//! ```
#![warn(missing_docs)]

mod batch;
mod error;
mod estimate;
mod lanes;
mod load;

pub use batch::{BatchStats, DEFAULT_BATCHES};
pub use error::DlcError;
pub use estimate::{combine, delta_dlc_pct, mean_estimate, paired_delta, Estimate};
pub use lanes::LaneLoad;
pub use load::LoadStats;
