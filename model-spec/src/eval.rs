//! Numeric evaluation of parameter expressions.

use crate::ast::{BinOp, ExprNode, Func, Ref};

/// Evaluates `node` with `values[i]` for `Ref::Param(i)`.
///
/// Any other reference (time, points, poses, ...) and `rate`/`accel` evaluate to NaN, as does a
/// parameter index out of range; so a finite result proves the expression is a function of the
/// parameters alone.
pub fn eval(node: &ExprNode, values: &[f64]) -> f64 {
    match node {
        ExprNode::Num(v) => *v,
        ExprNode::Ref(Ref::Param(i)) => values.get(*i).copied().unwrap_or(f64::NAN),
        ExprNode::Ref(_) => f64::NAN,
        ExprNode::Neg(a) => -eval(a, values),
        ExprNode::Bin(op, a, b) => {
            let (a, b) = (eval(a, values), eval(b, values));
            match op {
                BinOp::Add => a + b,
                BinOp::Sub => a - b,
                BinOp::Mul => a * b,
                BinOp::Div => a / b,
                BinOp::Pow => a.powf(b),
            }
        }
        ExprNode::Call(f, args) => {
            let x = args.first().map_or(f64::NAN, |a| eval(a, values));
            let y = || args.get(1).map_or(f64::NAN, |a| eval(a, values));
            match f {
                Func::Sin => x.sin(),
                Func::Cos => x.cos(),
                Func::Tan => x.tan(),
                Func::Asin => x.asin(),
                Func::Acos => x.acos(),
                Func::Atan => x.atan(),
                Func::Sqrt => x.sqrt(),
                Func::Exp => x.exp(),
                Func::Ln => x.ln(),
                Func::Abs => x.abs(),
                Func::Sign => sign(x),
                Func::Min => x.min(y()),
                Func::Max => x.max(y()),
                Func::Rate | Func::Accel => f64::NAN,
            }
        }
    }
}

/// `sign(x)`: -1, 0 or 1 (NaN stays NaN).
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::{parse, Name, NameError};

    fn ev(text: &str, values: &[f64]) -> f64 {
        let rules = crate::expr::Rules {
            derivatives: true,
            differentiated: false,
        };
        let node = parse(text, rules, &mut |n: &Name| match n.base {
            "a" => Ok(Ref::Param(0)),
            "b" => Ok(Ref::Param(1)),
            "t" => Ok(Ref::Time),
            _ => Err(NameError {
                message: "?".into(),
                help: None,
            }),
        })
        .unwrap();
        eval(&node, values)
    }

    #[test]
    fn arithmetic() {
        assert_eq!(ev("-a^2", &[3.0]), -9.0);
        assert_eq!(ev("2^-1", &[]), 0.5);
        assert_eq!(ev("2^3^2", &[]), 512.0);
        assert_eq!(ev("a - b - 1", &[10.0, 4.0]), 5.0);
        assert_eq!(ev("12 / a / 2", &[3.0]), 2.0);
        assert_eq!(ev("min(a, b) + max(a, b)", &[1.0, 5.0]), 6.0);
        assert_eq!(ev("sign(-a) + sign(0) + abs(-2)", &[4.0]), 1.0);
        assert!((ev("sqrt(exp(ln(4)))", &[]) - 2.0).abs() < 1e-12);
        assert!((ev("sin(a)^2 + cos(a)^2", &[0.7]) - 1.0).abs() < 1e-12);
        let pi_4 = std::f64::consts::FRAC_PI_4;
        assert!((ev("asin(1) - acos(0) + atan(1) + tan(0)", &[]) - pi_4).abs() < 1e-12);
    }

    #[test]
    fn non_parameters_are_nan() {
        assert!(ev("t + 1", &[]).is_nan());
        assert!(ev("rate(a)", &[1.0]).is_nan());
        assert!(ev("b", &[1.0]).is_nan());
    }
}
