//! Stage 4: template expansion. An entry with `for = ["a", "b"]` stands for one entry per row of
//! the cartesian product of sets `a` and `b` (the first set outermost); in every string value of
//! the entry, `{key}` is replaced by the row's value of `key`.
//!
//! Expansion is bounded before it happens: each kind of entry has a limit
//! ([`crate::limits::section_limit`]), set values are short ([`MAX_SET_VALUE_BYTES`]) and all
//! substituted text together is at most [`MAX_EXPANDED_BYTES`].

use std::collections::{BTreeMap, BTreeSet};

use crate::diag::{did_you_mean, Ctxt};
use crate::limits::{exceeded, section_limit, MAX_EXPANDED_BYTES, MAX_SET_VALUE_BYTES};
use crate::read::{get, str_list, Section};
use crate::tree::{Key, Node, SStr, Table, Val};

/// A template set: rows of `key -> text`, all rows with the same keys.
#[derive(Clone, Debug)]
pub(crate) struct Set {
    pub keys: Vec<String>,
    pub rows: Vec<BTreeMap<String, String>>,
}

/// The sets read from `[sets]`, and the names of those with errors (already reported; an
/// entry that uses one is dropped without a follow-on error).
#[derive(Clone, Debug, Default)]
pub(crate) struct Sets {
    pub good: BTreeMap<String, Set>,
    pub broken: BTreeSet<String>,
}

/// Reads the merged `[sets]` table.
pub(crate) fn read_sets(cx: &mut Ctxt, sets: &[(Key, Node)]) -> Sets {
    let mut out = Sets::default();
    for (key, node) in sets {
        match read_set(cx, key, node) {
            Some(set) => {
                out.good.insert(key.name.clone(), set);
            }
            None => {
                out.broken.insert(key.name.clone());
            }
        }
    }
    out
}

/// Reads one set (rows of `key -> text`); `None` after an error.
pub(crate) fn read_set(cx: &mut Ctxt, key: &Key, node: &Node) -> Option<Set> {
    let name = &key.name;
    let Val::Array(rows) = &node.val else {
        cx.error(
            node.span,
            format!("set `{name}` must be an array of tables (rows)"),
        );
        return None;
    };
    if rows.is_empty() {
        cx.error(node.span, format!("set `{name}` is empty"));
        return None;
    }
    let mut out = Set {
        keys: Vec::new(),
        rows: Vec::new(),
    };
    let errors = cx.count();
    for (i, row) in rows.iter().enumerate() {
        let Val::Table(t) = &row.val else {
            cx.error(
                row.span,
                format!(
                    "each row of set `{name}` must be a table, found {}",
                    row.val.kind_name()
                ),
            );
            continue;
        };
        let mut map = BTreeMap::new();
        for (k, v) in &t.entries {
            if !is_placeholder_key(&k.name) {
                cx.error(
                    k.span,
                    format!("set key `{}` is not a valid placeholder name", k.name),
                );
            }
            let text = match &v.val {
                Val::Str(s) => s.text.clone(),
                Val::Int(_, s) | Val::Float(_, s) => s.text.clone(),
                Val::Bool(b) => b.to_string(),
                other => {
                    cx.error(
                        v.span,
                        format!(
                            "set values must be strings, numbers or booleans, found {}",
                            other.kind_name()
                        ),
                    );
                    continue;
                }
            };
            if text.len() > MAX_SET_VALUE_BYTES {
                cx.error(
                    v.span,
                    format!(
                        "set value is too long: {}",
                        exceeded("bytes", MAX_SET_VALUE_BYTES)
                    ),
                );
                continue;
            }
            map.insert(k.name.clone(), text);
        }
        if i == 0 {
            out.keys = t.entries.iter().map(|(k, _)| k.name.clone()).collect();
        } else {
            let mut first: Vec<&String> = out.keys.iter().collect();
            first.sort();
            let this: Vec<&String> = map.keys().collect();
            if first != this {
                cx.error_help(
                    row.span,
                    format!(
                        "row {} of set `{name}` has different keys from its first row",
                        i + 1
                    ),
                    Some(format!(
                        "every row must define exactly: {}",
                        out.keys.join(", ")
                    )),
                );
            }
        }
        out.rows.push(map);
    }
    (cx.count() == errors).then_some(out)
}

fn is_placeholder_key(k: &str) -> bool {
    let mut c = k.chars();
    c.next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && c.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Expands every entry; entries with errors in their `for` or placeholders are dropped (after
/// reporting), as are entries past a limit.
///
/// Each entry carries a tag (where it comes from) to its instances. `budget` is the text
/// template expansion may still produce ([`MAX_EXPANDED_BYTES`] for a whole spec, shared by
/// the instances of its parts).
pub(crate) fn expand<T: Clone>(
    cx: &mut Ctxt,
    sets: &Sets,
    entries: Vec<(Section, Table, T)>,
    budget: &mut usize,
) -> Vec<(Section, Table, T)> {
    let mut out = Vec::new();
    let mut counts = [0usize; Section::ALL.len()];
    for (section, table, tag) in entries {
        let errors = cx.count();
        let for_entry = get(&table, "for");
        let used = match for_entry {
            Some((key, node)) => for_sets(cx, sets, key, node),
            None => Some(Vec::new()),
        };
        let Some(used) = used else {
            // The `for` is wrong: its placeholders cannot be checked against it.
            continue;
        };
        let has_for = for_entry.is_some();
        let keys: Vec<&str> = used
            .iter()
            .flat_map(|s| sets.good[s.as_str()].keys.iter().map(String::as_str))
            .collect();
        for (k, v) in &table.entries {
            if k.name != "for" {
                check_placeholders(cx, v, has_for, &keys);
            }
        }
        if cx.count() != errors {
            continue;
        }
        let chosen: Vec<&Set> = used.iter().map(|s| &sets.good[s.as_str()]).collect();
        let instances = chosen
            .iter()
            .try_fold(1usize, |n, s| n.checked_mul(s.rows.len()))
            .unwrap_or(usize::MAX);
        let slot = &mut counts[section as usize];
        let limit = section_limit(section);
        if instances > limit - *slot {
            let at = for_entry.map_or(table.span, |(k, _)| k.span);
            cx.error_help(
                at,
                format!(
                    "too many [[{}]] entries: {}",
                    section.key(),
                    exceeded(&format!("[[{}]] entries", section.key()), limit)
                ),
                Some(if has_for {
                    format!(
                        "this entry expands to {instances} entries, after {} before it",
                        *slot
                    )
                } else {
                    "split the model, or use fewer entries".to_string()
                }),
            );
            // One error per kind: later entries of it would only repeat it.
            *slot = limit;
            continue;
        }
        *slot += instances;
        let mut body = table.clone();
        body.entries.retain(|(k, _)| k.name != "for");
        if !has_for {
            out.push((section, body, tag));
            continue;
        }
        for row in product(&chosen) {
            match subst_table(&body, &row, budget) {
                Some(t) => out.push((section, t, tag.clone())),
                None => {
                    let at = for_entry.map_or(table.span, |(k, _)| k.span);
                    cx.error(
                        at,
                        format!(
                            "template expansion produces too much text: {}",
                            exceeded("MiB in all", MAX_EXPANDED_BYTES >> 20)
                        ),
                    );
                    return out;
                }
            }
        }
    }
    out
}

/// The sets named by a `for` value; `None` after an error.
fn for_sets(cx: &mut Ctxt, sets: &Sets, key: &Key, node: &Node) -> Option<Vec<String>> {
    let list = str_list(cx, key, node)?;
    let mut names: Vec<String> = Vec::new();
    let mut owner: BTreeMap<String, String> = BTreeMap::new();
    let mut ok = true;
    let broken = &sets.broken;
    let sets = &sets.good;
    for s in &list {
        if broken.contains(&s.text) {
            // Its error is reported where the set is defined.
            ok = false;
            continue;
        }
        let Some(set) = sets.get(&s.text) else {
            let help = did_you_mean(&s.text, sets.keys().map(String::as_str)).or_else(|| {
                Some(format!(
                    "the sets are: {}",
                    sets.keys().cloned().collect::<Vec<_>>().join(", ")
                ))
                .filter(|_| !sets.is_empty())
            });
            cx.error_help(s.span, format!("unknown set `{}`", s.text), help);
            ok = false;
            continue;
        };
        if names.contains(&s.text) {
            cx.error(s.span, format!("set `{}` is listed twice in `for`", s.text));
            ok = false;
            continue;
        }
        for k in &set.keys {
            if let Some(other) = owner.get(k) {
                cx.error(
                    s.span,
                    format!("sets `{other}` and `{}` both define `{k}`", s.text),
                );
                ok = false;
            } else {
                owner.insert(k.clone(), s.text.clone());
            }
        }
        names.push(s.text.clone());
    }
    ok.then_some(names)
}

/// Every `{key}` in `text`: (byte start, byte end, key).
pub(crate) fn placeholders(text: &str) -> Result<Vec<(usize, usize, &str)>, usize> {
    let mut out = Vec::new();
    let mut rest = 0;
    while let Some(i) = text[rest..].find('{') {
        let start = rest + i;
        let Some(close) = text[start..].find('}') else {
            return Err(start);
        };
        let key = &text[start + 1..start + close];
        if !is_placeholder_key(key) {
            return Err(start);
        }
        out.push((start, start + close + 1, key));
        rest = start + close + 1;
    }
    Ok(out)
}

fn check_placeholders(cx: &mut Ctxt, node: &Node, has_for: bool, keys: &[&str]) {
    match &node.val {
        Val::Str(s) => check_str(cx, s, has_for, keys),
        Val::Array(items) => items
            .iter()
            .for_each(|n| check_placeholders(cx, n, has_for, keys)),
        Val::Table(t) => t
            .entries
            .iter()
            .for_each(|(_, n)| check_placeholders(cx, n, has_for, keys)),
        _ => {}
    }
}

fn check_str(cx: &mut Ctxt, s: &SStr, has_for: bool, keys: &[&str]) {
    let found = match placeholders(&s.text) {
        Ok(found) => found,
        Err(at) => {
            cx.error_help(
                s.sub_span(at, at + 1),
                "malformed placeholder",
                Some("a placeholder is `{key}` with `key` a key of the sets in `for`".into()),
            );
            return;
        }
    };
    for (start, end, key) in found {
        let span = s.sub_span(start, end);
        if !has_for {
            cx.error_help(
                span,
                format!("placeholder `{{{key}}}` in an entry without `for`"),
                Some("add `for = [\"<set>\", ...]` naming the sets that define it".into()),
            );
        } else if !keys.contains(&key) {
            let help = did_you_mean(key, keys.iter().copied())
                .unwrap_or_else(|| format!("the sets in `for` define: {}", keys.join(", ")));
            cx.error_help(
                span,
                format!("placeholder `{{{key}}}` is not defined by the sets in `for`"),
                Some(help),
            );
        }
    }
}

/// The rows of the cartesian product, first set outermost.
pub(crate) fn product(sets: &[&Set]) -> Vec<BTreeMap<String, String>> {
    let mut rows = vec![BTreeMap::new()];
    for set in sets {
        let mut next = Vec::with_capacity(rows.len() * set.rows.len());
        for r in &rows {
            for add in &set.rows {
                let mut m = r.clone();
                m.extend(add.iter().map(|(k, v)| (k.clone(), v.clone())));
                next.push(m);
            }
        }
        rows = next;
    }
    rows
}

/// The table with the row substituted, or `None` when the text budget runs out.
fn subst_table(t: &Table, row: &BTreeMap<String, String>, budget: &mut usize) -> Option<Table> {
    let mut entries = Vec::with_capacity(t.entries.len());
    for (k, v) in &t.entries {
        entries.push((k.clone(), subst_node(v, row, budget)?));
    }
    Some(Table {
        entries,
        span: t.span,
    })
}

fn subst_node(n: &Node, row: &BTreeMap<String, String>, budget: &mut usize) -> Option<Node> {
    let val = match &n.val {
        Val::Str(s) => {
            let s = subst_str(s, row);
            *budget = budget.checked_sub(s.text.len())?;
            Val::Str(s)
        }
        Val::Array(items) => Val::Array(
            items
                .iter()
                .map(|i| subst_node(i, row, budget))
                .collect::<Option<_>>()?,
        ),
        Val::Table(t) => Val::Table(subst_table(t, row, budget)?),
        v => v.clone(),
    };
    Some(Node { val, span: n.span })
}

/// Substitutes placeholders; a changed string no longer maps verbatim to the source.
pub(crate) fn subst_str(s: &SStr, row: &BTreeMap<String, String>) -> SStr {
    let Ok(found) = placeholders(&s.text) else {
        return s.clone();
    };
    if found.is_empty() {
        return s.clone();
    }
    let mut text = String::new();
    let mut last = 0;
    for (start, end, key) in found {
        text.push_str(&s.text[last..start]);
        text.push_str(row.get(key).map_or("", String::as_str));
        last = end;
    }
    text.push_str(&s.text[last..]);
    SStr {
        text,
        span: s.span,
        base: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(key: &str, vals: &[&str]) -> Set {
        Set {
            keys: vec![key.into()],
            rows: vals
                .iter()
                .map(|v| BTreeMap::from([(key.to_string(), v.to_string())]))
                .collect(),
        }
    }

    #[test]
    fn product_first_set_outer() {
        let a = set("i", &["4", "5"]);
        let b = set("s", &["L", "R"]);
        let rows: Vec<String> = product(&[&a, &b])
            .iter()
            .map(|r| format!("{}{}", r["i"], r["s"]))
            .collect();
        assert_eq!(rows, ["4L", "4R", "5L", "5R"]);
    }

    #[test]
    fn placeholder_scan() {
        assert_eq!(
            placeholders("frame_{i}{s}").unwrap(),
            vec![(6, 9, "i"), (9, 12, "s")]
        );
        assert_eq!(placeholders("a{").unwrap_err(), 1);
        assert_eq!(placeholders("a{ i}").unwrap_err(), 1);
        assert!(placeholders("plain").unwrap().is_empty());
    }
}
