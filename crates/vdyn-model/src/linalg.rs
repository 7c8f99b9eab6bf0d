//! Fixed-size dense linear algebra without heap: what the statics needs and nothing more.

/// The matrix had no usable pivot: it is singular to working precision.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Singular {
    /// The elimination column at which no pivot was found.
    pub column: usize,
}

/// Solve `a · x = b` in place by LU decomposition with partial pivoting; `b` becomes `x`.
///
/// `a` is destroyed. A pivot smaller than `1e-14` times the largest entry of `a` counts as
/// singular. Allocation-free; `N` is known at compile time.
pub fn lu_solve<const N: usize>(a: &mut [[f64; N]; N], b: &mut [f64; N]) -> Result<(), Singular> {
    lu_solve_flat(a.as_flattened_mut(), b)
}

/// [`lu_solve`] over a row-major `n × n` matrix slice, for sizes known only at run time.
///
/// `b.len()` gives `n`; `a` must hold `n * n` entries (a shorter `a` reports [`Singular`]
/// at the first missing column rather than panicking).
pub fn lu_solve_flat(a: &mut [f64], b: &mut [f64]) -> Result<(), Singular> {
    let n = b.len();
    if a.len() < n * n {
        return Err(Singular {
            column: a.len() / n.max(1),
        });
    }
    let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let tiny = scale * 1e-14;
    for col in 0..n {
        let mut pivot = col;
        for row in col + 1..n {
            if a[row * n + col].abs() > a[pivot * n + col].abs() {
                pivot = row;
            }
        }
        let pivot_size = a[pivot * n + col].abs();
        if pivot_size.is_nan() || pivot_size <= tiny {
            return Err(Singular { column: col });
        }
        if pivot != col {
            for k in 0..n {
                a.swap(col * n + k, pivot * n + k);
            }
            b.swap(col, pivot);
        }
        for row in col + 1..n {
            let factor = a[row * n + col] / a[col * n + col];
            if factor != 0.0 {
                for k in col..n {
                    a[row * n + k] -= factor * a[col * n + k];
                }
                b[row] -= factor * b[col];
            }
        }
    }
    for col in (0..n).rev() {
        let mut acc = b[col];
        for k in col + 1..n {
            acc -= a[col * n + k] * b[k];
        }
        b[col] = acc / a[col * n + col];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_pivoting_system() {
        let mut a = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]];
        let x = [1.0, -2.0, 0.5];
        let mut b = [0.0; 3];
        for i in 0..3 {
            b[i] = (0..3).map(|j| a[i][j] * x[j]).sum();
        }
        lu_solve(&mut a, &mut b).unwrap();
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14);
        }
    }

    #[test]
    fn reports_singular() {
        let mut a = [[1.0, 2.0], [2.0, 4.0]];
        let mut b = [1.0, 1.0];
        assert_eq!(lu_solve(&mut a, &mut b), Err(Singular { column: 1 }));
    }
}
