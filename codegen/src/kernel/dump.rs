//! The kernel description as text (`vdyn-gen --ir SPEC`): layout, mass-matrix sparsity,
//! cache slots and every function's schedule. Deterministic, so it is snapshot-tested and
//! the assembler can be reviewed without reading emitted code.

use std::fmt::Write as _;

use crate::ir::Leaf;

use super::schedule::{Block, Expr, Stmt};
use super::{FnKind, KernelDesc, Reads};

/// The whole description.
pub fn dump(d: &KernelDesc) -> String {
    let mut s = String::new();
    let lay = &d.layout;
    let n = lay.n_coord();
    let _ = writeln!(s, "model {}", lay.name);
    let _ = writeln!(
        s,
        "state x[{}] = [q, q̇]; input u[{}] = [h, ḣ]; outputs y[{}]",
        lay.n_state(),
        lay.n_input(),
        lay.outputs.len()
    );
    let _ = writeln!(s, "\ncoordinates ({n}):");
    for (k, c) in lay.coords.iter().enumerate() {
        let _ = writeln!(
            s,
            "  q[{k}] {} [{}]  (x[{k}], rate x[{}])",
            c.name,
            c.unit,
            n + k
        );
    }
    let _ = writeln!(s, "\nroad channels ({}):", lay.n_road());
    for (r, c) in lay.roads.iter().enumerate() {
        let _ = writeln!(
            s,
            "  u[{r}] h_{}, u[{}] hd_{}  ({:?} track)",
            c.ident,
            lay.n_road() + r,
            c.ident,
            c.track
        );
    }
    let _ = writeln!(s, "\noutputs ({}):", lay.outputs.len());
    for (k, o) in lay.outputs.iter().enumerate() {
        let _ = writeln!(s, "  y[{k}] {} [{}]", o.name, o.unit);
    }
    let _ = writeln!(s, "\nparameters ({}):", lay.params.len());
    for p in &lay.params {
        let kind = match (p.settable(), p.solved) {
            (true, _) => "set",
            (false, true) => "solved",
            (false, false) => "derived",
        };
        let range = match p.range {
            Some([lo, hi]) => format!(" range [{lo:e}, {hi:e}]"),
            None => String::new(),
        };
        let _ = writeln!(
            s,
            "  {} [{}] {kind} ({}){range}",
            p.ident,
            p.unit,
            p.provenance.as_str()
        );
    }
    if !lay.levels.is_empty() {
        let _ = writeln!(s, "\nsolved by the statics ({}):", lay.levels.len());
        for (k, l) in lay.levels.iter().enumerate() {
            let _ = writeln!(
                s,
                "  q[{}] {} (from {:e})",
                lay.n_coord() + k,
                l.ident,
                l.start
            );
        }
    }
    let _ = writeln!(s, "\nride slots ({}):", lay.ride.len());
    for r in &lay.ride {
        let _ = writeln!(s, "  {}  (element {})", r.ident, r.element);
    }
    mass_sparsity(&mut s, d);
    let _ = writeln!(
        s,
        "\ncache slots ({}, {} ops in the cache fill):",
        lay.cache.len(),
        d.params.cache.ops
    );
    for c in &lay.cache {
        let _ = writeln!(s, "  {} = {}", c.ident, c.formula);
    }
    for f in &d.functions {
        let reads = match f.kind.reads() {
            Reads::Dynamic => "t, x, u",
            Reads::Static => "q",
            Reads::Params => "parameters",
        };
        let _ = writeln!(
            s,
            "\nfn {} ({reads}): {} ops, {} statements",
            f.kind.name(),
            f.block.ops,
            f.block.stmts.len()
        );
        block(&mut s, d, &f.block, f.kind);
    }
    s
}

/// The mass matrix's sparsity, a row per coordinate.
pub(crate) fn mass_sparsity(s: &mut String, d: &KernelDesc) {
    let lay = &d.layout;
    let n = lay.n_coord();
    let _ = writeln!(
        s,
        "\nmass matrix sparsity ({} of {} entries):",
        d.mass_pattern.len(),
        n * n
    );
    for i in 0..n {
        let row: String = (0..n)
            .map(|j| {
                if d.mass_pattern.contains(&(i, j)) {
                    'x'
                } else {
                    '.'
                }
            })
            .collect();
        let _ = writeln!(s, "  {row}  {}", lay.coords[i].name);
    }
}

fn block(s: &mut String, d: &KernelDesc, b: &Block, kind: FnKind) {
    let t = Text { d, b };
    for v in &b.leaf_vars {
        let _ = writeln!(s, "  {} = {}", v.name, t.source(v.leaf));
    }
    for st in &b.stmts {
        match st {
            Stmt::Let { var, expr } => {
                let _ = writeln!(s, "  {} = {}", b.vars[*var].name, t.expr(expr, 0));
            }
            Stmt::SinCos { sin, cos, arg } => {
                let _ = writeln!(
                    s,
                    "  ({}, {}) = sin_cos({})",
                    b.vars[*sin].name,
                    b.vars[*cos].name,
                    t.expr(arg, 0)
                );
            }
        }
    }
    let n = d.layout.n_coord();
    for (k, r) in b.results.iter().enumerate() {
        let dest = match kind {
            FnKind::Derivatives => format!("dx[{}]", n + k),
            FnKind::DerivativesOutputs if k < n => format!("dx[{}]", n + k),
            FnKind::DerivativesOutputs => format!("y[{}]", k - n),
            FnKind::Outputs => format!("y[{k}]"),
            FnKind::StaticJacobian => {
                let ns = d.layout.n_static();
                format!("[{}][{}]", k / ns, k % ns)
            }
            FnKind::MassMatrix => format!("[{}][{}]", k / n, k % n),
            FnKind::Energy => "energy".into(),
            _ => format!("[{k}]"),
        };
        let _ = writeln!(s, "  -> {dest} = {}", t.expr(r, 0));
    }
}

/// Expression text over one block's names.
struct Text<'a> {
    d: &'a KernelDesc,
    b: &'a Block,
}

impl Text<'_> {
    fn source(&self, l: Leaf) -> String {
        let (n, nr) = (self.d.layout.n_coord(), self.d.layout.n_road());
        match l {
            Leaf::Coord(k) => format!("x[{k}]"),
            Leaf::Vel(k) => format!("x[{}]", n + k as usize),
            Leaf::Road(r) => format!("u[{r}]"),
            Leaf::RoadRate(r) => format!("u[{}]", nr + r as usize),
            Leaf::Level(k) => format!("q[{}]", n + k as usize),
            _ => "?".into(),
        }
    }

    fn leaf(&self, l: Leaf) -> String {
        let lay = &self.d.layout;
        if let Some(name) = self.b.leaf_name(l) {
            return name.to_string();
        }
        match l {
            Leaf::Time => "t".into(),
            Leaf::Param(i) => lay.params[i as usize].ident.clone(),
            Leaf::Ride(j) => lay.ride[j as usize].ident.clone(),
            Leaf::Coord(k) => format!("q[{k}]"),
            other => format!("{other:?}"),
        }
    }

    /// `prec`: the binding strength of the context (0 top, 1 sum, 2 product, 3 unary).
    fn expr(&self, e: &Expr, prec: u8) -> String {
        let (text, own) = match e {
            Expr::Const(v) => (format!("{v:?}"), 4),
            Expr::Leaf(l) => (self.leaf(*l), 4),
            Expr::Var(i) => (self.b.vars[*i].name.clone(), 4),
            Expr::Cache(k) => (self.d.layout.cache[*k].ident.clone(), 4),
            Expr::Add(a, b) => (format!("{} + {}", self.expr(a, 1), self.expr(b, 2)), 1),
            Expr::Sub(a, b) => (format!("{} - {}", self.expr(a, 1), self.expr(b, 2)), 1),
            Expr::Mul(a, b) => (format!("{}*{}", self.expr(a, 2), self.expr(b, 3)), 2),
            Expr::Div(a, b) => (format!("{}/{}", self.expr(a, 2), self.expr(b, 3)), 2),
            Expr::Neg(a) => (format!("-{}", self.expr(a, 3)), 3),
            Expr::Powi(a, n) => (format!("{}^{n}", self.expr(a, 4)), 3),
            Expr::Powf(a, b) => (format!("{}^{}", self.expr(a, 4), self.expr(b, 4)), 3),
            Expr::Call(f, a) => (format!("{}({})", f.name(), self.expr(a, 0)), 4),
            Expr::MulAdd(v) => {
                let [a, b, c] = &**v;
                let (a, b, c) = (self.expr(a, 2), self.expr(b, 3), self.expr(c, 2));
                (format!("{a}*{b} + {c}"), 1)
            }
            Expr::MulSub(v) => {
                let [a, b, c] = &**v;
                let (a, b, c) = (self.expr(a, 2), self.expr(b, 3), self.expr(c, 2));
                (format!("{a}*{b} - {c}"), 1)
            }
            Expr::NegMulAdd(v) => {
                let [a, b, c] = &**v;
                let (a, b, c) = (self.expr(a, 2), self.expr(b, 3), self.expr(c, 1));
                (format!("{c} - {a}*{b}"), 1)
            }
            Expr::Select(v) => {
                let [a, b, t, e] = &**v;
                (
                    format!(
                        "select({} > {}, {}, {})",
                        self.expr(a, 0),
                        self.expr(b, 0),
                        self.expr(t, 0),
                        self.expr(e, 0)
                    ),
                    4,
                )
            }
        };
        if own < prec {
            format!("({text})")
        } else {
            text
        }
    }
}
