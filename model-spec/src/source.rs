//! The files a spec is read from and positions in them: [`SourceMap`], [`FileId`], [`Span`],
//! and turning a span into `path:line:col`.

use std::path::PathBuf;

/// Index of a source file in a [`SourceMap`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FileId(pub u32);

/// A byte range in one source file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Span {
    /// The file.
    pub file: FileId,
    /// Byte offset of the first character.
    pub start: usize,
    /// Byte offset one past the last character.
    pub end: usize,
}

/// One loaded spec file.
#[derive(Clone, Debug)]
pub struct SourceFile {
    /// Path on disk (absolute or as given), used to read includes.
    pub path: PathBuf,
    /// Name shown in messages (the path as the user wrote it).
    pub display: String,
    /// Full text.
    pub text: String,
}

/// All files a spec was loaded from; turns spans into `file:line:col`.
#[derive(Clone, Debug, Default)]
pub struct SourceMap {
    /// Files by [`FileId`] index.
    pub files: Vec<SourceFile>,
    /// Byte offsets of the line starts of each file added with [`SourceMap::add`], so that a
    /// location costs a binary search, not a scan of the file.
    pub(crate) line_starts: Vec<Vec<usize>>,
}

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

    /// [`SourceMap::location`] of a span in one of these files; `None` for a span of none.
    pub fn located(&self, span: Span) -> Option<String> {
        self.file(span.file).map(|_| self.location(span))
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
