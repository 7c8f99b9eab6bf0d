//! The parameter programs of a JIT model: the generated `Params::refresh`, step for step,
//! over compiled blocks — derived values in spec order, the bounds, the cache, Newton on the
//! static residual and Jacobian (with the levelling unknowns), the derived values and cache
//! again when the statics solved for parameters, the contact check and the static ride
//! deflections.

use vdyn_codegen::assemble::BoundRule;
use vdyn_model::abi::ParamPrograms;
use vdyn_model::statics::newton_levelled_in;
use vdyn_model::ParamError;

/// `(q, v, out)`: a compiled parameter-program block.
pub(crate) type BlockFn = unsafe extern "C" fn(q: *const f64, v: *mut f64, out: *mut f64);

/// A bound on a parameter set: a value that must keep a rule (positive, non-negative, at
/// least a floor).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bound {
    pub message: &'static str,
    pub rule: BoundRule,
}

/// A levelling unknown: parameter `param` (index in the values) is the unknown times `scale`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Level {
    pub param: usize,
    pub start: f64,
    pub scale: f64,
    /// Where the statics must put it, and the message when they do not.
    pub range: Option<([f64; 2], &'static str)>,
}

/// Everything the programs need: sizes, defaults, messages and the compiled blocks.
#[derive(Debug)]
pub(crate) struct Programs {
    pub n_coord: usize,
    pub n_state: usize,
    pub n_values: usize,
    /// Index of the first ride slot in the values.
    pub ride_at: usize,
    pub n_ride: usize,
    /// The kernel values before any program runs: defaults (NaN for derived ones), zeros.
    pub initial: Vec<f64>,
    pub bounds: Vec<Bound>,
    pub levels: Vec<Level>,
    /// Wheel names, for the contact message.
    pub wheel_messages: Vec<&'static str>,
    /// Every derived value in spec order, written into the values.
    pub derive: BlockFn,
    /// The bound values into `out`.
    pub bound_values: BlockFn,
    /// The cache, written into the values.
    pub cache: BlockFn,
    /// The static residual at `q` (coordinates and levelling unknowns) into `out`.
    pub residual: BlockFn,
    /// Its Jacobian, row-major.
    pub jacobian: BlockFn,
    /// Each tire's compression at the coordinates `q`.
    pub contact: BlockFn,
    /// The ride elements' deflections at `q`.
    pub ride: BlockFn,
}

impl Programs {
    /// Derived values, the bounds, then the cache.
    fn derive_and_cache(&self, v: &mut [f64]) -> Result<(), ParamError> {
        let mut out = vec![0.0; self.bounds.len()];
        // SAFETY: `v` has `n_values` doubles and `out` one per bound (the blocks' sizes);
        // the programs read no `q`.
        unsafe {
            (self.derive)(core::ptr::null(), v.as_mut_ptr(), out.as_mut_ptr());
            (self.bound_values)(core::ptr::null(), v.as_mut_ptr(), out.as_mut_ptr());
        }
        for (b, x) in self.bounds.iter().zip(&out) {
            if !b.rule.holds(*x) {
                return Err(ParamError::Invalid(b.message));
            }
        }
        self.fill_cache(v);
        Ok(())
    }

    /// The cache (of parameters and the static ride deflections), in place.
    fn fill_cache(&self, v: &mut [f64]) {
        let mut out = vec![0.0; self.bounds.len()];
        // SAFETY: `v` has `n_values` doubles; the cache reads parameters and ride slots and
        // writes its own slots (no `q`, no results).
        unsafe { (self.cache)(core::ptr::null(), v.as_mut_ptr(), out.as_mut_ptr()) };
    }

    /// Everything from the set parameters in `v`, in place; the equilibrium and iterations.
    fn run(&self, v: &mut [f64]) -> Result<(Vec<f64>, usize), ParamError> {
        self.derive_and_cache(v)?;
        let (n, ns) = (self.n_coord, self.n_coord + self.levels.len());
        let mut u = vec![0.0; ns];
        for (k, l) in self.levels.iter().enumerate() {
            u[n + k] = l.start / l.scale;
        }
        let (mut r, mut j) = (vec![0.0; ns], vec![0.0; ns * ns]);
        let values: &[f64] = v;
        let mut start = vec![0.0; ns];
        let iterations = newton_levelled_in(
            u.as_mut_slice(),
            r.as_mut_slice(),
            j.as_mut_slice(),
            n,
            &mut start,
            |u, r, j| {
                // SAFETY: `u` has the static unknowns, `r` one residual per unknown and `j`
                // their square; the values are the model's (read only).
                unsafe {
                    (self.residual)(u.as_ptr(), values.as_ptr().cast_mut(), r.as_mut_ptr());
                    (self.jacobian)(u.as_ptr(), values.as_ptr().cast_mut(), j.as_mut_ptr());
                }
            },
        )
        .map_err(ParamError::Statics)?;
        for (k, l) in self.levels.iter().enumerate() {
            v[l.param] = u[n + k] * l.scale;
            if let Some(([lo, hi], message)) = l.range {
                if !(v[l.param] >= lo && v[l.param] <= hi) {
                    return Err(ParamError::Invalid(message));
                }
            }
        }
        if !self.levels.is_empty() {
            self.derive_and_cache(v)?;
        }
        let q = &u[..n];
        let mut press = vec![0.0; self.wheel_messages.len()];
        // SAFETY: `q` has the coordinates, `press` one value per wheel.
        unsafe { (self.contact)(q.as_ptr(), v.as_mut_ptr(), press.as_mut_ptr()) };
        for (m, c) in self.wheel_messages.iter().zip(&press) {
            let presses = *c > 0.0; // false for NaN
            if !presses {
                return Err(ParamError::Invalid(m));
            }
        }
        let mut ride = vec![0.0; self.n_ride];
        // SAFETY: `ride` has one value per ride element.
        unsafe { (self.ride)(q.as_ptr(), v.as_mut_ptr(), ride.as_mut_ptr()) };
        v[self.ride_at..self.ride_at + self.n_ride].copy_from_slice(&ride);
        // The cache slots of ride deflections, now that they are set.
        self.fill_cache(v);
        let mut x = vec![0.0; self.n_state];
        x[..n].copy_from_slice(q);
        Ok((x, iterations))
    }

    fn sizes(&self, values: &[f64], equilibrium: &[f64]) -> Result<(), ParamError> {
        if values.len() == self.n_values && equilibrium.len() == self.n_state {
            Ok(())
        } else {
            Err(ParamError::Invalid(
                "kernel ABI: a parameter buffer does not have the model's size",
            ))
        }
    }
}

impl ParamPrograms for Programs {
    fn defaults(&self, values: &mut [f64], equilibrium: &mut [f64]) -> Result<usize, ParamError> {
        self.sizes(values, equilibrium)?;
        values.copy_from_slice(&self.initial);
        self.refresh(values, equilibrium)
    }

    fn refresh(&self, values: &mut [f64], equilibrium: &mut [f64]) -> Result<usize, ParamError> {
        self.sizes(values, equilibrium)?;
        let mut v = values.to_vec();
        let (x, iterations) = self.run(&mut v)?;
        values.copy_from_slice(&v);
        equilibrium.copy_from_slice(&x);
        Ok(iterations)
    }
}
