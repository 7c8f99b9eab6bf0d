//! Rewrites of kernel roots that make them cheaper to evaluate without changing what they
//! compute beyond rounding.
//!
//! - **Reciprocals.** A division by a parameter-only value `a / b` becomes `a · (1/b)`: the
//!   reciprocal is parameter-only, so it is hoisted into the cache, and a multiplication
//!   costs a fraction of a division (16 cycles for 8 lanes of `vdivpd` against 4 for
//!   `vmulpd` on AVX-512). Divisions by state-dependent values (the solve's pivots of a
//!   configuration-dependent mass matrix) stay.
//! - **Negated roots.** A root `-(x·p)` (or `-(x·p + y)`) with a parameter-only factor `p`,
//!   used by no other node, becomes `x·(-p)` (or `x·(-p) - y`): the negation moves into the
//!   cache (the same value to the bit).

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

/// `roots` with every root `-(x·p)` or `-(x·p + y)` that no other node of theirs uses, `p`
/// parameter-only, as `x·(-p)` or `x·(-p) - y`; a name hint moves with the root.
pub fn negated_roots(g: &mut Graph, roots: &[Id], hints: &mut HashMap<Id, String>) -> Vec<Id> {
    let mut seen = HashSet::new();
    let mut inner = HashSet::new();
    let mut stack = roots.to_vec();
    while let Some(id) = stack.pop() {
        if seen.insert(id) {
            inner.extend(g.children(id));
            stack.extend(g.children(id));
        }
    }
    roots
        .iter()
        .map(|&r| {
            let Node::Neg(m) = g.node(r) else { return r };
            if inner.contains(&r) {
                return r;
            }
            // -(x·p) is x·(-p); -(x·p + y) is x·(-p) - y.
            let (product, rest) = match g.node(m) {
                Node::Mul(..) => (m, None),
                Node::Add(a, b) if is_scaled(g, a) => (a, Some(b)),
                Node::Add(a, b) if is_scaled(g, b) => (b, Some(a)),
                _ => return r,
            };
            let Some(scaled) = negated_product(g, product) else {
                return r;
            };
            let new = match rest {
                Some(y) => g.sub(scaled, y),
                None => scaled,
            };
            if let Some(h) = hints.get(&r).cloned() {
                hints.entry(new).or_insert(h);
            }
            new
        })
        .collect()
}

/// True for a product `x·p` of a varying `x` and a parameter-only `p`.
fn is_scaled(g: &Graph, m: Id) -> bool {
    match g.node(m) {
        Node::Mul(a, b) => {
            let (da, db) = (g.deps(a).params_only(), g.deps(b).params_only());
            da != db
        }
        _ => false,
    }
}

/// `x·(-p)` for a product `x·p` of a varying `x` and a parameter-only `p`.
fn negated_product(g: &mut Graph, m: Id) -> Option<Id> {
    if !is_scaled(g, m) {
        return None;
    }
    let Node::Mul(a, b) = g.node(m) else {
        return None;
    };
    let (x, p) = if g.deps(b).params_only() {
        (a, b)
    } else {
        (b, a)
    };
    let np = g.neg(p);
    Some(g.scaled(x, np))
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

    #[test]
    fn a_negated_root_product_takes_the_negated_parameter() {
        let mut g = Graph::new();
        let (p, q) = (g.leaf(Leaf::Param(0)), g.leaf(Leaf::Coord(0)));
        let qp = g.mul(q, p);
        let root = g.neg(qp);
        let s = g.sin(q);
        let sp = g.mul(s, p);
        let used = g.neg(sp);
        let other = g.add(used, q);
        let r = negated_roots(&mut g, &[root, used, other], &mut HashMap::new());
        let np = g.neg(p);
        assert!(matches!(g.node(r[0]), Node::Mul(a, b) if (a, b) == (q, np) || (a, b) == (np, q)));
        // A negation another root uses stays.
        assert_eq!(r[1], used);
        let leaf = |l: Leaf| match l {
            Leaf::Param(_) => 3.0,
            _ => 0.7,
        };
        assert_eq!(eval(&g, r[0], &leaf), -(0.7 * 3.0));
        // -(q·p + sin q) is q·(-p) - sin q.
        let sum = g.add(qp, s);
        let root = g.neg(sum);
        let r = negated_roots(&mut g, &[root], &mut HashMap::new());
        let scaled = g.scaled(q, np);
        assert_eq!(r[0], g.sub(scaled, s));
    }
}
