//! vdyn's own elementary functions (`vdyn_model::math::elementary`: sine, cosine, their
//! pair, exponential, logarithm, power) emitted inline into the lane kernels, instead of a
//! call per function and lane.
//!
//! The functions are written once over `vdyn_model::math::simd::Simd`; [`Traced`] implements
//! that trait by recording each IEEE operation on a tape, so running a function on it
//! writes down exactly the operations (and roundings) every compiled lane type performs.
//! The tape is then replayed as Cranelift IR on `f64` (one lane) or on each `f64x2` half.
//! A call cost the kernel a spill of every live vector register (none is callee-saved) and
//! a round trip through memory; inline, the operations schedule with the kernel's own.

use std::cell::RefCell;
use std::ops::{Add, Div, Mul, Neg, Sub};

use cranelift_codegen::ir::condcodes::{FloatCC, IntCC};
use cranelift_codegen::ir::{types, InstBuilder, MemFlagsData, Type, Value};
use cranelift_frontend::FunctionBuilder;
use vdyn_model::math::elementary;
use vdyn_model::math::simd::Simd;

/// A function emitted inline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Inline {
    /// `sin x`.
    Sin,
    /// `cos x`.
    Cos,
    /// `(sin x, cos x)` from one argument reduction.
    SinCos,
    /// `eˣ`.
    Exp,
    /// `ln x`.
    Ln,
    /// `x^y`.
    Powf,
}

/// One recorded operation; operands are earlier entries of the tape.
#[derive(Clone, Copy, Debug)]
enum Node {
    /// Argument `k` of the function.
    Arg(usize),
    /// A double in every lane.
    Const(f64),
    /// Raw bits in every lane.
    Bits(u64),
    /// `a ∘ b` of doubles.
    Float(FloatOp, u32, u32),
    /// `a·b + c`, rounded once.
    Fma(u32, u32, u32),
    /// `-a`.
    Neg(u32),
    /// `a ⋈ b` of doubles, as a mask.
    Compare(FloatCC, u32, u32),
    /// `a ∘ b` of masks.
    MaskOp(BitOp, u32, u32),
    /// The opposite mask.
    MaskNot(u32),
    /// `a` where the mask `m`, else `b`.
    Select(u32, u32, u32),
    /// The bits of a double.
    ToBits(u32),
    /// A double from its bits.
    FromBits(u32),
    /// `a ∘ b` of bits.
    Int(BitOp, u32, u32),
    /// `a << n`.
    Shl(u32, u32),
    /// `a >> n`, logical.
    Shr(u32, u32),
    /// `a == b` of bits, as a mask.
    BitsEq(u32, u32),
}

/// Arithmetic on doubles.
#[derive(Clone, Copy, Debug)]
enum FloatOp {
    Add,
    Sub,
    Mul,
    Div,
}

/// Bitwise and integer operations.
#[derive(Clone, Copy, Debug)]
enum BitOp {
    And,
    Or,
    Xor,
    Add,
    Sub,
}

thread_local! {
    /// The tape a function being traced writes to.
    static TAPE: RefCell<Vec<Node>> = const { RefCell::new(Vec::new()) };
}

/// Record `n`; its index.
fn record(n: Node) -> u32 {
    TAPE.with(|t| {
        let mut t = t.borrow_mut();
        t.push(n);
        (t.len() - 1) as u32
    })
}

/// A double per lane, as recorded on the tape.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Traced(u32);

/// A lane's raw bits, as recorded.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TracedBits(u32);

/// A per-lane condition, as recorded.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TracedMask(u32);

macro_rules! float_op {
    ($trait:ident, $method:ident, $op:ident) => {
        impl $trait for Traced {
            type Output = Traced;
            fn $method(self, o: Traced) -> Traced {
                Traced(record(Node::Float(FloatOp::$op, self.0, o.0)))
            }
        }
    };
}
float_op!(Add, add, Add);
float_op!(Sub, sub, Sub);
float_op!(Mul, mul, Mul);
float_op!(Div, div, Div);

impl Neg for Traced {
    type Output = Traced;
    fn neg(self) -> Traced {
        Traced(record(Node::Neg(self.0)))
    }
}

impl Traced {
    fn compare(self, cc: FloatCC, o: Traced) -> TracedMask {
        TracedMask(record(Node::Compare(cc, self.0, o.0)))
    }
}

fn int(op: BitOp, a: TracedBits, b: TracedBits) -> TracedBits {
    TracedBits(record(Node::Int(op, a.0, b.0)))
}

impl Simd for Traced {
    type Mask = TracedMask;
    type Bits = TracedBits;

    fn splat(v: f64) -> Self {
        Traced(record(Node::Const(v)))
    }
    fn fma(a: Self, b: Self, c: Self) -> Self {
        Traced(record(Node::Fma(a.0, b.0, c.0)))
    }
    fn lt(self, o: Self) -> TracedMask {
        self.compare(FloatCC::LessThan, o)
    }
    fn gt(self, o: Self) -> TracedMask {
        self.compare(FloatCC::GreaterThan, o)
    }
    fn eq(self, o: Self) -> TracedMask {
        self.compare(FloatCC::Equal, o)
    }
    fn is_nan(self) -> TracedMask {
        self.compare(FloatCC::Unordered, self)
    }
    fn and(a: TracedMask, b: TracedMask) -> TracedMask {
        TracedMask(record(Node::MaskOp(BitOp::And, a.0, b.0)))
    }
    fn or(a: TracedMask, b: TracedMask) -> TracedMask {
        TracedMask(record(Node::MaskOp(BitOp::Or, a.0, b.0)))
    }
    fn not(a: TracedMask) -> TracedMask {
        TracedMask(record(Node::MaskNot(a.0)))
    }
    fn select(m: TracedMask, a: Self, b: Self) -> Self {
        Traced(record(Node::Select(m.0, a.0, b.0)))
    }
    fn to_bits(self) -> TracedBits {
        TracedBits(record(Node::ToBits(self.0)))
    }
    fn from_bits(b: TracedBits) -> Self {
        Traced(record(Node::FromBits(b.0)))
    }
    fn bits(u: u64) -> TracedBits {
        TracedBits(record(Node::Bits(u)))
    }
    fn band(a: TracedBits, b: TracedBits) -> TracedBits {
        int(BitOp::And, a, b)
    }
    fn bor(a: TracedBits, b: TracedBits) -> TracedBits {
        int(BitOp::Or, a, b)
    }
    fn bxor(a: TracedBits, b: TracedBits) -> TracedBits {
        int(BitOp::Xor, a, b)
    }
    fn badd(a: TracedBits, b: TracedBits) -> TracedBits {
        int(BitOp::Add, a, b)
    }
    fn bsub(a: TracedBits, b: TracedBits) -> TracedBits {
        int(BitOp::Sub, a, b)
    }
    fn shl<const N: u32>(a: TracedBits) -> TracedBits {
        TracedBits(record(Node::Shl(a.0, N)))
    }
    fn shr<const N: u32>(a: TracedBits) -> TracedBits {
        TracedBits(record(Node::Shr(a.0, N)))
    }
    fn beq(a: TracedBits, b: TracedBits) -> TracedMask {
        TracedMask(record(Node::BitsEq(a.0, b.0)))
    }
}

/// A function's tape and the entries that are its results.
struct Tape {
    nodes: Vec<Node>,
    results: Vec<u32>,
}

/// Run `f` on the tape: what it records, and its results.
fn trace(f: Inline) -> Tape {
    TAPE.with(|t| t.borrow_mut().clear());
    let x = Traced(record(Node::Arg(0)));
    let results = match f {
        Inline::Sin => vec![elementary::sin(x).0],
        Inline::Cos => vec![elementary::cos(x).0],
        Inline::SinCos => {
            let (s, c) = elementary::sin_cos(x);
            vec![s.0, c.0]
        }
        Inline::Exp => vec![elementary::exp(x).0],
        Inline::Ln => vec![elementary::ln(x).0],
        Inline::Powf => {
            let y = Traced(record(Node::Arg(1)));
            vec![elementary::powf(x, y).0]
        }
    };
    let nodes = TAPE.with(|t| std::mem::take(&mut *t.borrow_mut()));
    Tape { nodes, results }
}

/// Emit `f` on `args` (doubles: `f64`, or `f64x2` when `wide`): its results (two for
/// [`Inline::SinCos`], else one).
pub(crate) fn emit(
    b: &mut FunctionBuilder<'_>,
    f: Inline,
    wide: bool,
    args: &[Value],
) -> Vec<Value> {
    let tape = trace(f);
    let (float, bits): (Type, Type) = if wide {
        (types::F64X2, types::I64X2)
    } else {
        (types::F64, types::I64)
    };
    let flags = MemFlagsData::new();
    let mut v: Vec<Value> = Vec::with_capacity(tape.nodes.len());
    for n in &tape.nodes {
        let at = |k: &u32| v[*k as usize];
        let out = match *n {
            Node::Arg(k) => args[k],
            Node::Const(c) => {
                let s = b.ins().f64const(c);
                if wide {
                    b.ins().splat(float, s)
                } else {
                    s
                }
            }
            Node::Bits(u) => {
                let s = b.ins().iconst(types::I64, u as i64);
                if wide {
                    b.ins().splat(bits, s)
                } else {
                    s
                }
            }
            Node::Float(op, x, y) => {
                let (x, y) = (at(&x), at(&y));
                match op {
                    FloatOp::Add => b.ins().fadd(x, y),
                    FloatOp::Sub => b.ins().fsub(x, y),
                    FloatOp::Mul => b.ins().fmul(x, y),
                    FloatOp::Div => b.ins().fdiv(x, y),
                }
            }
            Node::Fma(x, y, z) => b.ins().fma(at(&x), at(&y), at(&z)),
            Node::Neg(x) => b.ins().fneg(at(&x)),
            // A scalar comparison is an `i8` 0 or 1; a vector one all ones or zeros per lane.
            Node::Compare(cc, x, y) => b.ins().fcmp(cc, at(&x), at(&y)),
            Node::MaskOp(op, x, y) => bitwise(b, op, at(&x), at(&y)),
            Node::MaskNot(x) => {
                if wide {
                    b.ins().bnot(at(&x))
                } else {
                    b.ins().bxor_imm_u(at(&x), 1)
                }
            }
            Node::Select(m, x, y) => {
                if wide {
                    let m = b.ins().bitcast(float, flags, at(&m));
                    b.ins().bitselect(m, at(&x), at(&y))
                } else {
                    b.ins().select(at(&m), at(&x), at(&y))
                }
            }
            Node::ToBits(x) => b.ins().bitcast(bits, flags, at(&x)),
            Node::FromBits(x) => b.ins().bitcast(float, flags, at(&x)),
            Node::Int(op, x, y) => bitwise(b, op, at(&x), at(&y)),
            Node::Shl(x, n) => b.ins().ishl_imm_u(at(&x), i64::from(n)),
            Node::Shr(x, n) => b.ins().ushr_imm_u(at(&x), i64::from(n)),
            Node::BitsEq(x, y) => b.ins().icmp(IntCC::Equal, at(&x), at(&y)),
        };
        v.push(out);
    }
    tape.results.iter().map(|r| v[*r as usize]).collect()
}

/// `a ∘ b` of integers or masks.
fn bitwise(b: &mut FunctionBuilder<'_>, op: BitOp, x: Value, y: Value) -> Value {
    match op {
        BitOp::And => b.ins().band(x, y),
        BitOp::Or => b.ins().bor(x, y),
        BitOp::Xor => b.ins().bxor(x, y),
        BitOp::Add => b.ins().iadd(x, y),
        BitOp::Sub => b.ins().isub(x, y),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trace_records_each_operation_once() {
        // exp: clamps, the reduction, the polynomial and two powers of two.
        let t = trace(Inline::Exp);
        assert!(t.nodes.len() > 30, "{}", t.nodes.len());
        assert_eq!(t.results.len(), 1);
        assert!(matches!(t.nodes[0], Node::Arg(0)));
        let both = trace(Inline::SinCos);
        assert_eq!(both.results.len(), 2);
        // Tracing is repeatable: the same function writes the same tape.
        assert_eq!(trace(Inline::Ln).nodes.len(), trace(Inline::Ln).nodes.len());
    }
}
