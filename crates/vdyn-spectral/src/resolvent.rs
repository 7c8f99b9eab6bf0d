//! The resolvent `(iω·I − A)⁻¹` of a real matrix for many frequencies, from one complex
//! Schur decomposition `A = Q·T·Qᴴ` (the real Schur form's, its 2×2 blocks triangularised): in the eigenvector basis (`T = Y·Λ·Y⁻¹`) a frequency
//! costs `n` divisions; when the eigenvectors are ill-conditioned (a defective or nearly
//! defective `A`) the triangular `T` is kept and a frequency is one back-substitution.

use nalgebra::DMatrix;
use vdyn_analysis::Complex;

/// Largest condition number `‖Y‖_F·‖Y⁻¹‖_F` of the unit eigenvectors for the modal basis:
/// rounding then costs at most about `1e6·ε ≈ 2e-10` relative.
pub const MODAL_CONDITION: f64 = 1e6;

/// `A = V·T·W` with `W = V⁻¹`: `T` diagonal (the modal basis) or upper triangular (the
/// Schur basis: `V` a unitary matrix with its rows scaled by the balancing).
#[derive(Clone, Debug)]
pub struct Resolvent {
    n: usize,
    /// From the basis to the states.
    v: DMatrix<Complex<f64>>,
    /// From the states to the basis.
    w: DMatrix<Complex<f64>>,
    /// The eigenvalues, `T`'s diagonal.
    lambda: Vec<Complex<f64>>,
    /// `T`'s strictly upper part row-major, when the basis is not modal.
    upper: Option<Vec<Complex<f64>>>,
}

impl Resolvent {
    /// The resolvent of `a` (square); `None` when the Schur iteration does not converge or
    /// `a` is not finite.
    pub fn new(a: &DMatrix<f64>) -> Option<Resolvent> {
        let n = a.nrows();
        if a.iter().any(|x| !x.is_finite()) {
            return None;
        }
        // A = D·B·D⁻¹ with B balanced: B = U·T·Uᴴ.
        let (b, d) = balanced(a);
        let (u, t) = complex_schur(&b)?;
        let lambda: Vec<Complex<f64>> = (0..n).map(|i| t[(i, i)]).collect();
        let scale_rows = |mut m: DMatrix<Complex<f64>>| {
            for (i, &di) in d.iter().enumerate() {
                m.row_mut(i).scale_mut(di);
            }
            m
        };
        let unscale_columns = |mut m: DMatrix<Complex<f64>>| {
            for (j, &dj) in d.iter().enumerate() {
                m.column_mut(j).unscale_mut(dj);
            }
            m
        };
        if let Some((y, yi)) = eigenvectors(&t) {
            return Some(Resolvent {
                n,
                v: scale_rows(&u * y),
                w: unscale_columns(yi * u.adjoint()),
                lambda,
                upper: None,
            });
        }
        let mut upper = vec![Complex::new(0.0, 0.0); n * n];
        for i in 0..n {
            for j in i + 1..n {
                upper[i * n + j] = t[(i, j)];
            }
        }
        Some(Resolvent {
            n,
            w: unscale_columns(u.adjoint()),
            v: scale_rows(u),
            lambda,
            upper: Some(upper),
        })
    }

    /// Size of the matrix.
    pub fn size(&self) -> usize {
        self.n
    }

    /// Whether the basis is the eigenvectors (else the Schur vectors).
    pub fn is_modal(&self) -> bool {
        self.upper.is_none()
    }

    /// From the basis to the states (`n × n`).
    pub fn to_states(&self) -> &DMatrix<Complex<f64>> {
        &self.v
    }

    /// From the states to the basis (`n × n`).
    pub fn to_basis(&self) -> &DMatrix<Complex<f64>> {
        &self.w
    }

    /// The eigenvalues of the matrix.
    pub fn eigenvalues(&self) -> &[Complex<f64>] {
        &self.lambda
    }

    /// `x ← (iω·I − T)⁻¹·x` for the `cols` columns of `x` (`n × cols`, row-major) in the
    /// basis; `false` when `iω` is an eigenvalue.
    pub fn solve(&self, omega: f64, x: &mut [Complex<f64>], cols: usize) -> bool {
        let iw = Complex::new(0.0, omega);
        let n = self.n;
        for i in (0..n).rev() {
            let d = iw - self.lambda[i];
            if d.norm_sqr() == 0.0 {
                return false;
            }
            let inv = d.inv();
            let (head, tail) = x.split_at_mut((i + 1) * cols);
            let row = &mut head[i * cols..];
            if let Some(u) = &self.upper {
                for l in i + 1..n {
                    let t = u[i * n + l];
                    if t != Complex::new(0.0, 0.0) {
                        let below = &tail[(l - i - 1) * cols..(l - i) * cols];
                        for (r, b) in row.iter_mut().zip(below) {
                            *r += t * b;
                        }
                    }
                }
            }
            row.iter_mut().for_each(|r| *r *= inv);
        }
        true
    }
}

/// `a` balanced (Parlett–Reinsch, as LAPACK's `gebal` without permutations): `B = D⁻¹·A·D`
/// with `D` diagonal powers of 2 (exact), each state's off-diagonal row and column sums
/// brought within a factor 2 of each other. Returns `B` and `D`'s diagonal. The Schur
/// iteration converges on the balanced matrix where it may not on a badly scaled one (the
/// 4-axle air vehicle's).
fn balanced(a: &DMatrix<f64>) -> (DMatrix<f64>, Vec<f64>) {
    let n = a.nrows();
    let mut b = a.clone();
    let mut d = vec![1.0; n];
    for _ in 0..100 {
        let mut done = true;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&j| j != i).map(|j| b[(j, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&j| j != i).map(|j| b[(i, j)].abs()).sum();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let (mut cc, mut rr, mut f) = (c, r, 1.0);
            while cc < rr / 2.0 {
                (cc, rr, f) = (cc * 2.0, rr / 2.0, f * 2.0);
            }
            while cc >= rr * 2.0 {
                (cc, rr, f) = (cc / 2.0, rr * 2.0, f / 2.0);
            }
            if cc + rr < 0.95 * (c + r) {
                done = false;
                d[i] *= f;
                b.column_mut(i).scale_mut(f);
                b.row_mut(i).unscale_mut(f);
            }
        }
        if done {
            break;
        }
    }
    (b, d)
}

/// The complex Schur form `A = U·T·Uᴴ` (`T` upper triangular) of real `a` from its real
/// Schur form (nalgebra's, 10 000 iterations at most), each 2×2 block of a complex pair
/// triangularised by a unitary rotation (MATLAB's `rsf2csf`); `None` when the real iteration
/// does not converge.
#[allow(clippy::type_complexity)]
fn complex_schur(a: &DMatrix<f64>) -> Option<(DMatrix<Complex<f64>>, DMatrix<Complex<f64>>)> {
    let n = a.nrows();
    let (q, t) = a.clone().try_schur(1e-14, 10_000)?.unpack();
    let c = |x: f64| Complex::new(x, 0.0);
    let (mut u, mut t) = (q.map(c), t.map(c));
    for m in (1..n).rev() {
        let sub = t[(m, m - 1)];
        if sub == c(0.0) {
            continue;
        }
        // An eigenvalue of the block, less its last diagonal entry.
        let (a11, a12, a22) = (t[(m - 1, m - 1)], t[(m - 1, m)], t[(m, m)]);
        let half = (a11 - a22) * 0.5;
        let mu = half + (half * half + a12 * sub).sqrt();
        let r = (mu.norm_sqr() + sub.norm_sqr()).sqrt();
        let (cs, sn) = (mu / r, sub / r);
        // G = [c̄ s; −s c] on rows m−1, m; then Gᴴ on columns m−1, m of T and U.
        for j in m - 1..n {
            let (x, y) = (t[(m - 1, j)], t[(m, j)]);
            t[(m - 1, j)] = cs.conj() * x + sn.conj() * y;
            t[(m, j)] = -sn * x + cs * y;
        }
        let rotate = |mat: &mut DMatrix<Complex<f64>>, rows: usize| {
            for i in 0..rows {
                let (x, y) = (mat[(i, m - 1)], mat[(i, m)]);
                mat[(i, m - 1)] = x * cs + y * sn;
                mat[(i, m)] = -x * sn.conj() + y * cs.conj();
            }
        };
        rotate(&mut t, m + 1);
        rotate(&mut u, n);
        t[(m, m - 1)] = c(0.0);
    }
    Some((u, t))
}

/// The unit eigenvectors `Y` of upper triangular `t` and `Y⁻¹` (upper triangular both), or
/// `None` when their condition number exceeds [`MODAL_CONDITION`]. Back-substitution as
/// LAPACK's `ztrevc`: a difference of eigenvalues below `ε·‖T‖` is taken as `ε·‖T‖`.
#[allow(clippy::type_complexity)]
fn eigenvectors(
    t: &DMatrix<Complex<f64>>,
) -> Option<(DMatrix<Complex<f64>>, DMatrix<Complex<f64>>)> {
    let n = t.nrows();
    let zero = Complex::new(0.0, 0.0);
    let norm = t.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let small = f64::EPSILON * norm.max(f64::MIN_POSITIVE);
    let mut y = DMatrix::from_element(n, n, zero);
    for j in 0..n {
        y[(j, j)] = Complex::new(1.0, 0.0);
        for i in (0..j).rev() {
            let mut s = zero;
            for l in i + 1..=j {
                s += t[(i, l)] * y[(l, j)];
            }
            let mut d = t[(i, i)] - t[(j, j)];
            if d.norm() < small {
                d = Complex::new(small, 0.0);
            }
            y[(i, j)] = -s / d;
        }
        let len = y.column(j).norm();
        if !len.is_finite() {
            return None;
        }
        y.column_mut(j).unscale_mut(len);
    }
    // Y⁻¹ by back-substitution, column by column (upper triangular).
    let mut yi = DMatrix::from_element(n, n, zero);
    for j in 0..n {
        for i in (0..=j).rev() {
            let mut s = if i == j { Complex::new(1.0, 0.0) } else { zero };
            for l in i + 1..=j {
                s -= y[(i, l)] * yi[(l, j)];
            }
            yi[(i, j)] = s / y[(i, i)];
        }
    }
    let condition = y.norm() * yi.norm();
    (condition.is_finite() && condition <= MODAL_CONDITION).then_some((y, yi))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(iω·I − A)⁻¹·b` through the resolvent, in the states.
    fn apply(r: &Resolvent, omega: f64, b: &[f64]) -> Vec<Complex<f64>> {
        let n = r.size();
        let mut x: Vec<Complex<f64>> = (0..n)
            .map(|i| (0..n).map(|k| r.to_basis()[(i, k)] * b[k]).sum())
            .collect();
        assert!(r.solve(omega, &mut x, 1));
        (0..n)
            .map(|i| (0..n).map(|k| r.to_states()[(i, k)] * x[k]).sum())
            .collect()
    }

    /// The largest `|(iω·I − A)·x − b|` over `|b|`.
    fn residual(a: &DMatrix<f64>, omega: f64, x: &[Complex<f64>], b: &[f64]) -> f64 {
        let n = a.nrows();
        let worst = (0..n)
            .map(|i| {
                let ax: Complex<f64> = (0..n).map(|k| a[(i, k)] * x[k]).sum();
                (Complex::new(0.0, omega) * x[i] - ax - b[i]).norm()
            })
            .fold(0.0, f64::max);
        worst / b.iter().map(|v| v.abs()).fold(0.0, f64::max)
    }

    #[test]
    fn modal_basis_solves_a_damped_system() {
        // Two coupled oscillators (a quarter car's shape) as [q, q̇].
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                0.0, 0.0, 1.0, 0.0, //
                0.0, 0.0, 0.0, 1.0, //
                -40.0, 40.0, -2.0, 2.0, //
                400.0, -4400.0, 20.0, -25.0,
            ],
        );
        let r = Resolvent::new(&a).unwrap();
        assert!(r.is_modal());
        let b = [0.0, 0.0, 0.3, -1.0];
        for omega in [0.0, 1.0, 6.3, 66.0, 400.0] {
            let x = apply(&r, omega, &b);
            assert!(residual(&a, omega, &x, &b) < 1e-12, "ω = {omega}");
        }
    }

    #[test]
    fn complex_schur_form_is_triangular_and_similar() {
        // A real matrix with two complex pairs and a real eigenvalue.
        let a = DMatrix::from_row_slice(
            5,
            5,
            &[
                -1.0, 4.0, 0.3, 0.0, 1.0, //
                -3.0, -0.5, 0.0, 2.0, 0.0, //
                0.2, 0.0, -2.0, 7.0, 0.5, //
                0.0, -1.0, -6.0, -1.5, 0.0, //
                1.0, 0.0, 0.4, 0.0, -3.0,
            ],
        );
        let (u, t) = complex_schur(&a).unwrap();
        for i in 0..5 {
            for j in 0..i {
                assert_eq!(t[(i, j)], Complex::new(0.0, 0.0), "T[{i},{j}]");
            }
        }
        let back = &u * &t * u.adjoint();
        let ac = a.map(|x| Complex::new(x, 0.0));
        assert!((back - &ac).norm() < 1e-13 * ac.norm());
        assert!((u.adjoint() * &u - DMatrix::identity(5, 5)).norm() < 1e-14);
    }

    #[test]
    fn defective_matrix_keeps_the_triangular_basis() {
        // A Jordan block: one eigenvector, no modal basis.
        let a = DMatrix::from_row_slice(3, 3, &[-1.0, 1.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, -1.0]);
        let r = Resolvent::new(&a).unwrap();
        assert!(!r.is_modal());
        let b = [1.0, -2.0, 0.5];
        for omega in [0.0, 0.7, 3.0] {
            let x = apply(&r, omega, &b);
            assert!(residual(&a, omega, &x, &b) < 1e-13, "ω = {omega}");
        }
    }

    #[test]
    fn repeated_eigenvalues_of_decoupled_twins_stay_modal() {
        // Two identical uncoupled oscillators (a vehicle's left and right air columns).
        let mut a = DMatrix::zeros(4, 4);
        for (q, v) in [(0, 2), (1, 3)] {
            a[(q, v)] = 1.0;
            a[(v, q)] = -2000.0;
            a[(v, v)] = -40.0;
        }
        let r = Resolvent::new(&a).unwrap();
        assert!(r.is_modal());
        let b = [0.0, 0.0, 1.0, 0.4];
        let x = apply(&r, 44.0, &b);
        assert!(residual(&a, 44.0, &x, &b) < 1e-12);
    }
}
