//! Newton's method for static equilibrium, fixed-size and allocation-free.
//!
//! Generated kernels call [`newton`] with their static generalized-force residual and its
//! analytic Jacobian (both emitted by the generator) to find the equilibrium once, whenever a
//! parameter set is built or changed.

use crate::linalg::{lu_solve, Singular};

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

/// Solve `r(q) = 0` by Newton's method from the given `q`, in place.
///
/// `eval(q, r, jac)` writes the residual and its Jacobian `∂r/∂q`. Iteration stops when the
/// update is below `1e-14·(1 + |q|∞)`, which for the near-linear statics of a vehicle takes
/// two to four steps. Returns the number of iterations.
pub fn newton<const N: usize>(
    q: &mut [f64; N],
    mut eval: impl FnMut(&[f64; N], &mut [f64; N], &mut [[f64; N]; N]),
) -> Result<usize, StaticsError> {
    const MAX_ITER: usize = 50;
    let mut r = [0.0; N];
    let mut jac = [[0.0; N]; N];
    for iter in 1..=MAX_ITER {
        eval(q, &mut r, &mut jac);
        if r.iter().any(|v| !v.is_finite()) {
            return Err(StaticsError::NotFinite);
        }
        lu_solve(&mut jac, &mut r)
            .map_err(|Singular { column }| StaticsError::Singular { coordinate: column })?;
        let mut step = 0.0_f64;
        let mut size = 0.0_f64;
        for i in 0..N {
            q[i] -= r[i];
            step = step.max(r[i].abs());
            size = size.max(q[i].abs());
        }
        if !step.is_finite() {
            return Err(StaticsError::NotFinite);
        }
        if step <= 1e-14 * (1.0 + size) {
            return Ok(iter);
        }
    }
    eval(q, &mut r, &mut jac);
    Err(StaticsError::NoConvergence {
        residual: r.iter().fold(0.0_f64, |m, v| m.max(v.abs())),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
