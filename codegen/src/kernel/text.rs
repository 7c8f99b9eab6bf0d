//! Readable text of IR nodes: formulas for documentation and the `--ir` dump, and short
//! identifier names for cache slots.

use crate::ir::{Graph, Id, Leaf, Node};

/// Formulas nest at most this deep before the rest is written `…`.
const MAX_FORMULA_DEPTH: usize = 10;
/// Cache slot names longer than this fall back to a number.
const MAX_NAME_LEN: usize = 28;

/// The infix formula of a node, leaves spelled by `leaf`.
pub fn formula(g: &Graph, id: Id, leaf: &dyn Fn(Leaf) -> String) -> String {
    write(g, id, leaf, 0)
}

fn write(g: &Graph, id: Id, leaf: &dyn Fn(Leaf) -> String, depth: usize) -> String {
    if depth > MAX_FORMULA_DEPTH {
        return "…".into();
    }
    let w = |x: Id| write(g, x, leaf, depth + 1);
    match g.node(id) {
        Node::Const(bits) => constant(f64::from_bits(bits)),
        Node::Leaf(l) => leaf(l),
        Node::Add(a, b) => match g.node(b) {
            Node::Neg(nb) => format!("({} - {})", w(a), w(nb)),
            _ => format!("({} + {})", w(a), w(b)),
        },
        Node::Mul(a, b) => format!("{}·{}", w(a), w(b)),
        Node::Div(a, b) => format!("{}/{}", w(a), w(b)),
        Node::Neg(a) => format!("-{}", w(a)),
        Node::Powi(a, n) => format!("{}^{n}", w(a)),
        Node::Powf(a, b) => format!("{}^{}", w(a), w(b)),
        Node::Unary(f, a) => format!("{}({})", f.name(), w(a)),
        Node::Select(a, b, t, e) => {
            format!("select({} > {}, {}, {})", w(a), w(b), w(t), w(e))
        }
    }
}

fn constant(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v}")
    }
}

/// A short identifier-like name for a parameter-only node (`inv_ms`, `neg_g_ms`,
/// `ks_plus_kt`), or `None` when it would not be short.
pub fn short_name(g: &Graph, id: Id, param: &dyn Fn(u32) -> String) -> Option<String> {
    let n = name(g, id, param, 0)?;
    (n.len() <= MAX_NAME_LEN).then_some(n)
}

fn name(g: &Graph, id: Id, param: &dyn Fn(u32) -> String, depth: usize) -> Option<String> {
    if depth > 4 {
        return None;
    }
    let w = |x: Id| name(g, x, param, depth + 1);
    let s = match g.node(id) {
        Node::Const(bits) => {
            let v = f64::from_bits(bits);
            match v {
                0.5 => "half".into(),
                _ if v.fract() == 0.0 && v.abs() < 1e6 => {
                    let n = v as i64;
                    if n < 0 {
                        format!("neg{}", -n)
                    } else {
                        format!("{n}")
                    }
                }
                _ => return None,
            }
        }
        Node::Leaf(Leaf::Param(i)) => param(i),
        Node::Leaf(_) => return None,
        Node::Neg(a) => format!("neg_{}", w(a)?),
        Node::Div(a, b) if g.as_const(a) == Some(1.0) => format!("inv_{}", w(b)?),
        Node::Div(a, b) => format!("{}_over_{}", w(a)?, w(b)?),
        Node::Mul(a, b) => format!("{}_{}", w(a)?, w(b)?),
        Node::Add(a, b) => match g.node(b) {
            Node::Neg(nb) => format!("{}_minus_{}", w(a)?, w(nb)?),
            _ => format!("{}_plus_{}", w(a)?, w(b)?),
        },
        Node::Powi(a, 2) => format!("{}_sq", w(a)?),
        Node::Powi(a, n) => format!("{}_pow{}", w(a)?, n.unsigned_abs()),
        Node::Powf(a, b) => format!("{}_pow_{}", w(a)?, w(b)?),
        Node::Unary(f, a) => format!("{}_{}", f.name(), w(a)?),
        Node::Select(..) => return None,
    };
    (s.len() <= MAX_NAME_LEN).then_some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_formulas_of_parameter_work() {
        let mut g = Graph::new();
        let (gr, ms) = (g.leaf(Leaf::Param(0)), g.leaf(Leaf::Param(1)));
        let w = g.mul(gr, ms);
        let nw = g.neg(w);
        let one = g.constant(1.0);
        let inv = g.div(one, ms);
        let names = ["g", "ms"];
        let param = |i: u32| names[i as usize].to_string();
        let leaf = |l: Leaf| match l {
            Leaf::Param(i) => names[i as usize].to_string(),
            _ => "?".into(),
        };
        assert_eq!(short_name(&g, nw, &param).as_deref(), Some("neg_g_ms"));
        assert_eq!(short_name(&g, inv, &param).as_deref(), Some("inv_ms"));
        assert_eq!(formula(&g, nw, &leaf), "-g·ms");
        let mut deep = ms;
        for _ in 0..40 {
            deep = g.mul(deep, gr);
        }
        assert_eq!(short_name(&g, deep, &param), None);
        assert!(formula(&g, deep, &leaf).contains('…'));
    }
}
