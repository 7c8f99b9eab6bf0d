//! Located error messages: [`Diagnostic`], the [`Report`] that renders them, and the
//! [`SourceMap`] helpers that turn a [`Span`] into `path:line:col`.
//!
//! The generator builds its own diagnostics from the spans in the [`crate::Spec`] and renders
//! them through the same [`Report`], so every vdyn error looks alike:
//!
//! ```text
//! error: mass of body `trailer` must be positive, got -1200 kg
//!   --> specs/bad.toml:12:8
//!    |
//! 12 | mass = "-m2"
//!    |        ^^^^^
//!    = help: ...
//! ```

use std::fmt;
use std::path::PathBuf;

use crate::ast::{FileId, SourceFile, SourceMap, Span};

/// One error, optionally located.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// Where it is; `None` for errors that concern no particular text (e.g. an unreadable file).
    pub span: Option<Span>,
    /// What is wrong, one line.
    pub message: String,
    /// How to fix it.
    pub help: Option<String>,
}

impl Diagnostic {
    /// An error at `span`.
    pub fn error(span: Span, message: impl Into<String>) -> Self {
        Diagnostic {
            span: Some(span),
            message: message.into(),
            help: None,
        }
    }

    /// An error that points at no text.
    pub fn unlocated(message: impl Into<String>) -> Self {
        Diagnostic {
            span: None,
            message: message.into(),
            help: None,
        }
    }

    /// The same error with a help line.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// `path:line:col` of the span's start, if located.
    pub fn location(&self, sources: &SourceMap) -> Option<String> {
        self.span
            .filter(|s| sources.file(s.file).is_some())
            .map(|s| sources.location(s))
    }

    /// Renders this diagnostic alone (see the module docs for the format).
    pub fn render(&self, sources: &SourceMap) -> String {
        let mut out = format!("error: {}\n", self.message);
        let mut gutter = 1;
        if let Some(span) = self.span.filter(|s| sources.file(s.file).is_some()) {
            let (line, col) = sources.line_col(span);
            let full_line = sources.line_text(span.file, line);
            gutter = line.to_string().len();
            let pad = " ".repeat(gutter);
            out.push_str(&format!("{pad}--> {}\n", sources.location(span)));
            out.push_str(&format!("{pad} |\n"));
            let file = &sources.files[span.file.0 as usize];
            let end = span.end.min(file.text.len()).max(span.start);
            let spanned = file.text.get(span.start..end).unwrap_or("");
            let on_line = spanned.split('\n').next().unwrap_or("");
            let (line_text, col, carets) = excerpt(full_line, col, on_line.chars().count().max(1));
            out.push_str(&format!("{line} | {line_text}\n"));
            // Indent with the line's own tabs so the carets line up.
            let indent: String = line_text
                .chars()
                .take(col - 1)
                .map(|c| if c == '\t' { '\t' } else { ' ' })
                .collect();
            out.push_str(&format!("{pad} | {indent}{}\n", "^".repeat(carets)));
        }
        if let Some(help) = &self.help {
            out.push_str(&format!("{} = help: {help}\n", " ".repeat(gutter)));
        }
        out
    }
}

/// Characters of a source line shown around the caret; longer lines are cut with `...`.
const EXCERPT_CHARS: usize = 100;

/// The part of `line` shown for a caret at 1-based char column `col` spanning `carets`
/// chars: the whole line when short, else a window around the caret. Returns the text, the
/// caret's column in it and the number of carets.
fn excerpt(line: &str, col: usize, carets: usize) -> (String, usize, usize) {
    let chars = line.chars().count();
    if chars <= EXCERPT_CHARS {
        return (line.to_string(), col, carets);
    }
    let at = col - 1; // the caret's char index in the line
    let start = at.saturating_sub(EXCERPT_CHARS / 2);
    let end = (start + EXCERPT_CHARS).min(chars);
    let carets = carets.min(end.saturating_sub(at)).max(1);
    let mut text: String = line.chars().skip(start).take(end - start).collect();
    let mut col = at - start + 1;
    if start > 0 {
        text.insert_str(0, "...");
        col += 3;
    }
    if end < chars {
        text.push_str("...");
    }
    (text, col, carets)
}

/// Every error found while loading (or generating from) a spec, with the files they point into.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// The files the spans point into.
    pub sources: SourceMap,
    /// The errors, in the order found.
    pub diagnostics: Vec<Diagnostic>,
}

impl Report {
    /// A report of several diagnostics.
    pub fn new(sources: SourceMap, diagnostics: Vec<Diagnostic>) -> Self {
        Report {
            sources,
            diagnostics,
        }
    }

    /// A report of one diagnostic.
    pub fn from_diagnostic(sources: SourceMap, diagnostic: Diagnostic) -> Self {
        Report {
            sources,
            diagnostics: vec![diagnostic],
        }
    }

    /// `path:line:col` of the first located diagnostic (for a proc-macro's `compile_error!`).
    pub fn first_location(&self) -> Option<String> {
        self.diagnostics
            .iter()
            .filter_map(|d| d.span)
            .find(|s| self.sources.file(s.file).is_some())
            .map(|s| self.sources.location(s))
    }

    /// Adds a diagnostic.
    pub fn push(&mut self, diagnostic: Diagnostic) {
        self.diagnostics.push(diagnostic);
    }

    /// True when there is no diagnostic.
    pub fn is_empty(&self) -> bool {
        self.diagnostics.is_empty()
    }

    /// The first diagnostic's message, if any.
    pub fn first_message(&self) -> Option<&str> {
        self.diagnostics.first().map(|d| d.message.as_str())
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, d) in self.diagnostics.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            f.write_str(&d.render(&self.sources))?;
        }
        Ok(())
    }
}

impl std::error::Error for Report {}

impl SourceMap {
    /// Adds a file and returns its id.
    pub fn add(&mut self, path: PathBuf, display: String, text: String) -> FileId {
        // Files pushed to `files` directly have no index: keep the two aligned.
        self.line_starts.resize(self.files.len(), Vec::new());
        let starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        self.line_starts.push(starts);
        self.files.push(SourceFile {
            path,
            display,
            text,
        });
        FileId(self.files.len() as u32 - 1)
    }

    /// The file of that id.
    pub fn file(&self, id: FileId) -> Option<&SourceFile> {
        self.files.get(id.0 as usize)
    }

    /// 1-based line and column (in characters) of the span's start.
    pub fn line_col(&self, span: Span) -> (usize, usize) {
        let Some(file) = self.file(span.file) else {
            return (1, 1);
        };
        let mut start = span.start.min(file.text.len());
        while !file.text.is_char_boundary(start) {
            start -= 1;
        }
        let (line, line_start) = match self.line_starts.get(span.file.0 as usize) {
            Some(starts) if !starts.is_empty() => {
                let line = starts.partition_point(|&s| s <= start);
                (line, starts[line - 1])
            }
            _ => {
                let before = &file.text[..start];
                let line_start = before.rfind('\n').map_or(0, |i| i + 1);
                (before.matches('\n').count() + 1, line_start)
            }
        };
        let col = file.text[line_start..start].chars().count() + 1;
        (line, col)
    }

    /// `path:line:col` of the span's start, with the file's display name.
    pub fn location(&self, span: Span) -> String {
        let (line, col) = self.line_col(span);
        let name = self
            .file(span.file)
            .map_or("<unknown>", |f| f.display.as_str());
        format!("{name}:{line}:{col}")
    }

    /// The text of 1-based line `line` of a file, without its line break.
    pub fn line_text(&self, file: FileId, line: usize) -> &str {
        let Some(f) = self.file(file) else {
            return "";
        };
        let text = match self.line_starts.get(file.0 as usize) {
            Some(starts) if line >= 1 && line <= starts.len() => {
                let end = starts.get(line).map_or(f.text.len(), |&e| e - 1);
                f.text.get(starts[line - 1]..end)
            }
            _ => f.text.split('\n').nth(line.saturating_sub(1)),
        };
        text.map_or("", |l| l.strip_suffix('\r').unwrap_or(l))
    }
}

/// Collects diagnostics across a stage (like `serde_derive`'s `Ctxt`).
#[derive(Default)]
pub(crate) struct Ctxt {
    diags: Vec<Diagnostic>,
    /// (span, message) of every diagnostic, to drop repeats in constant time.
    seen: std::collections::HashSet<(Option<Span>, String)>,
}

impl Ctxt {
    /// Records an error at `span`.
    pub fn error(&mut self, span: Span, message: impl Into<String>) {
        self.push(Diagnostic::error(span, message));
    }

    /// Records an error with a help line (none when `help` is `None`).
    pub fn error_help(&mut self, span: Span, message: impl Into<String>, help: Option<String>) {
        self.push(Diagnostic {
            span: Some(span),
            message: message.into(),
            help,
        });
    }

    /// Records a diagnostic; an identical one (same span and message) is recorded only once,
    /// so that an error in a template entry is not repeated for each of its instances.
    pub fn push(&mut self, d: Diagnostic) {
        if self.seen.insert((d.span, d.message.clone())) {
            self.diags.push(d);
        }
    }

    /// Number of errors so far.
    pub fn count(&self) -> usize {
        self.diags.len()
    }

    /// True when any error was recorded.
    pub fn has_errors(&self) -> bool {
        !self.diags.is_empty()
    }

    /// The errors.
    pub fn into_diagnostics(self) -> Vec<Diagnostic> {
        self.diags
    }
}

/// "did you mean" help: the candidate closest to `name` within edit distance 2 (and less than
/// the name's length), if any.
pub(crate) fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<String> {
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        if c == name {
            continue;
        }
        let d = edit_distance(name, c);
        if d <= 2 && d < name.chars().count() && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| format!("did you mean `{c}`?"))
}

/// Levenshtein distance in characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(text: &str) -> SourceMap {
        let mut m = SourceMap::default();
        m.add("x.toml".into(), "dir/x.toml".into(), text.into());
        m
    }

    #[test]
    fn renders_like_rustc() {
        let text = "a = 1\n\n\n\n\n\n\n\n\n\n\nmass = \"-m2\"\n";
        let sources = map(text);
        let start = text.find("\"-m2\"").unwrap();
        let d = Diagnostic::error(
            Span {
                file: FileId(0),
                start,
                end: start + 5,
            },
            "bad mass",
        )
        .with_help("make it positive");
        let r = Report::from_diagnostic(sources, d);
        assert_eq!(
            r.to_string(),
            "error: bad mass\n  --> dir/x.toml:12:8\n   |\n12 | mass = \"-m2\"\n   |        ^^^^^\n   = help: make it positive\n"
        );
        assert_eq!(r.first_location().as_deref(), Some("dir/x.toml:12:8"));
    }

    #[test]
    fn long_lines_are_cut_around_the_caret() {
        let text = format!("x = \"{}bad{}\"\n", "a".repeat(500), "b".repeat(500));
        let sources = map(&text);
        let start = text.find("bad").unwrap();
        let d = Diagnostic::error(
            Span {
                file: FileId(0),
                start,
                end: start + 3,
            },
            "bad",
        );
        let r = d.render(&sources);
        let lines: Vec<&str> = r.lines().collect();
        assert!(lines[3].len() < 120, "{r}");
        let caret = lines[4].find('^').unwrap();
        assert_eq!(&lines[3][caret..caret + 3], "bad", "{r}");
        assert_eq!(lines[4].matches('^').count(), 3, "{r}");
        assert!(
            lines[3].starts_with("1 | ...") && lines[3].ends_with("..."),
            "{r}"
        );
    }

    #[test]
    fn columns_count_chars() {
        let sources = map("n = \"é\" # ü\nx = 1");
        let start = "n = \"é\" # ".len();
        assert_eq!(
            sources.line_col(Span {
                file: FileId(0),
                start,
                end: start + 1
            }),
            (1, 11)
        );
        let start = sources.files[0].text.find('x').unwrap();
        assert_eq!(
            sources.location(Span {
                file: FileId(0),
                start,
                end: start
            }),
            "dir/x.toml:2:1"
        );
    }

    #[test]
    fn unlocated_and_suggestions() {
        let r = Report::from_diagnostic(SourceMap::default(), Diagnostic::unlocated("oops"));
        assert_eq!(r.to_string(), "error: oops\n");
        assert_eq!(r.first_location(), None);
        assert_eq!(
            did_you_mean("mas", ["mass", "name"]).as_deref(),
            Some("did you mean `mass`?")
        );
        assert_eq!(did_you_mean("zzzz", ["mass", "name"]), None);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}
