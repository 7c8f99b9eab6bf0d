//! The symbolic IR: a hash-consed expression DAG with simplification at construction.
//!
//! Every node is created through [`Graph`], which folds constants, applies algebraic
//! identities (`x + 0`, `x·1`, `x·0`, `--x`, …), orders the operands of commutative
//! operations and returns the existing node when an identical one was built before. Equal
//! subexpressions are therefore one node: common-subexpression elimination is a property
//! of the graph, not a pass. Children are always created before their parents, so node ids
//! are a topological order.

use std::collections::HashMap;

/// Index of a node in a [`Graph`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub u32);

/// Leaves: the values a kernel reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Leaf {
    /// Time `t`.
    Time,
    /// Parameter `i` of the spec (set or derived).
    Param(u32),
    /// Generalized coordinate `k`.
    Coord(u32),
    /// Rate of generalized coordinate `k`.
    Vel(u32),
    /// Acceleration of coordinate `k` (only in outputs; replaced by the solved value).
    Acc(u32),
    /// Road height of channel `r`.
    Road(u32),
    /// Road height rate of channel `r`.
    RoadRate(u32),
    /// Static ride deflection of stop-bearing element slot `j` (set by the statics).
    Ride(u32),
    /// Level unknown `k`: a parameter the statics solve for together with the coordinates
    /// (a spec parameter with `solve`), read only by the static residual and Jacobian.
    Level(u32),
}

/// Elementary functions of one argument: the one table of expression functions, shared with
/// the spec and the runtime (`vdyn_model::func`).
pub use vdyn_model::func::Unary;

/// A node of the DAG.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant, stored by its bits so that nodes hash.
    Const(u64),
    /// A leaf.
    Leaf(Leaf),
    /// Sum (operands ordered).
    Add(Id, Id),
    /// Product (operands ordered).
    Mul(Id, Id),
    /// Negation.
    Neg(Id),
    /// Quotient.
    Div(Id, Id),
    /// Integer power.
    Powi(Id, i32),
    /// Real power `a^b`.
    Powf(Id, Id),
    /// Elementary function.
    Unary(Unary, Id),
    /// Branch-free choice: `if a > b { t } else { e }` — `Select(a, b, t, e)`.
    Select(Id, Id, Id, Id),
}

/// What a node depends on, as a bit set (used to hoist parameter-only work).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Deps(u8);

impl Deps {
    const STATE: u8 = 1;
    const INPUT: u8 = 2;
    const TIME: u8 = 4;
    const RIDE: u8 = 8;

    /// True when the node depends on parameters and constants only (ride deflections excluded).
    pub fn params_only(self) -> bool {
        self.0 == 0
    }

    /// True when the node depends on time `t`.
    pub fn on_time(self) -> bool {
        self.0 & Self::TIME != 0
    }

    fn of_leaf(l: Leaf) -> Deps {
        Deps(match l {
            Leaf::Param(_) => 0,
            Leaf::Coord(_) | Leaf::Vel(_) | Leaf::Acc(_) | Leaf::Level(_) => Self::STATE,
            Leaf::Road(_) | Leaf::RoadRate(_) => Self::INPUT,
            Leaf::Time => Self::TIME,
            Leaf::Ride(_) => Self::RIDE,
        })
    }
}

/// The expression DAG.
#[derive(Default, Clone)]
pub struct Graph {
    nodes: Vec<Node>,
    deps: Vec<Deps>,
    index: HashMap<Node, Id>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when no node was built.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind an id.
    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.0 as usize]
    }

    /// What a node depends on.
    pub fn deps(&self, id: Id) -> Deps {
        self.deps[id.0 as usize]
    }

    /// The id of a node, if it was built.
    pub fn lookup(&self, node: Node) -> Option<Id> {
        self.index.get(&node).copied()
    }

    /// The constant value of a node, if it is a constant.
    pub fn as_const(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let deps = match node {
            Node::Const(_) => Deps(0),
            Node::Leaf(l) => Deps::of_leaf(l),
            Node::Neg(a) | Node::Powi(a, _) | Node::Unary(_, a) => self.deps(a),
            Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) | Node::Powf(a, b) => {
                Deps(self.deps(a).0 | self.deps(b).0)
            }
            Node::Select(a, b, t, e) => {
                Deps(self.deps(a).0 | self.deps(b).0 | self.deps(t).0 | self.deps(e).0)
            }
        };
        let id = Id(self.nodes.len() as u32);
        self.nodes.push(node);
        self.deps.push(deps);
        self.index.insert(node, id);
        id
    }

    /// A constant. `-0.0` is stored as `0.0`.
    pub fn constant(&mut self, v: f64) -> Id {
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Node::Const(v.to_bits()))
    }

    /// A leaf.
    pub fn leaf(&mut self, l: Leaf) -> Id {
        self.intern(Node::Leaf(l))
    }

    /// `a + b`.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(0.0), None) => return b,
            (None, Some(0.0)) => return a,
            _ => {}
        }
        if self.node(b) == Node::Neg(a) || self.node(a) == Node::Neg(b) {
            return self.constant(0.0);
        }
        if a == b {
            let two = self.constant(2.0);
            return self.mul(two, a);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Add(a, b))
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        if a == b {
            return self.constant(0.0);
        }
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// `a · b`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(0.0), _) | (_, Some(0.0)) => return self.constant(0.0),
            (Some(1.0), None) => return b,
            (None, Some(1.0)) => return a,
            (Some(-1.0), None) => return self.neg(b),
            (None, Some(-1.0)) => return self.neg(a),
            _ => {}
        }
        // Pull negations out so that sign variants share one product.
        if let Node::Neg(x) = self.node(a) {
            let p = self.mul(x, b);
            return self.neg(p);
        }
        if let Node::Neg(y) = self.node(b) {
            let p = self.mul(a, y);
            return self.neg(p);
        }
        if a == b {
            return self.powi(a, 2);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Mul(a, b))
    }

    /// `-a`.
    pub fn neg(&mut self, a: Id) -> Id {
        match self.node(a) {
            Node::Const(bits) => self.constant(-f64::from_bits(bits)),
            Node::Neg(x) => x,
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// `a / b`.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x / y),
            (Some(0.0), None) => return self.constant(0.0),
            (None, Some(1.0)) => return a,
            (None, Some(-1.0)) => return self.neg(a),
            _ => {}
        }
        if a == b {
            return self.constant(1.0);
        }
        if let Node::Neg(x) = self.node(a) {
            let q = self.div(x, b);
            return self.neg(q);
        }
        self.intern(Node::Div(a, b))
    }

    /// `a^n` for an integer `n`.
    pub fn powi(&mut self, a: Id, n: i32) -> Id {
        match n {
            0 => return self.constant(1.0),
            1 => return a,
            _ => {}
        }
        if let Some(x) = self.as_const(a) {
            return self.constant(x.powi(n));
        }
        self.intern(Node::Powi(a, n))
    }

    /// `a^b`; an integral constant exponent becomes [`Graph::powi`].
    pub fn powf(&mut self, a: Id, b: Id) -> Id {
        if let Some(e) = self.as_const(b) {
            if e.fract() == 0.0 && e.abs() <= 16.0 {
                return self.powi(a, e as i32);
            }
            if let Some(x) = self.as_const(a) {
                return self.constant(x.powf(e));
            }
        }
        self.intern(Node::Powf(a, b))
    }

    /// An elementary function.
    pub fn unary(&mut self, f: Unary, a: Id) -> Id {
        if let Some(x) = self.as_const(a) {
            return self.constant(f.apply(x));
        }
        match (f, self.node(a)) {
            (Unary::Abs, Node::Neg(x)) => return self.unary(Unary::Abs, x),
            (Unary::Abs, Node::Unary(Unary::Abs, _)) => return a,
            (Unary::Sign, Node::Neg(x)) => {
                let s = self.unary(Unary::Sign, x);
                return self.neg(s);
            }
            (Unary::Sin | Unary::Tan | Unary::Asin | Unary::Atan, Node::Neg(x)) => {
                let s = self.unary(f, x);
                return self.neg(s);
            }
            (Unary::Cos, Node::Neg(x)) => return self.unary(Unary::Cos, x),
            _ => {}
        }
        self.intern(Node::Unary(f, a))
    }

    /// `sin(a)`.
    pub fn sin(&mut self, a: Id) -> Id {
        self.unary(Unary::Sin, a)
    }

    /// `cos(a)`.
    pub fn cos(&mut self, a: Id) -> Id {
        self.unary(Unary::Cos, a)
    }

    /// Branch-free `if a > b { t } else { e }`.
    pub fn select_gt(&mut self, a: Id, b: Id, t: Id, e: Id) -> Id {
        if t == e {
            return t;
        }
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return if x > y { t } else { e };
        }
        self.intern(Node::Select(a, b, t, e))
    }

    /// `max(a, b)`, as the function table defines it (a choice).
    pub fn max(&mut self, a: Id, b: Id) -> Id {
        vdyn_model::func::Binary::Max.expand(self, a, b)
    }

    /// `min(a, b)`, as the function table defines it (a choice).
    pub fn min(&mut self, a: Id, b: Id) -> Id {
        vdyn_model::func::Binary::Min.expand(self, a, b)
    }

    /// Sum of many terms (zero for none).
    pub fn sum(&mut self, terms: impl IntoIterator<Item = Id>) -> Id {
        let mut acc = self.constant(0.0);
        for t in terms {
            acc = self.add(acc, t);
        }
        acc
    }

    /// `Σ ±t` of signed terms, collected like terms first: a term and its negation cancel,
    /// a term repeated is one product with its count (`t + t` is `2·t`). The terms that
    /// vary are added latest-built first, so that sums over sets sharing their latest terms
    /// (the forces on one body, reaching several coordinates through a joint) share that
    /// partial sum; the parameter-only terms are added last, as one sum to hoist. Exact in
    /// real arithmetic.
    pub fn signed_sum(&mut self, terms: impl IntoIterator<Item = (bool, Id)>) -> Id {
        let mut order: Vec<Id> = Vec::new();
        let mut count: HashMap<Id, i32> = HashMap::new();
        for (negated, t) in terms {
            let (base, sign) = match self.node(t) {
                Node::Neg(x) => (x, !negated),
                _ => (t, negated),
            };
            let c = count.entry(base).or_insert_with(|| {
                order.push(base);
                0
            });
            *c += if sign { -1 } else { 1 };
        }
        let (params, mut varying): (Vec<Id>, Vec<Id>) =
            order.into_iter().partition(|&t| self.deps(t).params_only());
        varying.sort_unstable_by(|a, b| b.cmp(a));
        let varying = self.counted_sum(&varying, &count);
        let params = self.counted_sum(&params, &count);
        self.add(varying, params)
    }

    /// `Σ count(t)·t` over `terms` as the sum of the positive terms minus the sum of the
    /// negative ones (one negation, not one per term), each left to right.
    fn counted_sum(&mut self, terms: &[Id], count: &HashMap<Id, i32>) -> Id {
        let zero = self.constant(0.0);
        let (mut positive, mut negative) = (zero, zero);
        for &t in terms {
            let c = count[&t];
            let term = match c.abs() {
                0 => continue,
                1 => t,
                m => {
                    let k = self.constant(f64::from(m));
                    self.mul(k, t)
                }
            };
            if c > 0 {
                positive = self.add(positive, term);
            } else {
                negative = self.add(negative, term);
            }
        }
        self.sub(positive, negative)
    }

    /// The children of a node.
    pub fn children(&self, id: Id) -> impl Iterator<Item = Id> {
        node_children(self.node(id)).into_iter().flatten()
    }

    /// Computes a value for `root` from values of nodes below it, children first: `f(g, id,
    /// node, memo)` runs once for each node not yet in `memo`, after every node `visit(node)`
    /// names (in that order, as a recursive walk would), and its result is stored in `memo`.
    /// Iterative (an explicit stack), so a graph of any depth is safe.
    pub fn post_order<T: Copy, E>(
        &mut self,
        root: Id,
        memo: &mut HashMap<Id, T>,
        visit: impl Fn(Node) -> [Option<Id>; 4],
        mut f: impl FnMut(&mut Graph, Id, Node, &HashMap<Id, T>) -> Result<T, E>,
    ) -> Result<T, E> {
        let mut stack = vec![(root, false)];
        while let Some((id, ready)) = stack.pop() {
            if memo.contains_key(&id) {
                continue;
            }
            let node = self.node(id);
            if !ready {
                stack.push((id, true));
                // Pushed last-first so that the first is visited first.
                for c in visit(node).into_iter().rev().flatten() {
                    if !memo.contains_key(&c) {
                        stack.push((c, false));
                    }
                }
                continue;
            }
            let value = f(self, id, node, memo)?;
            memo.insert(id, value);
        }
        Ok(memo[&root])
    }

    /// Replace leaves by other nodes everywhere below `root`, rebuilding (and re-simplifying)
    /// what changes.
    ///
    /// Iterative (children before parents, in the order a recursive walk would visit them), so
    /// a graph of any depth is safe.
    pub fn substitute(&mut self, root: Id, map: &HashMap<Leaf, Id>) -> Id {
        let mut memo: HashMap<Id, Id> = HashMap::new();
        let rebuilt = self.post_order(root, &mut memo, node_children, |g, id, node, memo| {
            let s = |x: Id| memo[&x];
            Ok::<_, std::convert::Infallible>(match node {
                Node::Const(_) => id,
                Node::Leaf(l) => map.get(&l).copied().unwrap_or(id),
                Node::Add(a, b) => g.add(s(a), s(b)),
                Node::Mul(a, b) => g.mul(s(a), s(b)),
                Node::Div(a, b) => g.div(s(a), s(b)),
                Node::Powf(a, b) => g.powf(s(a), s(b)),
                Node::Neg(a) => g.neg(s(a)),
                Node::Powi(a, n) => g.powi(s(a), n),
                Node::Unary(f, a) => g.unary(f, s(a)),
                Node::Select(a, b, t, e) => g.select_gt(s(a), s(b), s(t), s(e)),
            })
        });
        match rebuilt {
            Ok(id) => id,
            Err(never) => match never {},
        }
    }
}

/// The graph as an algebra: the function table writes derivatives and definitions in it.
impl vdyn_model::func::Algebra for Graph {
    type Value = Id;
    fn constant(&mut self, v: f64) -> Id {
        Graph::constant(self, v)
    }
    fn add(&mut self, a: Id, b: Id) -> Id {
        Graph::add(self, a, b)
    }
    fn sub(&mut self, a: Id, b: Id) -> Id {
        Graph::sub(self, a, b)
    }
    fn mul(&mut self, a: Id, b: Id) -> Id {
        Graph::mul(self, a, b)
    }
    fn div(&mut self, a: Id, b: Id) -> Id {
        Graph::div(self, a, b)
    }
    fn neg(&mut self, a: Id) -> Id {
        Graph::neg(self, a)
    }
    fn powi(&mut self, a: Id, n: i32) -> Id {
        Graph::powi(self, a, n)
    }
    fn unary(&mut self, f: Unary, a: Id) -> Id {
        Graph::unary(self, f, a)
    }
    fn select_gt(&mut self, a: Id, b: Id, t: Id, e: Id) -> Id {
        Graph::select_gt(self, a, b, t, e)
    }
}

/// The operands of a node, in order.
pub fn node_children(node: Node) -> [Option<Id>; 4] {
    match node {
        Node::Const(_) | Node::Leaf(_) => [None; 4],
        Node::Neg(a) | Node::Powi(a, _) | Node::Unary(_, a) => [Some(a), None, None, None],
        Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) | Node::Powf(a, b) => {
            [Some(a), Some(b), None, None]
        }
        Node::Select(a, b, t, e) => [Some(a), Some(b), Some(t), Some(e)],
    }
}

/// A chain `n` levels deep, `e = sin(e) + x`, for the tests of deep graphs.
#[cfg(test)]
pub(crate) fn deep_chain(g: &mut Graph, n: usize) -> Id {
    let x = g.leaf(Leaf::Coord(0));
    let mut e = x;
    for _ in 0..n {
        let s = g.sin(e);
        e = g.add(s, x);
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_subexpressions_are_one_node() {
        let mut g = Graph::new();
        let x = g.leaf(Leaf::Coord(0));
        let y = g.leaf(Leaf::Coord(1));
        let a = g.add(x, y);
        let b = g.add(y, x);
        assert_eq!(a, b);
        let s1 = g.sin(a);
        let s2 = g.sin(b);
        assert_eq!(s1, s2);
    }

    #[test]
    fn signed_sums_collect_like_terms_and_share_their_latest_terms() {
        let mut g = Graph::new();
        let (x, y, z) = (
            g.leaf(Leaf::Coord(0)),
            g.leaf(Leaf::Coord(1)),
            g.leaf(Leaf::Coord(2)),
        );
        let p = g.leaf(Leaf::Param(0));
        let nx = g.neg(x);
        // x - x cancels, y + y is 2·y, the parameter comes last.
        let s = g.signed_sum([(false, x), (false, y), (false, p), (true, x), (false, y)]);
        let two = g.constant(2.0);
        let two_y = g.mul(two, y);
        assert_eq!(s, g.add(two_y, p));
        // A negated term and a negated negation are the same term.
        assert_eq!(g.signed_sum([(true, nx)]), x);
        // Only negative terms: one negation of their sum.
        let zy = g.add(z, y);
        assert_eq!(g.signed_sum([(true, y), (true, z)]), g.neg(zy));
        // {x, y, z} and {y, z} share the sum of their latest terms, z + y.
        let all = g.signed_sum([(false, x), (false, y), (false, z)]);
        assert_eq!(all, g.add(zy, x));
        assert_eq!(g.signed_sum([(false, z), (false, y)]), zy);
    }

    #[test]
    fn identities_fold() {
        let mut g = Graph::new();
        let x = g.leaf(Leaf::Coord(0));
        let zero = g.constant(0.0);
        let one = g.constant(1.0);
        assert_eq!(g.add(x, zero), x);
        assert_eq!(g.mul(x, one), x);
        assert_eq!(g.mul(x, zero), zero);
        let nx = g.neg(x);
        assert_eq!(g.neg(nx), x);
        assert_eq!(g.add(x, nx), zero);
        assert_eq!(g.sub(x, x), zero);
        let two = g.constant(2.0);
        let three = g.constant(3.0);
        let six = g.mul(two, three);
        assert_eq!(g.as_const(six), Some(6.0));
    }

    #[test]
    fn params_only_tracks_dependencies() {
        let mut g = Graph::new();
        let p = g.leaf(Leaf::Param(0));
        let q = g.leaf(Leaf::Coord(0));
        let pp = g.mul(p, p);
        let pq = g.mul(p, q);
        assert!(g.deps(pp).params_only());
        assert!(!g.deps(pq).params_only());
    }

    #[test]
    fn substitution_of_deep_graphs_is_iterative() {
        let handle = std::thread::Builder::new()
            .stack_size(256 << 10)
            .spawn(|| {
                let mut g = Graph::new();
                let e = deep_chain(&mut g, 300_000);
                let zero = g.constant(0.0);
                let r = g.substitute(e, &HashMap::from([(Leaf::Coord(0), zero)]));
                g.as_const(r)
            })
            .unwrap();
        assert_eq!(handle.join().unwrap(), Some(0.0));
    }

    #[test]
    fn substitution_resimplifies() {
        let mut g = Graph::new();
        let q = g.leaf(Leaf::Coord(0));
        let v = g.leaf(Leaf::Vel(0));
        let e = g.mul(q, v);
        let zero = g.constant(0.0);
        let r = g.substitute(e, &HashMap::from([(Leaf::Vel(0), zero)]));
        assert_eq!(r, zero);
    }
}
