//! The dimension of an expression, from the units of the parameters and the kinematic
//! quantities it uses.
//!
//! Rules: `+`, `-`, `min` and `max` need equal dimensions; `*` and `/` combine them; in
//! `a^e` the exponent is dimensionless, and when `a` has a dimension `e` must be a number
//! (a simple fraction) or linear in parameters (`(2 - beta)`), which then appear in the
//! dimension; `sin`, `exp`, ... need a dimensionless argument (angles in rad are
//! dimensionless), `sqrt` halves exponents, `rate()` divides by s. A number has no dimension
//! of its own: it takes the one it is combined with (`l1 + 0.5` is in m, `mass = 750` in kg).

use crate::ast::{BinOp, ElementQty, ExprNode, Func, MathFunc, Pose, Ref, Spec};
use vdyn_model::func::UnitRule;

use super::dim::{Dim, Exponent, Rational};
use super::parse::{no_names, parse_unit};

/// The dimension of an expression.
// A value lives on the fold's stack for one step; boxing would only add allocations.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Q {
    /// Numbers only: any dimension.
    Free,
    /// A dimension.
    Known(Dim),
    /// Depends on something whose unit is broken (reported there).
    Unknown,
}

/// What names mean, dimensionally.
pub(crate) struct Env<'a> {
    pub spec: &'a Spec,
    /// Each parameter's declared dimension (`None` when its unit is broken).
    pub params: &'a [Option<Dim>],
    /// Each element's deflection dimension `D` (`None` when unknown).
    pub elements: &'a [Option<Dim>],
}

impl Env<'_> {
    /// The dimension of `node`, or a message naming the offending subexpressions.
    /// Iterative: a sum of a thousand terms is a tree a thousand levels deep.
    pub fn infer(&self, node: &ExprNode) -> Result<Q, String> {
        fold(node, &mut |n, kids: Vec<Q>| self.combine(n, kids))
    }

    /// The dimension of `node` from its children's.
    fn combine(&self, node: &ExprNode, mut kids: Vec<Q>) -> Result<Q, String> {
        Ok(match node {
            ExprNode::Num(_) => Q::Free,
            ExprNode::Ref(r) => self.reference(*r),
            ExprNode::Neg(_) => kids.pop().unwrap_or(Q::Unknown),
            ExprNode::Bin(op, a, b) => {
                let qb = kids.pop().unwrap_or(Q::Unknown);
                let qa = kids.pop().unwrap_or(Q::Unknown);
                match op {
                    BinOp::Add | BinOp::Sub => {
                        let verb = if *op == BinOp::Add { "add" } else { "subtract" };
                        self.same(qa, qb, |da, db| {
                            format!(
                                "cannot {verb} `{}` ({da}) and `{}` ({db})",
                                self.show(a),
                                self.show(b)
                            )
                        })?
                    }
                    BinOp::Mul | BinOp::Div => match (qa, qb) {
                        (Q::Unknown, _) | (_, Q::Unknown) => Q::Unknown,
                        (Q::Free, Q::Free) => Q::Free,
                        (qa, qb) => {
                            let (da, db) = (known(qa), known(qb));
                            let d = if *op == BinOp::Mul {
                                da.mul(&db)
                            } else {
                                da.div(&db)
                            };
                            Q::Known(d.ok_or_else(|| overflow(&self.show(node)))?)
                        }
                    },
                    BinOp::Pow => self.power(a, b, qa, qb)?,
                }
            }
            ExprNode::Call(f, args) => {
                if kids.contains(&Q::Unknown) {
                    return Ok(Q::Unknown);
                }
                match f {
                    Func::Rate | Func::Accel => {
                        let n = if *f == Func::Rate { -1 } else { -2 };
                        let per = Dim::s()
                            .pow(&Exponent::constant(Rational::int(n)))
                            .unwrap_or_default();
                        match &kids[..] {
                            [Q::Known(d)] => {
                                Q::Known(d.mul(&per).ok_or_else(|| overflow(&self.show(node)))?)
                            }
                            _ => Q::Known(Dim::one()),
                        }
                    }
                    Func::Math(m) => self.call(*m, args, kids)?,
                }
            }
        })
    }

    fn call(&self, f: MathFunc, args: &[ExprNode], qs: Vec<Q>) -> Result<Q, String> {
        if qs.iter().all(|q| *q == Q::Free) {
            return Ok(Q::Free);
        }
        let name = f.name();
        Ok(match f.unit_rule() {
            UnitRule::Dimensionless => {
                for (a, q) in args.iter().zip(&qs) {
                    if let Q::Known(d) = q {
                        if !d.is_one() {
                            return Err(format!(
                                "`{name}` needs a dimensionless argument (an angle in rad is one), but `{}` is {d}",
                                self.show(a)
                            ));
                        }
                    }
                }
                Q::Known(Dim::one())
            }
            UnitRule::ToDimensionless => Q::Known(Dim::one()),
            UnitRule::Same => {
                let mut it = qs.into_iter();
                let first = it.next().unwrap_or(Q::Free);
                let mut acc = first;
                for (i, q) in it.enumerate() {
                    acc = self.same(acc, q, |da, db| {
                        format!(
                            "the arguments of `{name}` differ: `{}` is {da}, `{}` is {db}",
                            self.show(&args[0]),
                            self.show(&args[i + 1])
                        )
                    })?;
                }
                acc
            }
            UnitRule::SquareRoot => match qs.into_iter().next() {
                Some(Q::Known(d)) => {
                    let half = Rational::new(1, 2).unwrap_or(Rational::ONE);
                    Q::Known(
                        d.pow(&Exponent::constant(half))
                            .ok_or_else(|| overflow(name))?,
                    )
                }
                _ => Q::Free,
            },
        })
    }

    /// Unifies two dimensions that must agree.
    fn same(&self, a: Q, b: Q, mismatch: impl FnOnce(&Dim, &Dim) -> String) -> Result<Q, String> {
        Ok(match (a, b) {
            (Q::Unknown, _) | (_, Q::Unknown) => Q::Unknown,
            (Q::Free, q) | (q, Q::Free) => q,
            (Q::Known(x), Q::Known(y)) if x == y => Q::Known(x),
            (Q::Known(x), Q::Known(y)) => return Err(mismatch(&x, &y)),
        })
    }

    fn power(&self, a: &ExprNode, e: &ExprNode, qa: Q, qe: Q) -> Result<Q, String> {
        match &qe {
            Q::Unknown => return Ok(Q::Unknown),
            Q::Known(d) if !d.is_one() => {
                return Err(format!(
                    "the exponent `{}` must be dimensionless, but it is {d}",
                    self.show(e)
                ))
            }
            _ => {}
        }
        match qa {
            Q::Unknown => Ok(Q::Unknown),
            Q::Free if qe == Q::Free => Ok(Q::Free),
            Q::Free => Ok(Q::Known(Dim::one())),
            Q::Known(d) if d.is_one() => Ok(Q::Known(d)),
            Q::Known(d) => {
                let exp = self.linear(e).ok_or_else(|| {
                    format!(
                        "`{}` is {d}, so its exponent `{}` must be a simple fraction or linear in parameters",
                        self.show(a),
                        self.show(e)
                    )
                })?;
                Ok(Q::Known(
                    d.pow(&exp).ok_or_else(|| overflow(&self.show(a)))?,
                ))
            }
        }
    }

    /// `e` as a linear form in parameters, when it is one (numbers simple fractions).
    pub fn linear(&self, e: &ExprNode) -> Option<Exponent> {
        fold(e, &mut |n, mut kids: Vec<Option<Exponent>>| {
            let b = kids.pop().flatten();
            let a = kids.pop().flatten();
            Ok::<_, ()>(self.linear_node(n, a, b))
        })
        .ok()
        .flatten()
    }

    fn linear_node(
        &self,
        n: &ExprNode,
        a: Option<Exponent>,
        b: Option<Exponent>,
    ) -> Option<Exponent> {
        match n {
            ExprNode::Num(v) => Rational::approximate(*v).map(Exponent::constant),
            ExprNode::Ref(Ref::Param(i)) => self
                .spec
                .params
                .get(*i)
                .map(|p| Exponent::param(*i, &p.name)),
            ExprNode::Ref(_) | ExprNode::Call(..) => None,
            ExprNode::Neg(_) => b.map(|x| x.neg()),
            ExprNode::Bin(op, _, _) => {
                let (la, lb) = (a?, b?);
                match op {
                    BinOp::Add => la.add(&lb),
                    BinOp::Sub => la.add(&lb.neg()),
                    BinOp::Mul => la.mul(&lb),
                    BinOp::Div => la.scale(lb.as_constant()?.recip()?),
                    BinOp::Pow => None,
                }
            }
        }
    }

    fn reference(&self, r: Ref) -> Q {
        let known = |d: Option<&Option<Dim>>| match d {
            Some(Some(d)) => Q::Known(d.clone()),
            _ => Q::Unknown,
        };
        match r {
            Ref::Time => Q::Known(Dim::s()),
            Ref::Param(i) => known(self.params.get(i)),
            Ref::Point(_) | Ref::Road(_) | Ref::Pose(_, Pose::Z) => Q::Known(Dim::m()),
            Ref::Pose(_, Pose::Pitch | Pose::Roll) => Q::Known(Dim::one()),
            Ref::JointCoord(j) => self
                .spec
                .joints
                .get(j)
                .and_then(|j| j.kind.ty().schema().coordinate)
                .and_then(|(_, unit)| parse_unit(unit, &no_names()).ok())
                .map_or(Q::Unknown, |u| Q::Known(u.dim)),
            Ref::Element(e, qty) => match self.elements.get(e) {
                Some(Some(d)) => match qty {
                    ElementQty::Deflection | ElementQty::Internal => Q::Known(d.clone()),
                    ElementQty::Force => force_per(d).map_or(Q::Unknown, Q::Known),
                },
                _ => Q::Unknown,
            },
        }
    }

    /// An expression as text, with the spec's names (for messages about a part of one).
    pub fn show(&self, n: &ExprNode) -> String {
        show(self.spec, n, 0)
    }
}

/// How [`fold`] combines a node with its children's values.
type Combine<'a, T, E> = dyn FnMut(&ExprNode, Vec<T>) -> Result<T, E> + 'a;

/// Folds an expression tree bottom-up without recursion: `f(node, children's values)`.
fn fold<T, E>(root: &ExprNode, f: &mut Combine<'_, T, E>) -> Result<T, E> {
    fn children(n: &ExprNode) -> Vec<&ExprNode> {
        match n {
            ExprNode::Num(_) | ExprNode::Ref(_) => Vec::new(),
            ExprNode::Neg(a) => vec![a],
            ExprNode::Bin(_, a, b) => vec![a, b],
            ExprNode::Call(_, args) => args.iter().collect(),
        }
    }
    let mut stack: Vec<(&ExprNode, bool)> = vec![(root, false)];
    let mut values: Vec<T> = Vec::new();
    while let Some((n, ready)) = stack.pop() {
        let kids = children(n);
        if !ready && !kids.is_empty() {
            stack.push((n, true));
            stack.extend(kids.into_iter().rev().map(|k| (k, false)));
            continue;
        }
        let args = values.split_off(values.len() - kids.len());
        values.push(f(n, args)?);
    }
    Ok(values
        .pop()
        .unwrap_or_else(|| unreachable!("the root leaves one value")))
}

/// `J / d`: the force conjugate to a deflection in `d` (N for m, N·m for rad).
pub(crate) fn force_per(d: &Dim) -> Option<Dim> {
    parse_unit("J", &no_names()).ok()?.dim.div(d)
}

fn known(q: Q) -> Dim {
    match q {
        Q::Known(d) => d,
        Q::Free | Q::Unknown => Dim::one(),
    }
}

fn overflow(what: &str) -> String {
    format!("the dimension of `{what}` overflows")
}

/// Precedence: 1 sum, 2 product, 3 unary minus, 4 power, 5 atom.
fn show(spec: &Spec, n: &ExprNode, outer: u8) -> String {
    let (prec, text) = match n {
        ExprNode::Num(v) => (5, format!("{v}")),
        ExprNode::Ref(r) => (5, ref_name(spec, *r)),
        ExprNode::Neg(a) => (3, format!("-{}", show(spec, a, 3))),
        ExprNode::Bin(op, a, b) => {
            let (p, s) = match op {
                BinOp::Add => (1, " + "),
                BinOp::Sub => (1, " - "),
                BinOp::Mul => (2, "*"),
                BinOp::Div => (2, "/"),
                BinOp::Pow => (4, "^"),
            };
            // Left-associative but `^`: the right operand of `-`, `/` needs parentheses at
            // equal precedence, the left operand of `^` too.
            let (lp, rp) = if *op == BinOp::Pow {
                (p + 1, p)
            } else {
                (p, p + 1)
            };
            (p, format!("{}{s}{}", show(spec, a, lp), show(spec, b, rp)))
        }
        ExprNode::Call(f, args) => (
            5,
            format!(
                "{}({})",
                f.name(),
                args.iter()
                    .map(|a| show(spec, a, 0))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ),
    };
    if prec < outer {
        format!("({text})")
    } else {
        text
    }
}

fn ref_name(spec: &Spec, r: Ref) -> String {
    let or = |s: Option<&String>| s.cloned().unwrap_or_else(|| "?".into());
    match r {
        Ref::Time => "t".into(),
        Ref::Param(i) => or(spec.params.get(i).map(|p| &p.name)),
        Ref::Point(i) => or(spec.points.get(i).map(|p| &p.name)),
        Ref::Road(i) => or(spec.roads.get(i).map(|p| &p.name)),
        Ref::Pose(b, p) => format!(
            "{}.{}",
            or(spec.bodies.get(b).map(|b| &b.name)),
            match p {
                Pose::Z => "z",
                Pose::Pitch => "pitch",
                Pose::Roll => "roll",
            }
        ),
        Ref::JointCoord(j) => {
            let joint = spec.joints.get(j);
            let field = joint
                .and_then(|j| j.kind.ty().schema().coordinate)
                .map_or("?", |(f, _)| f);
            format!("{}.{field}", or(joint.map(|j| &j.name)))
        }
        Ref::Element(e, q) => format!(
            "{}.{}",
            or(spec.elements.get(e).map(|e| &e.name)),
            match q {
                ElementQty::Force => "force",
                ElementQty::Deflection => "deflection",
                ElementQty::Internal => "internal",
            }
        ),
    }
}
