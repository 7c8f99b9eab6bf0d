//! The syntax of parts and their use: a part file's `[part]` header (what it needs and what
//! it provides), a `[[use]]` of a part, and a file's `[remove]` table. Read here, applied by
//! `parts` (instances) and `edits` (removal, replacement, the interface checks).

use crate::ast::Span;
use crate::diag::Ctxt;
use crate::read::{as_str, expect_table, get, str_list, unknown_key, Section};
use crate::tree::{Key, Node, SStr, Table, Val};

/// What kind of item a needed name is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum NeedKind {
    Param,
    Item(Section),
}

impl NeedKind {
    /// The `[part.needs]` key.
    pub fn key(self) -> &'static str {
        match self {
            NeedKind::Param => "params",
            NeedKind::Item(Section::Body) => "bodies",
            NeedKind::Item(Section::Point) => "points",
            NeedKind::Item(Section::Joint) => "joints",
            NeedKind::Item(Section::Road) => "roads",
            NeedKind::Item(Section::Element) => "elements",
            NeedKind::Item(Section::Output) => "outputs",
        }
    }

    /// "a parameter", "a body", ...
    pub fn article(self) -> &'static str {
        match self {
            NeedKind::Param => "a parameter",
            NeedKind::Item(Section::Body) => "a body",
            NeedKind::Item(Section::Point) => "a point",
            NeedKind::Item(Section::Joint) => "a joint",
            NeedKind::Item(Section::Road) => "a road",
            NeedKind::Item(Section::Element) => "an element",
            NeedKind::Item(Section::Output) => "an output",
        }
    }

    const NEEDABLE: [NeedKind; 6] = [
        NeedKind::Param,
        NeedKind::Item(Section::Body),
        NeedKind::Item(Section::Point),
        NeedKind::Item(Section::Joint),
        NeedKind::Item(Section::Road),
        NeedKind::Item(Section::Element),
    ];
}

/// A part file's header.
#[derive(Clone, Debug)]
pub(crate) struct PartHeader {
    /// The sets it needs, with the keys each must have.
    pub sets: Vec<(Key, Vec<SStr>)>,
    /// The names it needs (patterns over its sets' keys, `axle_seat_{i}{s}`).
    pub needs: Vec<(NeedKind, SStr)>,
    /// The names it provides (patterns); `None`: everything it defines.
    pub provides: Option<Vec<SStr>>,
}

/// One `[[use]]` of a part.
#[derive(Clone, Debug)]
pub(crate) struct UseDecl {
    /// The part file, relative to the using file.
    pub part: SStr,
    /// Prepended to every name the part defines.
    pub prefix: Option<SStr>,
    /// Each needed set: a set of the using file's scope, or rows written here.
    pub sets: Vec<(Key, SetBinding)>,
    /// Needed name (pattern) -> name in the using file's scope (pattern).
    pub bind: Vec<(Key, SStr)>,
    /// The `[[use]]` table.
    pub span: Span,
}

/// How a needed set is given.
#[derive(Clone, Debug)]
pub(crate) enum SetBinding {
    /// A set of the using file's scope, by name.
    Named(SStr),
    /// Rows, as in `[sets]`.
    Rows(Node),
}

/// One name of a `[remove]` table.
#[derive(Clone, Debug)]
pub(crate) struct Removal {
    pub section: Section,
    pub name: SStr,
}

const PART_KEYS: &[&str] = &["doc", "needs", "provides"];
const USE_KEYS: &[&str] = &["part", "prefix", "sets", "bind"];

/// Reads a `[part]` table.
pub(crate) fn read_header(cx: &mut Ctxt, key: &Key, node: &Node) -> Option<PartHeader> {
    let t = expect_table(cx, key, node)?;
    for (k, _) in &t.entries {
        if !PART_KEYS.contains(&k.name.as_str()) {
            unknown_key(cx, k, PART_KEYS, "the [part] table");
        }
    }
    if let Some((k, v)) = get(t, "doc") {
        as_str(cx, k, v);
    }
    let mut header = PartHeader {
        sets: Vec::new(),
        needs: Vec::new(),
        provides: None,
    };
    if let Some((k, v)) = get(t, "provides") {
        header.provides = Some(str_list(cx, k, v).unwrap_or_default());
    }
    let Some((nk, nv)) = get(t, "needs") else {
        return Some(header);
    };
    let needs = expect_table(cx, nk, nv)?;
    let known: Vec<&str> = ["sets"]
        .into_iter()
        .chain(NeedKind::NEEDABLE.iter().map(|k| k.key()))
        .collect();
    for (k, v) in &needs.entries {
        if k.name == "sets" {
            let Some(sets) = expect_table(cx, k, v) else {
                continue;
            };
            for (set, keys) in &sets.entries {
                if let Some(keys) = str_list(cx, set, keys) {
                    header.sets.push((set.clone(), keys));
                }
            }
            continue;
        }
        let Some(kind) = NeedKind::NEEDABLE.iter().find(|n| n.key() == k.name) else {
            unknown_key(cx, k, &known, "[part.needs]");
            continue;
        };
        for name in str_list(cx, k, v).unwrap_or_default() {
            header.needs.push((*kind, name));
        }
    }
    Some(header)
}

/// Reads the `[[use]]` tables of a file.
pub(crate) fn read_uses(cx: &mut Ctxt, key: &Key, node: &Node) -> Vec<UseDecl> {
    let Val::Array(items) = &node.val else {
        cx.error_help(
            key.span,
            "`use` must be an array of tables",
            Some("write each use of a part as [[use]]".into()),
        );
        return Vec::new();
    };
    let mut out = Vec::new();
    for item in items {
        let Val::Table(t) = &item.val else {
            cx.error(item.span, "each `use` entry must be a table");
            continue;
        };
        if let Some(u) = read_use(cx, t) {
            out.push(u);
        }
    }
    out
}

fn read_use(cx: &mut Ctxt, t: &Table) -> Option<UseDecl> {
    let errors = cx.count();
    for (k, _) in &t.entries {
        if !USE_KEYS.contains(&k.name.as_str()) {
            unknown_key(cx, k, USE_KEYS, "a [[use]] entry");
        }
    }
    let part = match get(t, "part") {
        Some((k, v)) => as_str(cx, k, v),
        None => {
            cx.error_help(
                t.span,
                "missing field `part` in this [[use]] entry",
                Some("name the part file: part = \"parts/x.toml\"".into()),
            );
            None
        }
    };
    let prefix = get(t, "prefix").and_then(|(k, v)| as_str(cx, k, v));
    if let Some(p) = &prefix {
        let ok = p
            .text
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && p.text
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !ok {
            cx.error_help(
                p.span,
                format!("prefix `{}` cannot begin a name", p.text),
                Some("a prefix is letters, digits and `_`, not starting with a digit".into()),
            );
        }
    }
    let mut sets = Vec::new();
    if let Some((k, v)) = get(t, "sets") {
        if let Some(st) = expect_table(cx, k, v) {
            for (set, value) in &st.entries {
                match &value.val {
                    Val::Str(s) => sets.push((set.clone(), SetBinding::Named(s.clone()))),
                    Val::Array(_) => sets.push((set.clone(), SetBinding::Rows(value.clone()))),
                    other => cx.error_help(
                        value.span,
                        format!(
                            "set `{}` must be given as a set's name or as rows, found {}",
                            set.name,
                            other.kind_name()
                        ),
                        Some("write `axle = \"rear_axles\"` or `axle = [{ i = \"2\" }]`".into()),
                    ),
                }
            }
        }
    }
    let mut bind = Vec::new();
    if let Some((k, v)) = get(t, "bind") {
        if let Some(bt) = expect_table(cx, k, v) {
            for (need, value) in &bt.entries {
                if let Some(s) = as_str(cx, need, value) {
                    bind.push((need.clone(), s));
                }
            }
        }
    }
    if cx.count() != errors {
        return None;
    }
    Some(UseDecl {
        part: part?,
        prefix,
        sets,
        bind,
        span: t.span,
    })
}

/// Reads a `[remove]` table: `element = ["damper_4L"]`, `body = [...]`, ...
pub(crate) fn read_removals(cx: &mut Ctxt, key: &Key, node: &Node) -> Vec<Removal> {
    let Some(t) = expect_table(cx, key, node) else {
        return Vec::new();
    };
    let keys: Vec<&str> = Section::ALL.iter().map(|s| s.key()).collect();
    let mut out = Vec::new();
    for (k, v) in &t.entries {
        let Some(&section) = Section::ALL.iter().find(|s| s.key() == k.name) else {
            unknown_key(cx, k, &keys, "the [remove] table");
            continue;
        };
        for name in str_list(cx, k, v).unwrap_or_default() {
            out.push(Removal { section, name });
        }
    }
    out
}
