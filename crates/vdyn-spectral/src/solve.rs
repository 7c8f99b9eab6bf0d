//! Complex solves with an upper Hessenberg matrix: `(iω·I − H)·z = g` in `O(n²)`.

use vdyn_analysis::Complex;

/// Complex numbers of the work buffer [`hessenberg_solve`] needs for an `n × n` matrix.
pub fn work_len(n: usize) -> usize {
    n * n + 2 * n
}

/// Solves `(iω·I − H)·z = g` for upper Hessenberg `H` (`n × n`, row-major `h`), overwriting
/// `g` with `z`; `work` holds [`work_len`]`(n)` complex numbers. Gaussian elimination with
/// partial pivoting between neighbouring rows (the only ones a Hessenberg column has), row
/// by row: the pivot row and the next row of `iω·I − H` are all it holds besides the
/// triangular factor. Returns `false` when a pivot is zero (`iω` is an eigenvalue).
pub fn hessenberg_solve(
    h: &[f64],
    n: usize,
    omega: f64,
    g: &mut [Complex<f64>],
    work: &mut [Complex<f64>],
) -> bool {
    if n == 0 {
        return true;
    }
    let (u, rows) = work.split_at_mut(n * n);
    let (cur, next) = rows.split_at_mut(n);
    let entry = |i: usize, k: usize| Complex::new(-h[i * n + k], if i == k { omega } else { 0.0 });
    for (k, c) in cur.iter_mut().enumerate() {
        *c = entry(0, k);
    }
    for j in 0..n - 1 {
        for (k, x) in next.iter_mut().enumerate().skip(j) {
            *x = entry(j + 1, k);
        }
        if next[j].norm_sqr() > cur[j].norm_sqr() {
            cur[j..].swap_with_slice(&mut next[j..]);
            g.swap(j, j + 1);
        }
        let pivot = cur[j];
        if pivot.norm_sqr() == 0.0 {
            return false;
        }
        let l = next[j] / pivot;
        u[j * n + j..(j + 1) * n].copy_from_slice(&cur[j..]);
        for k in j + 1..n {
            cur[k] = next[k] - l * cur[k];
        }
        let t = g[j];
        g[j + 1] -= l * t;
    }
    u[n * n - 1] = cur[n - 1];
    for i in (0..n).rev() {
        let mut s = g[i];
        for k in i + 1..n {
            s -= u[i * n + k] * g[k];
        }
        let d = u[i * n + i];
        if d.norm_sqr() == 0.0 {
            return false;
        }
        g[i] = s / d;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_hessenberg_system() {
        let n = 4;
        let h = [
            1.0, 2.0, 0.5, -1.0, //
            3.0, -1.0, 2.0, 0.3, //
            0.0, 0.7, 4.0, 1.0, //
            0.0, 0.0, -2.0, 0.1,
        ];
        let omega = 1.7;
        let z = [
            Complex::new(1.0, -0.5),
            Complex::new(0.2, 0.3),
            Complex::new(-1.0, 2.0),
            Complex::new(0.5, 0.0),
        ];
        let mut g: Vec<Complex<f64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let m = Complex::new(-h[i * n + j], if i == j { omega } else { 0.0 });
                        m * z[j]
                    })
                    .sum()
            })
            .collect();
        let mut work = vec![Complex::new(0.0, 0.0); work_len(n)];
        assert!(hessenberg_solve(&h, n, omega, &mut g, &mut work));
        for (a, b) in g.iter().zip(&z) {
            assert!((a - b).norm() < 1e-14);
        }
    }
}
