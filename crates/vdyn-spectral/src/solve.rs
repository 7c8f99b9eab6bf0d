//! Small dense complex systems: the low-rank corrections of the statistically linearised
//! columns, one `k × k` system per frequency.

use vdyn_analysis::Complex;

/// Solves `m·x = b` for the `k × k` matrix `m` (row-major, overwritten by its factors) and
/// every column of `b` (`k × cols`, row-major, overwritten by `x`): Gaussian elimination
/// with partial pivoting. Returns `false` when a pivot is zero.
pub fn lu_solve(m: &mut [Complex<f64>], k: usize, b: &mut [Complex<f64>], cols: usize) -> bool {
    let (m, b) = (&mut m[..k * k], &mut b[..k * cols]);
    for j in 0..k {
        let mut p = j;
        let mut best = m[j * k + j].norm_sqr();
        for i in j + 1..k {
            let v = m[i * k + j].norm_sqr();
            if v > best {
                (p, best) = (i, v);
            }
        }
        if best == 0.0 || best.is_nan() {
            return false;
        }
        if p != j {
            let (top, bottom) = m.split_at_mut(p * k);
            top[j * k..(j + 1) * k].swap_with_slice(&mut bottom[..k]);
            let (top, bottom) = b.split_at_mut(p * cols);
            top[j * cols..(j + 1) * cols].swap_with_slice(&mut bottom[..cols]);
        }
        let inv = m[j * k + j].inv();
        let (top, rest) = m.split_at_mut((j + 1) * k);
        let pivot_row = &top[j * k + j + 1..(j + 1) * k];
        let (btop, brest) = b.split_at_mut((j + 1) * cols);
        let pivot_rhs = &btop[j * cols..];
        for (row, rhs) in rest.chunks_exact_mut(k).zip(brest.chunks_exact_mut(cols)) {
            let l = row[j] * inv;
            if l == Complex::new(0.0, 0.0) {
                continue;
            }
            for (x, u) in row[j + 1..].iter_mut().zip(pivot_row) {
                *x -= l * u;
            }
            for (x, u) in rhs.iter_mut().zip(pivot_rhs) {
                *x -= l * u;
            }
        }
    }
    for i in (0..k).rev() {
        let inv = m[i * k + i].inv();
        let (top, below) = b.split_at_mut((i + 1) * cols);
        let row = &m[i * k + i + 1..(i + 1) * k];
        let x = &mut top[i * cols..];
        for (l, u) in row.iter().enumerate() {
            let solved = &below[l * cols..(l + 1) * cols];
            for (x, s) in x.iter_mut().zip(solved) {
                *x -= u * s;
            }
        }
        x.iter_mut().for_each(|x| *x *= inv);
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
