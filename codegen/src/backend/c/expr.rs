//! Expressions, statements and leaf bindings as C99 text.
//!
//! Everything computes in `double` exactly as the Rust scalar kernel does: products added to
//! something are written unfused (`((a * b) + c)`; compile with `-ffp-contract=off` so the
//! compiler does not fuse them either), `a^n` by the same repeated squaring as
//! `vdyn_model::math::powi`, `sign` as -1/0/+1 (0 for NaN), choices as `(a > b) ? t : e`,
//! and the elementary functions from `<math.h>`.

use crate::backend::infix::{self, leaf_ref, Call, Fusable, LeafRef, Op, Spelling};
use crate::ir::{Leaf, Unary};
use crate::kernel::schedule::leaf_local;
use crate::kernel::{Block, Layout, Reads, Stmt};

use super::names::Names;

/// How a body reaches the values struct.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    /// A kernel function: `p->v.field` through `const NAME_params *p`.
    Params,
    /// A parameter program: `v->field` through `NAME_values *v`.
    Values,
}

impl Access {
    fn field(self, ident: &str) -> String {
        match self {
            Access::Params => format!("p->v.{ident}"),
            Access::Values => format!("v->{ident}"),
        }
    }
}

/// A C `double` literal that reads back as exactly `v`.
pub fn float(v: f64) -> String {
    if v.is_nan() {
        "NAN".into()
    } else if v.is_infinite() {
        if v > 0.0 { "INFINITY" } else { "(-INFINITY)" }.into()
    } else if v.is_sign_negative() {
        format!("(-{:?})", -v)
    } else {
        // Rust's `{:?}` is the shortest text that rounds back to `v` (`0.1`, `1e-5`,
        // `5780.0`), and a valid C floating constant.
        format!("{v:?}")
    }
}

/// Spells the expressions of one block.
pub struct Printer<'a> {
    layout: &'a Layout,
    block: &'a Block,
    names: &'a Names,
    access: Access,
}

impl Spelling for Printer<'_> {
    type Out = String;

    fn constant(&self, v: f64) -> String {
        float(v)
    }

    fn leaf(&self, l: Leaf) -> String {
        let unbound = leaf_local(self.layout, l).unwrap_or_else(|| "unbound".into());
        match leaf_ref(self.layout, self.block, l, &unbound) {
            LeafRef::Local(n) => n.to_string(),
            LeafRef::Time => "t".into(),
            LeafRef::Field(f) => self.access.field(f),
        }
    }

    fn var(&self, i: usize) -> String {
        self.block.vars[i].name.clone()
    }

    fn cache(&self, k: usize) -> String {
        self.access.field(&self.layout.cache[k].ident)
    }

    fn infix(&self, op: Op, operands: Vec<String>) -> String {
        let sep = format!(" {} ", op.symbol());
        format!("({})", operands.join(&sep))
    }

    fn neg(&self, a: String) -> String {
        format!("(-{a})")
    }

    fn call(&self, f: Call, args: Vec<String>) -> String {
        let args = args.join(", ");
        match f {
            Call::Unary(u) => format!("{}({args})", self.unary(u)),
            Call::Powf => format!("pow({args})"),
            Call::Powi(n) => format!("{}({args}, {n})", self.names.helper("powi")),
        }
    }

    fn select_gt(&self, a: String, b: String, t: String, e: String) -> String {
        format!("(({a} > {b}) ? {t} : {e})")
    }

    fn fused(&self, _: Fusable, _: &String, _: &String, _: &String) -> Option<String> {
        None
    }
}

impl<'a> Printer<'a> {
    /// A printer for `block` of a model with `layout`.
    pub fn new(layout: &'a Layout, block: &'a Block, names: &'a Names, access: Access) -> Self {
        Printer {
            layout,
            block,
            names,
            access,
        }
    }

    fn unary(&self, u: Unary) -> String {
        match u {
            Unary::Sin => "sin".into(),
            Unary::Cos => "cos".into(),
            Unary::Tan => "tan".into(),
            Unary::Asin => "asin".into(),
            Unary::Acos => "acos".into(),
            Unary::Atan => "atan".into(),
            Unary::Sqrt => "sqrt".into(),
            Unary::Exp => "exp".into(),
            Unary::Ln => "log".into(),
            Unary::Abs => "fabs".into(),
            Unary::Sign => self.names.helper("sign"),
        }
    }

    /// The lines of the block: leaf bindings (for a function reading `reads`), then its
    /// statements, each indented by `indent`.
    pub fn body(&self, reads: Reads, indent: &str) -> String {
        let mut s = String::new();
        for b in infix::bindings(self.layout, self.block, reads) {
            s.push_str(&format!(
                "{indent}const double {} = {}[{}];\n",
                b.local,
                b.arg.name(),
                b.index
            ));
        }
        let b = self.block;
        for st in &b.stmts {
            match st {
                Stmt::Let { var, expr } => {
                    let e = infix::spell(self, expr);
                    s.push_str(&format!(
                        "{indent}const double {} = {e};\n",
                        b.vars[*var].name
                    ));
                }
                // Sine and cosine of one argument: the same values as Rust's `sin_cos`
                // (which is `(sin(a), cos(a))`); compilers merge the two calls.
                Stmt::SinCos { sin, cos, arg } => {
                    let a = infix::spell(self, arg);
                    s.push_str(&format!(
                        "{indent}const double {} = sin({a});\n{indent}const double {} = cos({a});\n",
                        b.vars[*sin].name, b.vars[*cos].name
                    ));
                }
            }
        }
        s
    }

    /// The block's results.
    pub fn results(&self) -> Vec<String> {
        self.block
            .results
            .iter()
            .map(|e| infix::spell(self, e))
            .collect()
    }
}
