//! Newton's method for static equilibrium, fixed-size and allocation-free.
//!
//! Generated kernels call [`newton`] with their static generalized-force residual and its
//! analytic Jacobian (both emitted by the generator) to find the equilibrium once, whenever a
//! parameter set is built or changed; the generator's build-time check runs the same
//! iteration ([`newton_in`]) on its IR, so both stop at the same tolerance.

use crate::linalg::{lu_solve_flat, Singular};

/// Why a static equilibrium could not be found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StaticsError {
    /// The stiffness matrix is singular: some coordinate has no stiffness path to the ground.
    Singular {
        /// Index of the coordinate at which elimination failed.
        coordinate: usize,
    },
    /// Newton's method did not converge in the allowed iterations.
    NoConvergence {
        /// Residual norm (max abs generalized force) at the last iterate.
        residual: f64,
    },
    /// The residual or the iterate became NaN or infinite.
    NotFinite,
}

impl core::fmt::Display for StaticsError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            StaticsError::Singular { coordinate } => {
                write!(f, "stiffness matrix singular at coordinate #{coordinate}")
            }
            StaticsError::NoConvergence { residual } => {
                write!(
                    f,
                    "Newton iteration did not converge (residual {residual:e})"
                )
            }
            StaticsError::NotFinite => write!(f, "residual became non-finite"),
        }
    }
}

/// Iterations Newton's method is allowed before [`StaticsError::NoConvergence`].
pub const MAX_ITERATIONS: usize = 50;

/// The step below which Newton's method has converged, relative to `1 + |q|∞`.
pub const TOLERANCE: f64 = 1e-14;

/// A square matrix stored row-major that [`newton_in`] can factor in place.
pub trait Matrix {
    /// The entries, row-major.
    fn entries_mut(&mut self) -> &mut [f64];
}

impl<const N: usize> Matrix for [[f64; N]; N] {
    fn entries_mut(&mut self) -> &mut [f64] {
        self.as_flattened_mut()
    }
}

impl Matrix for [f64] {
    fn entries_mut(&mut self) -> &mut [f64] {
        self
    }
}

/// Solve `r(q) = 0` by Newton's method from the given `q`, in place.
///
/// `eval(q, r, jac)` writes the residual and its Jacobian `∂r/∂q`. Iteration stops when the
/// update is below `TOLERANCE·(1 + |q|∞)`, which for the near-linear statics of a vehicle
/// takes two to four steps. Returns the number of iterations.
pub fn newton<const N: usize>(
    q: &mut [f64; N],
    eval: impl FnMut(&[f64; N], &mut [f64; N], &mut [[f64; N]; N]),
) -> Result<usize, StaticsError> {
    newton_in(q, &mut [0.0; N], &mut [[0.0; N]; N], eval)
}

/// [`newton`] with the workspace given: the residual `r` and the Jacobian `jac` (`n × n`
/// for `n = q.len() = r.len()`), so that the same iteration serves fixed-size kernels and
/// sizes known only at run time (the generator's build-time check). A residual or Jacobian
/// entry that is not finite ends it with [`StaticsError::NotFinite`] before the solve; `r`
/// and `jac` then hold the values `eval` wrote.
pub fn newton_in<Q, J>(
    q: &mut Q,
    r: &mut Q,
    jac: &mut J,
    mut eval: impl FnMut(&Q, &mut Q, &mut J),
) -> Result<usize, StaticsError>
where
    Q: AsRef<[f64]> + AsMut<[f64]> + ?Sized,
    J: Matrix + ?Sized,
{
    for iter in 1..=MAX_ITERATIONS {
        eval(q, r, jac);
        let finite = |v: &f64| v.is_finite();
        if !(r.as_ref().iter().all(finite) && jac.entries_mut().iter().all(finite)) {
            return Err(StaticsError::NotFinite);
        }
        lu_solve_flat(jac.entries_mut(), r.as_mut())
            .map_err(|Singular { column }| StaticsError::Singular { coordinate: column })?;
        let mut step = 0.0_f64;
        let mut size = 0.0_f64;
        for (qi, ri) in q.as_mut().iter_mut().zip(r.as_ref()) {
            *qi -= ri;
            step = step.max(ri.abs());
            size = size.max(qi.abs());
        }
        if !step.is_finite() {
            return Err(StaticsError::NotFinite);
        }
        if step <= TOLERANCE * (1.0 + size) {
            return Ok(iter);
        }
    }
    eval(q, r, jac);
    Err(StaticsError::NoConvergence {
        residual: r.as_ref().iter().fold(0.0_f64, |m, v| m.max(v.abs())),
    })
}

/// [`newton`] for statics that also solve for parameters (the spec's `solve`): unknowns
/// `q = [coordinates (n_coord), levels]`. When the first solve finds the Jacobian singular
/// (a force or condition that does not depend on its parameter yet at the start: a spring
/// rate solved for at the free configuration, where the spring carries nothing; a squared
/// condition at its zero), the coordinates are first solved alone, the levels held at their
/// start ([`hold_levels`]), and the whole system again from there. A system the first solve
/// handles is solved exactly as by [`newton`]. Returns the iterations of all solves.
pub fn newton_levelled<const N: usize>(
    q: &mut [f64; N],
    n_coord: usize,
    eval: impl FnMut(&[f64; N], &mut [f64; N], &mut [[f64; N]; N]),
) -> Result<usize, StaticsError> {
    let mut start = *q;
    newton_levelled_in(
        q,
        &mut [0.0; N],
        &mut [[0.0; N]; N],
        n_coord,
        &mut start,
        eval,
    )
}

/// [`newton_levelled`] with the workspace given (see [`newton_in`]; `start` has room for
/// `q`). When every solve fails, `q`, `r` and `jac` hold what the first solve left, and its
/// error is returned.
pub fn newton_levelled_in<Q, J>(
    q: &mut Q,
    r: &mut Q,
    jac: &mut J,
    n_coord: usize,
    start: &mut [f64],
    mut eval: impl FnMut(&Q, &mut Q, &mut J),
) -> Result<usize, StaticsError>
where
    Q: AsRef<[f64]> + AsMut<[f64]> + ?Sized,
    J: Matrix + ?Sized,
{
    let ns = q.as_ref().len();
    if start.len() < ns {
        return newton_in(q, r, jac, eval);
    }
    start[..ns].copy_from_slice(q.as_ref());
    let first = newton_in(q, r, jac, &mut eval);
    if n_coord >= ns || !matches!(first, Err(StaticsError::Singular { .. })) {
        return first;
    }
    q.as_mut().copy_from_slice(&start[..ns]);
    let coordinates = newton_in(q, r, jac, |q, r, j| {
        eval(q, r, j);
        hold_levels(r.as_mut(), j.entries_mut(), n_coord);
    });
    let whole = coordinates.and_then(|k| newton_in(q, r, jac, &mut eval).map(|m| k + m));
    if whole.is_ok() {
        return whole;
    }
    // As the first solve left them, with its error.
    q.as_mut().copy_from_slice(&start[..ns]);
    newton_in(q, r, jac, eval)
}

/// Hold the unknowns from `n_coord` on (the levels) where they are in one Newton step: their
/// residuals zero, their rows and columns of the Jacobian (`r.len()` square, row-major)
/// those of the identity. The step then moves the coordinates alone, exactly as the
/// coordinates' own system would (the elimination never pivots on the identity rows). The
/// C backend's `newton` does the same.
pub fn hold_levels(r: &mut [f64], jac: &mut [f64], n_coord: usize) {
    let ns = r.len();
    for i in n_coord..ns {
        r[i] = 0.0;
        for c in 0..ns {
            jac[i * ns + c] = 0.0;
            jac[c * ns + i] = 0.0;
        }
        jac[i * ns + i] = 1.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_parameter_that_acts_only_off_the_start_is_solved_after_the_coordinates() {
        // A spring rate k solved so that the mass hangs at z = -0.3 under its weight 1000:
        // r0 = -k z - 1000 (force), r1 = z + 0.3 (condition). At z = 0, ∂r0/∂k = -z = 0 and
        // ∂r1/∂k = 0: singular, although k = 1000/0.3 solves it.
        let eval = |q: &[f64; 2], r: &mut [f64; 2], j: &mut [[f64; 2]; 2]| {
            let (z, k) = (q[0], q[1] * 1e5);
            r[0] = -k * z - 1000.0;
            r[1] = z + 0.3;
            j[0] = [-k, -z * 1e5];
            j[1] = [1.0, 0.0];
        };
        let mut q = [0.0, 1.0];
        assert!(matches!(
            newton(&mut q, eval),
            Err(StaticsError::Singular { .. })
        ));
        let mut q = [0.0, 1.0];
        newton_levelled(&mut q, 1, eval).unwrap();
        assert!((q[0] + 0.3).abs() < 1e-12, "{q:?}");
        assert!((q[1] * 1e5 - 1000.0 / 0.3).abs() < 1e-6, "{q:?}");
        // Without levels it is `newton`.
        let mut a = [0.5, 0.0];
        let mut b = a;
        let lin = |q: &[f64; 2], r: &mut [f64; 2], j: &mut [[f64; 2]; 2]| {
            r[0] = 2.0 * q[0] - 1.0;
            r[1] = q[1] - q[0];
            j[0] = [2.0, 0.0];
            j[1] = [-1.0, 1.0];
        };
        assert_eq!(newton(&mut a, lin), newton_levelled(&mut b, 2, lin));
        assert_eq!(a, b);
    }

    #[test]
    fn finds_root_of_mildly_nonlinear_system() {
        // r = [k q0 + 0.1 sin(q1) - 1, q1 - 0.5 q0]
        let mut q = [0.0, 0.0];
        let iters = newton(&mut q, |q, r, j| {
            r[0] = 2.0 * q[0] + 0.1 * crate::math::sin(q[1]) - 1.0;
            r[1] = q[1] - 0.5 * q[0];
            j[0] = [2.0, 0.1 * crate::math::cos(q[1])];
            j[1] = [-0.5, 1.0];
        })
        .unwrap();
        assert!(iters < 8);
        assert!((2.0 * q[0] + 0.1 * q[1].sin() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn singular_is_reported() {
        let mut q = [0.0, 0.0];
        let e = newton(&mut q, |_, r, j| {
            r[0] = 1.0;
            r[1] = 1.0;
            j[0] = [1.0, 1.0];
            j[1] = [1.0, 1.0];
        });
        assert_eq!(e, Err(StaticsError::Singular { coordinate: 1 }));
    }

    #[test]
    fn run_time_sizes_iterate_the_same_as_fixed_ones() {
        let eval2 = |q: &[f64], r: &mut [f64], j: &mut [f64]| {
            r[0] = 2.0 * q[0] + 0.1 * crate::math::sin(q[1]) - 1.0;
            r[1] = q[1] - 0.5 * q[0];
            j.copy_from_slice(&[2.0, 0.1 * crate::math::cos(q[1]), -0.5, 1.0]);
        };
        let mut fixed = [0.0, 0.0];
        let n_fixed = newton(&mut fixed, |q, r, j| eval2(q, r, j.as_flattened_mut())).unwrap();
        let mut q = [0.0, 0.0];
        let n = newton_in(
            &mut q[..],
            &mut [0.0; 2][..],
            &mut [0.0; 4][..],
            |q, r, j| eval2(q, r, j),
        )
        .unwrap();
        assert_eq!((n, q), (n_fixed, fixed));
    }

    #[test]
    fn a_jacobian_that_is_not_finite_stops_before_the_solve() {
        let mut q = [0.0];
        let e = newton(&mut q, |_, r, j| {
            r[0] = 1.0;
            j[0] = [f64::INFINITY];
        });
        assert_eq!(e, Err(StaticsError::NotFinite));
        assert_eq!(q, [0.0]);
    }
}
