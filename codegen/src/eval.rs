//! Numeric evaluation of IR nodes: used for build-time checks and to test the generator.

use std::collections::HashMap;

use crate::ir::{Graph, Id, Leaf, Node};

/// Value of `root` with leaves valued by `leaf`.
pub fn eval(g: &Graph, root: Id, leaf: &dyn Fn(Leaf) -> f64) -> f64 {
    let mut memo = HashMap::new();
    eval_memo(g, root, leaf, &mut memo)
}

/// Value of `root`, sharing a memo across calls with the same leaf values.
pub fn eval_memo(
    g: &Graph,
    root: Id,
    leaf: &dyn Fn(Leaf) -> f64,
    memo: &mut HashMap<Id, f64>,
) -> f64 {
    // Iterative post-order to stay safe on deep graphs.
    let mut stack = vec![(root, false)];
    while let Some((id, expanded)) = stack.pop() {
        if memo.contains_key(&id) {
            continue;
        }
        if !expanded {
            stack.push((id, true));
            for c in g.children(id) {
                if !memo.contains_key(&c) {
                    stack.push((c, false));
                }
            }
            continue;
        }
        let v = |x: Id| memo[&x];
        let value = match g.node(id) {
            Node::Const(bits) => f64::from_bits(bits),
            Node::Leaf(l) => leaf(l),
            Node::Add(a, b) => v(a) + v(b),
            Node::Mul(a, b) => v(a) * v(b),
            Node::Neg(a) => -v(a),
            Node::Div(a, b) => v(a) / v(b),
            Node::Powi(a, n) => v(a).powi(n),
            Node::Powf(a, b) => v(a).powf(v(b)),
            Node::Unary(f, a) => f.apply(v(a)),
            Node::Select(a, b, t, e) => {
                if v(a) > v(b) {
                    v(t)
                } else {
                    v(e)
                }
            }
        };
        memo.insert(id, value);
    }
    memo[&root]
}
