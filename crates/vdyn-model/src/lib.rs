//! The contract between vdyn's generated kernels and everything that uses them.
//!
//! Every kernel module that `vdyn-codegen` emits implements [`Model`]: fixed-size state,
//! input and output vectors, a parameter set with its defaults and derived values, and
//! allocation-free functions for the right-hand side and the named outputs. The crate is
//! `no_std` (disable the default `std` feature) so that generated code can be embedded
//! anywhere; it has no heap use at all.
//!
//! Conventions shared by every model:
//! - The state is `[q, q̇]`: `N_COORD` generalized coordinates followed by their rates.
//! - Coordinates are measured from the configuration in which every elastic element is at
//!   its free length and the road is at height zero; gravity acts. The static equilibrium
//!   is therefore a non-zero state, found by [`Model::equilibrium`].
//! - The input vector holds one road height per road channel followed by its time rate:
//!   `u[i]` is the height under channel `i` (m), `u[N_ROAD + i]` its rate (m/s).
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

pub mod abi;
pub mod func;
pub mod isa;
pub mod linalg;
pub mod math;
mod real;
pub mod statics;

pub use abi::ModelAbi;
#[cfg(feature = "std")]
pub use abi::ParamSet;
pub use isa::{Isa, LaneTask};
pub use real::{Lanes, Real};

/// A state vector an integrator steps: `[f64; N]` (sized at compile time, on the stack) or,
/// with `std`, `Vec<f64>` (sized at run time, for models known by value). Integrators make
/// their stage vectors once, with [`State::zeros_like`], and reuse them.
pub trait State: Clone + AsRef<[f64]> + AsMut<[f64]> {
    /// A state of the same length, all zeros.
    fn zeros_like(&self) -> Self;
}

impl<const N: usize> State for [f64; N] {
    #[inline]
    fn zeros_like(&self) -> Self {
        [0.0; N]
    }
}

#[cfg(feature = "std")]
impl State for std::vec::Vec<f64> {
    fn zeros_like(&self) -> Self {
        std::vec![0.0; self.len()]
    }
}

/// A fixed-size vector of `f64`: a state, input or output record.
pub trait Vector:
    State + Copy + Send + Sync + core::fmt::Debug + AsRef<[f64]> + AsMut<[f64]> + 'static
{
    /// Number of components.
    const LEN: usize;
    /// The all-zero vector.
    fn zeros() -> Self;
}

impl<const N: usize> Vector for [f64; N] {
    const LEN: usize = N;
    fn zeros() -> Self {
        [0.0; N]
    }
}

/// A fixed-size array of a [`Real`] type: a state, input or output record, scalar or in lanes.
pub trait Array<R>:
    Copy + Send + Sync + core::fmt::Debug + AsRef<[R]> + AsMut<[R]> + 'static
{
    /// Number of components.
    const LEN: usize;
    /// Every component `v`.
    fn splat(v: R) -> Self;
}

impl<R: Real, const N: usize> Array<R> for [R; N] {
    const LEN: usize = N;
    fn splat(v: R) -> Self {
        [v; N]
    }
}

/// Which road track (wheel path) a road channel runs in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Track {
    /// The left wheel path (positive lateral coordinate).
    Left,
    /// The right wheel path.
    Right,
}

/// One road input channel: the contact of one wheel with one track.
#[derive(Clone, Copy, Debug)]
pub struct RoadChannel {
    /// Channel name, as in the spec.
    pub name: &'static str,
    /// The track it runs in.
    pub track: Track,
}

/// A wheel: one tire element, the axle it belongs to, and where its data lives.
#[derive(Clone, Copy, Debug)]
pub struct Wheel {
    /// Tire element name, as in the spec.
    pub name: &'static str,
    /// Name of the axle the wheel belongs to.
    pub axle: &'static str,
    /// Index of its road channel.
    pub road: usize,
    /// Index of its total (static + dynamic) tire force in the output vector.
    pub force_output: usize,
}

/// Where a parameter value comes from, as tagged in the spec.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Provenance {
    /// Stated in the source paper.
    Paper,
    /// Follows from the paper's numbers (an expression in the spec).
    Derived,
    /// A published typical value.
    Typical,
    /// Engineering judgement.
    Assumed,
}

impl Provenance {
    /// The spec's tag: `paper`, `derived`, `typical` or `assumed`.
    pub fn as_str(self) -> &'static str {
        match self {
            Provenance::Paper => "paper",
            Provenance::Derived => "derived",
            Provenance::Typical => "typical",
            Provenance::Assumed => "assumed",
        }
    }
}

/// Documentation of one parameter.
#[derive(Clone, Copy, Debug)]
pub struct ParamInfo {
    /// Parameter name, as in the spec.
    pub name: &'static str,
    /// Unit, as written in the spec.
    pub unit: &'static str,
    /// Where the value comes from.
    pub provenance: Provenance,
    /// The spec's one-line source or justification.
    pub note: &'static str,
    /// True when the value is computed from other parameters (it cannot be set).
    pub derived: bool,
    /// The spec's plausible range `[lo, hi]` of the value, in `unit` (every `assumed` or
    /// `typical` parameter of the shipped specs has one): what a sensitivity study perturbs.
    pub range: Option<[f64; 2]>,
}

/// Errors from changing a parameter set.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamError {
    /// No parameter of that name.
    Unknown,
    /// The parameter is derived from others and cannot be set directly.
    Derived,
    /// The value is NaN or infinite.
    NotFinite,
    /// The new parameter set has no static equilibrium that Newton's method could find.
    Statics(statics::StaticsError),
    /// The new parameter set is physically invalid (the message says why).
    Invalid(&'static str),
}

#[cfg(feature = "std")]
impl std::error::Error for ParamError {}

impl core::fmt::Display for ParamError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ParamError::Unknown => write!(f, "unknown parameter"),
            ParamError::Derived => write!(f, "parameter is derived from others and cannot be set"),
            ParamError::NotFinite => write!(f, "value is not finite"),
            ParamError::Statics(e) => write!(f, "no static equilibrium: {e}"),
            ParamError::Invalid(why) => write!(f, "{why}"),
        }
    }
}

/// A compiled vehicle model. Implemented by every generated kernel module's `Kernel` type.
pub trait Model: Send + Sync + 'static {
    /// Model name (the spec's `model.name`).
    const NAME: &'static str;
    /// What the model is and assumes (the spec's `model.doc`).
    const DOC: &'static str;
    /// The model's identity by content (16 hex digits): a hash of its kernel description
    /// and parameter defaults. Equal names with different hashes are different models.
    const CONTENT_HASH: &'static str;
    /// Number of generalized coordinates.
    const N_COORD: usize;
    /// Number of state components (`2 * N_COORD`).
    const N_STATE: usize;
    /// Number of road channels.
    const N_ROAD: usize;
    /// Number of named outputs.
    const N_OUTPUT: usize;
    /// Operations per [`Model::derivatives`] call after common-subexpression elimination
    /// and hoisting (0 when not known, e.g. for a hand-written model).
    const OPS: usize = 0;

    /// The state vector `[q, q̇]`.
    type State: Vector;
    /// The input vector `[heights, rates]` of length `2 * N_ROAD`.
    type Input: Vector;
    /// The output vector.
    type Output: Vector;
    /// Runtime parameter values, with derived values and the static equilibrium kept current.
    type Params: Clone + Send + Sync + core::fmt::Debug;

    /// Names of the generalized coordinates.
    fn coordinate_names() -> &'static [&'static str];
    /// Units of the generalized coordinates: `m` (heave, internal displacement) or `rad`
    /// (pitch, roll, hinge angle).
    fn coordinate_units() -> &'static [&'static str];
    /// Names of the named outputs.
    fn output_names() -> &'static [&'static str];
    /// The road channels.
    fn road_channels() -> &'static [RoadChannel];
    /// The wheels (tire elements).
    fn wheels() -> &'static [Wheel];
    /// Axle names, front to rear.
    fn axles() -> &'static [&'static str];
    /// Documentation of every parameter, in spec order.
    fn param_info() -> &'static [ParamInfo];

    /// Parameter set with the spec's default values, derived values and statics computed.
    fn default_params() -> Self::Params;
    /// Value of a parameter (set or derived) by name.
    fn get_param(p: &Self::Params, name: &str) -> Option<f64>;
    /// Set a parameter by name; derived values and the static equilibrium are recomputed.
    fn set_param(p: &mut Self::Params, name: &str, value: f64) -> Result<(), ParamError>;
    /// The static equilibrium state on a flat road at height zero (rates zero).
    fn equilibrium(p: &Self::Params) -> Self::State;
    /// Distance (m) of each road channel's contact point behind the front axle's.
    fn road_offsets(p: &Self::Params, out: &mut [f64]);

    /// State derivative: `dx = f(t, x, u)`. Straight-line, allocation-free.
    fn derivatives(
        t: f64,
        x: &Self::State,
        u: &Self::Input,
        p: &Self::Params,
        dx: &mut Self::State,
    );
    /// The named outputs at a state.
    fn outputs(t: f64, x: &Self::State, u: &Self::Input, p: &Self::Params, y: &mut Self::Output);
    /// The state derivative and the named outputs in one call (sharing every common
    /// subexpression); the same values as [`Model::derivatives`] and [`Model::outputs`].
    fn derivatives_outputs(
        t: f64,
        x: &Self::State,
        u: &Self::Input,
        p: &Self::Params,
        dx: &mut Self::State,
        y: &mut Self::Output,
    ) {
        Self::derivatives(t, x, u, p, dx);
        Self::outputs(t, x, u, p, y);
    }
    /// The mass matrix at the state's coordinates, row-major into `out` (`N_COORD²` entries).
    fn mass_matrix(x: &Self::State, p: &Self::Params, out: &mut [f64]);
    /// Total mechanical energy (J): kinetic, gravitational and the elastic part of every law.
    fn energy(x: &Self::State, u: &Self::Input, p: &Self::Params) -> f64;
}

/// A [`Model`] whose kernels are generic over the scalar type: the same straight-line code
/// runs on `f64` and on [`Lanes`] of independent scenarios, each lane with its own
/// parameters, state and input. Lane `i` of a lane evaluation equals the scalar evaluation
/// on lane `i`'s data bit for bit.
///
/// # Safety
/// The kernel ABI ([`abi`]) reads and writes these types through pointers to plain
/// buffers of `R`: an implementation guarantees that `StateOf<R>`, `InputOf<R>` and
/// `OutputOf<R>` are arrays `[R; N]` of `N_STATE`, `2·N_ROAD` and `N_OUTPUT` components,
/// and that `Values<R>` is a `#[repr(C)]` struct whose fields are all of type `R` (the
/// generated modules are).
pub unsafe trait LaneModel: Model {
    /// What the kernels read: parameter values, the cache of hoisted parameter-only work and
    /// the static ride deflections.
    type Values<R: Real>: Copy + Send + Sync + core::fmt::Debug;
    /// The state `[q, q̇]` in `R`.
    type StateOf<R: Real>: Array<R>;
    /// The input `[heights, rates]` in `R`.
    type InputOf<R: Real>: Array<R>;
    /// The outputs in `R`.
    type OutputOf<R: Real>: Array<R>;

    /// The kernel values of a parameter set.
    fn values(p: &Self::Params) -> &Self::Values<f64>;
    /// Lane `i` from parameter set `v[i]`; lanes beyond `v.len()` repeat the last set (an
    /// empty `v` gives NaN in every lane).
    fn gather<R: Real>(v: &[&Self::Values<f64>]) -> Self::Values<R>;
    /// [`Model::derivatives`] in `R`.
    fn derivatives_in<R: Real>(
        t: R,
        x: &Self::StateOf<R>,
        u: &Self::InputOf<R>,
        v: &Self::Values<R>,
        dx: &mut Self::StateOf<R>,
    );
    /// [`Model::derivatives`] from kernel values, in `f64`: the one compiled copy of the
    /// scalar body (not inlined), which the `Model` method and the ABI's scalar entry point
    /// both call.
    fn derivatives_f64(
        t: f64,
        x: &Self::StateOf<f64>,
        u: &Self::InputOf<f64>,
        v: &Self::Values<f64>,
        dx: &mut Self::StateOf<f64>,
    );
    /// [`Model::outputs`] from kernel values, in `f64` (as [`LaneModel::derivatives_f64`]).
    fn outputs_f64(
        t: f64,
        x: &Self::StateOf<f64>,
        u: &Self::InputOf<f64>,
        v: &Self::Values<f64>,
        y: &mut Self::OutputOf<f64>,
    );
    /// [`Model::derivatives_outputs`] from kernel values, in `f64` (as
    /// [`LaneModel::derivatives_f64`]).
    fn derivatives_outputs_f64(
        t: f64,
        x: &Self::StateOf<f64>,
        u: &Self::InputOf<f64>,
        v: &Self::Values<f64>,
        dx: &mut Self::StateOf<f64>,
        y: &mut Self::OutputOf<f64>,
    );
    /// [`Model::mass_matrix`] from kernel values: `x` holds a state (`N_STATE`), `out`
    /// receives `N_COORD²` entries row-major.
    fn mass_matrix_in(x: &[f64], v: &Self::Values<f64>, out: &mut [f64]);
    /// [`Model::road_offsets`] from kernel values (`out`: `N_ROAD` entries).
    fn road_offsets_in(v: &Self::Values<f64>, out: &mut [f64]);
    /// [`Model::energy`] from kernel values.
    fn energy_in(x: &Self::StateOf<f64>, u: &Self::InputOf<f64>, v: &Self::Values<f64>) -> f64;
    /// The gaps of every travel stop ([`abi::ModelAbi::stops`]) at the coordinates of `x` (a
    /// state, `N_STATE`), two per stop-bearing element into `out`: to its bump stop (the
    /// compression travel less the excursion from the static ride position) and to its
    /// rebound stop (the rebound travel plus the excursion); negative in contact.
    fn stop_gaps_in(x: &[f64], v: &Self::Values<f64>, out: &mut [f64]);
    /// The model as data: the kernel ABI table ([`abi::ModelAbi`]).
    fn abi() -> &'static ModelAbi;
    /// [`Model::derivatives_outputs`] in `R`.
    fn derivatives_outputs_in<R: Real>(
        t: R,
        x: &Self::StateOf<R>,
        u: &Self::InputOf<R>,
        v: &Self::Values<R>,
        dx: &mut Self::StateOf<R>,
        y: &mut Self::OutputOf<R>,
    );
}
