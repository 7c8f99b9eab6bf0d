//! Expressions, statements and leaf bindings as Rust tokens.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

use crate::ir::Leaf;
use crate::kernel::names::sanitize;
use crate::kernel::{Block, Expr, Layout, Reads};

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

/// An index literal.
pub fn index(v: usize) -> Literal {
    Literal::usize_unsuffixed(v)
}

/// Spells the expressions of one block.
pub struct Printer<'a> {
    layout: &'a Layout,
    vars: Vec<Ident>,
}

impl<'a> Printer<'a> {
    /// A printer for `block` of a model with `layout`.
    pub fn new(layout: &'a Layout, block: &Block) -> Self {
        Printer {
            layout,
            vars: block
                .stmts
                .iter()
                .map(|s| Ident::new(&s.name, Span::call_site()))
                .collect(),
        }
    }

    /// How a leaf is spelled inside a function body.
    pub fn leaf(&self, l: Leaf) -> TokenStream {
        let lay = self.layout;
        match l {
            Leaf::Time => quote!(t),
            Leaf::Param(i) => {
                let n = ident(&lay.params[i as usize].name);
                quote!(p.#n)
            }
            Leaf::Coord(k) => {
                let n = format_ident!("q_{}", sanitize(&lay.coords[k as usize].name));
                quote!(#n)
            }
            Leaf::Vel(k) => {
                let n = format_ident!("v_{}", sanitize(&lay.coords[k as usize].name));
                quote!(#n)
            }
            Leaf::Road(r) => {
                let n = format_ident!("h_{}", sanitize(&lay.roads[r as usize].name));
                quote!(#n)
            }
            Leaf::RoadRate(r) => {
                let n = format_ident!("hd_{}", sanitize(&lay.roads[r as usize].name));
                quote!(#n)
            }
            Leaf::Ride(j) => {
                let j = index(j as usize);
                quote!(p.ride[#j])
            }
            Leaf::Acc(_) => unreachable!("accelerations are substituted before scheduling"),
        }
    }

    /// An expression.
    pub fn expr(&self, e: &Expr) -> TokenStream {
        let x = |e: &Expr| self.expr(e);
        match e {
            Expr::Const(v) => float(*v),
            Expr::Leaf(l) => self.leaf(*l),
            Expr::Var(i) => {
                let v = &self.vars[*i];
                quote!(#v)
            }
            Expr::Cache(s) => {
                let s = index(*s);
                quote!(p.cache[#s])
            }
            Expr::Add(a, b) => {
                let (a, b) = (x(a), x(b));
                quote!((#a + #b))
            }
            Expr::Sub(a, b) => {
                let (a, b) = (x(a), x(b));
                quote!((#a - #b))
            }
            Expr::Mul(a, b) => {
                let (a, b) = (x(a), x(b));
                quote!((#a * #b))
            }
            Expr::Div(a, b) => {
                let (a, b) = (x(a), x(b));
                quote!((#a / #b))
            }
            Expr::Neg(a) => {
                let a = x(a);
                quote!((-#a))
            }
            Expr::Powi(a, n) => {
                let a = x(a);
                match n {
                    2 => quote!((#a * #a)),
                    3 => quote!((#a * #a * #a)),
                    _ => {
                        let n = Literal::i32_unsuffixed(*n);
                        quote!(m::powi(#a, #n))
                    }
                }
            }
            Expr::Powf(a, b) => {
                let (a, b) = (x(a), x(b));
                quote!(m::powf(#a, #b))
            }
            Expr::Call(f, a) => {
                let a = x(a);
                let f = format_ident!("{}", f.name());
                quote!(m::#f(#a))
            }
            Expr::Select(v) => {
                let [a, b, t, e] = &**v;
                let (a, b, t, e) = (x(a), x(b), x(t), x(e));
                quote!(m::select(#a > #b, #t, #e))
            }
        }
    }

    /// The block's `let` statements.
    pub fn lets(&self, block: &Block) -> Vec<TokenStream> {
        block
            .stmts
            .iter()
            .zip(&self.vars)
            .map(|(s, v)| {
                let e = self.expr(&s.expr);
                quote!(let #v = #e;)
            })
            .collect()
    }

    /// The block's results.
    pub fn results(&self, block: &Block) -> Vec<TokenStream> {
        block.results.iter().map(|e| self.expr(e)).collect()
    }

    /// `let` bindings of the leaves the block reads from the function's arguments.
    pub fn bindings(&self, block: &Block, reads: Reads) -> Vec<TokenStream> {
        let (n, n_road) = (self.layout.n_coord(), self.layout.n_road());
        block
            .reads
            .iter()
            .filter_map(|&l| {
                let src = match (l, reads) {
                    (Leaf::Coord(k), Reads::Dynamic) => {
                        let k = index(k as usize);
                        quote!(x[#k])
                    }
                    (Leaf::Vel(k), Reads::Dynamic) => {
                        let k = index(n + k as usize);
                        quote!(x[#k])
                    }
                    (Leaf::Coord(k), Reads::Static) => {
                        let k = index(k as usize);
                        quote!(q[#k])
                    }
                    (Leaf::Road(r), Reads::Dynamic) => {
                        let r = index(r as usize);
                        quote!(u[#r])
                    }
                    (Leaf::RoadRate(r), Reads::Dynamic) => {
                        let r = index(n_road + r as usize);
                        quote!(u[#r])
                    }
                    _ => return None,
                };
                let name = self.leaf(l);
                Some(quote!(let #name = #src;))
            })
            .collect()
    }
}

/// The parts of a scheduled block, printed.
pub struct Printed {
    /// Leaf bindings.
    pub binds: Vec<TokenStream>,
    /// `let` statements.
    pub lets: Vec<TokenStream>,
    /// Result expressions.
    pub results: Vec<TokenStream>,
}

/// Print a block whose leaves are read as `reads` says.
pub fn print(layout: &Layout, block: &Block, reads: Reads) -> Printed {
    let pr = Printer::new(layout, block);
    Printed {
        binds: pr.bindings(block, reads),
        lets: pr.lets(block),
        results: pr.results(block),
    }
}
