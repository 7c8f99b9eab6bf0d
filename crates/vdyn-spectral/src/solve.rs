//! Complex solves with an upper Hessenberg matrix: `(iω·I − H)·z = g` in `O(n²)`.

use vdyn_analysis::Complex;

/// Solves `(iω·I − H)·z = g` for upper Hessenberg `H` (`n × n`, row-major `h`), overwriting
/// `g` with `z`; `work` holds `n²` complex numbers. Gaussian elimination with partial
/// pivoting between neighbouring rows (the only ones a Hessenberg column has). Returns
/// `false` when a pivot is zero (`iω` is an eigenvalue).
pub fn hessenberg_solve(
    h: &[f64],
    n: usize,
    omega: f64,
    g: &mut [Complex<f64>],
    work: &mut [Complex<f64>],
) -> bool {
    for i in 0..n {
        for j in 0..n {
            let v = if j + 1 >= i { -h[i * n + j] } else { 0.0 };
            work[i * n + j] = Complex::new(v, if i == j { omega } else { 0.0 });
        }
    }
    for j in 0..n.saturating_sub(1) {
        let (top, below) = (j * n, (j + 1) * n);
        if work[below + j].norm_sqr() > work[top + j].norm_sqr() {
            for k in j..n {
                work.swap(top + k, below + k);
            }
            g.swap(j, j + 1);
        }
        let pivot = work[top + j];
        if pivot.norm_sqr() == 0.0 {
            return false;
        }
        let l = work[below + j] / pivot;
        if l.norm_sqr() != 0.0 {
            for k in j + 1..n {
                let t = work[top + k];
                work[below + k] -= l * t;
            }
            let t = g[j];
            g[j + 1] -= l * t;
        }
    }
    for i in (0..n).rev() {
        let mut s = g[i];
        for k in i + 1..n {
            s -= work[i * n + k] * g[k];
        }
        let d = work[i * n + i];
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
        let mut work = vec![Complex::new(0.0, 0.0); n * n];
        assert!(hessenberg_solve(&h, n, omega, &mut g, &mut work));
        for (a, b) in g.iter().zip(&z) {
            assert!((a - b).norm() < 1e-14);
        }
    }
}
