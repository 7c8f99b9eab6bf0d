//! Numeric evaluation of parameter expressions, with the functions of the one table
//! ([`vdyn_model::func`]) and `^` as `vdyn_model::math::powf`: the values the generated
//! parameter programs compute.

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
                BinOp::Pow => vdyn_model::math::powf(a, b),
            }
        }
        ExprNode::Call(Func::Math(f), args) => {
            let mut x = [f64::NAN; 2];
            for (slot, a) in x.iter_mut().zip(args) {
                *slot = eval(a, values);
            }
            f.apply(&x[..args.len().min(2)])
        }
        ExprNode::Call(Func::Rate | Func::Accel, _) => f64::NAN,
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
        // The table's choices: `min(x, NaN)` is NaN, `sign(NaN)` is 0, as in the kernels.
        assert!(ev("min(a, b)", &[1.0, f64::NAN]).is_nan());
        assert_eq!(ev("min(b, a)", &[1.0, f64::NAN]), 1.0);
        assert_eq!(ev("sign(a)", &[f64::NAN]), 0.0);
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
