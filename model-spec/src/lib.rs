//! vdyn's declarative model-spec format.
//!
//! A spec is a TOML file (plus the files it includes) describing a vehicle's bodies, points,
//! joints, road channels, force elements and outputs, with every quantity an expression over
//! named parameters. [`load`] reads one and returns the resolved [`Spec`] the generator
//! consumes, or a [`Report`] of every error found, each located as `file:line:col`.
//!
//! Stages, each in its own module: TOML with spans (`tree`), file sections (`parse`), includes
//! and merging (`include`), templates (`template`), typed items (`items`), name resolution
//! (`resolve`), checks (`validate`) and the dimension check with its plausibility warnings
//! (`units`). Laws and joint kinds are typed identities with schemas (`laws`, `joints`). Errors are collected within a stage; a stage with errors
//! stops the pipeline, so later stages never report follow-on errors. See `README.md` for the
//! format.
#![warn(missing_docs)]

pub mod ast;
pub mod diag;
pub mod eval;
pub mod expr;
pub mod joints;
pub mod laws;
pub mod roles;
pub mod units;

pub mod files;
pub mod limits;

mod edits;
mod fields;
mod include;
mod interface;
mod items;
mod parse;
mod parts;
mod range;
mod read;
mod resolve;
mod source;
mod spec;
mod template;
mod tree;
mod validate;

use std::path::Path;

pub use ast::*;
pub use diag::{Diagnostic, Report, Severity};
pub use joints::JointType;
pub use laws::{Arg, Law};

use diag::Ctxt;

/// How a spec may reach other files. The default is the secure one.
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// Allow includes that resolve (symbolic links followed) outside the top spec's directory
    /// tree. Off by default: a spec names files in its own directory or below.
    pub includes_outside_spec_dir: bool,
    /// A library of specs and parts: an `include` or a `[[use]] part = "NAME"` that names no
    /// file relative to the file naming it is read from `library/NAME` (e.g. the shipped
    /// `model-spec/specs`, whose parts are `parts/*.toml`), wherever the spec is.
    pub library: Option<std::path::PathBuf>,
}

/// Loads a spec file and everything it includes, with the default [`LoadOptions`].
///
/// The file's display name (in messages) is `path` as given.
pub fn load(path: &Path) -> Result<Spec, Report> {
    load_with(path, &LoadOptions::default())
}

/// [`load`] with explicit options.
pub fn load_with(path: &Path, options: &LoadOptions) -> Result<Spec, Report> {
    let display = include::normalize(path);
    match files::read_spec_file(path) {
        Ok(text) => run(include::Top {
            path: Some(path),
            base_dir: path.parent(),
            display: &display,
            text,
            options,
        }),
        Err(e) => {
            let message = format!("cannot read spec `{display}`: {e}");
            let mut sources = SourceMap::default();
            let d = match e {
                // Point at the offending byte, or where the file passes the limit.
                files::ReadError::TooLarge { text } => {
                    let offset = text.len();
                    let file = sources.add(path.to_path_buf(), display, text);
                    Diagnostic::error(
                        Span {
                            file,
                            start: offset,
                            end: offset,
                        },
                        message,
                    )
                }
                files::ReadError::NotUtf8 { offset, text } => {
                    let file = sources.add(path.to_path_buf(), display, text);
                    Diagnostic::error(
                        Span {
                            file,
                            start: offset,
                            end: offset + 1,
                        },
                        message,
                    )
                }
                files::ReadError::Unreadable(_) => Diagnostic::unlocated(message),
            };
            Err(Report::from_diagnostic(sources, d))
        }
    }
}

/// Loads a spec from a string; `display_name` names it in messages. Includes are resolved
/// relative to `base_dir` (an include without one is an error) and must stay inside it.
pub fn load_str(display_name: &str, text: &str, base_dir: Option<&Path>) -> Result<Spec, Report> {
    load_str_with(display_name, text, base_dir, &LoadOptions::default())
}

/// [`load_str`] with explicit options.
pub fn load_str_with(
    display_name: &str,
    text: &str,
    base_dir: Option<&Path>,
    options: &LoadOptions,
) -> Result<Spec, Report> {
    if let Err(e) = files::check_text_size(text) {
        return Err(Report::from_diagnostic(
            SourceMap::default(),
            Diagnostic::unlocated(format!("cannot read spec `{display_name}`: {e}")),
        ));
    }
    run(include::Top {
        path: None,
        base_dir,
        display: display_name,
        text: text.to_string(),
        options,
    })
}

/// The model name a spec's text declares (`[model] name`), if the text is TOML and the name
/// a valid one: what a proc-macro needs to declare a stand-in module when the spec fails.
pub fn declared_model_name(text: &str) -> Option<String> {
    let table: toml::Table = toml::from_str(text).ok()?;
    let name = table.get("model")?.get("name")?.as_str()?;
    let valid = name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_lowercase() || c == '_')
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        && name != "_"
        && !items::is_keyword(name);
    valid.then(|| name.to_string())
}

fn run(top: include::Top) -> Result<Spec, Report> {
    let mut cx = Ctxt::default();
    let (sources, merged) = include::load_all(&mut cx, top);
    let fail =
        |cx: Ctxt, sources: &SourceMap| Err(Report::new(sources.clone(), cx.into_diagnostics()));
    let Some(merged) = merged.filter(|_| !cx.has_errors()) else {
        return fail(cx, &sources);
    };
    let sets = template::read_sets(&mut cx, &merged.sets);
    let inst = parts::instantiate_all(&mut cx, &sources, &merged, &sets);
    let mut budget = limits::MAX_EXPANDED_BYTES;
    let mut entries = template::expand(&mut cx, &sets, inst.entries, &mut budget);
    edits::remove_and_replace(&mut cx, &sources, &merged.removals, &mut entries, |_| true);
    edits::check_interfaces(&mut cx, &inst.instances, &inst.params, &entries);
    let entries: Vec<(read::Section, tree::Table)> =
        entries.into_iter().map(|(s, t, _)| (s, t)).collect();
    let raw = items::read(&mut cx, &sources, &merged.model, &inst.params, &entries);
    let Some(raw) = raw.filter(|_| !cx.has_errors()) else {
        return fail(cx, &sources);
    };
    let Some(spec) = resolve::resolve(&mut cx, &sources, &raw) else {
        return fail(cx, &sources);
    };
    validate::validate(&mut cx, &raw, &spec);
    if cx.has_errors() {
        return fail(cx, &sources);
    }
    let dims = units::check(&mut cx, &spec);
    if cx.has_errors() {
        return fail(cx, &sources);
    }
    let mut spec = spec;
    units::warn(&mut cx, &spec, &spec.param_values(), &dims);
    if cx.has_errors() {
        return fail(cx, &sources);
    }
    spec.warnings = cx.take_warnings();
    Ok(spec)
}
