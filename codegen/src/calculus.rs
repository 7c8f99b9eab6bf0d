//! Symbolic differentiation on the IR: partial derivatives and total time derivatives.

use std::collections::HashMap;

use crate::ir::{Graph, Id, Leaf, Node, Unary};

/// An expression that cannot be differentiated symbolically.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NotDifferentiable(pub &'static str);

/// `∂e/∂leaf`, memoised per call.
pub fn partial(g: &mut Graph, e: Id, leaf: Leaf) -> Result<Id, NotDifferentiable> {
    let mut memo = HashMap::new();
    forward(
        g,
        e,
        &mut |g, l| (l == leaf).then(|| g.constant(1.0)),
        &mut memo,
    )
}

/// Total time derivative `de/dt` given the rate of each leaf that varies in time.
///
/// `rate(leaf)` returns the node that is the leaf's time derivative (for a coordinate, its
/// velocity), or `None` for a leaf constant in time (parameters, ride deflections).
pub fn time_derivative(
    g: &mut Graph,
    e: Id,
    rate: &dyn Fn(&mut Graph, Leaf) -> Option<Id>,
) -> Result<Id, NotDifferentiable> {
    // de/dt = Σ over time-varying leaves of (∂e/∂leaf)·rate(leaf): forward-mode
    // differentiation in which each leaf's tangent is its rate.
    let mut memo = HashMap::new();
    forward(g, e, &mut |g, l| rate(g, l), &mut memo)
}

/// The tangent of each leaf (`None`: zero).
type LeafTangent<'a> = dyn FnMut(&mut Graph, Leaf) -> Option<Id> + 'a;

/// Forward-mode differentiation of `e` with the given leaf tangents.
fn forward(
    g: &mut Graph,
    e: Id,
    leaf_tangent: &mut LeafTangent,
    memo: &mut HashMap<Id, Id>,
) -> Result<Id, NotDifferentiable> {
    if let Some(&r) = memo.get(&e) {
        return Ok(r);
    }
    let zero = g.constant(0.0);
    let r = match g.node(e) {
        Node::Const(_) => zero,
        Node::Leaf(l) => leaf_tangent(g, l).unwrap_or(zero),
        Node::Add(a, b) => {
            let da = forward(g, a, leaf_tangent, memo)?;
            let db = forward(g, b, leaf_tangent, memo)?;
            g.add(da, db)
        }
        Node::Mul(a, b) => {
            let da = forward(g, a, leaf_tangent, memo)?;
            let db = forward(g, b, leaf_tangent, memo)?;
            let t1 = g.mul(da, b);
            let t2 = g.mul(a, db);
            g.add(t1, t2)
        }
        Node::Neg(a) => {
            let da = forward(g, a, leaf_tangent, memo)?;
            g.neg(da)
        }
        Node::Div(a, b) => {
            // (a/b)' = a'/b - (a/b)·b'/b
            let da = forward(g, a, leaf_tangent, memo)?;
            let db = forward(g, b, leaf_tangent, memo)?;
            let t1 = g.div(da, b);
            let q = g.mul(e, db);
            let t2 = g.div(q, b);
            g.sub(t1, t2)
        }
        Node::Powi(a, n) => {
            let da = forward(g, a, leaf_tangent, memo)?;
            let nn = g.constant(n as f64);
            let p = g.powi(a, n - 1);
            let f = g.mul(nn, p);
            g.mul(f, da)
        }
        Node::Powf(a, b) => {
            let db = forward(g, b, leaf_tangent, memo)?;
            if g.as_const(db) != Some(0.0) {
                return Err(NotDifferentiable("a power whose exponent varies"));
            }
            // (a^b)' = b·a^(b-1)·a', well defined at a = 0 for b > 1.
            let da = forward(g, a, leaf_tangent, memo)?;
            let one = g.constant(1.0);
            let bm1 = g.sub(b, one);
            let p = g.powf(a, bm1);
            let f = g.mul(b, p);
            g.mul(f, da)
        }
        Node::Unary(f, a) => {
            let da = forward(g, a, leaf_tangent, memo)?;
            if g.as_const(da) == Some(0.0) {
                zero
            } else {
                let fp = unary_derivative(g, f, a, e);
                g.mul(fp, da)
            }
        }
        Node::Select(a, b, t, el) => {
            let dt = forward(g, t, leaf_tangent, memo)?;
            let de = forward(g, el, leaf_tangent, memo)?;
            g.select_gt(a, b, dt, de)
        }
    };
    memo.insert(e, r);
    Ok(r)
}

/// `f'(a)` where `fa` is the node `f(a)`.
fn unary_derivative(g: &mut Graph, f: Unary, a: Id, fa: Id) -> Id {
    let one = g.constant(1.0);
    match f {
        Unary::Sin => g.cos(a),
        Unary::Cos => {
            let s = g.sin(a);
            g.neg(s)
        }
        Unary::Tan => {
            let t2 = g.powi(fa, 2);
            g.add(one, t2)
        }
        Unary::Asin | Unary::Acos => {
            let a2 = g.powi(a, 2);
            let r = g.sub(one, a2);
            let s = g.unary(Unary::Sqrt, r);
            let inv = g.div(one, s);
            if f == Unary::Asin {
                inv
            } else {
                g.neg(inv)
            }
        }
        Unary::Atan => {
            let a2 = g.powi(a, 2);
            let r = g.add(one, a2);
            g.div(one, r)
        }
        Unary::Sqrt => {
            let two = g.constant(2.0);
            let den = g.mul(two, fa);
            g.div(one, den)
        }
        Unary::Exp => fa,
        Unary::Ln => g.div(one, a),
        Unary::Abs => g.unary(Unary::Sign, a),
        Unary::Sign => g.constant(0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::eval;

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
    fn time_derivative_uses_rates() {
        let mut g = Graph::new();
        let q = g.leaf(Leaf::Coord(0));
        let e = g.sin(q);
        let de = time_derivative(&mut g, e, &|g, l| match l {
            Leaf::Coord(k) => Some(g.leaf(Leaf::Vel(k))),
            _ => None,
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
