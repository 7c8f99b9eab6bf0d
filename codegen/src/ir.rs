//! The symbolic IR: a hash-consed expression DAG with simplification at construction.
//!
//! Every node is created through [`Graph`], which folds constants, applies algebraic
//! identities (`x + 0`, `x·1`, `x·0`, `--x`, …), orders the operands of commutative
//! operations and returns the existing node when an identical one was built before. Equal
//! subexpressions are therefore one node: common-subexpression elimination is a property
//! of the graph, not a pass. Children are always created before their parents, so node ids
//! are a topological order.

use std::collections::{HashMap, HashSet};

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

    /// True when the node is fixed while a model runs: parameters, constants and static ride
    /// deflections only (what the kernels can read from the cache).
    pub fn fixed(self) -> bool {
        self.0 & !Self::RIDE == 0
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
    /// The signed sums built, by their terms and counts (sorted).
    sums: HashMap<Vec<(Id, i32)>, Id>,
    /// The terms and counts of each signed sum built (of two terms or more), by its node
    /// (without its sign).
    sum_parts: HashMap<Id, Vec<(Id, i32)>>,
    /// The signed sums each term is part of, in the order they were built.
    sums_with: HashMap<Id, Vec<Id>>,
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
        // a·v + b·v with parameter-only a, b is (a + b)·v (distributivity; the sum hoisted):
        // the partials of frame points, `l·cos(pitch) + lk·cos(pitch)`.
        if let (Some((pa, va, na)), Some((pb, vb, nb))) = (self.scaled_term(a), self.scaled_term(b))
        {
            if va == vb {
                let k = match (na, nb) {
                    (false, false) => self.add(pa, pb),
                    (false, true) => self.sub(pa, pb),
                    (true, false) => self.sub(pb, pa),
                    (true, true) => {
                        let s = self.add(pa, pb);
                        self.neg(s)
                    }
                };
                return self.mul(k, va);
            }
        }
        // (-x) + (-y) is -(x + y): one negation, which a user absorbs (the same value to
        // the bit). Not for a parameter-only negation, which the kernels read from the cache.
        if let (Node::Neg(x), Node::Neg(y)) = (self.node(a), self.node(b)) {
            if !self.deps(a).fixed() && !self.deps(b).fixed() {
                let s = self.add(x, y);
                return self.neg(s);
            }
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Add(a, b))
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        if a == b {
            return self.constant(0.0);
        }
        // a - (c + p), p parameter-only, is (a - c) - p when a - c was built (an air
        // spring's deflection from its damper's: the seats differ by a level).
        if let Node::Add(x, y) = self.node(b) {
            for (c, p) in [(x, y), (y, x)] {
                if !self.deps(p).fixed() || self.deps(c).fixed() {
                    continue;
                }
                let nc = self.lookup(Node::Neg(c));
                let (lo, hi) = match nc {
                    Some(nc) if a <= nc => (a, nc),
                    Some(nc) => (nc, a),
                    None => continue,
                };
                if let Some(ac) = self.lookup(Node::Add(lo, hi)) {
                    return self.sub(ac, p);
                }
            }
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
        // Fixed factors gather (`c·(p·y)` is `(c·p)·y`, the product hoisted, or one
        // constant), and constants stay outside varying products (`(c·x)·y` is `c·(x·y)`),
        // so that the `2` of a square's tangent meets the `½` of a root's.
        for (c, x) in [(a, b), (b, a)] {
            if !self.deps(c).fixed() || self.deps(x).fixed() {
                continue;
            }
            if let Node::Mul(p, y) = self.node(x) {
                for (p, y) in [(p, y), (y, p)] {
                    if self.deps(p).fixed() {
                        let k = self.mul(c, p);
                        return self.mul(k, y);
                    }
                }
            }
        }
        for (cx, y) in [(a, b), (b, a)] {
            if self.deps(y).fixed() {
                continue;
            }
            if let Node::Mul(c, x) = self.node(cx) {
                for (c, x) in [(c, x), (x, c)] {
                    if self.as_const(c).is_some() && !self.deps(x).fixed() {
                        let xy = self.mul(x, y);
                        return self.mul(c, xy);
                    }
                }
            }
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Mul(a, b))
    }

    /// `x·p` as one product even when `p` is a negation (which [`Graph::mul`] pulls out):
    /// for a parameter-only `-p`, read from the cache.
    pub fn scaled(&mut self, x: Id, p: Id) -> Id {
        match self.node(p) {
            Node::Neg(_) => {
                let (a, b) = if x <= p { (x, p) } else { (p, x) };
                self.intern(Node::Mul(a, b))
            }
            _ => self.mul(x, p),
        }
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
        // A negative constant over b is the negation of its magnitude over b, so that
        // `-1/a` and `1/a` share one quotient.
        if let Some(x) = self.as_const(a).filter(|x| *x < 0.0) {
            let m = self.constant(-x);
            let q = self.div(m, b);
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
        // (-x)^n is x^n for even n, -(x^n) for odd n (the same value to the bit).
        if let Node::Neg(x) = self.node(a) {
            let p = self.powi(x, n);
            return if n % 2 == 0 { p } else { self.neg(p) };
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
    /// a term repeated is one product with its count (`t + t` is `2·t`). A term that is a
    /// sum built here before stands for its terms, and sums built before whose terms are
    /// among this one's (the largest first) are reused as one term each: a coordinate's
    /// forces reach another through a joint as the sums already made. A sum whose negation
    /// was built before is that sum's negation (`b - a` after `a - b`). The terms that vary
    /// are added latest-built first, so that sums over sets sharing their latest terms share
    /// that partial sum; the parameter-only terms are added last, as one sum to hoist.
    /// Exact in real arithmetic.
    pub fn signed_sum(&mut self, terms: impl IntoIterator<Item = (bool, Id)>) -> Id {
        let mut count: HashMap<Id, i32> = HashMap::new();
        for (negated, t) in terms {
            let (base, sign) = match self.node(t) {
                Node::Neg(x) => (x, !negated),
                _ => (t, negated),
            };
            let s = if sign { -1 } else { 1 };
            match self.sum_parts.get(&base) {
                Some(parts) => {
                    for &(u, c) in parts {
                        *count.entry(u).or_default() += s * c;
                    }
                }
                None => *count.entry(base).or_default() += s,
            }
        }
        let mut key: Vec<(Id, i32)> = count.into_iter().filter(|&(_, c)| c != 0).collect();
        key.sort_unstable();
        let key = self.gather_monomials(key);
        if let Some(&sum) = self.sums.get(&key) {
            return sum;
        }
        let negated: Vec<(Id, i32)> = key.iter().map(|&(t, c)| (t, -c)).collect();
        if let Some(&sum) = self.sums.get(&negated) {
            return self.neg(sum);
        }
        let mut rest: HashMap<Id, i32> = key.iter().copied().collect();
        while let Some((s, k)) = self.largest_cover(&key, &rest) {
            for &(u, c) in &self.sum_parts[&s] {
                *rest.get_mut(&u).expect("a cover's terms are the sum's") -= k * c;
            }
            *rest.entry(s).or_default() += k;
        }
        let count: HashMap<Id, i32> = rest.into_iter().filter(|&(_, c)| c != 0).collect();
        let mut order: Vec<Id> = count.keys().copied().collect();
        order.sort_unstable();
        let (params, mut varying): (Vec<Id>, Vec<Id>) =
            order.into_iter().partition(|&t| self.deps(t).fixed());
        varying.sort_unstable_by(|a, b| b.cmp(a));
        let varying = self.counted_sum(&varying, &count);
        let params = self.counted_sum(&params, &count);
        let sum = self.add(varying, params);
        self.remember_sum(key, sum);
        sum
    }

    /// Terms `a·v` with a fixed `a` and one varying `v` (two or more, `v` itself among them
    /// as `1·v`) as one term `(Σ ±a)·v`, the sum of the fixed factors hoisted
    /// (distributivity: the rockers' and the frame's `lk1·φ̇²·sin φ` in one product). `key`
    /// sorted, and so the result.
    fn gather_monomials(&mut self, key: Vec<(Id, i32)>) -> Vec<(Id, i32)> {
        let mut by_monomial: Vec<(Id, Vec<(Id, i32)>)> = Vec::new();
        let mut rest: Vec<(Id, i32)> = Vec::new();
        for &(t, c) in &key {
            if self.deps(t).fixed() {
                rest.push((t, c));
                continue;
            }
            let (a, v) = self.split_parameters(t);
            match by_monomial.iter_mut().find(|(w, _)| *w == v) {
                Some((_, list)) => list.push((a, c)),
                None => by_monomial.push((v, vec![(a, c)])),
            }
        }
        if by_monomial.iter().all(|(_, list)| list.len() < 2) {
            return key;
        }
        let mut count: HashMap<Id, i32> = rest.into_iter().collect();
        for (v, list) in by_monomial {
            if let [(a, c)] = list[..] {
                let t = if self.as_const(a) == Some(1.0) {
                    v
                } else {
                    self.mul(a, v)
                };
                *count.entry(t).or_default() += c;
                continue;
            }
            let coefficients: Vec<(bool, Id)> = list
                .iter()
                .flat_map(|&(a, c)| std::iter::repeat_n((c < 0, a), c.unsigned_abs() as usize))
                .collect();
            let a = self.signed_sum(coefficients);
            let t = self.mul(a, v);
            let (base, negated) = match self.node(t) {
                Node::Neg(x) => (x, true),
                _ => (t, false),
            };
            if self.as_const(base) != Some(0.0) {
                *count.entry(base).or_default() += if negated { -1 } else { 1 };
            }
        }
        let mut key: Vec<(Id, i32)> = count.into_iter().filter(|&(_, c)| c != 0).collect();
        key.sort_unstable();
        key
    }

    /// The largest sum built before (two terms or more) whose terms, with one sign `k`, are
    /// among `rest`'s, as `(sum, k)`.
    fn largest_cover(&self, key: &[(Id, i32)], rest: &HashMap<Id, i32>) -> Option<(Id, i32)> {
        let mut best: Option<(usize, Id, i32)> = None;
        for &(t, _) in key {
            if rest.get(&t).copied().unwrap_or(0) == 0 {
                continue;
            }
            for &s in self.sums_with.get(&t).into_iter().flatten() {
                let parts = &self.sum_parts[&s];
                if best.is_some_and(|(n, b, _)| {
                    (n, std::cmp::Reverse(b)) >= (parts.len(), std::cmp::Reverse(s))
                }) {
                    continue;
                }
                let r = |u: Id| rest.get(&u).copied().unwrap_or(0);
                let k = (r(parts[0].0) * parts[0].1).signum();
                let fits = k != 0
                    && parts
                        .iter()
                        .all(|&(u, c)| r(u) * k * c > 0 && r(u).abs() >= c.abs());
                if fits {
                    best = Some((parts.len(), s, k));
                }
            }
        }
        best.map(|(_, s, k)| (s, k))
    }

    /// Record a signed sum of the (sorted, nonzero) terms `key` built as `sum`.
    fn remember_sum(&mut self, key: Vec<(Id, i32)>, sum: Id) {
        let (base, sign) = match self.node(sum) {
            Node::Neg(x) => (x, -1),
            _ => (sum, 1),
        };
        if key.len() >= 2
            && !self.sum_parts.contains_key(&base)
            && !matches!(self.node(base), Node::Const(_))
        {
            let parts: Vec<(Id, i32)> = key.iter().map(|&(u, c)| (u, sign * c)).collect();
            for &(u, _) in &parts {
                self.sums_with.entry(u).or_default().push(base);
            }
            self.sum_parts.insert(base, parts);
        }
        self.sums.entry(key).or_insert(sum);
    }

    /// `Σ ±p·f` over signed products `(negated, p, f)`, as `Σ_p p·(Σ ±f)`: the factors `f`
    /// of the same `p` up to sign added before one product (distributivity, exact in real
    /// arithmetic), a unit `p`'s factors terms of the outer sum; every sum a
    /// [`Graph::signed_sum`], groups and their factors in the order they came.
    pub fn signed_dot(&mut self, terms: impl IntoIterator<Item = (bool, Id, Id)>) -> Id {
        // Per magnitude of `p`: the sign of its first term, and the factors with their signs
        // relative to it.
        type Group = (Id, bool, Vec<(bool, Id)>);
        let mut groups: Vec<Group> = Vec::new();
        let mut group_of: HashMap<Id, usize> = HashMap::new();
        for (negated, p, f) in terms {
            let (base, flipped) = self.unsigned(p);
            let i = *group_of.entry(base).or_insert_with(|| {
                groups.push((base, negated, Vec::new()));
                groups.len() - 1
            });
            let sign = negated != groups[i].1;
            groups[i].2.push((sign != flipped, f));
        }
        // Products `(a·v)·s` with a parameter-only `a` by their varying factor `v`: more than
        // one is `v·(Σ ±a·s)` (two partials `w·cos φ` and `b·cos φ`: one product by cos φ).
        let mut products: Vec<(bool, Id)> = Vec::new();
        type ByVarying = (Id, Vec<(bool, Id, Id)>);
        let mut by_varying: Vec<ByVarying> = Vec::new();
        for (p, sign, factors) in groups {
            if self.as_const(p) == Some(1.0) {
                products.extend(factors.into_iter().map(|(n, f)| (n != sign, f)));
                continue;
            }
            let s = self.signed_sum(factors);
            let (a, v) = self.coefficient_and_monomial(p);
            match by_varying.iter_mut().find(|(w, _)| *w == v) {
                Some((_, list)) => list.push((sign, a, s)),
                None => by_varying.push((v, vec![(sign, a, s)])),
            }
        }
        for (v, list) in by_varying {
            if let [(sign, a, s)] = list[..] {
                let p = self.mul(a, v);
                products.push((sign, self.mul(p, s)));
            } else {
                let inner = self.distributed(&list);
                let inner = self.signed_sum(inner);
                products.push((false, self.mul(v, inner)));
            }
        }
        self.signed_sum(products)
    }

    /// The terms `±a·s` of `list` (`a` fixed), each sum `s` distributed into `Σ ±a·s_j` when
    /// two terms of them, of one `s` or of two, have one varying monomial (which
    /// [`Graph::signed_sum`] then gathers into one product: the frame's and the rockers'
    /// `lk1·φ̇1²·sin φ1` on the semi-trailer's pitch); else `a·s` as they are.
    fn distributed(&mut self, list: &[(bool, Id, Id)]) -> Vec<(bool, Id)> {
        let mut expanded = Vec::new();
        let mut monomials = HashSet::new();
        let mut collide = false;
        for &(sign, a, s) in list {
            for (negated, t) in self.sum_terms(s) {
                let (_, v) = self.split_parameters(t);
                collide |= !self.deps(v).fixed() && !monomials.insert(v);
                expanded.push((sign != negated, a, t));
            }
        }
        let pairs: Vec<(bool, Id, Id)> = if collide { expanded } else { list.to_vec() };
        pairs
            .into_iter()
            .map(|(sign, a, t)| (sign, self.mul(a, t)))
            .collect()
    }

    /// `±p·v` with a parameter-only `p` and a varying `v`, as `(p, v, negated)`.
    fn scaled_term(&self, x: Id) -> Option<(Id, Id, bool)> {
        let (m, negated) = match self.node(x) {
            Node::Neg(m) => (m, true),
            _ => (x, false),
        };
        let Node::Mul(a, b) = self.node(m) else {
            return None;
        };
        [(a, b), (b, a)]
            .into_iter()
            .find(|&(p, v)| self.deps(p).fixed() && !self.deps(v).fixed())
            .map(|(p, v)| (p, v, negated))
    }

    /// The terms of a sum, through its additions and negations, as `(negated, term)` in the
    /// order an infix walk meets them (a value that is no sum is its own one term).
    /// Iterative, so a sum of any depth is safe.
    pub fn sum_terms(&self, e: Id) -> Vec<(bool, Id)> {
        let mut terms = Vec::new();
        let mut stack = vec![(false, e)];
        while let Some((negated, x)) = stack.pop() {
            match self.node(x) {
                Node::Add(a, b) => {
                    stack.push((negated, b));
                    stack.push((negated, a));
                }
                Node::Neg(a) => stack.push((!negated, a)),
                _ => terms.push((negated, x)),
            }
        }
        terms
    }

    /// A value as `(a, v)`, `a` fixed and `v` varying (1 when the value is fixed): through
    /// negations (`-x` as `(a, -v)`) and divisions by fixed values (`x/b` as `(a/b, v)`), a
    /// product with a fixed factor is split there, any other varying value is `(1, value)`.
    /// Exact in real arithmetic.
    pub fn coefficient_and_monomial(&mut self, p: Id) -> (Id, Id) {
        if self.deps(p).fixed() {
            return (p, self.constant(1.0));
        }
        let (mut x, mut negated, mut divisors) = (p, false, Vec::new());
        loop {
            match self.node(x) {
                Node::Neg(y) => {
                    negated = !negated;
                    x = y;
                }
                Node::Div(y, b) if self.deps(b).fixed() => {
                    divisors.push(b);
                    x = y;
                }
                _ => break,
            }
        }
        let (mut a, v) = self.split_parameters(x);
        for b in divisors {
            a = self.div(a, b);
        }
        (a, if negated { self.neg(v) } else { v })
    }

    /// A product as `(a, v)` with `a` its parameter-only factor (1 for none) and `v` the rest.
    fn split_parameters(&mut self, p: Id) -> (Id, Id) {
        if let Node::Mul(x, y) = self.node(p) {
            for (a, v) in [(x, y), (y, x)] {
                if self.deps(a).fixed() && !self.deps(v).fixed() {
                    return (a, v);
                }
            }
        }
        (self.constant(1.0), p)
    }

    /// A node as `(magnitude, negated)`: `-x` is `(x, true)`, a negative constant `c` is
    /// `(|c|, true)`.
    pub fn unsigned(&mut self, id: Id) -> (Id, bool) {
        match self.node(id) {
            Node::Neg(x) => (x, true),
            Node::Const(bits) if f64::from_bits(bits) < 0.0 => {
                (self.constant(-f64::from_bits(bits)), true)
            }
            _ => (id, false),
        }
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

    /// Every node at or below `roots`.
    pub fn reachable(&self, roots: &[Id]) -> HashSet<Id> {
        let mut seen = HashSet::new();
        let mut stack = roots.to_vec();
        while let Some(id) = stack.pop() {
            if seen.insert(id) {
                stack.extend(self.children(id));
            }
        }
        seen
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

/// The leaves of coordinates `0..N`, for tests.
#[cfg(test)]
pub(crate) fn coords<const N: usize>(g: &mut Graph) -> [Id; N] {
    std::array::from_fn(|k| g.leaf(Leaf::Coord(k as u32)))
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
        let [x, y, z] = coords(&mut g);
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
    fn negations_and_constants_gather() {
        let mut g = Graph::new();
        let (x, y) = (g.leaf(Leaf::Coord(0)), g.leaf(Leaf::Coord(1)));
        let p = g.leaf(Leaf::Param(0));
        let (nx, ny) = (g.neg(x), g.neg(y));
        // (-x) + (-y) is -(x + y); with a parameter-only negation (a cache read) it stays.
        let xy = g.add(x, y);
        assert_eq!(g.add(nx, ny), g.neg(xy));
        let np = g.neg(p);
        let sum = g.add(np, nx);
        assert_eq!(g.node(sum), Node::Add(nx, np));
        // -1/p is -(1/p).
        let (m1, one) = (g.constant(-1.0), g.constant(1.0));
        let inv = g.div(one, p);
        assert_eq!(g.div(m1, p), g.neg(inv));
        // p·x + q·x and p·x - q·x are one product by x.
        let q = g.leaf(Leaf::Param(1));
        let (px_, qx) = (g.mul(p, x), g.mul(q, x));
        let (pq, p_q) = (g.add(p, q), g.sub(p, q));
        assert_eq!(g.add(px_, qx), g.mul(pq, x));
        assert_eq!(g.sub(px_, qx), g.mul(p_q, x));
        // a - (c + p) reuses a - c.
        let c_p = g.add(y, p);
        let x_y = g.sub(x, y);
        let x_yp = g.sub(x, c_p);
        assert_eq!(x_yp, g.sub(x_y, p));
        // ½·(2·(x·y)), (2·x)·y and ½·(p·x) gather their constants.
        let (half, two) = (g.constant(0.5), g.constant(2.0));
        let x_y = g.mul(x, y);
        let two_x = g.mul(two, x);
        let two_x_y = g.mul(two_x, y);
        assert_eq!(two_x_y, g.mul(two, x_y));
        assert_eq!(g.mul(half, two_x_y), x_y);
        let px = g.mul(p, x);
        let hp = g.mul(half, p);
        assert_eq!(g.mul(half, px), g.mul(hp, x));
    }

    #[test]
    fn dots_share_factors_and_a_difference_is_its_reverse_negated() {
        let mut g = Graph::new();
        let [x, y, z] = coords(&mut g);
        let one = g.constant(1.0);
        let nx = g.neg(x);
        // z - x·y + (-x)·z: one product x·(y + z), the unit factor's term spliced.
        let d = g.signed_dot([(false, one, z), (true, x, y), (false, nx, z)]);
        let yz = g.add(y, z);
        let p = g.mul(x, yz);
        let np = g.neg(p);
        assert_eq!(d, g.add(z, np));
        // y - z after z - y is its negation.
        let zy = g.signed_sum([(false, z), (true, y)]);
        let yz = g.signed_sum([(false, y), (true, z)]);
        assert_eq!(yz, g.neg(zy));
    }

    #[test]
    fn sums_reuse_sums_of_their_terms_and_products_share_a_varying_factor() {
        let mut g = Graph::new();
        let t: Vec<Id> = (0..5).map(|k| g.leaf(Leaf::Coord(k))).collect();
        let ab = g.signed_sum([(false, t[0]), (false, t[1])]);
        let cd = g.signed_sum([(false, t[2]), (false, t[3])]);
        // a + b + c + d + e is (a + b) + (c + d) + e: two sums reused.
        let all = g.signed_sum([
            (false, t[4]),
            (false, t[3]),
            (false, t[2]),
            (false, t[1]),
            (false, t[0]),
        ]);
        let mut seen = std::collections::HashSet::new();
        let mut stack = vec![all];
        while let Some(id) = stack.pop() {
            if seen.insert(id) {
                stack.extend(g.children(id));
            }
        }
        assert!(seen.contains(&ab) && seen.contains(&cd));
        // w·cos·f + b·cos·h is cos·(w·f + b·h).
        let (w, b) = (g.leaf(Leaf::Param(0)), g.leaf(Leaf::Param(1)));
        let c = g.cos(t[0]);
        let (wc, bc) = (g.mul(w, c), g.mul(b, c));
        let d = g.signed_dot([(false, wc, t[1]), (false, bc, t[2])]);
        let (wf, bh) = (g.mul(w, t[1]), g.mul(b, t[2]));
        let inner = g.signed_sum([(false, wf), (false, bh)]);
        assert_eq!(d, g.mul(c, inner));
    }

    #[test]
    fn monomials_are_split_through_negations_and_fixed_divisors() {
        let mut g = Graph::new();
        let [x, y] = coords(&mut g);
        let (p, q, w) = (
            g.leaf(Leaf::Param(0)),
            g.leaf(Leaf::Param(1)),
            g.leaf(Leaf::Param(2)),
        );
        let c = g.cos(x);
        // -(p·cos x)/q is (p/q)·(-cos x), exactly.
        let pc = g.mul(p, c);
        let e = g.div(pc, q);
        let e = g.neg(e);
        let (a, v) = g.coefficient_and_monomial(e);
        assert_eq!(a, g.div(p, q));
        assert_eq!(v, g.neg(c));
        let value = |g: &Graph, id| {
            crate::eval::eval(g, id, &|l| match l {
                Leaf::Coord(0) => 0.7,
                Leaf::Coord(1) => -1.3,
                Leaf::Param(0) => 2.5,
                Leaf::Param(1) => 3.0,
                Leaf::Param(2) => 0.4,
                _ => unreachable!(),
            })
        };
        let av = g.mul(a, v);
        assert!((value(&g, av) - value(&g, e)).abs() <= 1e-15);
        // A fixed value is its own coefficient.
        let one = g.constant(1.0);
        assert_eq!(g.coefficient_and_monomial(p), (p, one));
        // So a dot's partials `w·cos x` and `(p·cos x)/q` share one product by cos x.
        let wc = g.mul(w, c);
        let d = g.signed_dot([(false, wc, y), (false, e, x)]);
        let products = g
            .reachable(&[d])
            .into_iter()
            .filter(|&n| matches!(g.node(n), Node::Mul(a, b) if a == c || b == c))
            .count();
        assert_eq!(products, 1, "{:?}", g.node(d));
        let (wy, ex) = (g.mul(wc, y), g.mul(e, x));
        let direct = g.add(wy, ex);
        assert!(
            (value(&g, d) - value(&g, direct)).abs() <= 1e-15 * (1.0 + value(&g, direct).abs())
        );
    }

    #[test]
    fn terms_of_one_monomial_gather_and_dots_distribute_over_sums_that_share_one() {
        let mut g = Graph::new();
        let [x, y, z] = coords(&mut g);
        let [a, b, p, q]: [Id; 4] = std::array::from_fn(|i| g.leaf(Leaf::Param(i as u32)));
        let value = |g: &Graph, id| {
            crate::eval::eval(g, id, &|l| match l {
                Leaf::Coord(k) => [0.3, -0.8, 1.1][k as usize],
                Leaf::Param(i) => [2.0, -0.7, 1.9, 0.45][i as usize],
                _ => unreachable!(),
            })
        };
        let close = |u: f64, w: f64| (u - w).abs() <= 1e-14 * (1.0 + w.abs());
        let products_by = |g: &Graph, root: Id, v: Id| {
            g.reachable(&[root])
                .into_iter()
                .filter(|&n| matches!(g.node(n), Node::Mul(l, r) if l == v || r == v))
                .count()
        };
        // p·sin x + q·sin x - sin x is one product (p + q - 1)·sin x.
        let sx = g.sin(x);
        let (psx, qsx) = (g.mul(p, sx), g.mul(q, sx));
        let sum = g.signed_sum([(false, psx), (false, qsx), (true, sx)]);
        assert_eq!(products_by(&g, sum, sx), 1);
        let (u, w) = (g.add(psx, qsx), g.sub(psx, sx));
        let direct = g.add(u, w);
        let direct = g.sub(direct, psx);
        assert!(close(value(&g, sum), value(&g, direct)));
        // a·cos z·(p·sin x + sin y) + b·cos z·(q·sin x - sin y): the sums distributed, sin x
        // and sin y in one product each: cos z·((a·p + b·q)·sin x + (a - b)·sin y).
        let sy = g.sin(y);
        let s1 = g.signed_sum([(false, psx), (false, sy)]);
        let s2 = g.signed_sum([(false, qsx), (true, sy)]);
        let cz = g.cos(z);
        let (acz, bcz) = (g.mul(a, cz), g.mul(b, cz));
        let d = g.signed_dot([(false, acz, s1), (false, bcz, s2)]);
        assert_eq!(products_by(&g, d, sx), 1);
        assert_eq!(products_by(&g, d, sy), 1);
        let (t1, t2) = (g.mul(acz, s1), g.mul(bcz, s2));
        let direct = g.add(t1, t2);
        assert!(close(value(&g, d), value(&g, direct)));
        // A sum's terms through its additions and negations.
        let n = g.neg(s2);
        let e = g.add(s1, n);
        let terms = g.sum_terms(e);
        assert_eq!(terms.len(), 4);
        assert!(terms.contains(&(true, qsx)) && terms.contains(&(false, sy)));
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
