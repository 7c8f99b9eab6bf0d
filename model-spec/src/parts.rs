//! Stage 3½: parts. Every `[[use]]` of a part is replaced, where it stands, by an instance
//! of the part: its entries expanded over its sets (its own, and those the use binds to the
//! sets it needs), its sub-parts instantiated the same way, its `[remove]` and
//! `replace = true` applied to them, and every name renamed into the using file's scope: the
//! names it defines get the use's `prefix`, the names it needs the use's `bind` (the same
//! name by default).
//!
//! The interface is checked here: a part uses only names it defines or declares in
//! `[part.needs]`; what it `provides` is defined; what it defines but does not provide is
//! not used by the part using it; a sub-part's needs are the part's own definitions or
//! needs. That the spec defines what each instance needs, with the kind declared, and uses
//! no name an instance keeps to itself is checked once the whole spec is known (`edits`).

use std::collections::{BTreeMap, HashMap, HashSet};

use crate::ast::{FileId, SourceMap, Span};
use crate::diag::{did_you_mean, Ctxt};
use crate::edits::{self, Instance, Tagged};
use crate::fields::{self, entry_name, Holds};
use crate::include::{Loaded, Merged, Piece};
use crate::interface::{NeedKind, SetBinding, UseDecl};
use crate::limits::{exceeded, MAX_EXPANDED_BYTES, MAX_PART_USES};
use crate::read::Section;
use crate::template::{self, placeholders, product, read_set, subst_str, Set, Sets};
use crate::tree::{Key, Node, SStr, Table, Val};

/// The parameters an instance adds: the file whose use made it, its parameters, its index.
type Added = (FileId, Vec<(Key, Node)>, usize);

/// A run of entries at a position of a part: `(byte offset, order, entries, own)`.
type Run = (usize, usize, Vec<(Section, Table)>, bool);

/// The spec with every use instantiated.
pub(crate) struct Instantiated {
    pub params: Vec<(Key, Node)>,
    pub entries: Vec<Tagged>,
    pub instances: Vec<Instance>,
}

/// An instance's content, in the names of the scope that uses it.
struct Content {
    params: Vec<(Key, Node)>,
    entries: Vec<(Section, Table)>,
    needs: Vec<(NeedKind, String, String)>,
    /// Where the use binds a need to a name of its scope: that name -> the bind value's span.
    bound_at: HashMap<String, Span>,
    /// Every name it defines (main namespace).
    defines: HashSet<String>,
    private: HashSet<String>,
}

struct Instantiator<'a, 'c> {
    cx: &'c mut Ctxt,
    sources: &'a SourceMap,
    files: &'a [Option<Loaded>],
    uses: usize,
    budget: usize,
}

/// Instantiates every use of the merged spec, with the spec's sets as their scope.
pub(crate) fn instantiate_all(
    cx: &mut Ctxt,
    sources: &SourceMap,
    merged: &Merged,
    sets: &Sets,
) -> Instantiated {
    let mut it = Instantiator {
        cx,
        sources,
        files: &merged.files,
        uses: 0,
        budget: MAX_EXPANDED_BYTES,
    };
    let mut entries = Vec::new();
    let mut instances: Vec<Instance> = Vec::new();
    // Parameters of each instance, with the file whose use made it.
    let mut added: Vec<Added> = Vec::new();
    for piece in &merged.pieces {
        match piece {
            Piece::Entry(s, t) => entries.push((*s, t.clone(), None)),
            Piece::Use { file, index } => {
                let Some((decl, part)) = decl(&merged.files, *file, *index) else {
                    continue;
                };
                let Some(c) = it.instantiate(decl, part, sets) else {
                    continue;
                };
                let origin = instances.len();
                instances.push(Instance {
                    span: decl.span,
                    part: it.display(part),
                    needs: c.needs,
                    bound_at: c.bound_at,
                    private: c.private,
                });
                entries.extend(c.entries.into_iter().map(|(s, t)| (s, t, Some(origin))));
                added.push((*file, c.params, origin));
            }
        }
    }
    let params = place_params(it.cx, merged.params.clone(), added, &instances);
    Instantiated {
        params,
        entries,
        instances,
    }
}

/// The spec's parameters with each instance's inserted before the own parameters of the file
/// that uses it; a parameter the spec (or an include) also defines overrides the instance's
/// in its place.
fn place_params(
    cx: &mut Ctxt,
    mut all: Vec<(Key, Node)>,
    added: Vec<Added>,
    instances: &[Instance],
) -> Vec<(Key, Node)> {
    let mut by_instance: HashMap<String, usize> = HashMap::new();
    let mut overridden: HashSet<String> = HashSet::new();
    for (file, params, origin) in added {
        let mut block = Vec::with_capacity(params.len());
        for (k, v) in params {
            if overridden.contains(&k.name) {
                // The spec's definition settles it for every instance.
                continue;
            }
            if let Some(&first) = by_instance.get(&k.name) {
                cx.error_help(
                    instances[origin].span,
                    format!(
                        "parameter `{}` is defined by two parts, `{}` and `{}`",
                        k.name, instances[first].part, instances[origin].part
                    ),
                    Some(
                        "give the uses different prefixes, or define it in the spec to choose"
                            .into(),
                    ),
                );
                continue;
            }
            by_instance.insert(k.name.clone(), origin);
            // Defined by the spec or an include too: that definition, in the instance's place.
            match all.iter().position(|(g, _)| g.name == k.name) {
                Some(pos) => {
                    overridden.insert(k.name.clone());
                    block.push(all.remove(pos));
                }
                None => block.push((k, v)),
            }
        }
        let at = all
            .iter()
            .position(|(k, _)| k.span.file == file)
            .unwrap_or(all.len());
        all.splice(at..at, block);
    }
    all
}

impl Instantiator<'_, '_> {
    fn display(&self, file: FileId) -> String {
        self.sources
            .file(file)
            .map_or_else(|| "?".into(), |f| f.display.clone())
    }

    /// One instance of `part` for the use `u` in a scope whose sets are `scope`.
    fn instantiate(&mut self, u: &UseDecl, part: FileId, scope: &Sets) -> Option<Content> {
        self.uses += 1;
        if self.uses > MAX_PART_USES {
            if self.uses == MAX_PART_USES + 1 {
                self.cx.error(
                    u.span,
                    format!(
                        "too many uses of parts: {}",
                        exceeded("instances of parts", MAX_PART_USES)
                    ),
                );
            }
            return None;
        }
        let files = self.files;
        let loaded = files.get(part.0 as usize)?.as_ref()?;
        let raw = &loaded.raw;
        let header = raw.part.as_ref()?;
        let name = self.display(part);
        let errors = self.cx.count();

        let env = self.environment(u, &name, raw, header, scope);
        // The part's own entries and its uses, in document order.
        let own: Vec<(Section, Table, usize)> = raw
            .entries
            .iter()
            .map(|(s, t)| (*s, t.clone(), t.span.start))
            .collect();
        let own = template::expand(self.cx, &env, own, &mut self.budget);
        let mut pieces: Vec<Run> = own
            .into_iter()
            .enumerate()
            .map(|(seq, (s, t, at))| (at, seq, vec![(s, t)], true))
            .collect();
        let mut subs: Vec<(Span, Content)> = Vec::new();
        for (index, sub) in raw.uses.iter().enumerate() {
            let Some(target) = loaded.uses.get(index).copied().flatten() else {
                continue;
            };
            if let Some(c) = self.instantiate(sub, target, &env) {
                pieces.push((sub.span.start, usize::MAX - index, c.entries.clone(), false));
                subs.push((sub.span, c));
            }
        }
        pieces.sort_by_key(|(at, seq, _, _)| (*at, *seq));
        let mut entries: Vec<(Section, Table, bool)> = pieces
            .into_iter()
            .flat_map(|(_, _, es, own)| es.into_iter().map(move |(s, t)| (s, t, own)))
            .collect();
        let removals: Vec<(FileId, crate::interface::Removal)> =
            raw.removals.iter().map(|r| (part, r.clone())).collect();
        edits::remove_and_replace(self.cx, self.sources, &removals, &mut entries, |e| !e.2);
        let entries: Vec<(Section, Table)> = entries.into_iter().map(|(s, t, _)| (s, t)).collect();

        // What it defines, needs and provides, in its own names.
        let mut defines: HashSet<String> = raw.params.iter().map(|(k, _)| k.name.clone()).collect();
        let mut outputs: HashSet<String> = HashSet::new();
        for (s, t) in &entries {
            if let Some(n) = entry_name(t) {
                if *s == Section::Output {
                    outputs.insert(n);
                } else {
                    defines.insert(n);
                }
            }
        }
        let mut params: Vec<(Key, Node)> = raw.params.clone();
        for (_, c) in &subs {
            defines.extend(c.defines.iter().cloned());
            params.extend(c.params.iter().cloned());
        }
        let needs = self.needs(&name, header, &env);
        let needed: HashSet<&str> = needs.iter().map(|(_, n, _)| n.as_str()).collect();
        self.check_uses(&name, raw, &entries, &defines, &needed, &subs);
        for (span, c) in &subs {
            for (kind, n, _) in &c.needs {
                if !defines.contains(n) && !needed.contains(n.as_str()) {
                    self.cx.error_help(
                        *span,
                        format!(
                            "the part used here needs {} `{n}`, which part `{name}` neither defines nor needs",
                            kind.article()
                        ),
                        Some(format!("define `{n}` in `{name}`, or add it to its [part.needs]")),
                    );
                }
            }
        }
        let private = self.private(&name, header, &env, &defines);
        if self.cx.count() != errors {
            return None;
        }

        // Into the user's names.
        let mut map: HashMap<String, String> = HashMap::new();
        if let Some(p) = &u.prefix {
            for d in &defines {
                map.insert(d.clone(), format!("{}{d}", p.text));
            }
        }
        let bound = self.bindings(u, &name, &env, &needs);
        let mut bound_at = HashMap::new();
        for (need, target, at) in &bound {
            map.insert(need.clone(), target.clone());
            bound_at.insert(target.clone(), *at);
        }
        let out_map: HashMap<String, String> = match &u.prefix {
            Some(p) => outputs
                .iter()
                .map(|o| (o.clone(), format!("{}{o}", p.text)))
                .collect(),
            None => HashMap::new(),
        };
        let rename = |n: &str| map.get(n).cloned().unwrap_or_else(|| n.to_string());
        let entries = entries
            .iter()
            .map(|(s, t)| {
                let mut t = fields::rename_entry(*s, t, &map);
                if *s == Section::Output {
                    // Outputs are a namespace of their own: their names take the prefix only.
                    t = rename_output(&t, &out_map);
                }
                (*s, t)
            })
            .collect();
        let params = params
            .iter()
            .map(|(k, v)| fields::rename_param(k, v, &map))
            .collect();
        Some(Content {
            params,
            entries,
            needs: needs
                .into_iter()
                .map(|(k, n, written)| (k, rename(&n), written))
                .collect(),
            bound_at,
            defines: defines.iter().map(|d| rename(d)).collect(),
            private: private.iter().map(|d| rename(d)).collect(),
        })
    }

    /// The sets the part's templates see: its own and those it needs, bound by the use.
    fn environment(
        &mut self,
        u: &UseDecl,
        name: &str,
        raw: &crate::parse::RawFile,
        header: &crate::interface::PartHeader,
        scope: &Sets,
    ) -> Sets {
        let mut env = template::read_sets(self.cx, &raw.sets);
        let given: HashMap<&str, &SetBinding> =
            u.sets.iter().map(|(k, b)| (k.name.as_str(), b)).collect();
        for (k, _) in &u.sets {
            if !header.sets.iter().any(|(n, _)| n.name == k.name) {
                let needed: Vec<&str> = header.sets.iter().map(|(n, _)| n.name.as_str()).collect();
                let help = did_you_mean(&k.name, needed.iter().copied())
                    .unwrap_or_else(|| format!("the sets it needs: {}", needed.join(", ")));
                self.cx.error_help(
                    k.span,
                    format!("part `{name}` needs no set `{}`", k.name),
                    Some(help),
                );
            }
        }
        for (set, keys) in &header.sets {
            if env.good.contains_key(&set.name) || env.broken.contains(&set.name) {
                self.cx.error(
                    set.span,
                    format!(
                        "set `{}` is both defined by part `{name}` and needed by it",
                        set.name
                    ),
                );
                continue;
            }
            let bound = match given.get(set.name.as_str()) {
                Some(SetBinding::Rows(node)) => read_set(self.cx, set, node),
                Some(SetBinding::Named(s)) => {
                    self.scope_set(scope, &s.text, s.span, name, &set.name)
                }
                None => self.scope_set(scope, &set.name, u.span, name, &set.name),
            };
            let Some(mut bound) = bound else {
                env.broken.insert(set.name.clone());
                continue;
            };
            // The values are the user's: marked, so that a name that is one stays theirs.
            for row in &mut bound.rows {
                for v in row.values_mut() {
                    *v = fields::marked(v);
                }
            }
            let missing: Vec<&str> = keys
                .iter()
                .map(|k| k.text.as_str())
                .filter(|k| !bound.keys.iter().any(|b| b == k))
                .collect();
            if !missing.is_empty() {
                self.cx.error_help(
                    u.span,
                    format!(
                        "part `{name}` needs set `{}` with keys {}; the set given has no {}",
                        set.name,
                        keys.iter()
                            .map(|k| format!("`{}`", k.text))
                            .collect::<Vec<_>>()
                            .join(", "),
                        missing
                            .iter()
                            .map(|k| format!("`{k}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                    Some(format!("the set given has keys {}", bound.keys.join(", "))),
                );
                env.broken.insert(set.name.clone());
                continue;
            }
            env.good.insert(set.name.clone(), bound);
        }
        env
    }

    fn scope_set(
        &mut self,
        scope: &Sets,
        set: &str,
        at: Span,
        part: &str,
        as_: &str,
    ) -> Option<Set> {
        if let Some(s) = scope.good.get(set) {
            return Some(s.clone());
        }
        if !scope.broken.contains(set) {
            let help = did_you_mean(set, scope.good.keys().map(String::as_str)).or_else(|| {
                Some(format!(
                    "bind it: sets = {{ {as_} = \"<a set>\" }}, or give its rows"
                ))
            });
            self.cx.error_help(
                at,
                format!("part `{part}` needs set `{as_}`, but there is no set `{set}` to give it"),
                help,
            );
        }
        None
    }

    /// The part's needs, expanded over its sets: `(kind, name, pattern)`.
    fn needs(
        &mut self,
        name: &str,
        header: &crate::interface::PartHeader,
        env: &Sets,
    ) -> Vec<(NeedKind, String, String)> {
        let mut out = Vec::new();
        for (kind, pattern) in &header.needs {
            for n in self.expand_pattern(pattern, env, name) {
                out.push((*kind, n, pattern.text.clone()));
            }
        }
        out
    }

    /// Every name a pattern (`axle_seat_{i}{s}`) stands for, over the sets defining its keys.
    fn expand_pattern(&mut self, pattern: &SStr, env: &Sets, part: &str) -> Vec<String> {
        let rows = match self.pattern_rows(pattern, env, part) {
            Some(rows) => rows,
            None => return Vec::new(),
        };
        rows.iter()
            .map(|r| fields::plain(&subst_str(pattern, r).text))
            .collect()
    }

    /// The rows a pattern is expanded over (one empty row for a plain name).
    fn pattern_rows(
        &mut self,
        pattern: &SStr,
        env: &Sets,
        part: &str,
    ) -> Option<Vec<BTreeMap<String, String>>> {
        let keys: Vec<String> = match placeholders(&pattern.text) {
            Ok(found) => found.iter().map(|(_, _, k)| k.to_string()).collect(),
            Err(at) => {
                self.cx
                    .error(pattern.sub_span(at, at + 1), "malformed placeholder");
                return None;
            }
        };
        let mut sets: Vec<&Set> = Vec::new();
        let mut names: Vec<&str> = Vec::new();
        for k in &keys {
            let owner = env.good.iter().find(|(_, s)| s.keys.iter().any(|x| x == k));
            match owner {
                Some((n, s)) if !names.contains(&n.as_str()) => {
                    names.push(n);
                    sets.push(s);
                }
                Some(_) => {}
                None if !env.broken.is_empty() => return None,
                None => {
                    self.cx.error_help(
                        pattern.span,
                        format!("placeholder `{{{k}}}` of `{}` is not a key of the sets of part `{part}`", pattern.text),
                        Some("a pattern's placeholders are keys of the sets the part defines or needs".into()),
                    );
                    return None;
                }
            }
        }
        Some(product(&sets))
    }

    /// Every name the part's own entries and parameters use must be its own or a need.
    fn check_uses(
        &mut self,
        name: &str,
        raw: &crate::parse::RawFile,
        entries: &[(Section, Table)],
        defines: &HashSet<String>,
        needed: &HashSet<&str>,
        subs: &[(Span, Content)],
    ) {
        let own_files: HashSet<FileId> = raw
            .entries
            .iter()
            .map(|(_, t)| t.span.file)
            .chain(raw.params.iter().map(|(k, _)| k.span.file))
            .collect();
        let internal: HashSet<&str> = subs
            .iter()
            .flat_map(|(_, c)| c.private.iter().map(String::as_str))
            .collect();
        let check = |cx: &mut Ctxt, s: &SStr, holds: Holds| {
            if holds == Holds::Definition {
                return;
            }
            for u in fields::uses(holds, &s.text) {
                if u.foreign {
                    continue;
                }
                let n = u.name.as_str();
                if internal.contains(n) {
                    cx.error_help(
                        s.sub_span(u.start, u.end),
                        format!("`{n}` is internal to a part that `{name}` uses"),
                        Some("a part's user may refer only to the names it provides".into()),
                    );
                } else if !defines.contains(n) && !needed.contains(n) {
                    cx.error_help(
                        s.sub_span(u.start, u.end),
                        format!("part `{name}` uses `{n}`, which it neither defines nor needs"),
                        Some("define it in the part, or add it to [part.needs]".into()),
                    );
                }
            }
        };
        for (section, t) in entries {
            if !own_files.contains(&t.span.file) {
                continue;
            }
            fields::strings(*section, t, &mut |_, s, h| check(self.cx, s, h));
        }
        for (_, v) in &raw.params {
            if let Val::Table(t) = &v.val {
                for (k, node) in &t.entries {
                    if let Val::Str(s) = &node.val {
                        check(self.cx, s, fields::param_holds(&k.name));
                    }
                }
            }
        }
    }

    /// The names the part defines and does not provide; each provided name must be defined.
    fn private(
        &mut self,
        name: &str,
        header: &crate::interface::PartHeader,
        env: &Sets,
        defines: &HashSet<String>,
    ) -> HashSet<String> {
        let Some(provides) = &header.provides else {
            return HashSet::new();
        };
        let mut provided = HashSet::new();
        for p in provides {
            for n in self.expand_pattern(p, env, name) {
                if !defines.contains(&n) {
                    let help = did_you_mean(&n, defines.iter().map(String::as_str));
                    self.cx.error_help(
                        p.span,
                        format!("part `{name}` provides `{n}`, which it does not define"),
                        help,
                    );
                }
                provided.insert(n);
            }
        }
        defines.difference(&provided).cloned().collect()
    }

    /// The use's bindings, expanded: `(needed name, name in the user's scope, the bind
    /// value's span)`.
    fn bindings(
        &mut self,
        u: &UseDecl,
        name: &str,
        env: &Sets,
        needs: &[(NeedKind, String, String)],
    ) -> Vec<(String, String, Span)> {
        let needed: HashSet<&str> = needs.iter().map(|(_, n, _)| n.as_str()).collect();
        let mut out = Vec::new();
        for (need, target) in &u.bind {
            let pattern = SStr {
                text: need.name.clone(),
                span: need.span,
                base: None,
            };
            let Some(rows) = self.pattern_rows(&pattern, env, name) else {
                continue;
            };
            for row in rows {
                let from = fields::plain(&subst_str(&pattern, &row).text);
                if !needed.contains(from.as_str()) {
                    let help = did_you_mean(&from, needed.iter().copied());
                    self.cx.error_help(
                        need.span,
                        format!("part `{name}` does not need `{from}`, so it cannot be bound"),
                        help,
                    );
                    break;
                }
                out.push((
                    from,
                    fields::plain(&subst_str(target, &row).text),
                    target.span,
                ));
            }
        }
        out
    }
}

/// Use `index` of `file` and its part's file, when both were read.
fn decl(files: &[Option<Loaded>], file: FileId, index: usize) -> Option<(&UseDecl, FileId)> {
    let loaded = files.get(file.0 as usize)?.as_ref()?;
    let decl = loaded.raw.uses.get(index)?;
    let part = (*loaded.uses.get(index)?)?;
    Some((decl, part))
}

/// An output entry with its name renamed by `map`.
fn rename_output(t: &Table, map: &HashMap<String, String>) -> Table {
    let mut t = t.clone();
    for (k, v) in &mut t.entries {
        if k.name == "name" {
            if let Val::Str(s) = &mut v.val {
                let name = fields::plain(&s.text);
                s.text = map.get(&name).cloned().unwrap_or(name);
                s.base = None;
            }
        }
    }
    t
}
