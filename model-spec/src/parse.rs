//! Stage 2: one file's tree to its sections ([`RawFile`]), plus the typed field readers the
//! later stages use.

use crate::ast::{SourceMap, Span};
use crate::diag::{did_you_mean, Ctxt};
use crate::interface::{self, PartHeader, Removal, UseDecl};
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

/// The `[model]` fields of the top file.
#[derive(Clone, Debug, Default)]
pub(crate) struct ModelHeader {
    pub name: Option<SStr>,
    pub doc: Option<SStr>,
    pub gravity: Option<SStr>,
    /// Span of the `[model]` table (or of the file start when there is none).
    pub span: Option<Span>,
}

/// One file split into its sections; values not yet interpreted.
#[derive(Clone, Debug)]
pub(crate) struct RawFile {
    pub model: ModelHeader,
    pub includes: Vec<SStr>,
    pub sets: Vec<(Key, Node)>,
    pub params: Vec<(Key, Node)>,
    pub entries: Vec<(Section, Table)>,
    /// The `[part]` header, when the file is a part.
    pub part: Option<PartHeader>,
    /// Its uses of parts.
    pub uses: Vec<UseDecl>,
    /// Its `[remove]` table.
    pub removals: Vec<Removal>,
}

const TOP_KEYS: &[&str] = &[
    "model", "part", "use", "remove", "sets", "params", "body", "point", "joint", "road",
    "element", "output",
];
const MODEL_KEYS: &[&str] = &["name", "doc", "gravity", "include"];

/// Splits a file's top table. `top` is true for the file `load` was called with.
pub(crate) fn split_file(cx: &mut Ctxt, sources: &SourceMap, root: &Table, top: bool) -> RawFile {
    let mut raw = RawFile {
        model: ModelHeader::default(),
        includes: Vec::new(),
        sets: Vec::new(),
        params: Vec::new(),
        entries: Vec::new(),
        part: None,
        uses: Vec::new(),
        removals: Vec::new(),
    };
    for (key, node) in &root.entries {
        match key.name.as_str() {
            "model" => {
                if let Some(t) = expect_table(cx, key, node) {
                    read_model(cx, sources, t, top, &mut raw);
                }
            }
            "part" if top => cx.error_help(
                key.span,
                "a spec cannot be a part: it has a [part] table",
                Some("a part is used by a spec with [[use]] part = \"...\"; load the spec that uses it".into()),
            ),
            "part" => raw.part = interface::read_header(cx, key, node),
            "use" => raw.uses = interface::read_uses(cx, key, node),
            "remove" => raw.removals = interface::read_removals(cx, key, node),
            "sets" => {
                if let Some(t) = expect_table(cx, key, node) {
                    raw.sets = t.entries.clone();
                }
            }
            "params" => {
                if let Some(t) = expect_table(cx, key, node) {
                    raw.params = t.entries.clone();
                }
            }
            k => match Section::ALL.iter().find(|s| s.key() == k) {
                Some(&section) => read_section(cx, section, key, node, &mut raw),
                None => unknown_key(cx, key, TOP_KEYS, "a spec file"),
            },
        }
    }
    if top && raw.model.span.is_none() {
        let file = root.span.file;
        cx.error_help(
            Span {
                file,
                start: 0,
                end: 0,
            },
            "missing [model] table",
            Some("start the file with [model] giving `name` and `gravity`".into()),
        );
    }
    raw
}

fn read_model(cx: &mut Ctxt, sources: &SourceMap, t: &Table, top: bool, raw: &mut RawFile) {
    raw.model.span = Some(t.span);
    for (key, node) in &t.entries {
        match key.name.as_str() {
            "include" => {
                if let Some(list) = str_list(cx, key, node) {
                    raw.includes = list;
                }
            }
            "name" | "doc" | "gravity" if !top => cx.error_help(
                key.span,
                format!(
                    "`{}` is not allowed in the [model] table of an included file",
                    key.name
                ),
                Some(
                    "only `include` is; the model's name, doc and gravity come from the top file"
                        .into(),
                ),
            ),
            "name" => raw.model.name = as_str(cx, key, node),
            "doc" => raw.model.doc = as_str(cx, key, node),
            "gravity" => raw.model.gravity = as_str(cx, key, node),
            _ => unknown_key(cx, key, MODEL_KEYS, "the [model] table"),
        }
    }
    if top {
        for (field, value) in [("name", &raw.model.name), ("gravity", &raw.model.gravity)] {
            if value.is_none() && !t.entries.iter().any(|(k, _)| k.name == field) {
                cx.error(
                    header_span(sources, t.span),
                    format!("missing field `{field}` in [model]"),
                );
            }
        }
    }
}

fn read_section(cx: &mut Ctxt, section: Section, key: &Key, node: &Node, raw: &mut RawFile) {
    let name = section.key();
    let Val::Array(items) = &node.val else {
        cx.error_help(
            key.span,
            format!("`{name}` must be an array of tables"),
            Some(format!("write each entry as [[{name}]]")),
        );
        return;
    };
    for item in items {
        match &item.val {
            Val::Table(t) => raw.entries.push((section, t.clone())),
            v => cx.error(
                item.span,
                format!(
                    "each `{name}` entry must be a table, found {}",
                    v.kind_name()
                ),
            ),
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

fn expect_table<'a>(cx: &mut Ctxt, key: &Key, node: &'a Node) -> Option<&'a Table> {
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
