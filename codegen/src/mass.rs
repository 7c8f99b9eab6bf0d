//! Symbolic sparse LDLᵀ solve of `M·q̈ = rhs`, emitted as straight-line code.
//!
//! The mass matrix's sparsity is known when the kernel is generated: bodies with their own
//! coordinates give diagonal entries, joints couple a few coordinates (a pin couples the
//! tractor's heave and pitch with the semi-trailer's pitch, a walking beam the two axles it
//! spans). Elimination runs over the IR, where products with a structural zero vanish at
//! construction, so the emitted solve touches only the non-zeros and their fill-in. The
//! reciprocal pivots `1/D_j` are parameter-only wherever the block is constant and are then
//! hoisted out of the kernel with the rest of the parameter-only work. Every sum of products
//! adds the terms with a shared factor before one product ([`Graph::signed_dot`]), exact in
//! real arithmetic.

use std::cmp::Reverse;
use std::collections::BTreeSet;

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

/// The accelerations `q̈ = M⁻¹·rhs` of a symmetric `n × n` mass matrix given row-major, and
/// the pivots `D` by coordinate: factored and solved in the elimination [`order`].
pub fn accelerations(g: &mut Graph, m: &[Id], rhs: &[Id], n: usize) -> (Vec<Id>, Vec<Id>) {
    let perm = order(g, m, n);
    let pm: Vec<Id> = (0..n * n)
        .map(|i| m[perm[i / n] * n + perm[i % n]])
        .collect();
    let prhs: Vec<Id> = perm.iter().map(|&k| rhs[k]).collect();
    let f = factor(g, &pm, n);
    let x = solve(g, &f, &prhs);
    let (mut accel, mut pivots) = (x.clone(), f.d.clone());
    for (i, &k) in perm.iter().enumerate() {
        accel[k] = x[i];
        pivots[k] = f.d[i];
    }
    (accel, pivots)
}

/// The elimination order: minimum degree on the matrix's structural nonzeros (a coordinate
/// coupled to the fewest others first, counting the couplings its elimination adds), so that
/// a star's leaves (an equalizer's rockers on the semi-trailer's pitch) go before its hub
/// and make no fill; ties by the costliest diagonal entry first, then by index (measured:
/// fewer operations in every shipped model than the coordinates' order).
pub fn order(g: &Graph, m: &[Id], n: usize) -> Vec<usize> {
    let mut adj: Vec<BTreeSet<usize>> = (0..n)
        .map(|i| {
            (0..n)
                .filter(|&j| j != i && g.as_const(m[i * n + j]) != Some(0.0))
                .collect()
        })
        .collect();
    let cost: Vec<usize> = (0..n).map(|k| g.reachable(&[m[k * n + k]]).len()).collect();
    let mut left: Vec<usize> = (0..n).collect();
    let mut order = Vec::with_capacity(n);
    while let Some(&next) = left
        .iter()
        .min_by_key(|&&k| (adj[k].len(), Reverse(cost[k]), k))
    {
        left.retain(|&k| k != next);
        let neighbours: Vec<usize> = adj[next].iter().copied().collect();
        for &a in &neighbours {
            adj[a].remove(&next);
            adj[a].extend(neighbours.iter().copied().filter(|&b| b != a));
        }
        order.push(next);
    }
    order
}

/// Factor a symmetric `n × n` mass matrix given row-major, by columns with the unscaled
/// column `U_ij = L_ij·D_j` kept: `D_j = M_jj - Σ_k L_jk·U_jk`, `U_ij = M_ij - Σ_k L_ik·U_jk`,
/// `L_ij = U_ij/D_j` (one product per term instead of two; exact in real arithmetic).
pub fn factor(g: &mut Graph, m: &[Id], n: usize) -> Ldl {
    let zero = g.constant(0.0);
    let one = g.constant(1.0);
    let mut l = vec![zero; n * n];
    let mut u = vec![zero; n * n];
    let mut d = vec![zero; n];
    let mut d_inv = vec![zero; n];
    // `Σ_k L_ik·U_jk` over the nonzero products, as subtracted terms.
    let terms = |g: &Graph, l: &[Id], u: &[Id], i: usize, j: usize| -> Vec<(bool, Id, Id)> {
        (0..j)
            .map(|k| (true, l[i * n + k], u[j * n + k]))
            .filter(|&(_, a, b)| g.as_const(a) != Some(0.0) && g.as_const(b) != Some(0.0))
            .collect()
    };
    for j in 0..n {
        let t = terms(g, &l, &u, j, j);
        d[j] = minus(g, m[j * n + j], t);
        d_inv[j] = g.div(one, d[j]);
        for i in j + 1..n {
            let t = terms(g, &l, &u, i, j);
            u[i * n + j] = minus(g, m[i * n + j], t);
            l[i * n + j] = g.mul(u[i * n + j], d_inv[j]);
        }
    }
    Ldl { n, l, d, d_inv }
}

/// `a + Σ ±p·f` with the products summed by shared factors ([`Graph::signed_dot`]); `a`
/// itself when there are none.
fn minus(g: &mut Graph, a: Id, terms: Vec<(bool, Id, Id)>) -> Id {
    if terms.is_empty() {
        return a;
    }
    let one = g.constant(1.0);
    g.signed_dot(std::iter::once((false, one, a)).chain(terms))
}

/// Solve `L·D·Lᵀ·x = b` symbolically.
pub fn solve(g: &mut Graph, f: &Ldl, b: &[Id]) -> Vec<Id> {
    let n = f.n;
    let mut y = b.to_vec();
    for i in 0..n {
        // y_i = b_i - Σ_k L_ik·y_k
        let terms: Vec<(bool, Id, Id)> = (0..i)
            .map(|k| (true, f.l[i * n + k], y[k]))
            .filter(|t| g.as_const(t.1) != Some(0.0))
            .collect();
        y[i] = minus(g, y[i], terms);
    }
    let mut x: Vec<Id> = (0..n).map(|i| g.mul(y[i], f.d_inv[i])).collect();
    for i in (0..n).rev() {
        // x_i = y_i/D_i - Σ_k L_ki·x_k
        let terms: Vec<(bool, Id, Id)> = (i + 1..n)
            .map(|k| (true, f.l[k * n + i], x[k]))
            .filter(|t| g.as_const(t.1) != Some(0.0))
            .collect();
        x[i] = minus(g, x[i], terms);
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::eval;
    use crate::ir::Leaf;

    #[test]
    fn a_star_is_eliminated_leaves_first_and_solved_in_coordinate_order() {
        let mut g = Graph::new();
        let p = |g: &mut Graph, i| g.leaf(Leaf::Param(i));
        let zero = g.constant(0.0);
        // A hub (0) coupled to three leaves: not eliminated while two leaves remain (no fill).
        let (h, a, b, c, k) = (
            p(&mut g, 0),
            p(&mut g, 1),
            p(&mut g, 2),
            p(&mut g, 3),
            p(&mut g, 4),
        );
        let m = vec![
            h, k, k, k, k, a, zero, zero, k, zero, b, zero, k, zero, zero, c,
        ];
        let o = order(&g, &m, 4);
        assert!(o[0] != 0 && o[1] != 0, "{o:?}");
        let rhs: Vec<Id> = (0..4).map(|i| g.leaf(Leaf::Coord(i))).collect();
        let (x, pivots) = accelerations(&mut g, &m, &rhs, 4);
        let vals = [10.0, 3.0, 4.0, 5.0, 1.0];
        let r = [1.0, -2.0, 0.5, 3.0];
        let leaf = |l: Leaf| match l {
            Leaf::Param(i) => vals[i as usize],
            Leaf::Coord(i) => r[i as usize],
            _ => f64::NAN,
        };
        let xs: Vec<f64> = x.iter().map(|&id| eval(&g, id, &leaf)).collect();
        let mm = [
            [10.0, 1.0, 1.0, 1.0],
            [1.0, 3.0, 0.0, 0.0],
            [1.0, 0.0, 4.0, 0.0],
            [1.0, 0.0, 0.0, 5.0],
        ];
        for i in 0..4 {
            let back: f64 = (0..4).map(|j| mm[i][j] * xs[j]).sum();
            assert!((back - r[i]).abs() < 1e-14);
        }
        // The leaves' pivots are their own diagonal entries.
        assert_eq!(eval(&g, pivots[2], &leaf), 4.0);
    }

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
