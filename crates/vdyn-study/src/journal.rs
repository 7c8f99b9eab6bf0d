//! `scenarios.jsonl`: append one whole line per finished scenario; read back tolerating a
//! line cut short by an interruption.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::error::StudyError;
use crate::record::JournalLine;

/// What [`read`] found.
#[derive(Debug, Default)]
pub struct Loaded {
    /// The complete, readable lines, in file order.
    pub lines: Vec<JournalLine>,
    /// Complete lines that could not be parsed (ignored; their scenarios are recomputed).
    pub unreadable: usize,
    /// True when the file ended in an unterminated line (cut by an interruption); it is
    /// ignored and removed.
    pub truncated_tail: bool,
}

/// Read the journal at `path` (a missing file is empty). An unterminated last line is cut
/// off the file so that appending continues on a fresh line.
pub fn read(path: &Path) -> Result<Loaded, StudyError> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Loaded::default()),
        Err(e) => return Err(StudyError::io(path, e)),
    };
    let complete = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let mut out = Loaded {
        truncated_tail: complete < bytes.len(),
        ..Loaded::default()
    };
    for line in bytes[..complete].split(|&b| b == b'\n') {
        if line.iter().all(u8::is_ascii_whitespace) {
            continue;
        }
        match serde_json::from_slice::<JournalLine>(line) {
            Ok(l) => out.lines.push(l),
            Err(_) => out.unreadable += 1,
        }
    }
    if out.truncated_tail {
        let f = OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| StudyError::io(path, e))?;
        f.set_len(complete as u64)
            .map_err(|e| StudyError::io(path, e))?;
    }
    Ok(out)
}

/// The journal open for appending; shared by the worker threads.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    file: Mutex<File>,
}

impl Journal {
    /// Open (create) `path` for appending.
    pub fn open(path: &Path) -> Result<Self, StudyError> {
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|e| StudyError::io(path, e))?;
        Ok(Journal {
            path: path.to_path_buf(),
            file: Mutex::new(file),
        })
    }

    /// Append one line, written whole with one `write_all` under the lock.
    pub fn append(&self, line: &JournalLine) -> Result<(), StudyError> {
        let mut text = serde_json::to_string(line)
            .map_err(|e| StudyError::io(&self.path, std::io::Error::other(e)))?;
        text.push('\n');
        let mut f = self
            .file
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        f.write_all(text.as_bytes())
            .and_then(|()| f.flush())
            .map_err(|e| StudyError::io(&self.path, e))
    }
}
