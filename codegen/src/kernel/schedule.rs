//! The schedule pass: which IR nodes a function computes as statements, in which order and
//! under which names, and which it reads from the parameter cache instead.
//!
//! For a set of root nodes the pass walks the DAG down to leaves, constants and (when the
//! function hoists) parameter-only nodes, which become cache reads. A reached node becomes a
//! named statement when it is used more than once, carries a name hint (an element's force,
//! a point's height), or when inlining it would nest expressions deeper than
//! [`MAX_INLINE_DEPTH`]; everything else is inlined into its single user. Statements come in
//! node-id order, which is a topological order, so every operand is defined before use.
//! The result is a language-neutral [`Block`] of [`Expr`] trees that every backend prints.

use std::collections::{BTreeSet, HashMap, HashSet};

use crate::ir::{Graph, Id, Leaf, Node, Unary};

use super::names::sanitize;

/// Inlined expressions nest at most this deep; a deeper node becomes a statement. Keeps
/// every printer's recursion (and the compiler's) shallow whatever the spec.
pub const MAX_INLINE_DEPTH: usize = 48;

/// A straight-line expression over leaves, earlier statements and cache slots.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A constant.
    Const(f64),
    /// A leaf read (parameter, coordinate, rate, road input, time, ride slot).
    Leaf(Leaf),
    /// The value of statement `i` of the same block.
    Var(usize),
    /// Cache slot `i` (hoisted parameter-only work).
    Cache(usize),
    /// `a + b`.
    Add(Box<Expr>, Box<Expr>),
    /// `a - b`.
    Sub(Box<Expr>, Box<Expr>),
    /// `a · b`.
    Mul(Box<Expr>, Box<Expr>),
    /// `a / b`.
    Div(Box<Expr>, Box<Expr>),
    /// `-a`.
    Neg(Box<Expr>),
    /// `a^n`.
    Powi(Box<Expr>, i32),
    /// `a^b`.
    Powf(Box<Expr>, Box<Expr>),
    /// An elementary function.
    Call(Unary, Box<Expr>),
    /// `if a > b { t } else { e }`, branch-free.
    Select(Box<[Expr; 4]>),
}

/// One statement: a named value.
#[derive(Clone, Debug, PartialEq)]
pub struct Stmt {
    /// Identifier, unique in its block.
    pub name: String,
    /// The IR node it computes.
    pub node: Id,
    /// Its definition.
    pub expr: Expr,
}

/// A scheduled function body.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Block {
    /// Leaves the block reads, sorted.
    pub reads: Vec<Leaf>,
    /// Statements in order.
    pub stmts: Vec<Stmt>,
    /// One expression per root.
    pub results: Vec<Expr>,
    /// Arithmetic operations in the block (cache reads excluded).
    pub ops: usize,
}

/// The cache: hoisted parameter-only nodes by slot, numbered in order of first use.
#[derive(Clone, Debug, Default)]
pub struct CacheSlots {
    /// Node of each slot.
    pub nodes: Vec<Id>,
    slot: HashMap<Id, usize>,
}

impl CacheSlots {
    /// The slot of a hoisted node, allocated on first use.
    fn slot(&mut self, id: Id) -> usize {
        if let Some(&s) = self.slot.get(&id) {
            return s;
        }
        self.nodes.push(id);
        self.slot.insert(id, self.nodes.len() - 1);
        self.nodes.len() - 1
    }

    /// Number of slots.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when nothing is hoisted.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
}

/// Whether parameter-only nodes are read from the cache.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hoist {
    /// Kernels: non-trivial parameter-only nodes become cache reads.
    Cache,
    /// Parameter programs (derived values, bounds, the cache fill): compute everything.
    Nothing,
}

/// Schedules blocks over one graph.
pub struct Scheduler<'g> {
    g: &'g Graph,
    hints: &'g HashMap<Id, String>,
    /// Hoisted nodes, shared by every block scheduled with [`Hoist::Cache`].
    pub cache: CacheSlots,
}

impl<'g> Scheduler<'g> {
    /// A scheduler over a graph with name hints.
    pub fn new(g: &'g Graph, hints: &'g HashMap<Id, String>) -> Self {
        Scheduler {
            g,
            hints,
            cache: CacheSlots::default(),
        }
    }

    /// True when `id` is read from the cache under `hoist`.
    fn hoisted(&self, id: Id, hoist: Hoist) -> bool {
        hoist == Hoist::Cache && is_interior(self.g, id) && self.g.deps(id).params_only()
    }

    /// Schedule a block computing `roots`.
    pub fn block(&mut self, roots: &[Id], hoist: Hoist) -> Block {
        let g = self.g;
        // Reachable nodes and use counts, stopping at leaves, constants and cache reads.
        let mut seen = HashSet::new();
        let mut uses: HashMap<Id, usize> = HashMap::new();
        let mut reads = BTreeSet::new();
        let mut stack: Vec<Id> = roots.to_vec();
        for &r in roots {
            *uses.entry(r).or_default() += 1;
        }
        while let Some(id) = stack.pop() {
            if !seen.insert(id) {
                continue;
            }
            match g.node(id) {
                Node::Leaf(l) => {
                    reads.insert(l);
                    continue;
                }
                Node::Const(_) => continue,
                _ if self.hoisted(id, hoist) => continue,
                _ => {}
            }
            for c in g.children(id) {
                *uses.entry(c).or_default() += 1;
                stack.push(c);
            }
        }
        let mut order: Vec<Id> = seen
            .into_iter()
            .filter(|&id| is_interior(g, id) && !self.hoisted(id, hoist))
            .collect();
        order.sort();

        // Which interior nodes are statements: shared, named, or too deep to inline.
        let mut bound: HashMap<Id, usize> = HashMap::new();
        let mut depth: HashMap<Id, usize> = HashMap::new();
        let mut to_bind = Vec::new();
        for &id in &order {
            let named = self.hints.contains_key(&id);
            let shared = uses.get(&id).copied().unwrap_or(0) >= 2;
            let d = 1 + g
                .children(id)
                .map(|c| depth.get(&c).copied().unwrap_or(0))
                .max()
                .unwrap_or(0);
            if named || shared || d >= MAX_INLINE_DEPTH {
                to_bind.push(id);
                depth.insert(id, 0);
            } else {
                depth.insert(id, d);
            }
        }

        let mut names_used: HashSet<String> = HashSet::new();
        let mut stmts = Vec::with_capacity(to_bind.len());
        for id in to_bind {
            let base = match self.hints.get(&id) {
                Some(h) => sanitize(h),
                None => format!("t{}", id.0),
            };
            let name = if names_used.insert(base.clone()) {
                base
            } else {
                format!("{base}_{}", id.0)
            };
            names_used.insert(name.clone());
            let expr = self.expr(id, &bound, hoist, true);
            bound.insert(id, stmts.len());
            stmts.push(Stmt {
                name,
                node: id,
                expr,
            });
        }
        let results = roots
            .iter()
            .map(|&r| self.expr(r, &bound, hoist, false))
            .collect();
        Block {
            reads: reads.into_iter().collect(),
            stmts,
            results,
            ops: order.len(),
        }
    }

    /// The expression of node `id`; `top`: spell the node itself even when it is bound.
    fn expr(&mut self, id: Id, bound: &HashMap<Id, usize>, hoist: Hoist, top: bool) -> Expr {
        if !top {
            if let Some(&i) = bound.get(&id) {
                return Expr::Var(i);
            }
        }
        let g = self.g;
        match g.node(id) {
            Node::Const(bits) => return Expr::Const(f64::from_bits(bits)),
            Node::Leaf(l) => return Expr::Leaf(l),
            _ => {}
        }
        if self.hoisted(id, hoist) {
            return Expr::Cache(self.cache.slot(id));
        }
        let sub = |me: &mut Self, x: Id| Box::new(me.expr(x, bound, hoist, false));
        match g.node(id) {
            Node::Add(a, b) => {
                let ea = sub(self, a);
                // a + (-b) reads better as a - b.
                if let Node::Neg(nb) = g.node(b) {
                    if !bound.contains_key(&b) && !self.hoisted(b, hoist) {
                        return Expr::Sub(ea, sub(self, nb));
                    }
                }
                Expr::Add(ea, sub(self, b))
            }
            Node::Mul(a, b) => Expr::Mul(sub(self, a), sub(self, b)),
            Node::Div(a, b) => Expr::Div(sub(self, a), sub(self, b)),
            Node::Neg(a) => Expr::Neg(sub(self, a)),
            Node::Powi(a, n) => Expr::Powi(sub(self, a), n),
            Node::Powf(a, b) => Expr::Powf(sub(self, a), sub(self, b)),
            Node::Unary(f, a) => Expr::Call(f, sub(self, a)),
            Node::Select(a, b, t, e) => {
                let (a, b) = (*sub(self, a), *sub(self, b));
                let (t, e) = (*sub(self, t), *sub(self, e));
                Expr::Select(Box::new([a, b, t, e]))
            }
            Node::Const(_) | Node::Leaf(_) => unreachable!("handled above"),
        }
    }
}

/// True for nodes that are operations (not leaves or constants).
pub fn is_interior(g: &Graph, id: Id) -> bool {
    !matches!(g.node(id), Node::Const(_) | Node::Leaf(_))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_nodes_are_statements_and_single_uses_are_inlined() {
        let mut g = Graph::new();
        let x = g.leaf(Leaf::Coord(0));
        let y = g.leaf(Leaf::Coord(1));
        let s = g.add(x, y);
        let a = g.sin(s);
        let b = g.mul(s, x);
        let hints = HashMap::new();
        let mut sch = Scheduler::new(&g, &hints);
        let blk = sch.block(&[a, b], Hoist::Cache);
        assert_eq!(blk.stmts.len(), 1);
        assert_eq!(blk.stmts[0].node, s);
        assert_eq!(
            blk.results[0],
            Expr::Call(Unary::Sin, Box::new(Expr::Var(0)))
        );
        assert_eq!(blk.reads, vec![Leaf::Coord(0), Leaf::Coord(1)]);
        assert_eq!(blk.ops, 3);
    }

    #[test]
    fn parameter_only_work_is_hoisted_only_in_kernels() {
        let mut g = Graph::new();
        let m = g.leaf(Leaf::Param(0));
        let one = g.constant(1.0);
        let inv = g.div(one, m);
        let q = g.leaf(Leaf::Coord(0));
        let r = g.mul(inv, q);
        let hints = HashMap::new();
        let mut sch = Scheduler::new(&g, &hints);
        let k = sch.block(&[r], Hoist::Cache);
        assert_eq!(
            k.results[0],
            Expr::Mul(
                Box::new(Expr::Cache(0)),
                Box::new(Expr::Leaf(Leaf::Coord(0)))
            )
        );
        assert_eq!(sch.cache.nodes, vec![inv]);
        let p = sch.block(&[r], Hoist::Nothing);
        assert_eq!(p.ops, 2);
        assert_eq!(sch.cache.len(), 1);
    }

    #[test]
    fn deep_chains_are_cut_into_statements() {
        let mut g = Graph::new();
        let mut acc = g.leaf(Leaf::Coord(0));
        for k in 0..500 {
            let c = g.constant(k as f64 + 0.5);
            let s = g.add(acc, c);
            acc = g.sin(s);
        }
        let hints = HashMap::new();
        let mut sch = Scheduler::new(&g, &hints);
        let blk = sch.block(&[acc], Hoist::Cache);
        // Operations nested in one expression (leaves, constants and variables count 0).
        fn depth(e: &Expr) -> usize {
            match e {
                Expr::Add(a, b) | Expr::Sub(a, b) | Expr::Mul(a, b) | Expr::Div(a, b) => {
                    1 + depth(a).max(depth(b))
                }
                Expr::Powf(a, b) => 1 + depth(a).max(depth(b)),
                Expr::Neg(a) | Expr::Powi(a, _) | Expr::Call(_, a) => 1 + depth(a),
                Expr::Select(v) => 1 + v.iter().map(depth).max().unwrap_or(0),
                _ => 0,
            }
        }
        let deepest = blk.stmts.iter().map(|s| depth(&s.expr)).max().unwrap_or(0);
        assert!(deepest <= MAX_INLINE_DEPTH, "{deepest}");
        assert!(blk.stmts.len() >= 1000 / MAX_INLINE_DEPTH);
    }
}
