//! What each field of a spec entry holds, for the stages that handle names before they are
//! resolved: the names a part instance uses and defines, and its renaming (prefixes and
//! bindings). Expressions are scanned with the expression lexer; a unit string's exponent
//! names (`N*(s/m)^beta`) count as names too.

use std::collections::HashMap;

use crate::expr::name_tokens;
use crate::joints::{FieldRole, JointType};
use crate::laws::Law;
use crate::read::{get, Section};
use crate::tree::{Key, Node, SStr, Table, Val};

/// How a field's string is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Holds {
    /// The entry's own name.
    Definition,
    /// The name of another item.
    Name,
    /// An expression (or a list of them, `between`).
    Expression,
    /// A unit string (exponents may name parameters).
    Unit,
    /// Text that is not a name (`law`, `kind`, `dofs`, `track`, `axle`, `note`, ...).
    Label,
}

/// What field `key` of an entry of `section` holds. `t` is the whole entry (a joint's
/// fields depend on its kind).
pub(crate) fn holds(section: Section, key: &str, t: &Table) -> Holds {
    if key == "name" {
        // Outputs are a namespace of their own: their names are not names of items.
        return if section == Section::Output {
            Holds::Label
        } else {
            Holds::Definition
        };
    }
    match section {
        Section::Body => match key {
            "mass" | "pitch_inertia" | "roll_inertia" => Holds::Expression,
            _ => Holds::Label,
        },
        Section::Point => match key {
            "body" => Holds::Name,
            "x" | "y" | "plus" | "z" => Holds::Expression,
            _ => Holds::Label,
        },
        Section::Joint => {
            let kind = get(t, "kind").and_then(|(_, v)| match &v.val {
                Val::Str(s) => JointType::from_name(&s.text),
                _ => None,
            });
            let field = kind.and_then(|k| k.schema().fields.iter().find(|f| f.key == key));
            match field.map(|f| f.role) {
                Some(FieldRole::Target | FieldRole::Body | FieldRole::Point { .. }) => Holds::Name,
                Some(FieldRole::Length | FieldRole::Offset) => Holds::Expression,
                None => Holds::Label,
            }
        }
        Section::Road => match key {
            "offset" => Holds::Expression,
            _ => Holds::Label,
        },
        Section::Element => {
            let law = get(t, "law").and_then(|(_, v)| match &v.val {
                Val::Str(s) => Law::from_name(&s.text),
                _ => None,
            });
            match key {
                "law" | "axle" | "for" | "replace" => Holds::Label,
                "road" => Holds::Name,
                "between" | "wheel" => Holds::Expression,
                _ if law.is_some_and(|l| l.arg(key).is_some()) => Holds::Expression,
                _ => Holds::Label,
            }
        }
        Section::Output => match key {
            "expr" => Holds::Expression,
            "unit" => Holds::Unit,
            _ => Holds::Label,
        },
    }
}

/// The marks around a set value a part's user gave (a value of a set the part needs): a name
/// that is such a value, whole, is the user's, not the part's (it is neither checked against
/// the part's interface nor renamed). Each instance removes one level of marks from what it
/// returns, so a value passed on through nested parts stays its giver's.
pub(crate) const OPEN: char = '\u{1}';
/// See [`OPEN`].
pub(crate) const CLOSE: char = '\u{2}';

/// A set value given by a part's user, marked.
pub(crate) fn marked(value: &str) -> String {
    format!("{OPEN}{value}{CLOSE}")
}

/// The text without any marks.
pub(crate) fn plain(text: &str) -> String {
    text.chars().filter(|&c| c != OPEN && c != CLOSE).collect()
}

/// The text with its outermost level of marks removed.
pub(crate) fn unmark_one(text: &str) -> String {
    let mut depth = 0u32;
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            OPEN => {
                if depth > 0 {
                    out.push(c);
                }
                depth += 1;
            }
            CLOSE => {
                depth = depth.saturating_sub(1);
                if depth > 0 {
                    out.push(c);
                }
            }
            c => out.push(c),
        }
    }
    out
}

/// A name used in a string.
pub(crate) struct Use {
    /// Byte offset in the (marked) text.
    pub start: usize,
    /// Byte offset one past it.
    pub end: usize,
    /// The name, without marks.
    pub name: String,
    /// True when the name is a value the part's user gave (all of it inside marks).
    pub foreign: bool,
}

/// The text without marks, with the offset in the text of each byte (and of the end), and
/// whether each byte is inside marks.
fn unmarked(text: &str) -> (String, Vec<usize>, Vec<bool>) {
    let mut plain = String::with_capacity(text.len());
    let mut at = Vec::with_capacity(text.len() + 1);
    let mut inside = Vec::with_capacity(text.len());
    let mut depth = 0u32;
    for (i, c) in text.char_indices() {
        match c {
            OPEN => depth += 1,
            CLOSE => depth = depth.saturating_sub(1),
            c => {
                for k in 0..c.len_utf8() {
                    at.push(i + k);
                    inside.push(depth > 0);
                }
                plain.push(c);
            }
        }
    }
    at.push(text.len());
    (plain, at, inside)
}

/// The names a string of kind `holds` uses or defines (all of it for a definition or a
/// reference).
pub(crate) fn uses(holds: Holds, text: &str) -> Vec<Use> {
    let (plain, at, inside) = unmarked(text);
    let ranges: Vec<(usize, usize)> = match holds {
        Holds::Name | Holds::Definition => vec![(0, plain.len())],
        Holds::Expression => name_tokens(&plain)
            .into_iter()
            .filter(|&(s, e)| &plain[s..e] != "t")
            .collect(),
        Holds::Unit => unit_exponent_names(&plain),
        Holds::Label => Vec::new(),
    };
    ranges
        .into_iter()
        .filter(|(s, e)| s < e)
        .map(|(s, e)| Use {
            start: at[s],
            end: if e < at.len() - 1 { at[e] } else { text.len() },
            name: plain[s..e].to_string(),
            foreign: inside[s..e].iter().all(|&x| x),
        })
        .collect()
}

/// The identifiers in the exponents of a unit string (after `^`).
fn unit_exponent_names(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] != b'^' {
            i += 1;
            continue;
        }
        i += 1;
        while i < b.len() && b[i] == b' ' {
            i += 1;
        }
        // One identifier, or a parenthesised group.
        let (from, to) = if i < b.len() && b[i] == b'(' {
            let close = text[i..].find(')').map_or(b.len(), |c| i + c);
            (i + 1, close)
        } else {
            let mut j = i;
            while j < b.len() && (b[j] == b'-' || b[j].is_ascii_alphanumeric() || b[j] == b'_') {
                j += 1;
            }
            (i, j)
        };
        let mut j = from;
        while j < to {
            if b[j].is_ascii_alphabetic() || b[j] == b'_' {
                let s = j;
                while j < to && (b[j].is_ascii_alphanumeric() || b[j] == b'_') {
                    j += 1;
                }
                out.push((s, j));
            } else {
                j += 1;
            }
        }
        i = to.max(i + 1);
    }
    out
}

/// `text` with every name of the part in `map` replaced and one level of marks removed;
/// `None` when that changes nothing.
pub(crate) fn renamed(holds: Holds, text: &str, map: &HashMap<String, String>) -> Option<String> {
    let mut out = String::with_capacity(text.len());
    let mut last = 0;
    for u in uses(holds, text) {
        if u.foreign {
            continue;
        }
        if let Some(to) = map.get(&u.name) {
            out.push_str(&text[last..u.start]);
            out.push_str(to);
            last = u.end;
        }
    }
    out.push_str(&text[last..]);
    let out = unmark_one(&out);
    (out != text).then_some(out)
}

/// Renames in one string value; a changed string no longer maps verbatim to the source.
fn rename_str(s: &SStr, holds: Holds, map: &HashMap<String, String>) -> SStr {
    match renamed(holds, &s.text, map) {
        Some(text) => SStr {
            text,
            span: s.span,
            base: None,
        },
        None => s.clone(),
    }
}

/// Calls `f` on every string of a field value with what it holds.
fn each_str<'a>(node: &'a Node, holds: Holds, f: &mut dyn FnMut(&'a SStr, Holds)) {
    match &node.val {
        Val::Str(s) => f(s, holds),
        Val::Array(items) => items.iter().for_each(|n| each_str(n, holds, f)),
        _ => {}
    }
}

/// Every string of an entry with what it holds.
pub(crate) fn strings<'a>(
    section: Section,
    t: &'a Table,
    f: &mut dyn FnMut(&'a Key, &'a SStr, Holds),
) {
    for (k, v) in &t.entries {
        let h = holds(section, &k.name, t);
        each_str(v, h, &mut |s, h| f(k, s, h));
    }
}

/// The entry with its names renamed (its own name, the names it uses).
pub(crate) fn rename_entry(section: Section, t: &Table, map: &HashMap<String, String>) -> Table {
    let entries = t
        .entries
        .iter()
        .map(|(k, v)| {
            let h = holds(section, &k.name, t);
            (k.clone(), rename_node(v, h, map))
        })
        .collect();
    Table {
        entries,
        span: t.span,
    }
}

fn rename_node(n: &Node, holds: Holds, map: &HashMap<String, String>) -> Node {
    let val = match &n.val {
        Val::Str(s) => Val::Str(rename_str(s, holds, map)),
        Val::Int(i, s) => Val::Int(*i, s.clone()),
        Val::Array(items) => Val::Array(items.iter().map(|i| rename_node(i, holds, map)).collect()),
        other => other.clone(),
    };
    Node { val, span: n.span }
}

/// The `name` of an entry (without the marks of values a part's user gave).
pub(crate) fn entry_name(t: &Table) -> Option<String> {
    match get(t, "name").map(|(_, v)| &v.val) {
        Some(Val::Str(s)) => Some(plain(&s.text)),
        _ => None,
    }
}

/// What a parameter table's field holds: `expr` and `solve` an expression, `unit` a unit.
pub(crate) fn param_holds(key: &str) -> Holds {
    match key {
        "expr" | "solve" => Holds::Expression,
        "unit" => Holds::Unit,
        _ => Holds::Label,
    }
}

/// A parameter `(key, table)` renamed: its name and the names its expression and unit use.
pub(crate) fn rename_param(key: &Key, node: &Node, map: &HashMap<String, String>) -> (Key, Node) {
    let key = Key {
        name: map
            .get(&key.name)
            .cloned()
            .unwrap_or_else(|| key.name.clone()),
        span: key.span,
    };
    let node = match &node.val {
        Val::Table(t) => Node {
            val: Val::Table(Table {
                entries: t
                    .entries
                    .iter()
                    .map(|(k, v)| (k.clone(), rename_node(v, param_holds(&k.name), map)))
                    .collect(),
                span: t.span,
            }),
            span: node.span,
        },
        _ => node.clone(),
    };
    (key, node)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(pairs: &[(&str, &str)]) -> HashMap<String, String> {
        pairs
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect()
    }

    #[test]
    fn values_the_user_gave_keep_their_meaning() {
        let m = map(&[
            ("l4", "rear_l4"),
            ("lever_45L", "rear_lever_45L"),
            ("w", "w_t"),
        ]);
        // `l4` is the user's (a whole marked value); `lever_45L` is the part's, built from
        // one; one level of marks goes.
        let text = format!(
            "{} + lever_{}{} + w",
            marked("l4"),
            marked("45"),
            marked("L")
        );
        assert_eq!(
            renamed(Holds::Expression, &text, &m).as_deref(),
            Some("l4 + rear_lever_45L + w_t")
        );
        let twice = marked(&marked("l4"));
        assert_eq!(renamed(Holds::Expression, &twice, &m), Some(marked("l4")));
    }

    #[test]
    fn expressions_rename_names_not_fields_functions_or_time() {
        let m = map(&[
            ("a", "x_a"),
            ("body", "rear_body"),
            ("sin", "no"),
            ("z", "no"),
        ]);
        assert_eq!(
            renamed(Holds::Expression, "a + sin(body.z)*t - 2*a", &m).as_deref(),
            Some("x_a + sin(rear_body.z)*t - 2*x_a")
        );
        assert_eq!(renamed(Holds::Expression, "b + 1", &m), None);
    }

    #[test]
    fn units_rename_their_exponent_names_only() {
        let m = map(&[("beta", "air_beta"), ("m", "no"), ("s", "no")]);
        assert_eq!(
            renamed(Holds::Unit, "N*(s/m)^beta", &m).as_deref(),
            Some("N*(s/m)^air_beta")
        );
        assert_eq!(
            renamed(Holds::Unit, "kg/m*(m/s)^(2 - beta)", &m).as_deref(),
            Some("kg/m*(m/s)^(2 - air_beta)")
        );
        assert_eq!(renamed(Holds::Unit, "m/s^2", &m), None);
    }
}
