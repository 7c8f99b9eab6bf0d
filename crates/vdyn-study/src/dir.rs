//! The study directory as a small database: one run at a time holds it (an exclusive lock
//! for the whole run, refused runs name the holder), or the shards of one cluster run
//! together ([`StudyDir::open_shard`], see [`crate::lock`]); every file in it is replaced
//! atomically (a table, report or plot is its previous version or its new one, whole).
//!
//! Files: `study.json` (the configuration), `scenarios.jsonl` (the journal of whole runs),
//! `shards/K-of-N.jsonl` (the journal of shard `K/N`), the tables and plots, the locks
//! `.lock`, `.config.lock` and `shards/K-of-N.lock`. A run reads every journal; it appends
//! only to its own.
//!
//! ```no_run
//! use vdyn_study::{engine, Catalog, StudyConfig, StudyDir};
//!
//! let catalog = Catalog::new(vdyn_kernels::MODELS)?;
//! let dir = StudyDir::open("out")?;          // created; refused while another run holds it
//! let config = StudyConfig::default();
//! let outcome = engine::run(&catalog, &dir, &config, &Default::default(), &engine::Quiet)?;
//! dir.write("notes.txt", b"done")?;          // replaced atomically, as the tables are
//! // (the tables: `vdyn_report::write_tables`)
//! # Ok::<(), vdyn_study::StudyError>(())
//! ```

use std::io;
use std::path::{Path, PathBuf};

use crate::atomic;
use crate::error::StudyError;
use crate::holder::Holder;
use crate::lock::{ConfigLock, DirLock, SHARDS_DIR};
use crate::shard::Shard;

/// Name of the configuration file in a study directory.
pub const STUDY_FILE: &str = "study.json";
/// Name of the journal in a study directory.
pub const JOURNAL_FILE: &str = "scenarios.jsonl";

/// An open study directory, held by this run until dropped: exclusively, or shared with the
/// other shards of a sharded run.
#[derive(Debug)]
pub struct StudyDir {
    path: PathBuf,
    lock: DirLock,
    leftovers: usize,
    shard: Option<Shard>,
}

impl StudyDir {
    /// Create `path` if needed and take its lock. Fails with [`StudyError::Busy`] (naming the
    /// holder) while another run holds it, and with [`StudyError::NotADirectory`] when `path`
    /// is an existing file. Temporary files of a writer that was killed are removed.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, StudyError> {
        let path = path.as_ref();
        create(path)?;
        let lock = DirLock::acquire(path)?;
        let leftovers = atomic::remove_leftovers(path).map_err(|e| StudyError::io(path, e))?;
        Ok(StudyDir {
            path: path.to_path_buf(),
            lock,
            leftovers,
            shard: None,
        })
    }

    /// Create `path` if needed and take it for shard `shard`, alongside the other shards.
    /// Fails with [`StudyError::Busy`] while a whole run holds it or the same shard runs.
    /// (Temporary files are left alone: another shard may be writing.)
    pub fn open_shard(path: impl AsRef<Path>, shard: Shard) -> Result<Self, StudyError> {
        let path = path.as_ref();
        create(path)?;
        let lock = DirLock::acquire_shard(path, shard)?;
        Ok(StudyDir {
            path: path.to_path_buf(),
            lock,
            leftovers: 0,
            shard: Some(shard),
        })
    }

    /// The shard this run computes, when it is one.
    pub fn shard(&self) -> Option<Shard> {
        self.shard
    }

    /// The journal this run appends to: `scenarios.jsonl`, or its shard's.
    pub fn journal_path(&self) -> PathBuf {
        match self.shard {
            Some(s) => self
                .path
                .join(SHARDS_DIR)
                .join(format!("{}.jsonl", s.stem())),
            None => self.file(JOURNAL_FILE),
        }
    }

    /// Every journal in the directory: `scenarios.jsonl` (listed even when missing), then
    /// the shards' journals in the order of their names.
    pub fn journals(&self) -> Result<Vec<PathBuf>, StudyError> {
        let mut shards = Vec::new();
        let folder = self.path.join(SHARDS_DIR);
        match std::fs::read_dir(&folder) {
            Ok(entries) => {
                for e in entries {
                    let p = e.map_err(|e| StudyError::io(&folder, e))?.path();
                    if p.extension().is_some_and(|x| x == "jsonl") {
                        shards.push(p);
                    }
                }
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err(StudyError::io(&folder, e)),
        }
        shards.sort();
        let mut all = vec![self.file(JOURNAL_FILE)];
        all.extend(shards);
        Ok(all)
    }

    /// Remove every journal (a study started over).
    pub fn remove_journals(&self) -> Result<(), StudyError> {
        for path in self.journals()? {
            match std::fs::remove_file(&path) {
                Ok(()) => {}
                Err(e) if e.kind() == io::ErrorKind::NotFound => {}
                Err(e) => return Err(StudyError::io(path, e)),
            }
        }
        atomic::sync_dir(&self.path).map_err(|e| StudyError::io(&self.path, e))
    }

    /// Wait for the short lock under which `study.json` is compared or written.
    pub fn config_lock(&self) -> Result<ConfigLock, StudyError> {
        ConfigLock::acquire(&self.path)
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The path of file `name` in the directory.
    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// The previous holder of the lock when it ended without releasing it (a killed run).
    pub fn took_over(&self) -> Option<&Holder> {
        self.lock.took_over()
    }

    /// Temporary files of an interrupted writer that opening the directory removed.
    pub fn leftovers_removed(&self) -> usize {
        self.leftovers
    }

    /// Replace file `name` with `bytes`, atomically; returns its path.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<PathBuf, StudyError> {
        let path = self.file(name);
        atomic::write(&path, bytes).map_err(|source| StudyError::Write {
            path: path.clone(),
            source,
        })?;
        Ok(path)
    }

    /// Replace file `name` with what `fill` writes at the temporary path it is given,
    /// atomically (for writers that want a path, such as plotting back ends); returns its
    /// path.
    pub fn write_with(
        &self,
        name: &str,
        fill: impl FnOnce(&Path) -> io::Result<()>,
    ) -> Result<PathBuf, StudyError> {
        let path = self.file(name);
        atomic::write_with(&path, fill).map_err(|source| StudyError::Write {
            path: path.clone(),
            source,
        })?;
        Ok(path)
    }

    /// Remove file `name` if it exists.
    pub fn remove(&self, name: &str) -> Result<(), StudyError> {
        let path = self.file(name);
        match std::fs::remove_file(&path) {
            Ok(()) => atomic::sync_dir(&self.path).map_err(|e| StudyError::io(&self.path, e)),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
            Err(e) => Err(StudyError::io(path, e)),
        }
    }
}

/// Create directory `path` if needed; refuse an existing file.
fn create(path: &Path) -> Result<(), StudyError> {
    if path.exists() && !path.is_dir() {
        return Err(StudyError::NotADirectory {
            path: path.to_path_buf(),
        });
    }
    std::fs::create_dir_all(path).map_err(|e| StudyError::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opening_removes_a_killed_writer_s_temporary_files_and_refuses_a_file() {
        let base = std::env::temp_dir().join(format!("vdyn-dir-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        let d = base.join("s");
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("dlc.csv"), "kept").unwrap();
        std::fs::write(atomic::temp_path(&d.join("dlc.csv")), "half").unwrap();
        let dir = StudyDir::open(&d).unwrap();
        assert_eq!(dir.leftovers_removed(), 1);
        assert_eq!(std::fs::read_to_string(d.join("dlc.csv")).unwrap(), "kept");
        drop(dir);
        let file = base.join("f");
        std::fs::write(&file, "").unwrap();
        let err = StudyDir::open(&file).unwrap_err();
        assert!(matches!(err, StudyError::NotADirectory { .. }), "{err}");
        let _ = std::fs::remove_dir_all(&base);
    }
}
