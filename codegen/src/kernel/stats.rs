//! Operation counts of a described model. A negation that is written as a subtraction
//! (`a + (-b)` as `a - b`) counts no operation, here as in the kernels' blocks.

use std::collections::{HashMap, HashSet};

use crate::ir::{Graph, Id, Node};

use super::schedule::is_interior;

/// Operation counts of the emitted functions.
#[derive(Clone, Debug, Default)]
pub struct Stats {
    /// Generalized coordinates.
    pub coordinates: usize,
    /// State components.
    pub states: usize,
    /// Operations of `derivatives` as expression trees (no sharing).
    pub derivatives_tree_ops: f64,
    /// Distinct operations of `derivatives` after CSE, hoisting nothing.
    pub derivatives_dag_ops: usize,
    /// Operations left in `derivatives` per call after CSE and hoisting.
    pub derivatives_kernel_ops: usize,
    /// Operations of `outputs` per call after CSE and hoisting.
    pub outputs_kernel_ops: usize,
    /// Operations of the fused `derivatives_outputs` per call.
    pub fused_kernel_ops: usize,
    /// Fixed (parameter- or ride-only) operations hoisted into the cache fill.
    pub hoisted_ops: usize,
    /// IR nodes built in all.
    pub graph_nodes: usize,
}

/// Operations a set of roots would take as expression trees, every shared subexpression
/// recomputed at each use (the size before common-subexpression elimination).
pub fn tree_ops(g: &Graph, roots: &[Id]) -> f64 {
    let mut memo: HashMap<Id, f64> = HashMap::new();
    let mut stack: Vec<(Id, bool)> = roots.iter().map(|&r| (r, false)).collect();
    while let Some((id, done)) = stack.pop() {
        if memo.contains_key(&id) {
            continue;
        }
        if !done {
            stack.push((id, true));
            stack.extend(
                g.children(id)
                    .filter(|c| !memo.contains_key(c))
                    .map(|c| (c, false)),
            );
            continue;
        }
        let own = if is_interior(g, id) { 1.0 } else { 0.0 };
        let v = own
            + g.children(id)
                .map(|c| memo[&c] - if subtracts(g, id, c) { 1.0 } else { 0.0 })
                .sum::<f64>();
        memo.insert(id, v);
    }
    roots.iter().map(|r| memo[r]).sum()
}

/// Distinct arithmetic operations (DAG nodes) needed for a set of roots, hoisting nothing.
pub fn dag_ops(g: &Graph, roots: &[Id]) -> usize {
    let seen = g.reachable(roots);
    // Negations some use needs computed (not written as a subtraction).
    let mut computed: HashSet<Id> = roots.iter().copied().collect();
    for &id in &seen {
        computed.extend(g.children(id).filter(|&c| !subtracts(g, id, c)));
    }
    seen.iter()
        .filter(|&&id| {
            is_interior(g, id) && (!matches!(g.node(id), Node::Neg(_)) || computed.contains(&id))
        })
        .count()
}

/// True when `parent` writes its operand `child`, a negation, as a subtraction (a sum with
/// one negated operand: `a + (-b)` is `a - b`), so that the negation is no operation.
fn subtracts(g: &Graph, parent: Id, child: Id) -> bool {
    let neg = |x: Id| matches!(g.node(x), Node::Neg(_));
    match g.node(parent) {
        Node::Add(a, b) => neg(child) && !(neg(a) && neg(b)),
        _ => false,
    }
}
