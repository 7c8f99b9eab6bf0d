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
use crate::limits::{exceeded, MAX_FILES};
use crate::parse::{split_file, ModelHeader, RawFile, Section};
use crate::tree::{parse_toml, Key, Node, Table};
use crate::LoadOptions;

/// All files merged into one.
#[derive(Debug)]
pub(crate) struct Merged {
    pub model: ModelHeader,
    pub sets: Vec<(Key, Node)>,
    pub params: Vec<(Key, Node)>,
    pub entries: Vec<(Section, Table)>,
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

struct Loaded {
    raw: RawFile,
    children: Vec<FileId>,
}

struct Loader<'c> {
    cx: &'c mut Ctxt,
    sources: SourceMap,
    files: Vec<Option<Loaded>>,
    /// Canonical paths of the files being loaded (for cycles).
    stack: Vec<PathBuf>,
    /// Canonical paths of all files loaded, with the include that loaded them.
    seen: HashMap<PathBuf, (Option<Span>, FileId)>,
    /// The directory includes must stay in (canonical), unless the options allow any.
    root: Option<PathBuf>,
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
    let (sets, params, entries) = l.merge(FileId(0));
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
            entries,
        }),
    )
}

type Parts = (Vec<(Key, Node)>, Vec<(Key, Node)>, Vec<(Section, Table)>);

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
            let Some(dir) = &dir else {
                self.cx.error_help(
                    inc.span,
                    format!(
                        "cannot include `{}`: the spec has no base directory",
                        inc.text
                    ),
                    Some("load the spec from a file, or pass a base directory".into()),
                );
                continue;
            };
            let disk = dir.join(&inc.text);
            let shown = normalize(
                &Path::new(&display)
                    .parent()
                    .unwrap_or(Path::new(""))
                    .join(&inc.text),
            );
            if self.sources.files.len() >= MAX_FILES {
                self.cx.error(
                    inc.span,
                    format!(
                        "cannot include `{shown}`: {}",
                        exceeded("files in one spec", MAX_FILES)
                    ),
                );
                continue;
            }
            let c = canonical(&disk);
            if let Some(pos) = self.stack.iter().position(|p| *p == c) {
                let chain: Vec<String> = self.stack[pos..]
                    .iter()
                    .map(|p| self.display_of(p))
                    .chain([shown.clone()])
                    .collect();
                self.cx
                    .error(inc.span, format!("include cycle: {}", chain.join(" -> ")));
                continue;
            }
            if let Some((first, _)) = self.seen.get(&c) {
                let help = first
                    .map(|s| format!("it is already included at {}", self.sources.location(s)));
                self.cx.error_help(
                    inc.span,
                    format!("`{shown}` is included more than once"),
                    help,
                );
                continue;
            }
            if self
                .root
                .as_ref()
                .is_some_and(|r| disk.exists() && !c.starts_with(r))
            {
                self.cx.error_help(
                    inc.span,
                    format!(
                        "cannot include `{shown}`: it is outside the spec's directory `{}`",
                        self.root_shown
                    ),
                    Some("includes name files in the top spec's directory or below; a build script may allow more with `Builder::allow_includes_outside_spec_dir`".into()),
                );
                continue;
            }
            let text = match read_spec_file(&disk) {
                Ok(t) => t,
                Err(e) => {
                    self.cx.error(
                        inc.span,
                        format!("cannot read included file `{shown}`: {e}"),
                    );
                    continue;
                }
            };
            let next = FileId(self.sources.files.len() as u32);
            self.seen.insert(c.clone(), (Some(inc.span), next));
            let child_dir = disk.parent().map(Path::to_path_buf);
            children.push(self.load(disk, child_dir, shown, text, Some(c)));
        }
        if canon.is_some() {
            self.stack.pop();
        }
        self.files[id.0 as usize] = Some(Loaded { raw, children });
        id
    }

    fn display_of(&self, canon: &Path) -> String {
        self.seen
            .get(canon)
            .and_then(|(_, id)| self.sources.file(*id))
            .map_or_else(|| canon.display().to_string(), |f| f.display.clone())
    }

    fn merge(&mut self, id: FileId) -> Parts {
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
            let (s, p, e) = self.merge(child);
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
        entries.extend(file.raw.entries.iter().cloned());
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
