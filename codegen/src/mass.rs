//! Symbolic sparse LDLᵀ solve of `M·q̈ = rhs`, emitted as straight-line code.
//!
//! The mass matrix's sparsity is known when the kernel is generated: bodies with their own
//! coordinates give diagonal entries, joints couple a few coordinates (a pin couples the
//! tractor's heave and pitch with the semi-trailer's pitch, a walking beam the two axles it
//! spans). Elimination runs over the IR, where products with a structural zero vanish at
//! construction, so the emitted solve touches only the non-zeros and their fill-in. The
//! reciprocal pivots `1/D_j` are parameter-only wherever the block is constant and are then
//! hoisted out of the kernel with the rest of the parameter-only work.

use crate::ir::{Graph, Id};

/// Factorisation `M = L·D·Lᵀ` as IR: unit lower `L` (row-major, strictly lower part used) and
/// the pivots `D`.
pub struct Ldl {
    /// Size.
    pub n: usize,
    /// `L[i][j]`, `i > j`, row-major `n × n`.
    pub l: Vec<Id>,
    /// Pivots `D_j`.
    pub d: Vec<Id>,
    /// `1 / D_j`.
    pub d_inv: Vec<Id>,
}

/// Factor a symmetric `n × n` mass matrix given row-major.
pub fn factor(g: &mut Graph, m: &[Id], n: usize) -> Ldl {
    let zero = g.constant(0.0);
    let one = g.constant(1.0);
    let mut l = vec![zero; n * n];
    let mut d = vec![zero; n];
    let mut d_inv = vec![zero; n];
    for j in 0..n {
        let mut djj = m[j * n + j];
        for k in 0..j {
            let ljk = l[j * n + k];
            if g.as_const(ljk) == Some(0.0) {
                continue;
            }
            let t = g.powi(ljk, 2);
            let t = g.mul(t, d[k]);
            djj = g.sub(djj, t);
        }
        d[j] = djj;
        d_inv[j] = g.div(one, djj);
        for i in j + 1..n {
            let mut s = m[i * n + j];
            for k in 0..j {
                let (lik, ljk) = (l[i * n + k], l[j * n + k]);
                if g.as_const(lik) == Some(0.0) || g.as_const(ljk) == Some(0.0) {
                    continue;
                }
                let t = g.mul(lik, ljk);
                let t = g.mul(t, d[k]);
                s = g.sub(s, t);
            }
            l[i * n + j] = g.mul(s, d_inv[j]);
        }
    }
    Ldl { n, l, d, d_inv }
}

/// Solve `L·D·Lᵀ·x = b` symbolically.
pub fn solve(g: &mut Graph, f: &Ldl, b: &[Id]) -> Vec<Id> {
    let n = f.n;
    let mut y = b.to_vec();
    for i in 0..n {
        for k in 0..i {
            let lik = f.l[i * n + k];
            if g.as_const(lik) == Some(0.0) {
                continue;
            }
            let t = g.mul(lik, y[k]);
            y[i] = g.sub(y[i], t);
        }
    }
    let mut x: Vec<Id> = (0..n).map(|i| g.mul(y[i], f.d_inv[i])).collect();
    for i in (0..n).rev() {
        for k in i + 1..n {
            let lki = f.l[k * n + i];
            if g.as_const(lki) == Some(0.0) {
                continue;
            }
            let t = g.mul(lki, x[k]);
            x[i] = g.sub(x[i], t);
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::eval;
    use crate::ir::Leaf;

    #[test]
    fn solves_a_coupled_block_and_keeps_diagonal_parts_diagonal() {
        let mut g = Graph::new();
        let p = |g: &mut Graph, i| g.leaf(Leaf::Param(i));
        let zero = g.constant(0.0);
        // M = [[a, c, 0], [c, b, 0], [0, 0, e]]
        let (a, b, c, e) = (p(&mut g, 0), p(&mut g, 1), p(&mut g, 2), p(&mut g, 3));
        let m = vec![a, c, zero, c, b, zero, zero, zero, e];
        let f = factor(&mut g, &m, 3);
        assert_eq!(f.l[2 * 3], zero);
        assert_eq!(f.l[2 * 3 + 1], zero);
        let rhs: Vec<Id> = (0..3).map(|i| g.leaf(Leaf::Coord(i))).collect();
        let x = solve(&mut g, &f, &rhs);
        let vals = [4.0, 3.0, 1.0, 2.0];
        let r = [1.0, -2.0, 0.5];
        let leaf = |l: Leaf| match l {
            Leaf::Param(i) => vals[i as usize],
            Leaf::Coord(i) => r[i as usize],
            _ => f64::NAN,
        };
        let xs: Vec<f64> = x.iter().map(|&id| eval(&g, id, &leaf)).collect();
        let mm = [[4.0, 1.0, 0.0], [1.0, 3.0, 0.0], [0.0, 0.0, 2.0]];
        for i in 0..3 {
            let back: f64 = (0..3).map(|j| mm[i][j] * xs[j]).sum();
            assert!((back - r[i]).abs() < 1e-14);
        }
    }
}
