//! Stage 3: reading a file and everything it includes, and merging them into one.
//!
//! Merge rule: array entries (`[[body]]`, ...) concatenate in include order, included files
//! first; `[sets]` and `[params]` of the including file replace same-named entries of the files
//! it includes. Two files included side by side may not both define a set or parameter unless
//! the including file overrides it. Only the top file's `[model]` gives name, doc and gravity.
//!
//! Files are read through [`crate::files::read_spec_file`] (regular files below the size
//! limit); an include must resolve, symbolic links followed, inside the top spec's directory
//! tree unless [`crate::LoadOptions::includes_outside_spec_dir`] allows more; a spec reads at
//! most [`MAX_FILES`] files. Every look-up is a hash look-up, so merging is linear in size.

use std::collections::{HashMap, HashSet};
use std::path::{Component, Path, PathBuf};

use crate::ast::{FileId, SourceMap, Span};
use crate::diag::{Ctxt, Diagnostic};
use crate::files::read_spec_file;
use crate::interface::Removal;
use crate::limits::{exceeded, MAX_FILES};
use crate::parse::{split_file, ModelHeader, RawFile};
use crate::read::Section;
use crate::tree::{parse_toml, Key, Node, SStr, Table};
use crate::LoadOptions;

/// All files merged into one: the spec and its includes, with the uses of parts where
/// they stand (instantiated by `parts`).
pub(crate) struct Merged {
    pub model: ModelHeader,
    pub sets: Vec<(Key, Node)>,
    pub params: Vec<(Key, Node)>,
    /// Entries and uses in order: each file's includes first, then its own entries and uses
    /// in document order.
    pub pieces: Vec<Piece>,
    /// Every `[remove]` of the spec and its includes, with the file that declares it.
    pub removals: Vec<(FileId, Removal)>,
    /// Every file read, by [`FileId`] (parts are instantiated from these).
    pub files: Vec<Option<Loaded>>,
}

/// An entry of a merged spec, or a use of a part to be instantiated in its place.
#[derive(Clone, Debug)]
pub(crate) enum Piece {
    /// A `[[section]]` entry.
    Entry(Section, Table),
    /// Use number `index` of file `file`.
    Use { file: FileId, index: usize },
}

/// Where the top file comes from.
pub(crate) struct Top<'a> {
    /// Path on disk, when there is one.
    pub path: Option<&'a Path>,
    /// Directory its includes are relative to.
    pub base_dir: Option<&'a Path>,
    pub display: &'a str,
    pub text: String,
    pub options: &'a LoadOptions,
}

/// One file read: its sections, the files it includes, and the parts its uses name.
pub(crate) struct Loaded {
    pub raw: RawFile,
    children: Vec<FileId>,
    /// The part file of each of `raw.uses` (`None` when it could not be read).
    pub uses: Vec<Option<FileId>>,
}

struct Loader<'c> {
    cx: &'c mut Ctxt,
    sources: SourceMap,
    files: Vec<Option<Loaded>>,
    /// Canonical paths of the files being loaded (for cycles).
    stack: Vec<PathBuf>,
    /// Canonical paths of all files loaded, with the include that loaded them.
    seen: HashMap<PathBuf, (Option<Span>, FileId)>,
    /// Canonical paths of the part files loaded (a part may be used many times).
    parts: HashMap<PathBuf, FileId>,
    /// The directory includes must stay in (canonical), unless the options allow any.
    root: Option<PathBuf>,
    /// The parts library (canonical), when there is one.
    library: Option<PathBuf>,
    /// That directory as messages show it (relative like the top file's name).
    root_shown: String,
    syntax_errors: bool,
}

/// Loads the top file and its includes. Returns the sources (always) and the merged spec
/// unless a file could not be read or parsed.
pub(crate) fn load_all(cx: &mut Ctxt, top: Top) -> (SourceMap, Option<Merged>) {
    let mut l = Loader {
        cx,
        sources: SourceMap::default(),
        files: Vec::new(),
        stack: Vec::new(),
        seen: HashMap::new(),
        parts: HashMap::new(),
        library: top.options.library.as_deref().map(canonical),
        root: top
            .base_dir
            .filter(|_| !top.options.includes_outside_spec_dir)
            .map(|d| {
                canonical(if d.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    d
                })
            }),
        root_shown: match normalize(Path::new(top.display).parent().unwrap_or(Path::new(""))) {
            s if s.is_empty() => ".".into(),
            s => s,
        },
        syntax_errors: false,
    };
    let canon = top.path.map(canonical);
    if let Some(c) = &canon {
        l.seen.insert(c.clone(), (None, FileId(0)));
    }
    let path = top
        .path
        .map_or_else(|| PathBuf::from(top.display), Path::to_path_buf);
    l.load(
        path,
        top.base_dir.map(Path::to_path_buf),
        top.display.to_string(),
        top.text,
        canon,
    );
    if l.syntax_errors || l.files.first().is_none_or(Option::is_none) {
        return (l.sources, None);
    }
    let mut removals = Vec::new();
    let (sets, params, pieces) = l.merge(FileId(0), &mut removals);
    let model = l.files[0]
        .as_ref()
        .map(|f| f.raw.model.clone())
        .unwrap_or_default();
    (
        l.sources,
        Some(Merged {
            model,
            sets,
            params,
            pieces,
            removals,
            files: l.files,
        }),
    )
}

type Parts = (Vec<(Key, Node)>, Vec<(Key, Node)>, Vec<Piece>);

/// How a file is reached.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Reach {
    Include,
    Part,
}

impl Loader<'_> {
    fn load(
        &mut self,
        path: PathBuf,
        dir: Option<PathBuf>,
        display: String,
        text: String,
        canon: Option<PathBuf>,
    ) -> FileId {
        let id = self.sources.add(path, display.clone(), text);
        self.files.push(None);
        let root = match parse_toml(id, &self.sources.files[id.0 as usize].text) {
            Ok(root) => root,
            Err(d) => {
                self.cx.push(d);
                self.syntax_errors = true;
                return id;
            }
        };
        let raw = split_file(self.cx, &self.sources, &root, id.0 == 0);
        if let Some(c) = &canon {
            self.stack.push(c.clone());
        }
        let mut children = Vec::new();
        for inc in &raw.includes {
            if let Some(child) = self.reach(inc, dir.as_deref(), &display, Reach::Include) {
                children.push(child);
            }
        }
        let mut uses = Vec::new();
        for u in &raw.uses {
            uses.push(self.reach(&u.part, dir.as_deref(), &display, Reach::Part));
        }
        if canon.is_some() {
            self.stack.pop();
        }
        self.files[id.0 as usize] = Some(Loaded {
            raw,
            children,
            uses,
        });
        id
    }

    /// Reads the file an include or a use names (`name`, relative to `dir`, the directory of
    /// the file `from` that names it), under the rules of both: a base directory, the file
    /// limit, no cycle, inside the spec's directory tree, a readable spec file. An include
    /// reads a file once and it may not be a part; a part is read once however often used.
    fn reach(&mut self, name: &SStr, dir: Option<&Path>, from: &str, how: Reach) -> Option<FileId> {
        let verb = match how {
            Reach::Include => "include",
            Reach::Part => "use",
        };
        let Some(dir) = dir else {
            self.cx.error_help(
                name.span,
                format!(
                    "cannot {verb} `{}`: the spec has no base directory",
                    name.text
                ),
                Some("load the spec from a file, or pass a base directory".into()),
            );
            return None;
        };
        let mut disk = dir.join(&name.text);
        let mut shown = normalize(
            &Path::new(from)
                .parent()
                .unwrap_or(Path::new(""))
                .join(&name.text),
        );
        // A file found nowhere near the spec comes from the library, when there is one.
        if !disk.exists() {
            if let Some(lib) = &self.library {
                let there = lib.join(&name.text);
                if there.is_file() {
                    shown = normalize(&there);
                    disk = there;
                }
            }
        }
        let in_library = self
            .library
            .as_ref()
            .is_some_and(|lib| canonical(&disk).starts_with(lib));
        if self.sources.files.len() >= MAX_FILES
            && !(how == Reach::Part && self.parts.contains_key(&canonical(&disk)))
        {
            self.cx.error(
                name.span,
                format!(
                    "cannot {verb} `{shown}`: {}",
                    exceeded("files in one spec", MAX_FILES)
                ),
            );
            return None;
        }
        let c = canonical(&disk);
        if let Some(pos) = self.stack.iter().position(|p| *p == c) {
            let chain: Vec<String> = self.stack[pos..]
                .iter()
                .map(|p| self.display_of(p))
                .chain([shown.clone()])
                .collect();
            let what = match how {
                Reach::Include => "include cycle",
                Reach::Part => "a part uses itself",
            };
            self.cx
                .error(name.span, format!("{what}: {}", chain.join(" -> ")));
            return None;
        }
        if how == Reach::Part {
            if let Some(&id) = self.parts.get(&c) {
                return Some(id);
            }
        }
        if let Some((first, _)) = self.seen.get(&c) {
            let help =
                first.map(|s| format!("it is already included at {}", self.sources.location(s)));
            self.cx.error_help(
                name.span,
                format!("`{shown}` is included more than once"),
                help,
            );
            return None;
        }
        if !in_library
            && self
                .root
                .as_ref()
                .is_some_and(|r| disk.exists() && !c.starts_with(r))
        {
            self.cx.error_help(
                name.span,
                format!(
                    "cannot {verb} `{shown}`: it is outside the spec's directory `{}`",
                    self.root_shown
                ),
                Some("includes and parts name files in the top spec's directory or below; a build script may allow more with `Builder::allow_includes_outside_spec_dir`".into()),
            );
            return None;
        }
        let text = match read_spec_file(&disk) {
            Ok(t) => t,
            Err(e) => {
                let what = match how {
                    Reach::Include => "included file",
                    Reach::Part => "part",
                };
                self.cx
                    .error(name.span, format!("cannot read {what} `{shown}`: {e}"));
                return None;
            }
        };
        let next = FileId(self.sources.files.len() as u32);
        match how {
            Reach::Include => {
                self.seen.insert(c.clone(), (Some(name.span), next));
            }
            Reach::Part => {
                self.parts.insert(c.clone(), next);
            }
        }
        let child_dir = disk.parent().map(Path::to_path_buf);
        let id = self.load(disk, child_dir, shown.clone(), text, Some(c));
        let raw = self.files[id.0 as usize].as_ref().map(|f| &f.raw);
        let (is_part, model) = (
            raw.is_some_and(|r| r.part.is_some()),
            raw.and_then(|r| r.model.span),
        );
        match how {
            Reach::Include if is_part => self.cx.error_help(
                name.span,
                format!("`{shown}` is a part (it has a [part] table), so it cannot be included"),
                Some(format!("use it: [[use]] part = \"{}\"", name.text)),
            ),
            Reach::Part if raw.is_some() && !is_part => self.cx.error_help(
                name.span,
                format!("`{shown}` is not a part: it has no [part] table"),
                Some("a part declares what it needs and provides in [part]; include a plain file with `include` instead".into()),
            ),
            Reach::Part if model.is_some() => self.cx.error_help(
                model.unwrap_or(name.span),
                format!("part `{shown}` has a [model] table"),
                Some("a part has a [part] table instead, and includes no files".into()),
            ),
            _ => {}
        }
        Some(id)
    }

    fn display_of(&self, canon: &Path) -> String {
        self.seen
            .get(canon)
            .map(|(_, id)| *id)
            .or_else(|| self.parts.get(canon).copied())
            .and_then(|id| self.sources.file(id))
            .map_or_else(|| canon.display().to_string(), |f| f.display.clone())
    }

    fn merge(&mut self, id: FileId, removals: &mut Vec<(FileId, Removal)>) -> Parts {
        let Some(file) = self.files[id.0 as usize].take() else {
            return (Vec::new(), Vec::new(), Vec::new());
        };
        let (mut sets, mut params, mut entries) = (Keyed::default(), Keyed::default(), Vec::new());
        let own_sets: HashSet<&str> = file.raw.sets.iter().map(|(k, _)| k.name.as_str()).collect();
        let own_params: HashSet<&str> = file
            .raw
            .params
            .iter()
            .map(|(k, _)| k.name.as_str())
            .collect();
        for &child in &file.children {
            let (s, p, e) = self.merge(child, removals);
            self.combine(&mut sets, s, &own_sets, "set", id);
            self.combine(&mut params, p, &own_params, "parameter", id);
            entries.extend(e);
        }
        for (k, v) in file.raw.sets.iter().cloned() {
            sets.replace_or_push(k, v);
        }
        for (k, v) in file.raw.params.iter().cloned() {
            params.replace_or_push(k, v);
        }
        // Own entries and uses where they are written.
        let mut own: Vec<(usize, Piece)> = file
            .raw
            .entries
            .iter()
            .map(|(s, t)| (t.span.start, Piece::Entry(*s, t.clone())))
            .chain(
                file.raw
                    .uses
                    .iter()
                    .enumerate()
                    .map(|(index, u)| (u.span.start, Piece::Use { file: id, index })),
            )
            .collect();
        own.sort_by_key(|(at, _)| *at);
        entries.extend(own.into_iter().map(|(_, p)| p));
        removals.extend(file.raw.removals.iter().map(|r| (id, r.clone())));
        self.files[id.0 as usize] = Some(file);
        (sets.items, params.items, entries)
    }

    /// Adds an included file's sets or params; a name defined by two included files is an
    /// error unless the including file (`own`) overrides it.
    fn combine(
        &mut self,
        acc: &mut Keyed,
        add: Vec<(Key, Node)>,
        own: &HashSet<&str>,
        what: &str,
        includer: FileId,
    ) {
        for (k, v) in add {
            if let Some((first, _)) = acc.get(&k.name) {
                if !own.contains(k.name.as_str()) {
                    let d = Diagnostic::error(
                        k.span,
                        format!("{what} `{}` is defined by two included files", k.name),
                    )
                    .with_help(format!(
                        "it is also defined at {}; define it in `{}` to choose",
                        self.sources.location(first.span),
                        self.sources.files[includer.0 as usize].display
                    ));
                    self.cx.push(d);
                }
                continue;
            }
            acc.replace_or_push(k, v);
        }
    }
}

/// Named entries in order, with a hash index by name.
#[derive(Default)]
struct Keyed {
    items: Vec<(Key, Node)>,
    index: HashMap<String, usize>,
}

impl Keyed {
    fn get(&self, name: &str) -> Option<&(Key, Node)> {
        self.index.get(name).map(|&i| &self.items[i])
    }

    fn replace_or_push(&mut self, k: Key, v: Node) {
        match self.index.get(&k.name) {
            Some(&i) => self.items[i] = (k, v),
            None => {
                self.index.insert(k.name.clone(), self.items.len());
                self.items.push((k, v));
            }
        }
    }
}

fn canonical(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| PathBuf::from(normalize(p)))
}

/// Lexically normalizes a path (drops `.`, folds `dir/..`) and shows it with `/`.
pub(crate) fn normalize(p: &Path) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut prefix = String::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if parts.last().is_some_and(|l| l != "..") {
                    parts.pop();
                } else if prefix.is_empty() {
                    parts.push("..".into());
                }
            }
            Component::Normal(s) => parts.push(s.to_string_lossy().into_owned()),
            Component::RootDir => prefix.push('/'),
            Component::Prefix(pre) => prefix.push_str(&pre.as_os_str().to_string_lossy()),
        }
    }
    format!("{prefix}{}", parts.join("/"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalizes_display_paths() {
        assert_eq!(
            normalize(Path::new("model-spec/specs/./parts/tractor.toml")),
            "model-spec/specs/parts/tractor.toml"
        );
        assert_eq!(normalize(Path::new("a/b/../c.toml")), "a/c.toml");
        assert_eq!(normalize(Path::new("../x.toml")), "../x.toml");
        assert_eq!(normalize(Path::new("/abs/./y.toml")), "/abs/y.toml");
    }
}
