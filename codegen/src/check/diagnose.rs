//! Explaining a numeric failure of the checks by the parameters behind it.
//!
//! Three questions, answered from the IR: where does a non-finite value come from (the
//! deepest operation that turns finite operands into an infinity or a NaN, and the parameters
//! below it); where is precision lost (a sum whose smaller term is below the larger's rounding
//! error); and which parameter dominates a value (the largest elasticity `|∂v/∂p · p / v|`,
//! by symbolic differentiation).

use std::collections::{HashMap, HashSet};

use vdyn_spec::Spec;

use crate::calculus::partial;
use crate::eval::eval_memo;
use crate::ir::{Graph, Id, Leaf, Node};

/// The parameters below the operation where `root` stops being finite, in index order.
///
/// `values` holds every node of `root`'s graph already evaluated (the memo of an
/// [`eval_memo`] call that computed `root`).
pub(super) fn non_finite_origin(g: &Graph, root: Id, values: &HashMap<Id, f64>) -> Vec<u32> {
    let finite = |id: Id| values.get(&id).is_some_and(|v| v.is_finite());
    let mut at = root;
    while let Some(c) = g.children(at).find(|&c| !finite(c)) {
        at = c;
    }
    params_below(g, at)
}

/// A sum in which a non-zero term vanishes in the rounding of the other.
pub(super) struct Absorbed {
    /// The larger term's node.
    pub big: Id,
    /// Its value.
    pub big_value: f64,
    /// The smaller term's value.
    pub small_value: f64,
}

/// A term smaller than this fraction of the one it is added to is lost (double precision
/// keeps about 16 digits; the statics' LU tolerance is `1e-14`).
const ABSORPTION: f64 = 1e-12;

/// The sum below `roots` that loses the largest term's worth of precision, if any.
pub(super) fn absorbed(g: &Graph, roots: &[Id], values: &HashMap<Id, f64>) -> Option<Absorbed> {
    let mut seen = HashSet::new();
    let mut stack: Vec<Id> = roots.to_vec();
    let mut best: Option<Absorbed> = None;
    while let Some(id) = stack.pop() {
        if !seen.insert(id) {
            continue;
        }
        stack.extend(g.children(id));
        let Node::Add(a, b) = g.node(id) else {
            continue;
        };
        let (Some(&va), Some(&vb)) = (values.get(&a), values.get(&b)) else {
            continue;
        };
        let ((big, bv), sv) = if va.abs() >= vb.abs() {
            ((a, va), vb)
        } else {
            ((b, vb), va)
        };
        let lost = sv != 0.0 && bv.is_finite() && sv.abs() < ABSORPTION * bv.abs();
        if lost && best.as_ref().is_none_or(|x| bv.abs() > x.big_value.abs()) {
            best = Some(Absorbed {
                big,
                big_value: bv,
                small_value: sv,
            });
        }
    }
    best
}

/// Every parameter leaf below `root` (iterative), in index order.
fn params_below(g: &Graph, root: Id) -> Vec<u32> {
    let mut seen = HashSet::new();
    let mut out = Vec::new();
    let mut stack = vec![root];
    while let Some(id) = stack.pop() {
        if !seen.insert(id) {
            continue;
        }
        if let Node::Leaf(Leaf::Param(i)) = g.node(id) {
            out.push(i);
        }
        stack.extend(g.children(id));
    }
    out.sort_unstable();
    out
}

/// The parameter with the largest elasticity on `node` at `leaf` values, with it.
pub(super) fn dominant_param(
    g: &Graph,
    node: Id,
    leaf: &dyn Fn(Leaf) -> f64,
    params: &[f64],
) -> Option<(u32, f64)> {
    let mut g = g.clone();
    let value = eval_memo(&g, node, leaf, &mut HashMap::new());
    let mut best: Option<(u32, f64)> = None;
    for p in params_below(&g, node) {
        let Ok(d) = partial(&mut g, node, Leaf::Param(p)) else {
            continue;
        };
        let dv = eval_memo(&g, d, leaf, &mut HashMap::new());
        let e = (dv * params[p as usize] / value).abs();
        if e.is_finite() && best.is_none_or(|(_, b)| e > b) {
            best = Some((p, e));
        }
    }
    best
}

/// `` `name` = value `` for each parameter, joined.
pub(super) fn describe_params(spec: &Spec, params: &[f64], which: &[u32]) -> String {
    which
        .iter()
        .filter_map(|&i| {
            let p = spec.params.get(i as usize)?;
            Some(format!(
                "`{}` = {:e} {}",
                p.name, params[i as usize], p.unit
            ))
        })
        .map(|s| s.trim_end().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}
