//! The typed field readers every stage uses on a file's tree: the sections, strings (numbers
//! accepted as their text), lists of strings, tables, look-ups, and the error for an unknown
//! key with its suggestion.

use crate::ast::{SourceMap, Span};
use crate::diag::{did_you_mean, Ctxt};
use crate::tree::{Key, Node, SStr, Table, Val};

/// The array-of-tables sections, in the order they are listed in messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Section {
    Body,
    Point,
    Joint,
    Road,
    Element,
    Output,
}

impl Section {
    pub const ALL: [Section; 6] = [
        Section::Body,
        Section::Point,
        Section::Joint,
        Section::Road,
        Section::Element,
        Section::Output,
    ];

    /// The TOML key, e.g. `body` for `[[body]]`.
    pub fn key(self) -> &'static str {
        match self {
            Section::Body => "body",
            Section::Point => "point",
            Section::Joint => "joint",
            Section::Road => "road",
            Section::Element => "element",
            Section::Output => "output",
        }
    }
}

/// The span of a table's first line (its `[header]`), for "missing field" errors.
pub(crate) fn header_span(sources: &SourceMap, span: Span) -> Span {
    let text = sources.file(span.file).map_or("", |f| f.text.as_str());
    let rest = text.get(span.start..span.end.min(text.len())).unwrap_or("");
    let len = rest.find('\n').unwrap_or(rest.len());
    Span {
        file: span.file,
        start: span.start,
        end: span.start + len,
    }
}

/// The text of a string as written in the source (placeholders unexpanded), for naming a
/// template entry in messages so that one error is not repeated per instance.
pub(crate) fn written(sources: &SourceMap, s: &SStr) -> String {
    let text = sources.file(s.span.file).map_or("", |f| f.text.as_str());
    let slice = text.get(s.span.start..s.span.end).unwrap_or(&s.text);
    let t = slice.trim_matches(|c| c == '"' || c == '\'');
    if t.contains('\n') {
        s.text.clone()
    } else {
        t.to_string()
    }
}

/// Error for a key not in `known`, with a suggestion.
pub(crate) fn unknown_key(cx: &mut Ctxt, key: &Key, known: &[&str], place: &str) {
    let help = did_you_mean(&key.name, known.iter().copied())
        .or_else(|| Some(format!("the fields of {place} are: {}", known.join(", "))));
    cx.error_help(
        key.span,
        format!("unknown field `{}` in {place}", key.name),
        help,
    );
}

/// A table value, or an error naming the key.
pub(crate) fn expect_table<'a>(cx: &mut Ctxt, key: &Key, node: &'a Node) -> Option<&'a Table> {
    match &node.val {
        Val::Table(t) => Some(t),
        v => {
            cx.error(
                node.span,
                format!("`{}` must be a table, found {}", key.name, v.kind_name()),
            );
            None
        }
    }
}

/// A string value; numbers are accepted and turned into their text (so `mass = 750` works).
pub(crate) fn as_str(cx: &mut Ctxt, key: &Key, node: &Node) -> Option<SStr> {
    match number_or_string(node) {
        Ok(s) => Some(s),
        Err(msg) => {
            cx.error(node.span, format!("`{}` {msg}", key.name));
            None
        }
    }
}

/// A list of strings (numbers accepted as in [`as_str`]).
pub(crate) fn str_list(cx: &mut Ctxt, key: &Key, node: &Node) -> Option<Vec<SStr>> {
    let Val::Array(items) = &node.val else {
        cx.error(
            node.span,
            format!(
                "`{}` must be an array of strings, found {}",
                key.name,
                node.val.kind_name()
            ),
        );
        return None;
    };
    let mut out = Vec::new();
    let mut ok = true;
    for item in items {
        match number_or_string(item) {
            Ok(s) => out.push(s),
            Err(msg) => {
                cx.error(item.span, format!("each item of `{}` {msg}", key.name));
                ok = false;
            }
        }
    }
    ok.then_some(out)
}

fn number_or_string(node: &Node) -> Result<SStr, String> {
    match &node.val {
        Val::Str(s) => Ok(s.clone()),
        Val::Int(_, s) => Ok(s.clone()),
        Val::Float(f, s) if f.is_finite() => Ok(s.clone()),
        Val::Float(f, _) => Err(format!("must be a finite number, got {f}")),
        v => Err(format!("must be a string, found {}", v.kind_name())),
    }
}

/// Looks up a key in a table.
pub(crate) fn get<'a>(t: &'a Table, key: &str) -> Option<(&'a Key, &'a Node)> {
    t.entries
        .iter()
        .find(|(k, _)| k.name == key)
        .map(|(k, v)| (k, v))
}
