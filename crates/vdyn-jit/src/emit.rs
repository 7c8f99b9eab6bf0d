//! A scheduled [`Block`] as Cranelift IR: the JIT's spelling of the one infix walk every
//! printer uses ([`vdyn_codegen::backend::infix`]), so the operations and their order (and
//! with them every rounding) are those of the Rust and C kernels.
//!
//! A block is emitted at one [`Flavor`]: scalar `f64` with products and sums rounded
//! separately and the platform's libm (the scalar kernel), or lanes — one `f64` or one
//! `f64x2` — with fused multiply-adds and vdyn's own elementary functions, inline
//! ([`crate::inline`]). Four lanes are two passes of `f64x2` over the block (`module.rs`).
//! Leaves are loaded from the function's argument pointers at `index · stride` bytes, the
//! stride being 8 bytes times the lanes of the buffers (component-major, as the kernel ABI
//! lays lanes out).

use std::cell::RefCell;
use std::collections::HashMap;

use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::{types, FuncRef, InstBuilder, MemFlagsData, Type, Value};
use cranelift_frontend::FunctionBuilder;
use vdyn_codegen::backend::infix::{self, Call, Fusable, Op, Spelling};
use vdyn_codegen::ir::{Leaf, Unary};
use vdyn_codegen::kernel::{Block, Layout, Reads, Stmt};

use crate::inline::{self, Inline};
use crate::shims::{self, Math};

/// The lane kernels' elementary function `u` when it is emitted inline.
fn inlined(u: Unary) -> Option<Inline> {
    match u {
        Unary::Sin => Some(Inline::Sin),
        Unary::Cos => Some(Inline::Cos),
        Unary::Exp => Some(Inline::Exp),
        Unary::Ln => Some(Inline::Ln),
        _ => None,
    }
}

/// How a block is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Flavor {
    /// Lanes per value: 1 (`f64`) or 2 (`f64x2`).
    pub width: u8,
    /// `a·b ± c` rounded once (lanes) or twice (the scalar kernel).
    pub fused: bool,
    /// The elementary functions.
    pub math: Math,
}

impl Flavor {
    /// The scalar kernel's: `f64`, unfused, libm.
    pub const SCALAR: Flavor = Flavor {
        width: 1,
        fused: false,
        math: Math::Libm,
    };

    /// The Cranelift type of a value.
    pub fn ty(self) -> Type {
        if self.width == 1 {
            types::F64
        } else {
            types::F64X2
        }
    }
}

/// A value of a block: one Cranelift value (`f64` or `f64x2`).
pub(crate) type V = Value;

/// Where a block's leaves are: the argument pointers (each may be absent when the function
/// does not read it) and the byte stride between components.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Frame {
    /// Time: a value of the flavor's type.
    pub t: Option<V>,
    /// The state `x = [q, q̇]` (dynamic reads) or the static unknowns `q` (static reads).
    pub x: Option<Value>,
    /// The input `u = [h, ḣ]`.
    pub u: Option<Value>,
    /// The kernel values.
    pub v: Value,
    /// What the block reads.
    pub reads: Reads,
    /// Bytes from one component to the next: 8 · lanes.
    pub stride: i32,
}

/// The functions a JIT function may call, declared in it.
#[derive(Clone, Debug, Default)]
pub(crate) struct Imports {
    refs: HashMap<&'static str, FuncRef>,
}

impl Imports {
    /// Record `symbol` as callable through `f`.
    pub fn insert(&mut self, symbol: &'static str, f: FuncRef) {
        self.refs.insert(symbol, f);
    }

    fn get(&self, symbol: &str) -> Option<FuncRef> {
        self.refs.get(symbol).copied()
    }
}

/// The layout facts the leaf reads need.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sizes {
    pub n_coord: usize,
    pub n_road: usize,
    pub n_param: usize,
    pub n_ride: usize,
}

impl Sizes {
    pub fn of(layout: &Layout) -> Sizes {
        Sizes {
            n_coord: layout.n_coord(),
            n_road: layout.n_road(),
            n_param: layout.params.len(),
            n_ride: layout.ride.len(),
        }
    }

    /// Index of ride slot `j` in the kernel values.
    pub fn ride(&self, j: usize) -> usize {
        self.n_param + j
    }

    /// Index of cache slot `k` in the kernel values.
    pub fn cache(&self, k: usize) -> usize {
        self.n_param + self.n_ride + k
    }
}

/// Why a block cannot be emitted (an IR the kernels never hold).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Unsupported(pub String);

/// The emitter of one block into the function being built.
pub(crate) struct Emitter<'a, 'b> {
    b: RefCell<&'a mut FunctionBuilder<'b>>,
    frame: Frame,
    flavor: Flavor,
    sizes: Sizes,
    imports: &'a Imports,
    vars: RefCell<Vec<Option<V>>>,
    leaves: RefCell<HashMap<Leaf, V>>,
    error: RefCell<Option<Unsupported>>,
}

impl<'a, 'b> Emitter<'a, 'b> {
    pub fn new(
        b: &'a mut FunctionBuilder<'b>,
        frame: Frame,
        flavor: Flavor,
        sizes: Sizes,
        imports: &'a Imports,
    ) -> Self {
        Emitter {
            b: RefCell::new(b),
            frame,
            flavor,
            sizes,
            imports,
            vars: RefCell::new(Vec::new()),
            leaves: RefCell::new(HashMap::new()),
            error: RefCell::new(None),
        }
    }

    /// The block's statements, then its results (one value per root).
    pub fn block(&self, block: &Block) -> Result<Vec<V>, Unsupported> {
        *self.vars.borrow_mut() = vec![None; block.vars.len()];
        self.leaves.borrow_mut().clear();
        for s in &block.stmts {
            match s {
                Stmt::Let { var, expr } => {
                    let v = infix::spell(self, expr);
                    self.set_var(*var, v);
                }
                Stmt::SinCos { sin, cos, arg } => {
                    // `sin_cos` is `(sin, cos)` bit for bit in both sets (std's `f64::sin_cos`,
                    // and vdyn's `elementary::sin_cos`, tested in vdyn-model).
                    let a = infix::spell(self, arg);
                    let (s, c) = if self.inlines_math() {
                        let sc = self.inline(Inline::SinCos, &[a]);
                        (sc[0], sc[1])
                    } else {
                        (
                            self.call(Call::Unary(Unary::Sin), vec![a]),
                            self.call(Call::Unary(Unary::Cos), vec![a]),
                        )
                    };
                    self.set_var(*sin, s);
                    self.set_var(*cos, c);
                }
            }
        }
        let out = block
            .results
            .iter()
            .map(|e| infix::spell(self, e))
            .collect();
        match self.error.borrow_mut().take() {
            Some(e) => Err(e),
            None => Ok(out),
        }
    }

    /// Load component `index` of the buffer at `base`.
    pub fn load(&self, base: Value, index: usize) -> V {
        let offset = self.offset(index);
        let ty = self.flavor.ty();
        let mut b = self.b.borrow_mut();
        b.ins().load(ty, MemFlagsData::trusted(), base, offset)
    }

    /// Store `value` as component `index` of the buffer at `base`.
    pub fn store(&self, base: Value, index: usize, value: V) {
        let offset = self.offset(index);
        let mut b = self.b.borrow_mut();
        b.ins().store(MemFlagsData::trusted(), value, base, offset);
    }

    /// `f` on `a`.
    fn each(&self, a: V, f: impl Fn(&mut FunctionBuilder<'_>, Value) -> Value) -> V {
        f(&mut self.b.borrow_mut(), a)
    }

    /// `f` on `a` and `c`.
    fn each2(&self, a: V, c: V, f: impl Fn(&mut FunctionBuilder<'_>, Value, Value) -> Value) -> V {
        f(&mut self.b.borrow_mut(), a, c)
    }

    /// `f` on `a`, `c` and `d`.
    fn each3(
        &self,
        a: V,
        c: V,
        d: V,
        f: impl Fn(&mut FunctionBuilder<'_>, Value, Value, Value) -> Value,
    ) -> V {
        f(&mut self.b.borrow_mut(), a, c, d)
    }

    fn offset(&self, index: usize) -> i32 {
        i32::try_from(index)
            .ok()
            .and_then(|i| i.checked_mul(self.frame.stride))
            .unwrap_or_else(|| {
                self.fail(format!("component {index} beyond a 2 GB buffer"));
                0
            })
    }

    fn fail(&self, why: String) {
        self.error.borrow_mut().get_or_insert(Unsupported(why));
    }

    fn set_var(&self, i: usize, v: V) {
        if let Some(slot) = self.vars.borrow_mut().get_mut(i) {
            *slot = Some(v);
        } else {
            self.fail(format!("statement {i} outside the block"));
        }
    }

    /// A constant of the flavor's type.
    fn splat(&self, c: f64) -> V {
        let mut b = self.b.borrow_mut();
        let s = b.ins().f64const(c);
        let v = if self.flavor.width == 1 {
            s
        } else {
            b.ins().splat(types::F64X2, s)
        };
        v
    }

    /// A pointer argument the block needs.
    fn arg(&self, p: Option<Value>, what: &str) -> Option<Value> {
        if p.is_none() {
            self.fail(format!(
                "a block reads {what}, which its function does not take"
            ));
        }
        p
    }

    fn read(&self, l: Leaf) -> V {
        if let Some(&v) = self.leaves.borrow().get(&l) {
            return v;
        }
        let (n, nr) = (self.sizes.n_coord, self.sizes.n_road);
        let (f, v) = (self.frame, self.frame.v);
        let loaded = match (l, f.reads) {
            (Leaf::Time, _) => match f.t {
                Some(t) => Some(t),
                None => {
                    self.fail("a block reads the time, which its function does not take".into());
                    None
                }
            },
            (Leaf::Param(i), _) => Some(self.load(v, i as usize)),
            (Leaf::Ride(j), _) => Some(self.load(v, self.sizes.ride(j as usize))),
            (Leaf::Coord(k), Reads::Dynamic | Reads::Static) => self
                .arg(f.x, "coordinates")
                .map(|x| self.load(x, k as usize)),
            (Leaf::Vel(k), Reads::Dynamic) => {
                self.arg(f.x, "rates").map(|x| self.load(x, n + k as usize))
            }
            (Leaf::Level(k), Reads::Static) => self
                .arg(f.x, "levelling unknowns")
                .map(|x| self.load(x, n + k as usize)),
            (Leaf::Road(r), Reads::Dynamic) => self
                .arg(f.u, "road heights")
                .map(|u| self.load(u, r as usize)),
            (Leaf::RoadRate(r), Reads::Dynamic) => self
                .arg(f.u, "road rates")
                .map(|u| self.load(u, nr + r as usize)),
            (l, r) => {
                self.fail(format!("leaf {l:?} in a function reading {r:?}"));
                None
            }
        };
        let value = loaded.unwrap_or_else(|| self.splat(f64::NAN));
        self.leaves.borrow_mut().insert(l, value);
        value
    }

    /// Call the shim `symbol` on `args`, lane by lane for vectors.
    fn call_shim(&self, symbol: &'static str, args: &[V]) -> V {
        let Some(f) = self.imports.get(symbol) else {
            self.fail(format!("the elementary function {symbol} is not imported"));
            return self.splat(f64::NAN);
        };
        let mut b = self.b.borrow_mut();
        if self.flavor.width == 1 {
            let call = b.ins().call(f, args);
            return b.inst_results(call)[0];
        }
        let mut out = args[0];
        for lane in 0..2u8 {
            let lane_args: Vec<Value> =
                args.iter().map(|a| b.ins().extractlane(*a, lane)).collect();
            let call = b.ins().call(f, &lane_args);
            let r = b.inst_results(call)[0];
            out = b.ins().insertlane(out, r, lane);
        }
        out
    }

    /// True when vdyn's elementary functions are emitted inline: in the lane kernels (the
    /// scalar kernel calls the platform's libm, as the compiled scalar kernel does).
    fn inlines_math(&self) -> bool {
        self.flavor.math == Math::Lanes
    }

    /// vdyn's elementary function `f` of `args`, inline (see [`crate::inline`]): its
    /// results.
    fn inline(&self, f: Inline, args: &[V]) -> Vec<V> {
        inline::emit(&mut self.b.borrow_mut(), f, self.flavor.width > 1, args)
    }

    /// `x^n` by repeated squaring, as `vdyn_model::math::powi` (the same products).
    fn powi(&self, x: V, n: i32) -> V {
        let mut result = self.splat(1.0);
        let mut base = x;
        let mut k = n.unsigned_abs();
        while k > 0 {
            if k & 1 == 1 {
                result = self.each2(result, base, |b, r, x| b.ins().fmul(r, x));
            }
            k >>= 1;
            if k > 0 {
                base = self.each2(base, base, |b, x, y| b.ins().fmul(x, y));
            }
        }
        if n < 0 {
            let one = self.splat(1.0);
            self.each2(one, result, |b, o, r| b.ins().fdiv(o, r))
        } else {
            result
        }
    }

    /// `t` where `a > b`, else `e` (false for NaN).
    fn choose_gt(&self, a: V, b_: V, t: V, e: V) -> V {
        let scalar = self.flavor.width == 1;
        let mask = self.each2(a, b_, |b, x, y| {
            let c = b.ins().fcmp(FloatCC::GreaterThan, x, y);
            if scalar {
                c
            } else {
                b.ins().bitcast(types::F64X2, MemFlagsData::new(), c)
            }
        });
        self.each3(mask, t, e, |b, m, t, e| {
            if scalar {
                b.ins().select(m, t, e)
            } else {
                b.ins().bitselect(m, t, e)
            }
        })
    }
}

impl Spelling for Emitter<'_, '_> {
    type Out = V;

    fn constant(&self, v: f64) -> V {
        self.splat(v)
    }

    fn leaf(&self, l: Leaf) -> V {
        self.read(l)
    }

    fn var(&self, i: usize) -> V {
        let v = self.vars.borrow().get(i).copied().flatten();
        v.unwrap_or_else(|| {
            self.fail(format!("statement {i} read before it is defined"));
            self.splat(f64::NAN)
        })
    }

    fn cache(&self, k: usize) -> V {
        self.load(self.frame.v, self.sizes.cache(k))
    }

    fn infix(&self, op: Op, operands: Vec<V>) -> V {
        let mut it = operands.into_iter();
        let Some(mut acc) = it.next() else {
            self.fail("an operator without operands".into());
            return self.splat(f64::NAN);
        };
        for x in it {
            acc = self.each2(acc, x, |b, a, x| match op {
                Op::Add => b.ins().fadd(a, x),
                Op::Sub => b.ins().fsub(a, x),
                Op::Mul => b.ins().fmul(a, x),
                Op::Div => b.ins().fdiv(a, x),
            });
        }
        acc
    }

    fn neg(&self, a: V) -> V {
        self.each(a, |b, a| b.ins().fneg(a))
    }

    fn call(&self, f: Call, args: Vec<V>) -> V {
        let arg = |i: usize| {
            args.get(i).copied().unwrap_or_else(|| {
                self.fail(format!("{f:?} without argument {i}"));
                self.splat(f64::NAN)
            })
        };
        match f {
            Call::Unary(Unary::Sqrt) => self.each(arg(0), |b, a| b.ins().sqrt(a)),
            Call::Unary(Unary::Abs) => self.each(arg(0), |b, a| b.ins().fabs(a)),
            Call::Unary(Unary::Sign) => {
                // `math::sign`: select(x > 0, 1, select(x < 0, -1, 0)).
                let x = arg(0);
                let (zero, one, minus) = (self.splat(0.0), self.splat(1.0), self.splat(-1.0));
                let negative = self.choose_gt(zero, x, minus, zero);
                self.choose_gt(x, zero, one, negative)
            }
            Call::Unary(u) => match inlined(u).filter(|_| self.inlines_math()) {
                Some(f) => self.inline(f, &[arg(0)])[0],
                _ => match shims::unary(u, self.flavor.math) {
                    Some(s) => self.call_shim(s.symbol, &[arg(0)]),
                    None => {
                        self.fail(format!("no implementation of {}", u.name()));
                        self.splat(f64::NAN)
                    }
                },
            },
            Call::Powi(n) => self.powi(arg(0), n),
            Call::Powf if self.inlines_math() => self.inline(Inline::Powf, &[arg(0), arg(1)])[0],
            Call::Powf => {
                let s = shims::powf();
                self.call_shim(s.symbol, &[arg(0), arg(1)])
            }
        }
    }

    fn select_gt(&self, a: V, b: V, t: V, e: V) -> V {
        self.choose_gt(a, b, t, e)
    }

    fn fused(&self, kind: Fusable, a: &V, b: &V, c: &V) -> Option<V> {
        if !self.flavor.fused {
            return None;
        }
        Some(self.each3(*a, *b, *c, |bd, a, b, c| match kind {
            Fusable::MulAdd => bd.ins().fma(a, b, c),
            Fusable::MulSub => {
                let nc = bd.ins().fneg(c);
                bd.ins().fma(a, b, nc)
            }
            Fusable::NegMulAdd => {
                let na = bd.ins().fneg(a);
                bd.ins().fma(na, b, c)
            }
        }))
    }
}
