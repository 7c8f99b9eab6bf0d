//! The exclusive lock of a study directory: one run at a time, a refused second run names
//! the holder.
//!
//! The lock is the operating system's advisory lock on `DIR/.lock` (`File::try_lock`:
//! `flock` on Unix, `LockFileEx` on Windows). The kernel releases it when the holding
//! process ends in any way (exit, crash, `kill -9`), so a dead holder never blocks a
//! later run, and taking over its lock is race-free. The file itself holds a description
//! of the holder (pid, host, start time) for the message of a refused run; a clean release
//! replaces it by the word `released`, so a description found by the next holder is the
//! trace of a run that ended without releasing (killed), which the new holder reports and
//! replaces. The file is rewritten in place and never emptied, so taking the lock of an
//! existing study needs no new disk space (a full disk then fails on the tables, which keep
//! their previous version, not on the lock).

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::Path;
use std::time::Duration;

use crate::error::StudyError;
use crate::holder::Holder;

/// Name of the lock file in a study directory.
pub const LOCK_FILE: &str = ".lock";

/// The held lock of one study directory; released (and its description emptied) on drop.
#[derive(Debug)]
pub struct DirLock {
    file: File,
    stale: Option<Holder>,
}

impl DirLock {
    /// Take the lock of directory `dir` (which must exist), or fail with
    /// [`StudyError::Busy`] naming the holder.
    pub fn acquire(dir: &Path) -> Result<Self, StudyError> {
        let path = dir.join(LOCK_FILE);
        let io = |e| StudyError::io(&path, e);
        let mut file = OpenOptions::new()
            .create(true)
            .truncate(false)
            .read(true)
            .write(true)
            .open(&path)
            .map_err(io)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                return Err(StudyError::Busy {
                    dir: dir.to_path_buf(),
                    holder: read_holder_patiently(&path),
                })
            }
            Err(TryLockError::Error(e)) => return Err(io(e)),
        }
        let stale = read_holder(&mut file);
        let me = serde_json::to_string(&Holder::this_process())
            .map_err(|e| io(std::io::Error::other(e)))?;
        rewrite(&mut file, me.as_bytes()).map_err(io)?;
        Ok(DirLock { file, stale })
    }

    /// The previous holder when it ended without releasing the lock (a killed run), whose
    /// lock this one took over.
    pub fn took_over(&self) -> Option<&Holder> {
        self.stale.as_ref()
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        // The next holder sees a clean release. The lock itself goes with the file.
        let _ = rewrite(&mut self.file, RELEASED.as_bytes());
        let _ = self.file.unlock();
    }
}

/// The content of the lock file after a clean release.
const RELEASED: &str = "released";

/// Replace the content of `file` with `text` in place (written from the start, then cut to
/// its length). Not flushed to the disk: the lock is the kernel's, and the description only
/// informs a refused run, which reads it from the same kernel.
fn rewrite(file: &mut File, text: &[u8]) -> std::io::Result<()> {
    file.seek(SeekFrom::Start(0))?;
    file.write_all(text)?;
    file.set_len(text.len() as u64)
}

/// The description in an open lock file, if it holds one.
fn read_holder(file: &mut File) -> Option<Holder> {
    let mut text = String::new();
    file.seek(SeekFrom::Start(0)).ok()?;
    file.read_to_string(&mut text).ok()?;
    serde_json::from_str(text.trim()).ok()
}

/// The holder's description, waiting briefly for a holder that has just taken the lock
/// and not yet written it.
fn read_holder_patiently(path: &Path) -> Option<Holder> {
    for _ in 0..20 {
        if let Some(h) = File::open(path).ok().as_mut().and_then(read_holder) {
            return Some(h);
        }
        std::thread::sleep(Duration::from_millis(25));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_is_refused_naming_the_holder_and_a_released_one_is_clean() {
        let dir = std::env::temp_dir().join(format!("vdyn-lock-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let first = DirLock::acquire(&dir).unwrap();
        assert_eq!(first.took_over(), None);
        let err = DirLock::acquire(&dir).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains(&format!("pid {}", std::process::id())) && msg.contains("UTC"),
            "{msg}"
        );
        drop(first);
        let again = DirLock::acquire(&dir).unwrap();
        assert_eq!(again.took_over(), None, "a clean release leaves no trace");
        drop(again);
        // A holder that ended without releasing (the description left behind).
        let ghost = Holder {
            pid: 999_999_999,
            host: "elsewhere".into(),
            started_unix_s: 0,
        };
        std::fs::write(dir.join(LOCK_FILE), serde_json::to_string(&ghost).unwrap()).unwrap();
        let taken = DirLock::acquire(&dir).unwrap();
        assert_eq!(taken.took_over(), Some(&ghost));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
