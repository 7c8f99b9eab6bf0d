//! What every printer of a [`Block`] shares: the infix walk over [`Expr`] trees, where each
//! function's leaves come from, and where its results go.
//!
//! A backend supplies a [`Spelling`] (how constants, leaves, calls and choices are written);
//! [`spell`] does the rest. Operators are written fully parenthesised, left to right, so the
//! evaluation order (and with it every rounding) is the same in every language: `a·b + c`
//! not fused is `((a * b) + c)`, `a³` is `(a * a * a)`.

use crate::ir::{Leaf, Unary};
use crate::kernel::{Block, Expr, FnKind, Layout, Reads};

/// An infix operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// `+`.
    Add,
    /// `-`.
    Sub,
    /// `*`.
    Mul,
    /// `/`.
    Div,
}

impl Op {
    /// The operator's symbol, the same in Rust and C.
    pub fn symbol(self) -> &'static str {
        match self {
            Op::Add => "+",
            Op::Sub => "-",
            Op::Mul => "*",
            Op::Div => "/",
        }
    }
}

/// A product added to something: `a·b + c`, `a·b - c` or `c - a·b`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fusable {
    /// `a·b + c`.
    MulAdd,
    /// `a·b - c`.
    MulSub,
    /// `c - a·b`.
    NegMulAdd,
}

/// A function call of a kernel expression.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    /// An elementary function of one argument.
    Unary(Unary),
    /// `a^n` for an exponent other than 2 or 3 (those are written as products).
    Powi(i32),
    /// `a^b`.
    Powf,
}

/// How one language writes the pieces of an expression.
pub trait Spelling {
    /// Printed text: a string or a token stream.
    type Out: Clone;

    /// A constant.
    fn constant(&self, v: f64) -> Self::Out;
    /// A leaf read (parameter, ride slot, time, or a local bound from the arguments).
    fn leaf(&self, l: Leaf) -> Self::Out;
    /// The variable of statement `i`.
    fn var(&self, i: usize) -> Self::Out;
    /// Cache slot `k`.
    fn cache(&self, k: usize) -> Self::Out;
    /// `(x₀ op x₁ op …)`, evaluated left to right.
    fn infix(&self, op: Op, operands: Vec<Self::Out>) -> Self::Out;
    /// `(-a)`.
    fn neg(&self, a: Self::Out) -> Self::Out;
    /// A function call.
    fn call(&self, f: Call, args: Vec<Self::Out>) -> Self::Out;
    /// `t` where `a > b`, else `e` (both sides evaluated; no branch needed).
    fn select_gt(&self, a: Self::Out, b: Self::Out, t: Self::Out, e: Self::Out) -> Self::Out;
    /// A fused spelling of `kind`, or `None` to write it unfused (product rounded, then
    /// the sum).
    fn fused(
        &self,
        kind: Fusable,
        a: &Self::Out,
        b: &Self::Out,
        c: &Self::Out,
    ) -> Option<Self::Out>;
}

/// An expression in the language of `s`.
pub fn spell<S: Spelling>(s: &S, e: &Expr) -> S::Out {
    let x = |e: &Expr| spell(s, e);
    match e {
        Expr::Const(v) => s.constant(*v),
        Expr::Leaf(l) => s.leaf(*l),
        Expr::Var(i) => s.var(*i),
        Expr::Cache(k) => s.cache(*k),
        Expr::Add(a, b) => s.infix(Op::Add, vec![x(a), x(b)]),
        Expr::Sub(a, b) => s.infix(Op::Sub, vec![x(a), x(b)]),
        Expr::Mul(a, b) => s.infix(Op::Mul, vec![x(a), x(b)]),
        Expr::Div(a, b) => s.infix(Op::Div, vec![x(a), x(b)]),
        Expr::Neg(a) => s.neg(x(a)),
        Expr::Powi(a, n) => {
            let a = x(a);
            match n {
                2 => s.infix(Op::Mul, vec![a.clone(), a]),
                3 => s.infix(Op::Mul, vec![a.clone(), a.clone(), a]),
                _ => s.call(Call::Powi(*n), vec![a]),
            }
        }
        Expr::Powf(a, b) => s.call(Call::Powf, vec![x(a), x(b)]),
        Expr::Call(f, a) => s.call(Call::Unary(*f), vec![x(a)]),
        Expr::Select(v) => {
            let [a, b, t, e] = &**v;
            s.select_gt(x(a), x(b), x(t), x(e))
        }
        Expr::MulAdd(v) | Expr::MulSub(v) | Expr::NegMulAdd(v) => {
            let [a, b, c] = &**v;
            let (a, b, c) = (x(a), x(b), x(c));
            let kind = match e {
                Expr::MulAdd(_) => Fusable::MulAdd,
                Expr::MulSub(_) => Fusable::MulSub,
                _ => Fusable::NegMulAdd,
            };
            if let Some(f) = s.fused(kind, &a, &b, &c) {
                return f;
            }
            let product = s.infix(Op::Mul, vec![a, b]);
            match kind {
                Fusable::MulAdd => s.infix(Op::Add, vec![product, c]),
                Fusable::MulSub => s.infix(Op::Sub, vec![product, c]),
                Fusable::NegMulAdd => s.infix(Op::Sub, vec![c, product]),
            }
        }
    }
}

/// What a leaf of a block refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LeafRef<'a> {
    /// A local (bound from the arguments, or named after one when unbound).
    Local(&'a str),
    /// Time `t`.
    Time,
    /// A field of the values struct (a parameter or a ride slot).
    Field(&'a str),
}

/// What leaf `l` of `block` refers to; `unbound` names the local a leaf that should have
/// been bound would read (coordinates, rates and road inputs are bound first).
pub fn leaf_ref<'a>(
    layout: &'a Layout,
    block: &'a Block,
    l: Leaf,
    unbound: &'a str,
) -> LeafRef<'a> {
    if let Some(n) = block.leaf_name(l) {
        return LeafRef::Local(n);
    }
    match l {
        Leaf::Time => LeafRef::Time,
        Leaf::Param(i) => LeafRef::Field(&layout.params[i as usize].ident),
        Leaf::Ride(j) => LeafRef::Field(&layout.ride[j as usize].ident),
        Leaf::Coord(_)
        | Leaf::Vel(_)
        | Leaf::Road(_)
        | Leaf::RoadRate(_)
        | Leaf::Acc(_)
        | Leaf::Level(_) => LeafRef::Local(unbound),
    }
}

/// An argument array a function reads its leaves from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arg {
    /// The state `x = [q, q̇]`.
    X,
    /// The coordinates `q`.
    Q,
    /// The input `u = [h, ḣ]`.
    U,
}

impl Arg {
    /// The argument's name in generated code.
    pub fn name(self) -> &'static str {
        match self {
            Arg::X => "x",
            Arg::Q => "q",
            Arg::U => "u",
        }
    }
}

/// A leaf local of a block and the argument element it is read from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Binding<'a> {
    /// The local's name.
    pub local: &'a str,
    /// The argument array.
    pub arg: Arg,
    /// The element index.
    pub index: usize,
}

/// Where each leaf local of `block` is read from, for a function reading `reads`.
pub fn bindings<'a>(layout: &Layout, block: &'a Block, reads: Reads) -> Vec<Binding<'a>> {
    let (n, n_road) = (layout.n_coord(), layout.n_road());
    block
        .leaf_vars
        .iter()
        .filter_map(|v| {
            let (arg, index) = match (v.leaf, reads) {
                (Leaf::Coord(k), Reads::Dynamic) => (Arg::X, k as usize),
                (Leaf::Vel(k), Reads::Dynamic) => (Arg::X, n + k as usize),
                (Leaf::Coord(k), Reads::Static) => (Arg::Q, k as usize),
                (Leaf::Level(k), Reads::Static) => (Arg::Q, n + k as usize),
                (Leaf::Road(r), Reads::Dynamic) => (Arg::U, r as usize),
                (Leaf::RoadRate(r), Reads::Dynamic) => (Arg::U, n_road + r as usize),
                _ => return None,
            };
            Some(Binding {
                local: &v.name,
                arg,
                index,
            })
        })
        .collect()
}

/// Where a function result is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dest {
    /// Element `k` of the output array `name`.
    Vector(&'static str, usize),
    /// Element `[i][j]` of the output matrix `name`.
    Matrix(&'static str, usize, usize),
    /// The function's return value.
    Return,
    /// A condition that must hold (`> 0`): wheel `k` presses on the road.
    Check(usize),
}

/// The destination of result `k` of a function of `kind` in a model of `n` coordinates and
/// `n_static` static unknowns (the coordinates and the parameters the statics solve for).
pub fn dest(kind: FnKind, n: usize, n_static: usize, k: usize) -> Dest {
    match kind {
        FnKind::Derivatives => Dest::Vector("dx", n + k),
        FnKind::Outputs => Dest::Vector("y", k),
        FnKind::DerivativesOutputs if k < n => Dest::Vector("dx", n + k),
        FnKind::DerivativesOutputs => Dest::Vector("y", k - n),
        FnKind::StaticResidual => Dest::Vector("r", k),
        FnKind::StaticJacobian => Dest::Matrix("j", k / n_static, k % n_static),
        FnKind::MassMatrix => Dest::Matrix("mass", k / n, k % n),
        FnKind::Energy => Dest::Return,
        FnKind::RideDeflections | FnKind::StopGaps | FnKind::RoadOffsets => Dest::Vector("out", k),
        FnKind::Contact => Dest::Check(k),
    }
}

/// True when a function of `kind` first copies the rates: `dx[k] = x[n + k]`.
pub fn copies_rates(kind: FnKind) -> bool {
    matches!(kind, FnKind::Derivatives | FnKind::DerivativesOutputs)
}
