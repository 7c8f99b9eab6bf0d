//! Operation counts of a described model.

use std::collections::{HashMap, HashSet};

use crate::ir::{Graph, Id};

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
    /// Parameter-only operations hoisted into the cache fill.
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
        let v = own + g.children(id).map(|c| memo[&c]).sum::<f64>();
        memo.insert(id, v);
    }
    roots.iter().map(|r| memo[r]).sum()
}

/// Distinct arithmetic operations (DAG nodes) needed for a set of roots, hoisting nothing.
pub fn dag_ops(g: &Graph, roots: &[Id]) -> usize {
    let mut seen = HashSet::new();
    let mut stack: Vec<Id> = roots.to_vec();
    let mut n = 0;
    while let Some(id) = stack.pop() {
        if !seen.insert(id) {
            continue;
        }
        if is_interior(g, id) {
            n += 1;
        }
        stack.extend(g.children(id));
    }
    n
}
