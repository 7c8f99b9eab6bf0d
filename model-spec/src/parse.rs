//! Stage 2: one file's tree to its sections ([`RawFile`]), plus the typed field readers the
//! later stages use.

use crate::ast::{SourceMap, Span};
use crate::diag::Ctxt;
use crate::interface::{self, PartHeader, Removal, UseDecl};
use crate::read::{as_str, expect_table, header_span, str_list, unknown_key, Section};
use crate::tree::{Key, Node, SStr, Table, Val};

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
