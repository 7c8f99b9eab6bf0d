//! The kernel ABI: a compiled model as data.
//!
//! A [`ModelAbi`] is everything the runtime needs to know about a model and every entry
//! point it calls, as values: sizes, names, units, parameters, wheels, the content hash, and
//! tables of plain function pointers over caller-owned buffers — scalar, and in lanes for
//! each instruction set ([`LaneFns`]). Code that runs models through it is compiled once,
//! whatever the models: the kernels' bodies are compiled where the table is built (the
//! kernels crate, one `static ABI` per generated module), and a model that is not a Rust type
//! at all (a spec compiled while the program runs) can fill the same table.
//!
//! Buffers: a state holds `n_state` doubles `[q, q̇]`, an input `n_input = 2·n_road`
//! `[heights, rates]`, an output `n_output`, and the kernel values `n_values` doubles: the
//! parameters in spec order, then the static ride deflections and the cache of
//! parameter-only work (kept consistent by the model's parameter set; see
//! [`value_words`]). In lanes, each buffer holds `L` doubles per component, component-major
//! (component `c` of lane `i` at `c·L + i`), aligned to `8·L` bytes, and the time is `L`
//! doubles too.
//!
//! Generated modules build their table with [`scalar_fns`] and [`lane_fns`]: the entry
//! points are the generic kernels of the [`LaneModel`] instantiated for `f64`, the portable
//! [`crate::Lanes`]`<1>` and the AVX2 and AVX-512 lane types, so every entry point gives the
//! same numbers as the generic kernel it wraps (and every lane type the bits of `Lanes<1>`).

use crate::isa::Isa;
use crate::{LaneModel, Lanes, ParamError, ParamInfo, Real, RoadChannel, Wheel};

/// A scalar entry point: `(t, x, u, v, dx, y)`. [`ScalarFns::derivatives`] writes `dx` and
/// ignores `y`, [`ScalarFns::outputs`] writes `y` and ignores `dx`,
/// [`ScalarFns::derivatives_outputs`] writes both.
///
/// # Safety
/// Every pointer the function writes or reads addresses a buffer of the model's size
/// (module docs), valid for the call; `dx` and `y` do not alias the inputs.
pub type ScalarFn = unsafe extern "C" fn(
    t: f64,
    x: *const f64,
    u: *const f64,
    v: *const f64,
    dx: *mut f64,
    y: *mut f64,
);

/// A lane entry point: `(t, x, u, v, dx, y)` over `L` lanes (module docs); which of `dx`
/// and `y` it writes is as for [`ScalarFn`].
///
/// # Safety
/// As [`ScalarFn`], with buffers of `L` doubles per component, aligned to `8·L` bytes; the
/// CPU supports the instruction set of the table the function came from.
pub type LaneFn = unsafe extern "C" fn(
    t: *const f64,
    x: *const f64,
    u: *const f64,
    v: *const f64,
    dx: *mut f64,
    y: *mut f64,
);

/// A parameter program as a plain function ([`ParamFns`]).
pub type ParamFn = fn(values: &mut [f64], equilibrium: &mut [f64]) -> Result<usize, ParamError>;

/// A model's parameter programs ([`ModelAbi::programs`]): what keeps the kernel values
/// consistent (derived values, bounds, the cache of parameter-only work, the statics and
/// the static ride deflections). Generated modules give plain functions ([`ParamFns`]); a
/// model compiled while the program runs gives its compiled programs.
pub trait ParamPrograms: Sync + core::fmt::Debug {
    /// `(values, equilibrium) → iterations`: the spec's defaults with their derived values,
    /// cache and statics, and the static equilibrium.
    fn defaults(&self, values: &mut [f64], equilibrium: &mut [f64]) -> Result<usize, ParamError>;
    /// From the set parameters in `values`: the derived values, cache and statics in place,
    /// and the static equilibrium; on an error both buffers are left as they were.
    fn refresh(&self, values: &mut [f64], equilibrium: &mut [f64]) -> Result<usize, ParamError>;
}

/// [`ParamPrograms`] as two plain functions (what generated modules give).
#[derive(Clone, Copy, Debug)]
pub struct ParamFns {
    /// [`ParamPrograms::defaults`].
    pub defaults: ParamFn,
    /// [`ParamPrograms::refresh`].
    pub refresh: ParamFn,
}

impl ParamPrograms for ParamFns {
    fn defaults(&self, values: &mut [f64], equilibrium: &mut [f64]) -> Result<usize, ParamError> {
        (self.defaults)(values, equilibrium)
    }
    fn refresh(&self, values: &mut [f64], equilibrium: &mut [f64]) -> Result<usize, ParamError> {
        (self.refresh)(values, equilibrium)
    }
}

/// The scalar (`f64`) entry points of a model.
#[derive(Clone, Copy, Debug)]
pub struct ScalarFns {
    /// `dx = f(t, x, u)`.
    pub derivatives: ScalarFn,
    /// The named outputs `y` at `(t, x, u)`.
    pub outputs: ScalarFn,
    /// Both in one call (sharing every common subexpression).
    pub derivatives_outputs: ScalarFn,
    /// `(x, v, out)`: the mass matrix at the state's coordinates, `n_coord²` doubles
    /// row-major.
    ///
    /// # Safety
    /// As [`ScalarFn`].
    pub mass_matrix: unsafe extern "C" fn(x: *const f64, v: *const f64, out: *mut f64),
    /// `(x, u, v) → E`: total mechanical energy, J.
    ///
    /// # Safety
    /// As [`ScalarFn`].
    pub energy: unsafe extern "C" fn(x: *const f64, u: *const f64, v: *const f64) -> f64,
    /// `(v, out)`: each road channel's distance behind the front axle's contact point, m
    /// (`n_road` doubles).
    ///
    /// # Safety
    /// As [`ScalarFn`].
    pub road_offsets: unsafe extern "C" fn(v: *const f64, out: *mut f64),
    /// `(x, v, out)`: the gaps of every travel stop at the state's coordinates, two per
    /// element of [`ModelAbi::stops`] (`2·stops.len()` doubles; see
    /// [`crate::LaneModel::stop_gaps_in`]).
    ///
    /// # Safety
    /// As [`ScalarFn`].
    pub stop_gaps: unsafe extern "C" fn(x: *const f64, v: *const f64, out: *mut f64),
}

/// The entry points of a model in `lanes` lanes of one instruction set.
#[derive(Clone, Copy, Debug)]
pub struct LaneFns {
    /// Lanes per call.
    pub lanes: usize,
    /// `dx = f(t, x, u)` in every lane.
    pub derivatives: LaneFn,
    /// The state derivative and the named outputs in every lane.
    pub derivatives_outputs: LaneFn,
}

/// A compiled model as data (module docs). Generated modules define one as `ABI`; the
/// kernels crate lists them all.
#[derive(Clone, Copy, Debug)]
pub struct ModelAbi {
    /// Model name (the spec's `model.name`).
    pub name: &'static str,
    /// What the model is and assumes (the spec's `model.doc`).
    pub doc: &'static str,
    /// The model's identity by content (16 hex digits, see
    /// [`crate::Model::CONTENT_HASH`]).
    pub content_hash: &'static str,
    /// Operations per derivatives call after CSE and hoisting.
    pub ops: usize,
    /// Number of generalized coordinates.
    pub n_coord: usize,
    /// Number of state components (`2 · n_coord`).
    pub n_state: usize,
    /// Number of road channels (inputs are `2 · n_road`).
    pub n_road: usize,
    /// Number of named outputs.
    pub n_output: usize,
    /// Number of kernel values: parameters, ride deflections, cache.
    pub n_values: usize,
    /// Names of the generalized coordinates.
    pub coordinates: &'static [&'static str],
    /// Units of the generalized coordinates (`m` or `rad`).
    pub coordinate_units: &'static [&'static str],
    /// Names of the named outputs.
    pub outputs: &'static [&'static str],
    /// The road channels.
    pub roads: &'static [RoadChannel],
    /// The wheels.
    pub wheels: &'static [Wheel],
    /// Axle names, front to rear.
    pub axles: &'static [&'static str],
    /// The elements with travel stops (bump and rebound, measured from the static ride
    /// position), in spec order: their gaps are [`ScalarFns::stop_gaps`].
    pub stops: &'static [&'static str],
    /// Every parameter, in spec order (the first values of the kernel values).
    pub params: &'static [ParamInfo],
    /// The parameter programs over the kernel values (`n_values`) and the equilibrium
    /// (`n_state`): what [`ParamSet::new`] and [`ParamSet::set`] call.
    pub programs: &'static dyn ParamPrograms,
    /// The scalar entry points.
    pub scalar: ScalarFns,
    /// One lane of portable code: runs on every CPU.
    pub single: LaneFns,
    /// 4 lanes of AVX2 and FMA (`None` off x86-64).
    pub avx2: Option<LaneFns>,
    /// 8 lanes of AVX-512F (`None` off x86-64).
    pub avx512: Option<LaneFns>,
}

/// A buffer of the wrong length handed to a [`ModelAbi`] call.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SizeMismatch {
    /// Which buffer.
    pub buffer: &'static str,
    /// Its length.
    pub len: usize,
    /// The length the model needs.
    pub expected: usize,
}

/// Why a call through a [`ModelAbi`]'s safe wrappers did not run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CallError {
    /// A buffer of the wrong length.
    Size(SizeMismatch),
    /// A road input that is not finite: an error, not a wheel in the air (the tire laws
    /// would read a NaN height as lift-off).
    InputNotFinite {
        /// Index in the input `[heights, rates]`.
        index: usize,
        /// `height` or `rate`.
        kind: &'static str,
        /// The road channel's name.
        channel: &'static str,
        /// The value.
        value: f64,
    },
}

impl From<SizeMismatch> for CallError {
    fn from(e: SizeMismatch) -> Self {
        CallError::Size(e)
    }
}

impl core::fmt::Display for CallError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            CallError::Size(e) => e.fmt(f),
            CallError::InputNotFinite {
                index,
                kind,
                channel,
                value,
            } => write!(
                f,
                "road input {index} (the {kind} of channel `{channel}`) is {value}: a road input must be finite"
            ),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for CallError {}

impl core::fmt::Display for SizeMismatch {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "buffer `{}` holds {} values, the model needs {}",
            self.buffer, self.len, self.expected
        )
    }
}

impl SizeMismatch {
    /// `Ok(())` when buffer `buffer` holds `len == expected` values.
    pub fn check(buffer: &'static str, len: usize, expected: usize) -> Result<(), SizeMismatch> {
        if len == expected {
            Ok(())
        } else {
            Err(SizeMismatch {
                buffer,
                len,
                expected,
            })
        }
    }
}

impl ModelAbi {
    /// Number of inputs `[heights, rates]`.
    pub fn n_input(&self) -> usize {
        2 * self.n_road
    }

    /// The lane entry points of `isa` (`None` when this table has none for it).
    pub fn lanes(&self, isa: Isa) -> Option<&LaneFns> {
        match isa {
            Isa::Avx512 => self.avx512.as_ref(),
            Isa::Avx2 => self.avx2.as_ref(),
            Isa::Single => Some(&self.single),
        }
    }

    fn check(
        &self,
        x: &[f64],
        u: &[f64],
        v: &[f64],
        dx: Option<&[f64]>,
        y: Option<&[f64]>,
    ) -> Result<(), CallError> {
        SizeMismatch::check("x", x.len(), self.n_state)?;
        SizeMismatch::check("u", u.len(), self.n_input())?;
        // Branch-free over the inputs (vectorised), then the search only when one is bad.
        let bad = u.iter().fold(false, |bad, h| bad | !h.is_finite());
        if let Some(index) = bad.then(|| u.iter().position(|h| !h.is_finite())).flatten() {
            let channel = self
                .roads
                .get(index % self.n_road.max(1))
                .map_or("?", |r| r.name);
            return Err(CallError::InputNotFinite {
                index,
                kind: if index < self.n_road {
                    "height"
                } else {
                    "rate"
                },
                channel,
                value: u[index],
            });
        }
        SizeMismatch::check("v", v.len(), self.n_values)?;
        if let Some(dx) = dx {
            SizeMismatch::check("dx", dx.len(), self.n_state)?;
        }
        if let Some(y) = y {
            SizeMismatch::check("y", y.len(), self.n_output)?;
        }
        Ok(())
    }

    /// `dx = f(t, x, u)` with kernel values `v`, scalar. A road input that is not finite is
    /// an error ([`CallError::InputNotFinite`]), as is a buffer of the wrong length.
    pub fn derivatives(
        &self,
        t: f64,
        x: &[f64],
        u: &[f64],
        v: &[f64],
        dx: &mut [f64],
    ) -> Result<(), CallError> {
        self.check(x, u, v, Some(dx), None)?;
        // SAFETY: every buffer has the model's size (checked); `dx` is exclusive.
        unsafe {
            (self.scalar.derivatives)(
                t,
                x.as_ptr(),
                u.as_ptr(),
                v.as_ptr(),
                dx.as_mut_ptr(),
                core::ptr::null_mut(),
            );
        }
        Ok(())
    }

    /// The named outputs at `(t, x, u)` with kernel values `v`, scalar.
    pub fn outputs(
        &self,
        t: f64,
        x: &[f64],
        u: &[f64],
        v: &[f64],
        y: &mut [f64],
    ) -> Result<(), CallError> {
        self.check(x, u, v, None, Some(y))?;
        // SAFETY: as in `derivatives`.
        unsafe {
            (self.scalar.outputs)(
                t,
                x.as_ptr(),
                u.as_ptr(),
                v.as_ptr(),
                core::ptr::null_mut(),
                y.as_mut_ptr(),
            );
        }
        Ok(())
    }

    /// The state derivative and the named outputs in one call, scalar.
    pub fn derivatives_outputs(
        &self,
        t: f64,
        x: &[f64],
        u: &[f64],
        v: &[f64],
        dx: &mut [f64],
        y: &mut [f64],
    ) -> Result<(), CallError> {
        self.check(x, u, v, Some(dx), Some(y))?;
        // SAFETY: as in `derivatives`.
        unsafe {
            (self.scalar.derivatives_outputs)(
                t,
                x.as_ptr(),
                u.as_ptr(),
                v.as_ptr(),
                dx.as_mut_ptr(),
                y.as_mut_ptr(),
            );
        }
        Ok(())
    }

    /// The mass matrix at the coordinates of `x`, row-major into `out` (`n_coord²`).
    pub fn mass_matrix(&self, x: &[f64], v: &[f64], out: &mut [f64]) -> Result<(), SizeMismatch> {
        SizeMismatch::check("x", x.len(), self.n_state)?;
        SizeMismatch::check("v", v.len(), self.n_values)?;
        SizeMismatch::check("out", out.len(), self.n_coord * self.n_coord)?;
        // SAFETY: every buffer has the model's size (checked).
        unsafe { (self.scalar.mass_matrix)(x.as_ptr(), v.as_ptr(), out.as_mut_ptr()) };
        Ok(())
    }

    /// Total mechanical energy at `(x, u)`, J.
    pub fn energy(&self, x: &[f64], u: &[f64], v: &[f64]) -> Result<f64, CallError> {
        self.check(x, u, v, None, None)?;
        // SAFETY: every buffer has the model's size (checked).
        Ok(unsafe { (self.scalar.energy)(x.as_ptr(), u.as_ptr(), v.as_ptr()) })
    }

    /// Each road channel's distance behind the front axle's contact point, m.
    pub fn road_offsets(&self, v: &[f64], out: &mut [f64]) -> Result<(), SizeMismatch> {
        SizeMismatch::check("values", v.len(), self.n_values)?;
        SizeMismatch::check("road offsets", out.len(), self.n_road)?;
        // SAFETY: both buffers have the model's sizes (checked).
        unsafe { (self.scalar.road_offsets)(v.as_ptr(), out.as_mut_ptr()) };
        Ok(())
    }

    /// The gaps of every travel stop at the coordinates of `x`, into `out`
    /// (`2·stops.len()`: to the bump stop, to the rebound stop, per element of
    /// [`ModelAbi::stops`]; negative in contact).
    pub fn stop_gaps(&self, x: &[f64], v: &[f64], out: &mut [f64]) -> Result<(), SizeMismatch> {
        SizeMismatch::check("x", x.len(), self.n_state)?;
        SizeMismatch::check("values", v.len(), self.n_values)?;
        SizeMismatch::check("stop gaps", out.len(), 2 * self.stops.len())?;
        // SAFETY: every buffer has the model's size (checked).
        unsafe { (self.scalar.stop_gaps)(x.as_ptr(), v.as_ptr(), out.as_mut_ptr()) };
        Ok(())
    }

    /// Index of parameter `name` in [`ModelAbi::params`] (and in the kernel values).
    pub fn param_index(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|p| p.name == name)
    }

    /// The parameter called `name`.
    pub fn param(&self, name: &str) -> Option<&'static ParamInfo> {
        self.params.iter().find(|p| p.name == name)
    }
}

/// The kernel values of a parameter set of `M` as doubles: parameters in spec order, ride
/// deflections, cache (the layout [`LaneModel`] guarantees).
pub fn value_words<M: LaneModel>(p: &M::Params) -> &[f64] {
    let v: &M::Values<f64> = M::values(p);
    let n = core::mem::size_of::<M::Values<f64>>() / core::mem::size_of::<f64>();
    // SAFETY: `Values<f64>` is `repr(C)` with only `f64` fields (the `LaneModel` contract),
    // so it is `n` consecutive doubles, borrowed for as long as `p`.
    unsafe { core::slice::from_raw_parts((v as *const M::Values<f64>).cast::<f64>(), n) }
}

/// Number of kernel values of `M`.
pub const fn n_values<M: LaneModel>() -> usize {
    core::mem::size_of::<M::Values<f64>>() / core::mem::size_of::<f64>()
}

/// One call of `M`'s kernels in lane type `R` over raw buffers.
///
/// # Safety
/// The buffers have `M`'s sizes in `R` (module docs) and `R`'s alignment; `dx` (and `y`,
/// when `outputs`) are exclusive; `R`'s instructions run on this CPU.
#[inline(always)]
unsafe fn call<M: LaneModel, R: Real>(
    t: R,
    x: *const f64,
    u: *const f64,
    v: *const f64,
    dx: *mut f64,
    y: *mut f64,
    what: Call,
) {
    // SAFETY: `StateOf<R>`, `InputOf<R>` and `OutputOf<R>` are arrays of `R` and `Values<R>`
    // a `repr(C)` struct of `R` (the `LaneModel` contract), so each is the buffer it is
    // cast from; the caller guarantees sizes, alignment and exclusivity.
    unsafe {
        let x = &*x.cast::<M::StateOf<R>>();
        let u = &*u.cast::<M::InputOf<R>>();
        let v = &*v.cast::<M::Values<R>>();
        match what {
            Call::Derivatives => M::derivatives_in(t, x, u, v, &mut *dx.cast::<M::StateOf<R>>()),
            Call::Both => M::derivatives_outputs_in(
                t,
                x,
                u,
                v,
                &mut *dx.cast::<M::StateOf<R>>(),
                &mut *y.cast::<M::OutputOf<R>>(),
            ),
        }
    }
}

/// Which kernel a [`call`] runs.
#[derive(Clone, Copy)]
enum Call {
    Derivatives,
    Both,
}

unsafe extern "C" fn scalar_derivatives<M: LaneModel>(
    t: f64,
    x: *const f64,
    u: *const f64,
    v: *const f64,
    dx: *mut f64,
    _y: *mut f64,
) {
    // SAFETY: the `ScalarFn` contract; the buffers are the types they are cast to (the
    // `LaneModel` contract).
    unsafe {
        M::derivatives_f64(
            t,
            &*x.cast::<M::StateOf<f64>>(),
            &*u.cast::<M::InputOf<f64>>(),
            &*v.cast::<M::Values<f64>>(),
            &mut *dx.cast::<M::StateOf<f64>>(),
        );
    }
}

unsafe extern "C" fn scalar_outputs<M: LaneModel>(
    t: f64,
    x: *const f64,
    u: *const f64,
    v: *const f64,
    _dx: *mut f64,
    y: *mut f64,
) {
    // SAFETY: as in `scalar_derivatives`.
    unsafe {
        M::outputs_f64(
            t,
            &*x.cast::<M::StateOf<f64>>(),
            &*u.cast::<M::InputOf<f64>>(),
            &*v.cast::<M::Values<f64>>(),
            &mut *y.cast::<M::OutputOf<f64>>(),
        );
    }
}

unsafe extern "C" fn scalar_derivatives_outputs<M: LaneModel>(
    t: f64,
    x: *const f64,
    u: *const f64,
    v: *const f64,
    dx: *mut f64,
    y: *mut f64,
) {
    // SAFETY: as in `scalar_derivatives`.
    unsafe {
        M::derivatives_outputs_f64(
            t,
            &*x.cast::<M::StateOf<f64>>(),
            &*u.cast::<M::InputOf<f64>>(),
            &*v.cast::<M::Values<f64>>(),
            &mut *dx.cast::<M::StateOf<f64>>(),
            &mut *y.cast::<M::OutputOf<f64>>(),
        );
    }
}

unsafe extern "C" fn scalar_mass_matrix<M: LaneModel>(x: *const f64, v: *const f64, out: *mut f64) {
    // SAFETY: the `ScalarFns::mass_matrix` contract: `n_state`, `n_values` and `n_coord²`
    // doubles.
    unsafe {
        let x = core::slice::from_raw_parts(x, M::N_STATE);
        let v = &*v.cast::<M::Values<f64>>();
        let out = core::slice::from_raw_parts_mut(out, M::N_COORD * M::N_COORD);
        M::mass_matrix_in(x, v, out);
    }
}

unsafe extern "C" fn scalar_road_offsets<M: LaneModel>(v: *const f64, out: *mut f64) {
    // SAFETY: the `ScalarFns::road_offsets` contract: `n_values` and `n_road` doubles.
    unsafe {
        let out = core::slice::from_raw_parts_mut(out, M::N_ROAD);
        M::road_offsets_in(&*v.cast::<M::Values<f64>>(), out);
    }
}

unsafe extern "C" fn scalar_stop_gaps<M: LaneModel>(x: *const f64, v: *const f64, out: *mut f64) {
    // SAFETY: the `ScalarFns::stop_gaps` contract: `n_state`, `n_values` and `2·stops.len()`
    // doubles.
    unsafe {
        let x = core::slice::from_raw_parts(x, M::N_STATE);
        let v = &*v.cast::<M::Values<f64>>();
        let out = core::slice::from_raw_parts_mut(out, 2 * M::abi().stops.len());
        M::stop_gaps_in(x, v, out);
    }
}

unsafe extern "C" fn scalar_energy<M: LaneModel>(
    x: *const f64,
    u: *const f64,
    v: *const f64,
) -> f64 {
    // SAFETY: the `ScalarFns::energy` contract.
    unsafe {
        M::energy_in(
            &*x.cast::<M::StateOf<f64>>(),
            &*u.cast::<M::InputOf<f64>>(),
            &*v.cast::<M::Values<f64>>(),
        )
    }
}

/// The scalar entry points of `M`.
pub const fn scalar_fns<M: LaneModel>() -> ScalarFns {
    ScalarFns {
        derivatives: scalar_derivatives::<M>,
        outputs: scalar_outputs::<M>,
        derivatives_outputs: scalar_derivatives_outputs::<M>,
        mass_matrix: scalar_mass_matrix::<M>,
        energy: scalar_energy::<M>,
        road_offsets: scalar_road_offsets::<M>,
        stop_gaps: scalar_stop_gaps::<M>,
    }
}

macro_rules! lane_entry {
    ($name:ident, $ty:ty, $what:expr $(, $feature:literal)?) => {
        $(#[target_feature(enable = $feature)])?
        unsafe extern "C" fn $name<M: LaneModel>(
            t: *const f64,
            x: *const f64,
            u: *const f64,
            v: *const f64,
            dx: *mut f64,
            y: *mut f64,
        ) {
            // SAFETY: the `LaneFn` contract (the CPU runs the instructions of `$ty`).
            unsafe { call::<M, $ty>(*t.cast::<$ty>(), x, u, v, dx, y, $what) }
        }
    };
}

lane_entry!(single_derivatives, Lanes<1>, Call::Derivatives);
lane_entry!(single_both, Lanes<1>, Call::Both);
#[cfg(target_arch = "x86_64")]
lane_entry!(
    avx2_derivatives,
    crate::isa::x86::F64x4,
    Call::Derivatives,
    "avx2,fma"
);
#[cfg(target_arch = "x86_64")]
lane_entry!(avx2_both, crate::isa::x86::F64x4, Call::Both, "avx2,fma");
#[cfg(target_arch = "x86_64")]
lane_entry!(
    avx512_derivatives,
    crate::isa::x86::F64x8,
    Call::Derivatives,
    "avx512f"
);
#[cfg(target_arch = "x86_64")]
lane_entry!(avx512_both, crate::isa::x86::F64x8, Call::Both, "avx512f");

/// The lane entry points of `M` for `isa` (`None` where this target has no such lane type).
pub const fn lane_fns<M: LaneModel>(isa: Isa) -> Option<LaneFns> {
    match isa {
        Isa::Single => Some(single_lane_fns::<M>()),
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => Some(LaneFns {
            lanes: 4,
            derivatives: avx2_derivatives::<M>,
            derivatives_outputs: avx2_both::<M>,
        }),
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => Some(LaneFns {
            lanes: 8,
            derivatives: avx512_derivatives::<M>,
            derivatives_outputs: avx512_both::<M>,
        }),
        #[cfg(not(target_arch = "x86_64"))]
        _ => None,
    }
}

/// The single-lane entry points of `M` (every target has them).
pub const fn single_lane_fns<M: LaneModel>() -> LaneFns {
    LaneFns {
        lanes: 1,
        derivatives: single_derivatives::<M>,
        derivatives_outputs: single_both::<M>,
    }
}

/// A parameter set of a model given by value ([`ModelAbi`]): its kernel values and static
/// equilibrium, kept consistent by every change, as the generated `Params` keeps them.
#[cfg(feature = "std")]
#[derive(Clone, Debug)]
pub struct ParamSet {
    model: &'static ModelAbi,
    values: Vec<f64>,
    equilibrium: Vec<f64>,
    iterations: usize,
}

#[cfg(feature = "std")]
impl ParamSet {
    /// The spec's defaults of `model`.
    pub fn new(model: &'static ModelAbi) -> Result<Self, ParamError> {
        let mut p = ParamSet {
            model,
            values: vec![0.0; model.n_values],
            equilibrium: vec![0.0; model.n_state],
            iterations: 0,
        };
        p.iterations = model.programs.defaults(&mut p.values, &mut p.equilibrium)?;
        Ok(p)
    }

    /// The parameter set `p` of a model compiled into this program as type `M` (for the
    /// analyses that take models by value).
    pub fn of<M: LaneModel>(p: &M::Params) -> Self {
        ParamSet {
            model: M::abi(),
            values: value_words::<M>(p).to_vec(),
            equilibrium: AsRef::<[f64]>::as_ref(&M::equilibrium(p)).to_vec(),
            iterations: 0,
        }
    }

    /// The model.
    pub fn model(&self) -> &'static ModelAbi {
        self.model
    }

    /// Index of parameter `name` in [`ModelAbi::params`] (and in the kernel values).
    pub fn index(&self, name: &str) -> Option<usize> {
        self.model.param_index(name)
    }

    /// Value of a parameter (set or derived) by name.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.index(name).and_then(|i| self.values.get(i).copied())
    }

    /// Set a parameter by name; derived values and the statics are recomputed. On any error
    /// the previous values are kept.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        if !value.is_finite() {
            return Err(ParamError::NotFinite);
        }
        let i = self.index(name).ok_or(ParamError::Unknown)?;
        if self.model.params[i].derived {
            return Err(ParamError::Derived);
        }
        let mut values = self.values.clone();
        values[i] = value;
        let mut equilibrium = self.equilibrium.clone();
        self.iterations = self.model.programs.refresh(&mut values, &mut equilibrium)?;
        self.values = values;
        self.equilibrium = equilibrium;
        Ok(())
    }

    /// What the kernels read.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The static equilibrium state on a flat road at height zero.
    pub fn equilibrium(&self) -> &[f64] {
        &self.equilibrium
    }

    /// Newton iterations the last static solve took.
    pub fn statics_iterations(&self) -> usize {
        self.iterations
    }
}
