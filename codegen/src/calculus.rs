//! Symbolic differentiation on the IR: partial derivatives and total time derivatives.

use std::collections::HashMap;

use crate::ir::{Graph, Id, Leaf, Node};

/// An expression that cannot be differentiated symbolically, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NotDifferentiable(pub String);

/// `∂e/∂leaf`, memoised per call.
pub fn partial(g: &mut Graph, e: Id, leaf: Leaf) -> Result<Id, NotDifferentiable> {
    let mut memo = HashMap::new();
    forward(
        g,
        e,
        &mut |g, l| Ok((l == leaf).then(|| g.constant(1.0))),
        &mut memo,
    )
}

/// The rate of a leaf: its node, `None` when constant in time, an error when not available.
pub type LeafRate<'a> = dyn Fn(&mut Graph, Leaf) -> Result<Option<Id>, NotDifferentiable> + 'a;

/// Total time derivative `de/dt` given the rate of each leaf that varies in time.
///
/// `rate(leaf)` returns the node that is the leaf's time derivative (for a coordinate, its
/// velocity), `None` for a leaf constant in time (parameters, ride deflections), or an error
/// for a leaf whose rate is not available.
pub fn time_derivative(g: &mut Graph, e: Id, rate: &LeafRate<'_>) -> Result<Id, NotDifferentiable> {
    // de/dt = Σ over time-varying leaves of (∂e/∂leaf)·rate(leaf): forward-mode
    // differentiation in which each leaf's tangent is its rate.
    let mut memo = HashMap::new();
    forward(g, e, &mut |g, l| rate(g, l), &mut memo)
}

/// The tangent of each leaf (`None`: zero).
type LeafTangent<'a> = dyn FnMut(&mut Graph, Leaf) -> Result<Option<Id>, NotDifferentiable> + 'a;

/// Forward-mode differentiation of `e` with the given leaf tangents, iterative
/// ([`Graph::post_order`]), so a graph of any depth is safe.
fn forward(
    g: &mut Graph,
    e: Id,
    leaf_tangent: &mut LeafTangent,
    memo: &mut HashMap<Id, Id>,
) -> Result<Id, NotDifferentiable> {
    let zero = g.constant(0.0);
    g.post_order(e, memo, differentiated_children, |g, id, node, memo| {
        tangent(g, id, node, zero, leaf_tangent, memo)
    })
}

/// The children whose tangents a node's tangent needs, in the order they are differentiated
/// (a power's exponent first, to reject a varying one; a choice's condition not at all).
fn differentiated_children(node: Node) -> [Option<Id>; 4] {
    match node {
        Node::Const(_) | Node::Leaf(_) => [None; 4],
        Node::Neg(a) | Node::Powi(a, _) | Node::Unary(_, a) => [Some(a), None, None, None],
        Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => [Some(a), Some(b), None, None],
        Node::Powf(a, b) => [Some(b), Some(a), None, None],
        Node::Select(_, _, t, e) => [Some(t), Some(e), None, None],
    }
}

/// The tangent of node `e` from its children's tangents (in `memo`).
fn tangent(
    g: &mut Graph,
    e: Id,
    node: Node,
    zero: Id,
    leaf_tangent: &mut LeafTangent,
    memo: &HashMap<Id, Id>,
) -> Result<Id, NotDifferentiable> {
    let d = |x: Id| memo[&x];
    Ok(match node {
        Node::Const(_) => zero,
        Node::Leaf(l) => leaf_tangent(g, l)?.unwrap_or(zero),
        Node::Add(a, b) => g.add(d(a), d(b)),
        Node::Mul(a, b) => {
            let t1 = g.mul(d(a), b);
            let t2 = g.mul(a, d(b));
            g.add(t1, t2)
        }
        Node::Neg(a) => g.neg(d(a)),
        Node::Div(a, b) if g.as_const(a) == Some(1.0) => {
            // (1/b)' = -(1/b)²·b'
            let e2 = g.powi(e, 2);
            let t = g.mul(e2, d(b));
            g.neg(t)
        }
        Node::Div(a, b) => {
            // (a/b)' = a'/b - (a/b)·b'/b
            let t1 = g.div(d(a), b);
            let q = g.mul(e, d(b));
            let t2 = g.div(q, b);
            g.sub(t1, t2)
        }
        Node::Powi(a, n) => {
            let nn = g.constant(n as f64);
            let p = g.powi(a, n - 1);
            let f = g.mul(nn, p);
            g.mul(f, d(a))
        }
        Node::Powf(a, b) => {
            if g.as_const(d(b)) != Some(0.0) {
                return Err(NotDifferentiable("a power whose exponent varies".into()));
            }
            // (a^b)' = b·a^(b-1)·a', well defined at a = 0 for b > 1.
            let one = g.constant(1.0);
            let bm1 = g.sub(b, one);
            let p = g.powf(a, bm1);
            let f = g.mul(b, p);
            g.mul(f, d(a))
        }
        Node::Unary(f, a) => {
            let da = d(a);
            if g.as_const(da) == Some(0.0) {
                zero
            } else {
                f.chain(g, a, e, da)
            }
        }
        Node::Select(a, b, t, el) => g.select_gt(a, b, d(t), d(el)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::eval;
    use crate::ir::Unary;

    fn fd_check(build: impl Fn(&mut Graph, Id) -> Id, x0: f64) {
        let mut g = Graph::new();
        let x = g.leaf(Leaf::Coord(0));
        let e = build(&mut g, x);
        let de = partial(&mut g, e, Leaf::Coord(0)).unwrap();
        let at = |v: f64| {
            move |l: Leaf| match l {
                Leaf::Coord(0) => v,
                _ => f64::NAN,
            }
        };
        let h = 1e-6;
        let fd = (eval(&g, e, &at(x0 + h)) - eval(&g, e, &at(x0 - h))) / (2.0 * h);
        let an = eval(&g, de, &at(x0));
        assert!((fd - an).abs() < 1e-6 * (1.0 + an.abs()), "fd {fd} vs {an}");
    }

    #[test]
    fn derivatives_match_finite_differences() {
        fd_check(
            |g, x| {
                let s = g.sin(x);
                g.mul(s, x)
            },
            0.7,
        );
        fd_check(
            |g, x| {
                let c = g.constant(3.0);
                let d = g.add(x, c);
                g.div(x, d)
            },
            0.4,
        );
        fd_check(|g, x| g.unary(Unary::Asin, x), 0.3);
        fd_check(
            |g, x| {
                let b = g.constant(1.8);
                let a = g.unary(Unary::Abs, x);
                let p = g.powf(a, b);
                let s = g.unary(Unary::Sign, x);
                g.mul(p, s)
            },
            -0.6,
        );
        fd_check(
            |g, x| {
                let z = g.constant(0.0);
                let k = g.constant(5.0);
                let kx = g.mul(k, x);
                g.max(kx, z)
            },
            0.2,
        );
        fd_check(|g, x| g.unary(Unary::Sqrt, x), 2.0);
        fd_check(|g, x| g.unary(Unary::Tan, x), 0.5);
    }

    #[test]
    fn deep_graphs_do_not_overflow_the_stack() {
        // A chain 600 000 nodes deep, differentiated on a small thread.
        let handle = std::thread::Builder::new()
            .stack_size(256 << 10)
            .spawn(|| {
                let mut g = Graph::new();
                let e = crate::ir::deep_chain(&mut g, 300_000);
                let de = partial(&mut g, e, Leaf::Coord(0)).unwrap();
                eval(&g, de, &|_| 0.0)
            })
            .unwrap();
        assert!(handle.join().unwrap().is_finite());
    }

    #[test]
    fn time_derivative_uses_rates() {
        let mut g = Graph::new();
        let q = g.leaf(Leaf::Coord(0));
        let e = g.sin(q);
        let de = time_derivative(&mut g, e, &|g, l| {
            Ok(match l {
                Leaf::Coord(k) => Some(g.leaf(Leaf::Vel(k))),
                _ => None,
            })
        })
        .unwrap();
        let v = eval(&g, de, &|l| match l {
            Leaf::Coord(_) => 0.0,
            Leaf::Vel(_) => 2.0,
            _ => f64::NAN,
        });
        assert_eq!(v, 2.0);
    }
}
