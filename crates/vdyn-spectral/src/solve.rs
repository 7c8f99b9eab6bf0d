//! Small dense complex systems: the low-rank corrections of the statistically linearised
//! columns, one `k × k` system per frequency.

use vdyn_analysis::Complex;

/// Solves `m·x = b` for the `k × k` matrix `m` (row-major, overwritten by its factors) and
/// every column of `b` (`k × cols`, row-major, overwritten by `x`): Gaussian elimination
/// with partial pivoting. Returns `false` when a pivot is zero.
pub fn lu_solve(m: &mut [Complex<f64>], k: usize, b: &mut [Complex<f64>], cols: usize) -> bool {
    for j in 0..k {
        let p = (j..k)
            .max_by(|&x, &y| m[x * k + j].norm_sqr().total_cmp(&m[y * k + j].norm_sqr()))
            .unwrap_or(j);
        if m[p * k + j].norm_sqr() == 0.0 {
            return false;
        }
        if p != j {
            for c in 0..k {
                m.swap(p * k + c, j * k + c);
            }
            for c in 0..cols {
                b.swap(p * cols + c, j * cols + c);
            }
        }
        let inv = m[j * k + j].inv();
        for i in j + 1..k {
            let l = m[i * k + j] * inv;
            if l == Complex::new(0.0, 0.0) {
                continue;
            }
            for c in j + 1..k {
                let t = m[j * k + c];
                m[i * k + c] -= l * t;
            }
            for c in 0..cols {
                let t = b[j * cols + c];
                b[i * cols + c] -= l * t;
            }
        }
    }
    for i in (0..k).rev() {
        let inv = m[i * k + i].inv();
        for c in 0..cols {
            let mut s = b[i * cols + c];
            for l in i + 1..k {
                s -= m[i * k + l] * b[l * cols + c];
            }
            b[i * cols + c] = s * inv;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        let k = 3;
        let c = |re: f64, im: f64| Complex::new(re, im);
        let m0 = [
            c(0.0, 0.0),
            c(2.0, 1.0),
            c(1.0, 0.0),
            c(1.0, -1.0),
            c(0.5, 0.0),
            c(0.0, 3.0),
            c(4.0, 0.0),
            c(-1.0, 0.2),
            c(1.0, 1.0),
        ];
        let x = [
            c(1.0, -0.5),
            c(0.2, 0.3),
            c(-1.0, 2.0),
            c(0.5, 0.0),
            c(0.0, 1.0),
            c(3.0, -1.0),
        ];
        // Two right-hand sides: b = m·x.
        let mut b = vec![c(0.0, 0.0); 6];
        for i in 0..k {
            for col in 0..2 {
                b[i * 2 + col] = (0..k).map(|l| m0[i * k + l] * x[l * 2 + col]).sum();
            }
        }
        let mut m = m0;
        assert!(lu_solve(&mut m, k, &mut b, 2));
        for (a, e) in b.iter().zip(&x) {
            assert!((a - e).norm() < 1e-14, "{a} against {e}");
        }
        let mut singular = [c(1.0, 0.0), c(2.0, 0.0), c(2.0, 0.0), c(4.0, 0.0)];
        let mut rhs = [c(1.0, 0.0), c(1.0, 0.0)];
        assert!(!lu_solve(&mut singular, 2, &mut rhs, 1));
    }
}
