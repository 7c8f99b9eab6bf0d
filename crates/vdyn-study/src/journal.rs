//! `scenarios.jsonl`: one whole line per finished scenario, each carrying the fingerprint of
//! the configuration and the content hash of the model that computed it; read back
//! tolerating a line cut short by an interruption, ignoring lines of any other
//! configuration, lines of another line format and lines of a model that has changed since.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::error::StudyError;
use crate::identity::{ModelHashes, JOURNAL_FORMAT};
use crate::record::{JournalEntry, JournalLine};

/// What [`read`] found.
#[derive(Debug, Default)]
pub struct Loaded {
    /// The complete, readable lines of this configuration, in file order.
    pub lines: Vec<JournalLine>,
    /// Complete lines that could not be parsed (ignored; their scenarios are recomputed).
    pub unreadable: usize,
    /// Lines of another configuration (another fingerprint, or none): ignored, never used.
    pub foreign: usize,
    /// The scenario ids ([`crate::ScenarioKey::id`]) of the lines of this configuration in
    /// another line format ([`JOURNAL_FORMAT`]; a journal written before the road-damage
    /// metrics has format 2): ignored, their scenarios recomputed unless a line of this
    /// format has them.
    pub other_format: Vec<String>,
    /// Lines of this configuration computed by another version of their model (another
    /// content hash, or none): ignored, their scenarios recomputed; by model name.
    pub changed: ModelHashCounts,
    /// Length of the file up to its last complete line, bytes.
    pub complete_len: u64,
    /// True when the file ended in an unterminated line (cut by an interruption); it is
    /// ignored, and [`cut_tail`] removes it before appending.
    pub truncated_tail: bool,
}

/// Journal lines by model name.
pub type ModelHashCounts = std::collections::BTreeMap<String, usize>;

/// Read the journal at `path` (a missing file is empty), keeping the lines of the
/// configuration with fingerprint `fingerprint`, in this line format, whose model has the
/// hash in `models`.
/// The file is not changed.
pub fn read(path: &Path, fingerprint: &str, models: &ModelHashes) -> Result<Loaded, StudyError> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Loaded::default()),
        Err(e) => return Err(StudyError::io(path, e)),
    };
    let complete = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let mut out = Loaded {
        complete_len: complete as u64,
        truncated_tail: complete < bytes.len(),
        ..Loaded::default()
    };
    for line in bytes[..complete].split(|&b| b == b'\n') {
        if line.iter().all(u8::is_ascii_whitespace) {
            continue;
        }
        match serde_json::from_slice::<JournalEntry>(line) {
            Ok(e) if e.config.as_deref() != Some(fingerprint) => out.foreign += 1,
            Ok(e) if e.format != Some(JOURNAL_FORMAT) => out.other_format.push(e.line.key().id()),
            Ok(e) => {
                let model = &e.line.key().model;
                let current = models.get(model);
                if current.is_some() && e.model_hash.as_ref() == current {
                    out.lines.push(e.line);
                } else {
                    *out.changed.entry(model.clone()).or_default() += 1;
                }
            }
            Err(_) => out.unreadable += 1,
        }
    }
    Ok(out)
}

/// Cut the journal at `path` to `len` bytes (its last complete line), so that appending
/// continues on a fresh line.
pub fn cut_tail(path: &Path, len: u64) -> Result<(), StudyError> {
    let f = OpenOptions::new()
        .write(true)
        .open(path)
        .map_err(|e| StudyError::io(path, e))?;
    f.set_len(len)
        .and_then(|()| f.sync_data())
        .map_err(|e| StudyError::io(path, e))
}

/// The journal open for appending; shared by the worker threads.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    fingerprint: String,
    models: ModelHashes,
    /// `None` after a failed write: nothing more is appended behind a partial line.
    file: Mutex<Option<File>>,
}

impl Journal {
    /// Open (create) `path` for appending lines of the configuration with fingerprint
    /// `fingerprint`, computed by the models of `models` (each line carries its model's
    /// hash).
    pub fn open(path: &Path, fingerprint: &str, models: &ModelHashes) -> Result<Self, StudyError> {
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|e| StudyError::io(path, e))?;
        Ok(Journal {
            path: path.to_path_buf(),
            fingerprint: fingerprint.to_string(),
            models: models.clone(),
            file: Mutex::new(Some(file)),
        })
    }

    /// Append one line, written whole with one `write_all` under the lock and flushed to
    /// the disk (`fsync`) before returning, so a finished scenario survives a crash. After a
    /// failed write (a full disk) every later append fails too, so nothing is written behind
    /// the partial line (which the next run ignores and cuts off).
    pub fn append(&self, line: &JournalLine) -> Result<(), StudyError> {
        let entry = JournalEntry {
            config: Some(self.fingerprint.clone()),
            format: Some(JOURNAL_FORMAT),
            model_hash: self.models.get(&line.key().model).cloned(),
            line: line.clone(),
        };
        let mut text = serde_json::to_string(&entry)
            .map_err(|e| StudyError::io(&self.path, std::io::Error::other(e)))?;
        text.push('\n');
        let mut slot = self
            .file
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let Some(f) = slot.as_mut() else {
            return Err(StudyError::io(
                &self.path,
                std::io::Error::other("not appended: an earlier write to the journal failed"),
            ));
        };
        let written = f.write_all(text.as_bytes()).and_then(|()| f.sync_data());
        if let Err(e) = written {
            *slot = None;
            return Err(StudyError::io(&self.path, e));
        }
        Ok(())
    }
}
