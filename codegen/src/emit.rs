//! IR → Rust tokens: straight-line blocks with named temporaries and hoisted parameter work.
//!
//! A block is emitted for a set of root nodes. Nodes used more than once in the block (and
//! nodes with a name hint, such as an element's force) become `let` bindings, in id order,
//! which is a topological order; the rest is inlined. Non-trivial nodes that depend on
//! parameters only are not computed in kernels at all: they get a slot in `Params::cache`,
//! filled once by `Params::refresh`.

use std::collections::{HashMap, HashSet};

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

use crate::ir::{Graph, Id, Leaf, Node};

/// How leaves are spelled in a function.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Frame {
    /// `derivatives`/`outputs`: `x`, `u`, `t`, `p`.
    Kernel,
    /// Static functions over `q` (rates zero).
    Static,
    /// Inside `Params::refresh`: parameters are `p.<name>`, nothing is hoisted.
    Params,
}

/// Shared emission state: names and the cache of hoisted parameter-only nodes.
pub struct Emitter<'g> {
    g: &'g Graph,
    param_names: Vec<Ident>,
    coord_names: Vec<String>,
    road_names: Vec<String>,
    hints: &'g HashMap<Id, String>,
    /// Hoisted nodes by cache slot.
    pub cache: Vec<Id>,
    cache_slot: HashMap<Id, usize>,
}

/// A spec name as identifier text (`trailer.pitch` → `trailer_pitch`), never raw.
pub fn sanitize(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.starts_with(|c: char| c.is_ascii_digit()) {
        format!("_{s}")
    } else {
        s
    }
}

/// A Rust identifier from a spec name; raw (`r#type`) for keywords.
pub fn ident(name: &str) -> Ident {
    let s = sanitize(name);
    if syn::parse_str::<Ident>(&s).is_ok() {
        Ident::new(&s, Span::call_site())
    } else {
        Ident::new_raw(&s, Span::call_site())
    }
}

/// A float literal token (parenthesised when negative; named constants for non-finite).
pub fn float(v: f64) -> TokenStream {
    if v.is_nan() {
        quote!(f64::NAN)
    } else if v.is_infinite() {
        if v > 0.0 {
            quote!(f64::INFINITY)
        } else {
            quote!(f64::NEG_INFINITY)
        }
    } else if v < 0.0 {
        let l = Literal::f64_unsuffixed(-v);
        quote!((-#l))
    } else {
        let l = Literal::f64_unsuffixed(v);
        quote!(#l)
    }
}

impl<'g> Emitter<'g> {
    /// A new emitter over a graph.
    pub fn new(
        g: &'g Graph,
        param_names: &[String],
        coord_names: &[String],
        road_names: &[String],
        hints: &'g HashMap<Id, String>,
    ) -> Self {
        Emitter {
            g,
            param_names: param_names.iter().map(|n| ident(n)).collect(),
            coord_names: coord_names.to_vec(),
            road_names: road_names.to_vec(),
            hints,
            cache: Vec::new(),
            cache_slot: HashMap::new(),
        }
    }

    fn hoistable(&self, id: Id) -> bool {
        !matches!(self.g.node(id), Node::Const(_) | Node::Leaf(_)) && self.g.deps(id).params_only()
    }

    fn cache_ref(&mut self, id: Id) -> TokenStream {
        let slot = *self.cache_slot.entry(id).or_insert_with(|| {
            self.cache.push(id);
            self.cache.len() - 1
        });
        let s = Literal::usize_unsuffixed(slot);
        quote!(p.cache[#s])
    }

    fn leaf(&self, l: Leaf) -> TokenStream {
        match l {
            Leaf::Time => quote!(t),
            Leaf::Param(i) => {
                let n = &self.param_names[i as usize];
                quote!(p.#n)
            }
            Leaf::Coord(k) => {
                let n = format_ident!("q_{}", sanitize(&self.coord_names[k as usize]));
                quote!(#n)
            }
            Leaf::Vel(k) => {
                let n = format_ident!("v_{}", sanitize(&self.coord_names[k as usize]));
                quote!(#n)
            }
            Leaf::Road(r) => {
                let n = format_ident!("h_{}", sanitize(&self.road_names[r as usize]));
                quote!(#n)
            }
            Leaf::RoadRate(r) => {
                let n = format_ident!("hd_{}", sanitize(&self.road_names[r as usize]));
                quote!(#n)
            }
            Leaf::Ride(j) => {
                let j = Literal::usize_unsuffixed(j as usize);
                quote!(p.ride[#j])
            }
            Leaf::Acc(_) => unreachable!("accelerations are substituted before emission"),
        }
    }

    /// Emit a straight-line block computing `roots`; returns the `let` statements, the root
    /// expressions, and the leaves read (for binding them at the top of the function).
    pub fn block(&mut self, roots: &[Id], frame: Frame) -> Block {
        let hoist = frame != Frame::Params;
        // Reachable interior nodes, stopping at leaves, constants and hoisted nodes.
        let mut seen = HashSet::new();
        let mut stack: Vec<Id> = roots.to_vec();
        let mut uses: HashMap<Id, usize> = HashMap::new();
        for &r in roots {
            *uses.entry(r).or_default() += 1;
        }
        let mut leaves = HashSet::new();
        while let Some(id) = stack.pop() {
            if !seen.insert(id) {
                continue;
            }
            match self.g.node(id) {
                Node::Leaf(l) => {
                    leaves.insert(l);
                    continue;
                }
                Node::Const(_) => continue,
                _ if hoist && self.hoistable(id) => continue,
                _ => {}
            }
            for c in self.g.children(id) {
                *uses.entry(c).or_default() += 1;
                stack.push(c);
            }
        }
        let mut order: Vec<Id> = seen.iter().copied().collect();
        order.sort();
        let mut bound: HashMap<Id, Ident> = HashMap::new();
        let mut names_used: HashSet<String> = HashSet::new();
        let mut lets = Vec::new();
        let mut ops = 0usize;
        for id in order {
            let interior = !(matches!(self.g.node(id), Node::Const(_) | Node::Leaf(_))
                || hoist && self.hoistable(id));
            if !interior {
                continue;
            }
            ops += 1;
            let hinted = self.hints.get(&id);
            if uses.get(&id).copied().unwrap_or(0) < 2 && hinted.is_none() {
                continue;
            }
            let base = match hinted {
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
            let ident = Ident::new(&name, Span::call_site());
            lets.push(quote!(let #ident = #expr;));
            bound.insert(id, ident);
        }
        let outs = roots
            .iter()
            .map(|&r| self.expr(r, &bound, hoist, false))
            .collect();
        Block {
            lets,
            outs,
            leaves,
            ops,
        }
    }

    /// The expression of node `id`; `top` means: spell the node itself even if it is bound.
    fn expr(&mut self, id: Id, bound: &HashMap<Id, Ident>, hoist: bool, top: bool) -> TokenStream {
        if !top {
            if let Some(name) = bound.get(&id) {
                return quote!(#name);
            }
        }
        match self.g.node(id) {
            Node::Const(bits) => return float(f64::from_bits(bits)),
            Node::Leaf(l) => return self.leaf(l),
            _ => {}
        }
        if hoist && self.hoistable(id) {
            return self.cache_ref(id);
        }
        let c = |me: &mut Self, x: Id| me.expr(x, bound, hoist, false);
        match self.g.node(id) {
            Node::Add(a, b) => {
                let (ea, eb) = (c(self, a), c(self, b));
                // a + (-b) reads better as a - b.
                if let Node::Neg(nb) = self.g.node(b) {
                    if !(bound.contains_key(&b) || hoist && self.hoistable(b)) {
                        let enb = c(self, nb);
                        return quote!((#ea - #enb));
                    }
                }
                quote!((#ea + #eb))
            }
            Node::Mul(a, b) => {
                let (ea, eb) = (c(self, a), c(self, b));
                quote!((#ea * #eb))
            }
            Node::Div(a, b) => {
                let (ea, eb) = (c(self, a), c(self, b));
                quote!((#ea / #eb))
            }
            Node::Neg(a) => {
                let ea = c(self, a);
                quote!((-#ea))
            }
            Node::Powi(a, n) => {
                let ea = c(self, a);
                match n {
                    2 => quote!((#ea * #ea)),
                    3 => quote!((#ea * #ea * #ea)),
                    _ => {
                        let n = Literal::i32_unsuffixed(n);
                        quote!(m::powi(#ea, #n))
                    }
                }
            }
            Node::Powf(a, b) => {
                let (ea, eb) = (c(self, a), c(self, b));
                quote!(m::powf(#ea, #eb))
            }
            Node::Unary(f, a) => {
                let ea = c(self, a);
                let f = format_ident!("{}", f.name());
                quote!(m::#f(#ea))
            }
            Node::Select(a, b, t, e) => {
                let (ea, eb, et, ee) = (c(self, a), c(self, b), c(self, t), c(self, e));
                quote!(m::select(#ea > #eb, #et, #ee))
            }
            Node::Const(_) | Node::Leaf(_) => unreachable!(),
        }
    }

    /// `let` bindings of the leaves a block reads, spelled for `frame`.
    pub fn leaf_bindings(
        &self,
        leaves: &HashSet<Leaf>,
        frame: Frame,
        n_coord: usize,
        n_road: usize,
    ) -> Vec<TokenStream> {
        let mut ls: Vec<Leaf> = leaves.iter().copied().collect();
        ls.sort();
        ls.into_iter()
            .filter_map(|l| {
                let name = self.leaf(l);
                let src = match (l, frame) {
                    (Leaf::Coord(k), Frame::Kernel) => {
                        let k = Literal::usize_unsuffixed(k as usize);
                        quote!(x[#k])
                    }
                    (Leaf::Vel(k), Frame::Kernel) => {
                        let k = Literal::usize_unsuffixed(n_coord + k as usize);
                        quote!(x[#k])
                    }
                    (Leaf::Coord(k), Frame::Static) => {
                        let k = Literal::usize_unsuffixed(k as usize);
                        quote!(q[#k])
                    }
                    (Leaf::Road(r), Frame::Kernel) => {
                        let r = Literal::usize_unsuffixed(r as usize);
                        quote!(u[#r])
                    }
                    (Leaf::RoadRate(r), Frame::Kernel) => {
                        let r = Literal::usize_unsuffixed(n_road + r as usize);
                        quote!(u[#r])
                    }
                    _ => return None,
                };
                Some(quote!(let #name = #src;))
            })
            .collect()
    }
}

/// An emitted block.
pub struct Block {
    /// `let` statements.
    pub lets: Vec<TokenStream>,
    /// One expression per root.
    pub outs: Vec<TokenStream>,
    /// Leaves read.
    pub leaves: HashSet<Leaf>,
    /// Arithmetic operations in the block after CSE (hoisted work excluded).
    pub ops: usize,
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
        let own = match g.node(id) {
            Node::Const(_) | Node::Leaf(_) => 0.0,
            _ => 1.0,
        };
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
        if !matches!(g.node(id), Node::Const(_) | Node::Leaf(_)) {
            n += 1;
        }
        stack.extend(g.children(id));
    }
    n
}
