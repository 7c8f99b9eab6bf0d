//! Expressions, statements and leaf bindings as Rust tokens.
//!
//! Kernel functions are generic over the scalar `R: vdyn_model::Real` (`f64` or lanes):
//! constants are `R::from(c)`, functions `R::sin(a)`, piecewise choices
//! `R::select_gt(a, b, t, e)`, products added to something `R::mul_add(a, b, c)` (fused in
//! lanes, two roundings on `f64`). The parameter programs run on `f64` only and use the
//! `vdyn_model::math` functions, which give the same values.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

use crate::backend::infix::{self, leaf_ref, Call, Fusable, LeafRef, Op, Spelling};
use crate::ir::Leaf;
use crate::kernel::names::sanitize;
use crate::kernel::schedule::leaf_local;
use crate::kernel::{Block, Expr, Layout, Reads, Stmt};

/// A Rust identifier from a spec name; raw (`r#type`) for keywords.
pub fn ident(name: &str) -> Ident {
    let s = sanitize(name);
    if syn::parse_str::<Ident>(&s).is_ok() {
        Ident::new(&s, Span::call_site())
    } else {
        Ident::new_raw(&s, Span::call_site())
    }
}

/// An identifier the kernel description made legal.
pub fn name(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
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

/// An index literal.
pub fn index(v: usize) -> Literal {
    Literal::usize_unsuffixed(v)
}

/// Which scalar type a body computes in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scalar {
    /// Generic `R: Real` (kernel functions).
    Generic,
    /// `f64` (parameter programs).
    F64,
}

/// Spells the expressions of one block.
pub struct Printer<'a> {
    layout: &'a Layout,
    block: &'a Block,
    scalar: Scalar,
}

impl Spelling for Printer<'_> {
    type Out = TokenStream;

    fn constant(&self, v: f64) -> TokenStream {
        let f = float(v);
        match self.scalar {
            Scalar::Generic => quote!(R::from(#f)),
            Scalar::F64 => f,
        }
    }

    fn leaf(&self, l: Leaf) -> TokenStream {
        let unbound = leaf_local(self.layout, l).unwrap_or_else(|| "unbound".into());
        match leaf_ref(self.layout, self.block, l, &unbound) {
            LeafRef::Local(n) => {
                let n = name(n);
                quote!(#n)
            }
            LeafRef::Time => quote!(t),
            LeafRef::Field(f) => {
                let n = name(f);
                quote!(p.#n)
            }
        }
    }

    fn var(&self, i: usize) -> TokenStream {
        let v = name(&self.block.vars[i].name);
        quote!(#v)
    }

    fn cache(&self, k: usize) -> TokenStream {
        let n = name(&self.layout.cache[k].ident);
        quote!(p.#n)
    }

    fn infix(&self, op: Op, operands: Vec<TokenStream>) -> TokenStream {
        let op: TokenStream = op
            .symbol()
            .parse()
            .unwrap_or_else(|e| unreachable!("operators are tokens: {e}"));
        let mut it = operands.into_iter();
        let first = it.next().unwrap_or_default();
        let rest = it.map(|x| quote!(#op #x));
        quote!((#first #(#rest)*))
    }

    fn neg(&self, a: TokenStream) -> TokenStream {
        quote!((-#a))
    }

    fn call(&self, f: Call, args: Vec<TokenStream>) -> TokenStream {
        let (f, args) = match f {
            Call::Unary(u) => (u.name(), args),
            Call::Powf => ("powf", args),
            Call::Powi(n) => {
                let n = Literal::i32_unsuffixed(n);
                ("powi", args.into_iter().chain([quote!(#n)]).collect())
            }
        };
        self.named_call(f, &args)
    }

    fn select_gt(
        &self,
        a: TokenStream,
        b: TokenStream,
        t: TokenStream,
        e: TokenStream,
    ) -> TokenStream {
        match self.scalar {
            Scalar::Generic => quote!(R::select_gt(#a, #b, #t, #e)),
            Scalar::F64 => quote!(::vdyn_model::math::select(#a > #b, #t, #e)),
        }
    }

    fn fused(
        &self,
        kind: Fusable,
        a: &TokenStream,
        b: &TokenStream,
        c: &TokenStream,
    ) -> Option<TokenStream> {
        (self.scalar == Scalar::Generic).then(|| match kind {
            Fusable::MulAdd => quote!(R::mul_add(#a, #b, #c)),
            Fusable::MulSub => quote!(R::mul_sub(#a, #b, #c)),
            Fusable::NegMulAdd => quote!(R::neg_mul_add(#a, #b, #c)),
        })
    }
}

impl<'a> Printer<'a> {
    /// A printer for `block` of a model with `layout`.
    pub fn new(layout: &'a Layout, block: &'a Block, scalar: Scalar) -> Self {
        Printer {
            layout,
            block,
            scalar,
        }
    }

    fn named_call(&self, f: &str, args: &[TokenStream]) -> TokenStream {
        let f = format_ident!("{}", f);
        match self.scalar {
            Scalar::Generic => quote!(R::#f(#(#args),*)),
            Scalar::F64 => quote!(::vdyn_model::math::#f(#(#args),*)),
        }
    }

    /// An expression.
    pub fn expr(&self, e: &Expr) -> TokenStream {
        infix::spell(self, e)
    }

    /// The block's statements.
    pub fn stmts(&self) -> Vec<TokenStream> {
        let b = self.block;
        b.stmts
            .iter()
            .map(|s| match s {
                Stmt::Let { var, expr } => {
                    let v = name(&b.vars[*var].name);
                    let e = self.expr(expr);
                    quote!(let #v = #e;)
                }
                Stmt::SinCos { sin, cos, arg } => {
                    let (s, c) = (name(&b.vars[*sin].name), name(&b.vars[*cos].name));
                    let call = self.named_call("sin_cos", &[self.expr(arg)]);
                    quote!(let (#s, #c) = #call;)
                }
            })
            .collect()
    }

    /// The block's results.
    pub fn results(&self) -> Vec<TokenStream> {
        self.block.results.iter().map(|e| self.expr(e)).collect()
    }

    /// `let` bindings of the leaves the block reads from the function's arguments.
    pub fn bindings(&self, reads: Reads) -> Vec<TokenStream> {
        infix::bindings(self.layout, self.block, reads)
            .into_iter()
            .map(|b| {
                let (local, arg, k) = (name(b.local), name(b.arg.name()), index(b.index));
                quote!(let #local = #arg[#k];)
            })
            .collect()
    }
}
/// The parts of a scheduled block, printed.
pub struct Printed {
    /// Leaf bindings.
    pub binds: Vec<TokenStream>,
    /// Statements.
    pub stmts: Vec<TokenStream>,
    /// Result expressions.
    pub results: Vec<TokenStream>,
}

/// Print a block whose leaves are read as `reads` says.
pub fn print(layout: &Layout, block: &Block, reads: Reads, scalar: Scalar) -> Printed {
    let pr = Printer::new(layout, block, scalar);
    Printed {
        binds: pr.bindings(reads),
        stmts: pr.stmts(),
        results: pr.results(),
    }
}
