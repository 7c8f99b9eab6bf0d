//! The schedule pass: which IR nodes a function computes as statements, in which order and
//! under which names, and which it reads from the parameter cache instead.
//!
//! For a set of root nodes the pass walks the DAG down to leaves, constants and (when the
//! function hoists) parameter-only nodes, which become cache reads. A reached node becomes a
//! named variable when it is used more than once, carries a name hint (an element's force,
//! a point's height), is the sine or cosine of an angle whose other function the block also
//! needs (one `sin_cos` statement computes both), or when inlining it would nest
//! expressions deeper than [`MAX_INLINE_DEPTH`]; everything else is inlined into its single
//! user. Statements come in node-id order, which is a topological order, so every operand
//! is defined before use. The result is a language-neutral [`Block`] of [`Expr`] trees that
//! every backend prints.

use std::collections::{BTreeSet, HashMap, HashSet};

use crate::ir::{Graph, Id, Leaf, Node, Unary};

use super::layout::Layout;
use super::names::Namespace;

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
    /// `a·b + c`, which a backend may fuse into one rounding.
    MulAdd(Box<[Expr; 3]>),
    /// `a·b - c`, fusable.
    MulSub(Box<[Expr; 3]>),
    /// `c - a·b`, fusable.
    NegMulAdd(Box<[Expr; 3]>),
}

impl Expr {
    /// The operations evaluating the expression takes: one per operator, function call and
    /// choice, two for a multiply-add; leaves, constants, variables and cache reads none.
    pub fn ops(&self) -> usize {
        match self {
            Expr::Const(_) | Expr::Leaf(_) | Expr::Var(_) | Expr::Cache(_) => 0,
            Expr::Add(a, b)
            | Expr::Sub(a, b)
            | Expr::Mul(a, b)
            | Expr::Div(a, b)
            | Expr::Powf(a, b) => 1 + a.ops() + b.ops(),
            Expr::Neg(a) | Expr::Powi(a, _) | Expr::Call(_, a) => 1 + a.ops(),
            Expr::Select(v) => 1 + v.iter().map(Expr::ops).sum::<usize>(),
            Expr::MulAdd(v) | Expr::MulSub(v) | Expr::NegMulAdd(v) => {
                2 + v.iter().map(Expr::ops).sum::<usize>()
            }
        }
    }
}

/// `x + y`, as a multiply-add when either side is a product.
fn add(x: Expr, y: Expr) -> Expr {
    match (x, y) {
        (Expr::Mul(a, b), c) | (c, Expr::Mul(a, b)) => Expr::MulAdd(Box::new([*a, *b, c])),
        (x, y) => Expr::Add(Box::new(x), Box::new(y)),
    }
}

/// `x - y`, as a multiply-subtract when either side is a product.
fn sub(x: Expr, y: Expr) -> Expr {
    match (x, y) {
        (Expr::Mul(a, b), c) => Expr::MulSub(Box::new([*a, *b, c])),
        (c, Expr::Mul(a, b)) => Expr::NegMulAdd(Box::new([*a, *b, c])),
        (x, y) => Expr::Sub(Box::new(x), Box::new(y)),
    }
}

/// A named value of a block.
#[derive(Clone, Debug, PartialEq)]
pub struct Var {
    /// Identifier, unique among the block's locals.
    pub name: String,
    /// The IR node it holds.
    pub node: Id,
}

/// One statement.
#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    /// `var = expr`.
    Let {
        /// The variable defined.
        var: usize,
        /// Its definition.
        expr: Expr,
    },
    /// `(sin, cos) = sin_cos(arg)`: both from one argument reduction.
    SinCos {
        /// The variable holding the sine.
        sin: usize,
        /// The variable holding the cosine.
        cos: usize,
        /// The angle.
        arg: Expr,
    },
}

/// A local leaf binding: a leaf read from the function's arguments into a named local.
#[derive(Clone, Debug, PartialEq)]
pub struct LeafVar {
    /// The leaf.
    pub leaf: Leaf,
    /// The local's name.
    pub name: String,
}

/// A scheduled function body.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Block {
    /// Leaves the block reads, sorted.
    pub reads: Vec<Leaf>,
    /// The locals bound from arguments (coordinates, rates, road inputs), sorted by leaf.
    pub leaf_vars: Vec<LeafVar>,
    /// Variables, in definition order.
    pub vars: Vec<Var>,
    /// Statements in order.
    pub stmts: Vec<Stmt>,
    /// One expression per root.
    pub results: Vec<Expr>,
    /// Arithmetic operations the block performs, counted in its statements and results
    /// ([`Expr::ops`]; a `sin_cos` counts two, cache reads none): a negation the block
    /// writes as a subtraction (`a + (-b)` as `a - b`) is no operation of its own.
    pub ops: usize,
}

impl Block {
    /// The local name of a leaf read from the arguments, if it has one.
    pub fn leaf_name(&self, l: Leaf) -> Option<&str> {
        self.leaf_vars
            .iter()
            .find(|v| v.leaf == l)
            .map(|v| v.name.as_str())
    }
}

/// Names of the arguments and helpers every function's scope holds.
pub const SCOPE: &[&str] = &[
    "t", "x", "u", "p", "q", "dx", "y", "r", "j", "mass", "out", "m", "R", "L", "v",
];

/// The local name of a leaf read from the arguments: `q_`, `v_`, `h_` or `hd_` and the
/// coordinate's or road channel's identifier. Parameters, cache and ride slots, and time
/// are read in place and have none.
pub fn leaf_local(layout: &Layout, l: Leaf) -> Option<String> {
    Some(match l {
        Leaf::Coord(k) => format!("q_{}", layout.coords[k as usize].ident),
        Leaf::Vel(k) => format!("v_{}", layout.coords[k as usize].ident),
        Leaf::Road(r) => format!("h_{}", layout.roads[r as usize].ident),
        Leaf::RoadRate(r) => format!("hd_{}", layout.roads[r as usize].ident),
        Leaf::Level(k) => format!("s_{}", layout.levels[k as usize].ident),
        Leaf::Time | Leaf::Param(_) | Leaf::Ride(_) | Leaf::Acc(_) => return None,
    })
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

/// Which fixed nodes are read from the cache.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hoist {
    /// Kernels: non-trivial nodes of parameters and static ride deflections become cache
    /// reads (the cache is filled again after the statics set the ride deflections).
    Cache,
    /// The functions the statics run before the ride deflections are set (static residual
    /// and Jacobian, contact, ride deflections): parameter-only nodes only.
    Parameters,
    /// Parameter programs (derived values, bounds, the cache fill): compute everything.
    Nothing,
}

/// Schedules blocks over one graph.
pub struct Scheduler<'g> {
    g: &'g Graph,
    hints: &'g HashMap<Id, String>,
    layout: &'g Layout,
    /// Hoisted nodes, shared by every block scheduled with [`Hoist::Cache`] or
    /// [`Hoist::Parameters`].
    pub cache: CacheSlots,
}

impl<'g> Scheduler<'g> {
    /// A scheduler over a graph with name hints, naming locals after `layout`.
    pub fn new(g: &'g Graph, hints: &'g HashMap<Id, String>, layout: &'g Layout) -> Self {
        Scheduler {
            g,
            hints,
            layout,
            cache: CacheSlots::default(),
        }
    }

    /// The sine/cosine partner of a node in the block (`sin a` ↔ `cos a`).
    fn partner(&self, id: Id, in_block: &HashSet<Id>) -> Option<Id> {
        let other = match self.g.node(id) {
            Node::Unary(Unary::Sin, a) => Node::Unary(Unary::Cos, a),
            Node::Unary(Unary::Cos, a) => Node::Unary(Unary::Sin, a),
            _ => return None,
        };
        self.g.lookup(other).filter(|o| in_block.contains(o))
    }

    /// The name a variable asks for: its hint, `sin_`/`cos_` and a coordinate, or `t<id>`.
    fn var_base(&self, id: Id) -> String {
        if let Some(h) = self.hints.get(&id) {
            return h.clone();
        }
        if let Node::Unary(f @ (Unary::Sin | Unary::Cos), a) = self.g.node(id) {
            if let Node::Leaf(Leaf::Coord(k)) = self.g.node(a) {
                return format!("{}_{}", f.name(), self.layout.coords[k as usize].ident);
            }
        }
        format!("t{}", id.0)
    }

    /// True when `id` is read from the cache under `hoist`.
    fn hoisted(&self, id: Id, hoist: Hoist) -> bool {
        is_interior(self.g, id)
            && match hoist {
                Hoist::Cache => self.g.deps(id).fixed(),
                Hoist::Parameters => self.g.deps(id).params_only(),
                Hoist::Nothing => false,
            }
    }

    /// Schedule a block computing `roots`.
    pub fn block(&mut self, roots: &[Id], hoist: Hoist) -> Block {
        let g = self.g;
        // Reachable nodes and use counts, stopping at leaves, constants and cache reads.
        let mut seen = HashSet::new();
        let mut uses: HashMap<Id, usize> = HashMap::new();
        // Uses of a negation as the operand of a sum whose other operand is no negation:
        // each is written as a subtraction.
        let mut absorbed: HashMap<Id, usize> = HashMap::new();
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
            if let Node::Add(a, b) = g.node(id) {
                for (x, y) in [(a, b), (b, a)] {
                    if self.negation(x, hoist) && !self.negation(y, hoist) {
                        *absorbed.entry(x).or_default() += 1;
                    }
                }
            }
        }
        let reads: Vec<Leaf> = reads.into_iter().collect();
        let mut order: Vec<Id> = seen
            .into_iter()
            .filter(|&id| is_interior(g, id) && !self.hoisted(id, hoist))
            .collect();
        order.sort();

        // Which interior nodes are variables: shared, named, paired, or too deep to inline.
        let in_block: HashSet<Id> = order.iter().copied().collect();
        let mut depth: HashMap<Id, usize> = HashMap::new();
        let mut to_bind = Vec::new();
        for &id in &order {
            let named = self.hints.contains_key(&id);
            let n_uses = uses.get(&id).copied().unwrap_or(0);
            // A negation used only in sums is written as their subtractions, never computed.
            let subtracted = absorbed.get(&id).copied().unwrap_or(0) == n_uses;
            let shared = n_uses >= 2 && !subtracted;
            let paired = self.partner(id, &in_block).is_some();
            let d = 1 + g
                .children(id)
                .map(|c| depth.get(&c).copied().unwrap_or(0))
                .max()
                .unwrap_or(0);
            if named || shared || paired || d >= MAX_INLINE_DEPTH {
                to_bind.push(id);
                depth.insert(id, 0);
            } else {
                depth.insert(id, d);
            }
        }

        // Names: leaf locals first, then variables, in one namespace with the scope's own.
        let mut names = Namespace::new();
        for s in SCOPE {
            names.claim(s);
        }
        let leaf_vars: Vec<LeafVar> = reads
            .iter()
            .filter_map(|&l| {
                leaf_local(self.layout, l).map(|n| LeafVar {
                    leaf: l,
                    name: names.claim(&n),
                })
            })
            .collect();
        let mut var_of: HashMap<Id, usize> = HashMap::new();
        let mut vars = Vec::with_capacity(to_bind.len());
        for &id in &to_bind {
            var_of.insert(id, vars.len());
            vars.push(Var {
                name: names.claim(&self.var_base(id)),
                node: id,
            });
        }

        let mut bound: HashMap<Id, usize> = HashMap::new();
        let mut stmts = Vec::with_capacity(to_bind.len());
        for &id in &to_bind {
            if bound.contains_key(&id) {
                continue;
            }
            match self.partner(id, &in_block) {
                Some(other) => {
                    let Node::Unary(f, a) = g.node(id) else {
                        unreachable!("partners are sines and cosines")
                    };
                    let arg = self.expr(a, &bound, hoist, false);
                    let (sin, cos) = if f == Unary::Sin {
                        (var_of[&id], var_of[&other])
                    } else {
                        (var_of[&other], var_of[&id])
                    };
                    bound.insert(id, var_of[&id]);
                    bound.insert(other, var_of[&other]);
                    stmts.push(Stmt::SinCos { sin, cos, arg });
                }
                None => {
                    let expr = self.expr(id, &bound, hoist, true);
                    bound.insert(id, var_of[&id]);
                    stmts.push(Stmt::Let {
                        var: var_of[&id],
                        expr,
                    });
                }
            }
        }
        let results: Vec<Expr> = roots
            .iter()
            .map(|&r| self.expr(r, &bound, hoist, false))
            .collect();
        let ops = stmts
            .iter()
            .map(|s| match s {
                Stmt::Let { expr, .. } => expr.ops(),
                Stmt::SinCos { arg, .. } => 2 + arg.ops(),
            })
            .chain(results.iter().map(Expr::ops))
            .sum();
        Block {
            reads,
            leaf_vars,
            vars,
            stmts,
            ops,
            results,
        }
    }

    /// True for a negation computed in the block (not a cache read).
    fn negation(&self, id: Id, hoist: Hoist) -> bool {
        matches!(self.g.node(id), Node::Neg(_)) && !self.hoisted(id, hoist)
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
        let operand = |me: &mut Self, x: Id| Box::new(me.expr(x, bound, hoist, false));
        match g.node(id) {
            Node::Add(a, b) => {
                // a + (-b) is a - b, and (-a) + b is b - a: the same value to the bit, one
                // operation instead of two.
                let unbound_neg = |me: &Self, x: Id| match g.node(x) {
                    Node::Neg(n) if !bound.contains_key(&x) && !me.hoisted(x, hoist) => Some(n),
                    _ => None,
                };
                if let Some(nb) = unbound_neg(self, b) {
                    let ea = *operand(self, a);
                    return sub(ea, *operand(self, nb));
                }
                if let Some(na) = unbound_neg(self, a) {
                    let ea = *operand(self, na);
                    return sub(*operand(self, b), ea);
                }
                let ea = *operand(self, a);
                add(ea, *operand(self, b))
            }
            Node::Mul(a, b) => Expr::Mul(operand(self, a), operand(self, b)),
            Node::Div(a, b) => Expr::Div(operand(self, a), operand(self, b)),
            Node::Neg(a) => Expr::Neg(operand(self, a)),
            Node::Powi(a, n) => Expr::Powi(operand(self, a), n),
            Node::Powf(a, b) => Expr::Powf(operand(self, a), operand(self, b)),
            Node::Unary(f, a) => Expr::Call(f, operand(self, a)),
            Node::Select(a, b, t, e) => {
                let (a, b) = (*operand(self, a), *operand(self, b));
                let (t, e) = (*operand(self, t), *operand(self, e));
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
    use crate::kernel::layout::test_layout;

    #[test]
    fn shared_nodes_are_statements_and_single_uses_are_inlined() {
        let mut g = Graph::new();
        let x = g.leaf(Leaf::Coord(0));
        let y = g.leaf(Leaf::Coord(1));
        let s = g.add(x, y);
        let a = g.sin(s);
        let b = g.mul(s, x);
        let hints = HashMap::new();
        let layout = test_layout(2);
        let mut sch = Scheduler::new(&g, &hints, &layout);
        let blk = sch.block(&[a, b], Hoist::Cache);
        assert_eq!(blk.stmts.len(), 1);
        assert_eq!(blk.vars[0].node, s);
        assert_eq!(
            blk.results[0],
            Expr::Call(Unary::Sin, Box::new(Expr::Var(0)))
        );
        assert_eq!(blk.reads, vec![Leaf::Coord(0), Leaf::Coord(1)]);
        assert_eq!(blk.ops, 3);
    }

    #[test]
    fn negations_in_sums_are_subtractions_and_no_operations() {
        let mut g = Graph::new();
        let [x, y, z] = crate::ir::coords(&mut g);
        let nx = g.neg(x);
        // -x shared by two sums: never computed, both are subtractions.
        let a = g.add(y, nx);
        let b = g.add(z, nx);
        // (-(y·z)) + x is x - y·z.
        let yz = g.mul(y, z);
        let nyz = g.neg(yz);
        let c = g.add(nyz, x);
        // -x also used outside a sum: computed once, a variable.
        let s = g.unary(Unary::Exp, nx);
        let hints = HashMap::new();
        let layout = test_layout(3);
        let mut sch = Scheduler::new(&g, &hints, &layout);
        let blk = sch.block(&[a, b, c], Hoist::Cache);
        assert!(blk.stmts.is_empty());
        let leaf = |k| Box::new(Expr::Leaf(Leaf::Coord(k)));
        assert_eq!(blk.results[0], Expr::Sub(leaf(1), leaf(0)));
        assert_eq!(blk.results[1], Expr::Sub(leaf(2), leaf(0)));
        assert_eq!(
            blk.results[2],
            Expr::NegMulAdd(Box::new([*leaf(1), *leaf(2), *leaf(0)]))
        );
        assert_eq!(blk.ops, 4);
        let blk = sch.block(&[a, b, s], Hoist::Cache);
        assert_eq!(blk.vars[0].node, nx);
        assert_eq!(blk.ops, 4);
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
        let layout = test_layout(2);
        let mut sch = Scheduler::new(&g, &hints, &layout);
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
    fn ride_deflections_are_hoisted_only_where_they_are_set() {
        let mut g = Graph::new();
        let (ride, travel) = (g.leaf(Leaf::Ride(0)), g.leaf(Leaf::Param(0)));
        let stop = g.add(ride, travel);
        let q = g.leaf(Leaf::Coord(0));
        let r = g.sub(q, stop);
        let hints = HashMap::new();
        let layout = test_layout(1);
        let mut sch = Scheduler::new(&g, &hints, &layout);
        // A kernel reads the stop's position from the cache, the statics compute it.
        assert_eq!(sch.block(&[r], Hoist::Cache).ops, 1);
        assert_eq!(sch.cache.nodes, vec![g.lookup(Node::Neg(stop)).unwrap()]);
        assert_eq!(sch.block(&[r], Hoist::Parameters).ops, 2);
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
        let layout = test_layout(2);
        let mut sch = Scheduler::new(&g, &hints, &layout);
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
                Expr::MulAdd(v) | Expr::MulSub(v) | Expr::NegMulAdd(v) => {
                    2 + v.iter().map(depth).max().unwrap_or(0)
                }
                _ => 0,
            }
        }
        let deepest = blk
            .stmts
            .iter()
            .map(|s| match s {
                Stmt::Let { expr, .. } => depth(expr),
                Stmt::SinCos { arg, .. } => depth(arg) + 1,
            })
            .max()
            .unwrap_or(0);
        assert!(deepest <= MAX_INLINE_DEPTH, "{deepest}");
        assert!(blk.stmts.len() >= 1000 / MAX_INLINE_DEPTH);
    }

    #[test]
    fn sine_and_cosine_of_one_angle_are_one_statement() {
        let mut g = Graph::new();
        let a = g.leaf(Leaf::Coord(0));
        let (s, c) = (g.sin(a), g.cos(a));
        let b = g.leaf(Leaf::Coord(1));
        let only_sin = g.sin(b);
        let hints = HashMap::new();
        let layout = test_layout(2);
        let mut sch = Scheduler::new(&g, &hints, &layout);
        let blk = sch.block(&[s, c, only_sin], Hoist::Cache);
        assert_eq!(blk.stmts.len(), 1);
        let Stmt::SinCos { sin, cos, .. } = &blk.stmts[0] else {
            panic!("expected sin_cos, got {:?}", blk.stmts[0]);
        };
        assert_eq!(blk.vars[*sin].name, "sin_c0");
        assert_eq!(blk.vars[*cos].name, "cos_c0");
        assert_eq!(
            blk.results[2],
            Expr::Call(Unary::Sin, Box::new(Expr::Leaf(Leaf::Coord(1))))
        );
        assert_eq!(blk.ops, 3);
    }
}
