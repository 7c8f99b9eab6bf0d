//! Stage 4½: editing what a spec includes and uses, then checking the parts' interfaces.
//!
//! `[remove]` deletes included entries by name (`element = ["damper_4L"]`); an entry with
//! `replace = true` takes the place of the included entry of its kind and name (so the order
//! of the model, and with it its kernel, is kept). Only entries from other files (included
//! ones, parts used) can be removed or replaced. Then every part instance's needs must be
//! defined by the spec with the kind declared, and no entry outside an instance may use a
//! name the instance does not provide.

use std::collections::{HashMap, HashSet};

use crate::ast::{FileId, SourceMap, Span};
use crate::diag::{did_you_mean, Ctxt};
use crate::fields::{self, entry_name};
use crate::interface::{NeedKind, Removal};
use crate::read::Section;
use crate::tree::{Key, Node, Table, Val};

/// An entry after instantiation, with the instance it comes from (`None`: the spec or a
/// file it includes).
pub(crate) type Tagged = (Section, Table, Option<usize>);

/// What the spec-level checks need to know about one instance of a part.
#[derive(Clone, Debug)]
pub(crate) struct Instance {
    /// The `[[use]]` it stands for.
    pub span: Span,
    /// The part, as messages name it.
    pub part: String,
    /// What it needs, in the spec's names: `(kind, name, as the part writes it)`.
    pub needs: Vec<(NeedKind, String, String)>,
    /// Where the use binds a need to a name of its scope: that name -> the bind value's
    /// span (an error about the name points there, not at the `[[use]]`).
    pub bound_at: HashMap<String, Span>,
    /// The names it defines and does not provide.
    pub private: HashSet<String>,
}

/// An entry with its section and table, whatever else it carries.
pub(crate) trait EntryLike {
    /// Its section.
    fn section(&self) -> Section;
    /// Its table.
    fn table(&self) -> &Table;
    /// Its table, to edit.
    fn table_mut(&mut self) -> &mut Table;
}

impl<T> EntryLike for (Section, Table, T) {
    fn section(&self) -> Section {
        self.0
    }
    fn table(&self) -> &Table {
        &self.1
    }
    fn table_mut(&mut self) -> &mut Table {
        &mut self.1
    }
}

/// Applies `removals` (with the file declaring each) and every `replace = true` entry to
/// `entries`; `editable(e)` says whether an entry may be removed or replaced (besides coming
/// from another file than the one editing it).
pub(crate) fn remove_and_replace<E: EntryLike>(
    cx: &mut Ctxt,
    sources: &SourceMap,
    removals: &[(FileId, Removal)],
    entries: &mut Vec<E>,
    editable: impl Fn(&E) -> bool,
) {
    let can = |e: &E, by: FileId| e.table().span.file != by && editable(e);
    // What was removed and replaced, and where: a second edit of one entry names the first.
    let mut removed: Vec<(Section, &str, Span)> = Vec::new();
    let twice = |done: &[(Section, &str, Span)], section: Section, name: &str| {
        done.iter()
            .find(|(s, n, _)| *s == section && *n == name)
            .map(|(_, _, at)| sources.location(*at))
    };
    for (file, r) in removals {
        let found = entries.iter().position(|e| {
            e.section() == r.section
                && can(e, *file)
                && entry_name(e.table()).as_deref() == Some(r.name.text.as_str())
        });
        match found {
            Some(i) => {
                entries.remove(i);
                removed.push((r.section, r.name.text.as_str(), r.name.span));
            }
            None if twice(&removed, r.section, &r.name.text).is_some() => {
                cx.error_help(
                    r.name.span,
                    format!("[[{}]] `{}` is removed twice", r.section.key(), r.name.text),
                    twice(&removed, r.section, &r.name.text)
                        .map(|at| format!("it is already removed at {at}; delete this removal")),
                );
            }
            None => {
                let names: Vec<String> = entries
                    .iter()
                    .filter(|e| e.section() == r.section && can(e, *file))
                    .filter_map(|e| entry_name(e.table()))
                    .collect();
                let help =
                    did_you_mean(&r.name.text, names.iter().map(String::as_str)).or_else(|| {
                        Some(format!(
                            "only entries of included files and used parts can be removed; {}",
                            sources
                                .file(*file)
                                .map_or("this file".to_string(), |f| format!(
                                    "`{}` is the file removing",
                                    f.display
                                ))
                        ))
                    });
                cx.error_help(
                    r.name.span,
                    format!(
                        "there is no included [[{}]] `{}` to remove",
                        r.section.key(),
                        r.name.text
                    ),
                    help,
                );
            }
        }
    }
    let mut replaced: Vec<(Section, String, Span)> = Vec::new();
    let mut i = 0;
    while i < entries.len() {
        let Some(replace) = take_replace(cx, entries[i].table_mut()) else {
            i += 1;
            continue;
        };
        if !replace {
            i += 1;
            continue;
        }
        let (section, file) = (entries[i].section(), entries[i].table().span.file);
        let name = entry_name(entries[i].table());
        let target = entries
            .iter()
            .position(|e| e.section() == section && can(e, file) && entry_name(e.table()) == name);
        match target {
            Some(t) => {
                replaced.push((
                    section,
                    name.clone().unwrap_or_default(),
                    entries[i].table().span,
                ));
                let replacing = entries.remove(i);
                let t = if t > i { t - 1 } else { t };
                entries[t] = replacing;
                if t >= i {
                    i += 1;
                }
            }
            None if replaced
                .iter()
                .any(|(s, n, _)| *s == section && Some(n) == name.as_ref()) =>
            {
                let first = replaced
                    .iter()
                    .find(|(s, n, _)| *s == section && Some(n) == name.as_ref())
                    .map(|(_, _, at)| sources.location(*at));
                cx.error_help(
                    entries[i].table().span,
                    format!(
                        "[[{}]] `{}` is replaced twice",
                        section.key(),
                        name.clone().unwrap_or_default()
                    ),
                    first.map(|at| {
                        format!("it is already replaced by the entry at {at}; keep one of the two")
                    }),
                );
                i += 1;
            }
            None => {
                cx.error_help(
                    entries[i].table().span,
                    format!(
                        "this [[{}]] `{}` has `replace = true`, but there is no included one of that name to replace",
                        section.key(),
                        name.unwrap_or_default()
                    ),
                    Some("`replace` takes the place of an entry of an included file or a used part; remove it to add a new entry".into()),
                );
                i += 1;
            }
        }
    }
}

/// Removes the `replace` key of an entry: `Some(its value)` when it had one.
fn take_replace(cx: &mut Ctxt, t: &mut Table) -> Option<bool> {
    let at = t.entries.iter().position(|(k, _)| k.name == "replace")?;
    let (k, v): (Key, Node) = t.entries.remove(at);
    match v.val {
        Val::Bool(b) => Some(b),
        other => {
            cx.error(
                v.span,
                format!(
                    "`{}` must be true or false, found {}",
                    k.name,
                    other.kind_name()
                ),
            );
            None
        }
    }
}

/// Every instance's needs are defined, with their kind; no entry uses a name an instance
/// keeps to itself.
pub(crate) fn check_interfaces(
    cx: &mut Ctxt,
    instances: &[Instance],
    params: &[(Key, Node)],
    entries: &[Tagged],
) {
    if instances.is_empty() {
        return;
    }
    let mut defined: HashMap<&str, NeedKind> = HashMap::new();
    for (k, _) in params {
        defined.insert(&k.name, NeedKind::Param);
    }
    let names: Vec<Option<String>> = entries.iter().map(|(_, t, _)| entry_name(t)).collect();
    for ((s, _, _), n) in entries.iter().zip(&names) {
        if let (Some(n), true) = (n, *s != Section::Output) {
            defined.insert(n, NeedKind::Item(*s));
        }
    }
    for inst in instances {
        for (kind, name, written) in &inst.needs {
            let at = inst.bound_at.get(name).copied().unwrap_or(inst.span);
            let as_written = if written != name {
                format!(" (`{written}` in the part)")
            } else {
                String::new()
            };
            match defined.get(name.as_str()) {
                Some(k) if k == kind => {}
                Some(k) => cx.error(
                    at,
                    format!(
                        "part `{}` needs {} `{name}`{as_written}, but `{name}` is {}",
                        inst.part,
                        kind.article(),
                        k.article()
                    ),
                ),
                None => {
                    let same: Vec<&str> = defined
                        .iter()
                        .filter(|(_, k)| *k == kind)
                        .map(|(n, _)| *n)
                        .collect();
                    let help = did_you_mean(name, same.iter().copied()).or_else(|| {
                        Some("define it, or bind the need to a name the spec defines: bind = { need = \"name\" }".into())
                    });
                    cx.error_help(
                        at,
                        format!(
                            "part `{}` needs {} `{name}`{as_written}, which the spec does not define",
                            inst.part,
                            kind.article()
                        ),
                        help,
                    );
                }
            }
        }
    }
    let mut private: HashMap<&str, usize> = HashMap::new();
    for (i, inst) in instances.iter().enumerate() {
        for n in &inst.private {
            private.insert(n, i);
        }
    }
    if private.is_empty() {
        return;
    }
    for (section, t, origin) in entries {
        fields::strings(*section, t, &mut |_, s, holds| {
            if holds == fields::Holds::Definition {
                return;
            }
            for u in fields::uses(holds, &s.text) {
                let n = u.name.as_str();
                if let Some(&i) = private.get(n) {
                    if *origin != Some(i) {
                        cx.error_help(
                            s.sub_span(u.start, u.end),
                            format!("`{n}` is internal to part `{}`", instances[i].part),
                            Some("a part's user may refer only to the names it provides (its [part] `provides`)".into()),
                        );
                    }
                }
            }
        });
    }
}
