//! A parameter's plausible range (`range = [lo, hi]`): the interval a study may perturb an
//! `assumed` or `typical` value over. Read with the parameter, in its unit, located errors.

use crate::ast::Span;
use crate::diag::Ctxt;
use crate::tree::{Node, Val};

/// The plausible interval of a parameter's value, in the parameter's unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Lower end.
    pub lo: f64,
    /// Upper end, greater than `lo`.
    pub hi: f64,
    /// Span of the `[lo, hi]` array.
    pub span: Span,
}

/// Reads `range = [lo, hi]` of parameter `name`, whose literal value is `value` (`None` for
/// an `expr` parameter, which has no range of its own). Both ends must be finite numbers in
/// the parameter's unit with `lo < hi`, and the value must lie within them.
pub(crate) fn read_range(
    cx: &mut Ctxt,
    name: &str,
    unit: &str,
    node: &Node,
    value: Option<f64>,
) -> Option<Range> {
    let Val::Array(items) = &node.val else {
        cx.error_help(
            node.span,
            format!(
                "`range` of parameter `{name}` must be an array of two numbers, found {}",
                node.val.kind_name()
            ),
            Some(format!("write `range = [low, high]` in {}", shown(unit))),
        );
        return None;
    };
    let [lo_node, hi_node] = items.as_slice() else {
        cx.error_help(
            node.span,
            format!(
                "`range` of parameter `{name}` must have two numbers, low and high; it has {}",
                items.len()
            ),
            Some(format!("write `range = [low, high]` in {}", shown(unit))),
        );
        return None;
    };
    let (lo, hi) = (number(cx, name, lo_node), number(cx, name, hi_node));
    let (lo, hi) = (lo?, hi?);
    if lo >= hi {
        cx.error_help(
            node.span,
            format!("`range` of parameter `{name}` is [{lo}, {hi}]: the low end must be below the high end"),
            Some("write the ends as `[low, high]` with low < high".into()),
        );
        return None;
    }
    let Some(v) = value else {
        cx.error_help(
            node.span,
            format!("parameter `{name}` is an expression, so it has no `range` of its own"),
            Some("give the range to the parameters it is computed from".into()),
        );
        return None;
    };
    if !(lo..=hi).contains(&v) {
        cx.error_help(
            node.span,
            format!(
                "value {v} {} of parameter `{name}` lies outside its `range` [{lo}, {hi}]",
                unit
            ),
            Some("the range must contain the value it is a range of".into()),
        );
        return None;
    }
    Some(Range {
        lo,
        hi,
        span: node.span,
    })
}

fn number(cx: &mut Ctxt, name: &str, node: &Node) -> Option<f64> {
    match node.val {
        Val::Int(i, _) => Some(i as f64),
        Val::Float(f, _) if f.is_finite() => Some(f),
        ref other => {
            let found = match other {
                Val::Float(..) => "a non-finite number".to_string(),
                v => v.kind_name().to_string(),
            };
            cx.error(
                node.span,
                format!("an end of the `range` of parameter `{name}` must be a finite number, found {found}"),
            );
            None
        }
    }
}

fn shown(unit: &str) -> String {
    if unit.trim().is_empty() || unit.trim() == "1" {
        "the parameter's unit (dimensionless)".into()
    } else {
        format!("the parameter's unit, {unit}")
    }
}
