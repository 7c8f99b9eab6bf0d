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

use crate::source::{SourceMap, Span};

/// How bad a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Severity {
    /// The spec cannot be used.
    #[default]
    Error,
    /// The spec is valid but something looks wrong (a value outside its typical range);
    /// never fails a build.
    Warning,
}

impl Severity {
    /// `error` or `warning`, as rendered.
    pub fn label(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
        }
    }
}

/// One error or warning, optionally located.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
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
            severity: Severity::Error,
            span: Some(span),
            message: message.into(),
            help: None,
        }
    }

    /// A warning at `span`.
    pub fn warning(span: Span, message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(span, message)
        }
    }

    /// An error that points at no text.
    pub fn unlocated(message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Error,
            span: None,
            message: message.into(),
            help: None,
        }
    }

    /// The same diagnostic with a help line, if `help` is some.
    pub fn with_help_opt(mut self, help: Option<String>) -> Self {
        self.help = help;
        self
    }

    /// The same error with a help line.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// `path:line:col` of the span's start, if located.
    pub fn location(&self, sources: &SourceMap) -> Option<String> {
        self.span.and_then(|s| sources.located(s))
    }

    /// Renders this diagnostic alone (see the module docs for the format).
    pub fn render(&self, sources: &SourceMap) -> String {
        let mut out = format!("{}: {}\n", self.severity.label(), self.message);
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

/// Every error found while loading (or generating from) a spec, with the files they point into
/// (and the warnings found up to the stage that failed).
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

    /// True when any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics
            .iter()
            .any(|d| d.severity == Severity::Error)
    }

    /// True when there is no diagnostic.
    pub fn is_empty(&self) -> bool {
        self.diagnostics.is_empty()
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

/// Collects diagnostics across a stage (like `serde_derive`'s `Ctxt`); warnings are kept
/// apart, so that counting errors decides whether a stage failed.
#[derive(Default)]
pub(crate) struct Ctxt {
    diags: Vec<Diagnostic>,
    warnings: Vec<Diagnostic>,
    /// (span, message) of every diagnostic, to drop repeats in constant time.
    seen: std::collections::HashSet<(Option<Span>, String)>,
    /// Spans reported through [`Ctxt::once_per_span`].
    spans: std::collections::HashSet<Span>,
}

impl Ctxt {
    /// Records an error at `span`.
    pub fn error(&mut self, span: Span, message: impl Into<String>) {
        self.push(Diagnostic::error(span, message));
    }

    /// Records an error with a help line (none when `help` is `None`).
    pub fn error_help(&mut self, span: Span, message: impl Into<String>, help: Option<String>) {
        self.push(Diagnostic::error(span, message).with_help_opt(help));
    }

    /// Records a diagnostic (error or warning) unless one was recorded at its span this way:
    /// the instances of a template entry share its spans, and a message naming each instance
    /// would repeat one mistake per instance.
    pub fn once_per_span(&mut self, d: Diagnostic) {
        if let Some(span) = d.span {
            if !self.spans.insert(span) {
                return;
            }
        }
        match d.severity {
            Severity::Error => self.push(d),
            Severity::Warning => self.warn(d),
        }
    }

    /// Records a warning.
    pub fn warn(&mut self, d: Diagnostic) {
        if self.seen.insert((d.span, d.message.clone())) {
            self.warnings.push(Diagnostic {
                severity: Severity::Warning,
                ..d
            });
        }
    }

    /// The warnings so far.
    pub fn take_warnings(&mut self) -> Vec<Diagnostic> {
        std::mem::take(&mut self.warnings)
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

    /// The errors, then the warnings.
    pub fn into_diagnostics(self) -> Vec<Diagnostic> {
        let mut all = self.diags;
        all.extend(self.warnings);
        all
    }
}

/// "did you mean" help: the candidates closest to `name`, when close enough to be a slip
/// of the same name rather than another name ([`name_distance`] at most a third of the
/// name's length, at least ½, at most 2); several equally close ones are all named.
pub(crate) fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<String> {
    let limit = (name.chars().count() as f64 / 3.0).clamp(0.5, 2.0);
    let mut best: Vec<&str> = Vec::new();
    let mut best_d = f64::INFINITY;
    for c in candidates {
        if c == name {
            continue;
        }
        let d = name_distance(name, c);
        if d > limit || d > best_d {
            continue;
        }
        if d < best_d {
            best.clear();
            best_d = d;
        }
        if !best.contains(&c) {
            best.push(c);
        }
    }
    best.sort_unstable();
    match best.as_slice() {
        [] => None,
        [one] => Some(format!("did you mean `{one}`?")),
        [rest @ .., last] if rest.len() < 3 => Some(format!(
            "did you mean {} or `{last}`?",
            rest.iter()
                .map(|c| format!("`{c}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
        _ => None,
    }
}

/// Edit distance between two names, weighted by how likely each edit is a slip of the same
/// name: a change of case costs ¼, an inserted or dropped `_` or doubled letter ½, swapping
/// two neighbours ¾, any other insertion, deletion or substitution 1, and a substitution of or by a digit 1½
/// (`CL1`, `CL2` and `CLt` name different things; `kt` and `kT` the same).
pub(crate) fn name_distance(a: &str, b: &str) -> f64 {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // Inserting or dropping `_`, or a letter next to the same letter (`kk`), is a slip.
    let indel = |s: &[char], i: usize| {
        if s[i] == '_' || (i > 0 && s[i - 1] == s[i]) {
            0.5_f64
        } else {
            1.0
        }
    };
    let sub = |x: char, y: char| -> f64 {
        if x == y {
            0.0
        } else if x.eq_ignore_ascii_case(&y) {
            0.25
        } else if x.is_ascii_digit() || y.is_ascii_digit() {
            1.5
        } else {
            1.0
        }
    };
    // d[i][j]: distance between a[..i] and b[..j], rows kept for the transposition.
    let mut d = vec![vec![0.0_f64; b.len() + 1]; a.len() + 1];
    for i in 1..=a.len() {
        d[i][0] = d[i - 1][0] + indel(&a, i - 1);
    }
    for j in 1..=b.len() {
        d[0][j] = d[0][j - 1] + indel(&b, j - 1);
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let mut v = (d[i - 1][j - 1] + sub(a[i - 1], b[j - 1]))
                .min(d[i - 1][j] + indel(&a, i - 1))
                .min(d[i][j - 1] + indel(&b, j - 1));
            if i > 1
                && j > 1
                && a[i - 1] == b[j - 2]
                && a[i - 2] == b[j - 1]
                && a[i - 1] != a[i - 2]
            {
                v = v.min(d[i - 2][j - 2] + 0.75);
            }
            d[i][j] = v;
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FileId;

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
        assert_eq!(name_distance("kitten", "sitting"), 3.0);
    }

    #[test]
    fn suggestions_are_slips_of_the_same_name() {
        // The issue's cases: another tyre's stiffness and another rate are not suggested.
        let params = ["CL1", "CL2", "CL3", "CL_t", "ks", "kt", "K_t", "C_t"];
        assert_eq!(
            did_you_mean("CLt", params).as_deref(),
            Some("did you mean `CL_t`?")
        );
        assert_eq!(
            did_you_mean("kT", params).as_deref(),
            Some("did you mean `kt`?")
        );
        assert_eq!(did_you_mean("CLt", ["CL1", "CL2"]), None);
        assert_eq!(did_you_mean("kT", ["ks", "kx"]), None);
        // Typos of longer names still are.
        assert_eq!(
            did_you_mean("whee1", ["wheel", "hub"]).as_deref(),
            Some("did you mean `wheel`?")
        );
        assert_eq!(
            did_you_mean("stop_rebuond", ["stop_rebound", "stop_compression"]).as_deref(),
            Some("did you mean `stop_rebound`?")
        );
        assert_eq!(did_you_mean("m3", ["m1", "m2"]).as_deref(), None);
        assert_eq!(did_you_mean("mA4", ["mA1", "mA_t"]), None);
        assert_eq!(
            did_you_mean("sping", ["spring", "string"]).as_deref(),
            Some("did you mean `spring`?")
        );
        assert_eq!(
            did_you_mean("damp", ["damper", "dump"]).as_deref(),
            Some("did you mean `dump`?")
        );
    }
}
