//! Rewrites of kernel roots that make them cheaper to evaluate without changing what they
//! compute beyond rounding.
//!
//! - **Reciprocals.** A division by a parameter-only value `a / b` becomes `a · (1/b)`: the
//!   reciprocal is parameter-only, so it is hoisted into the cache, and a multiplication
//!   costs a fraction of a division (16 cycles for 8 lanes of `vdivpd` against 4 for
//!   `vmulpd` on AVX-512). Divisions by state-dependent values (the solve's pivots of a
//!   configuration-dependent mass matrix) stay.

use std::collections::{HashMap, HashSet};

use crate::ir::{Graph, Id, Node};

/// Rewrite `roots`, returning the new roots (nodes not rewritten keep their ids); a name
/// hint moves to the node that replaces its node.
pub fn reciprocals(g: &mut Graph, roots: &[Id], hints: &mut HashMap<Id, String>) -> Vec<Id> {
    // Ids are a topological order: rebuild reachable nodes in ascending order.
    let mut seen = HashSet::new();
    let mut stack = roots.to_vec();
    while let Some(id) = stack.pop() {
        if seen.insert(id) {
            stack.extend(g.children(id));
        }
    }
    let mut order: Vec<Id> = seen.into_iter().collect();
    order.sort();
    let mut map: HashMap<Id, Id> = HashMap::with_capacity(order.len());
    let one = g.constant(1.0);
    for id in order {
        let m = |x: Id| map.get(&x).copied().unwrap_or(x);
        let new = match g.node(id) {
            Node::Const(_) | Node::Leaf(_) => id,
            Node::Div(a, b) => {
                let (a, b) = (m(a), m(b));
                let hoistable = g.deps(b).params_only() && g.as_const(b).is_none();
                if hoistable && !g.deps(a).params_only() && g.as_const(a) != Some(1.0) {
                    let inv = g.div(one, b);
                    g.mul(a, inv)
                } else {
                    g.div(a, b)
                }
            }
            Node::Add(a, b) => {
                let (a, b) = (m(a), m(b));
                g.add(a, b)
            }
            Node::Mul(a, b) => {
                let (a, b) = (m(a), m(b));
                g.mul(a, b)
            }
            Node::Powf(a, b) => {
                let (a, b) = (m(a), m(b));
                g.powf(a, b)
            }
            Node::Neg(a) => {
                let a = m(a);
                g.neg(a)
            }
            Node::Powi(a, n) => {
                let a = m(a);
                g.powi(a, n)
            }
            Node::Unary(f, a) => {
                let a = m(a);
                g.unary(f, a)
            }
            Node::Select(a, b, t, e) => {
                let (a, b, t, e) = (m(a), m(b), m(t), m(e));
                g.select_gt(a, b, t, e)
            }
        };
        if new != id {
            if let Some(h) = hints.get(&id).cloned() {
                hints.entry(new).or_insert(h);
            }
        }
        map.insert(id, new);
    }
    roots
        .iter()
        .map(|r| map.get(r).copied().unwrap_or(*r))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::eval;
    use crate::ir::Leaf;

    #[test]
    fn divisions_by_parameters_become_products_with_reciprocals() {
        let mut g = Graph::new();
        let (p, q) = (g.leaf(Leaf::Param(0)), g.leaf(Leaf::Coord(0)));
        let d = g.div(q, p);
        let s = g.sin(d);
        let by_state = g.div(p, q);
        let r = reciprocals(&mut g, &[s, by_state], &mut HashMap::new());
        assert!(matches!(g.node(r[1]), Node::Div(..)));
        let Node::Unary(_, arg) = g.node(r[0]) else {
            panic!("sin expected")
        };
        assert!(matches!(g.node(arg), Node::Mul(..)));
        let leaf = |l: Leaf| match l {
            Leaf::Param(_) => 3.0,
            _ => 0.7,
        };
        assert!((eval(&g, r[0], &leaf) - (0.7f64 / 3.0).sin()).abs() < 1e-15);
    }
}
