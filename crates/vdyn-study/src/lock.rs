//! The lock of a study directory: one run at a time, or the concurrent shards of one
//! cluster run; a refused run names the holder.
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
//!
//! Shards ([`crate::Shard`], `vdyn study --shard K/N`) share the directory: each takes the
//! lock of `DIR/.lock` *shared* (`File::try_lock_shared`), so any number of shards run at
//! once while a whole run (which takes it exclusively) is refused, and a whole run in
//! progress refuses every shard. Each shard also takes the exclusive lock of its own
//! `DIR/shards/K-of-N.lock`, which holds its description: a second copy of the same shard is
//! refused, naming the first. A whole run refused by running shards names one of them
//! (found by the shard lock files it cannot take). That every shard works on the same
//! configuration is checked under a third, short lock ([`ConfigLock`]): the first shard
//! writes `study.json`, the others must match it.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::Path;
use std::time::Duration;

use crate::error::StudyError;
use crate::holder::Holder;
use crate::shard::Shard;

/// Name of the lock file in a study directory.
pub const LOCK_FILE: &str = ".lock";
/// Name of the folder of the shards' journals and locks in a study directory.
pub const SHARDS_DIR: &str = "shards";
/// Name of the lock file held while a run compares or writes `study.json`.
const CONFIG_LOCK_FILE: &str = ".config.lock";

/// The held lock of one study directory; released (and its description emptied) on drop.
#[derive(Debug)]
pub struct DirLock {
    /// `DIR/.lock`: exclusive for a whole run, shared by shards.
    file: File,
    /// A shard's own `DIR/shards/K-of-N.lock` (exclusive; holds its description).
    shard: Option<File>,
    stale: Option<Holder>,
}

impl DirLock {
    /// Take the lock of directory `dir` (which must exist), or fail with
    /// [`StudyError::Busy`] naming the holder.
    pub fn acquire(dir: &Path) -> Result<Self, StudyError> {
        let path = dir.join(LOCK_FILE);
        let io = |e| StudyError::io(&path, e);
        let mut file = open_lock_file(&path)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                return Err(StudyError::Busy {
                    dir: dir.to_path_buf(),
                    holder: running_shard(dir).or_else(|| read_holder_patiently(&path)),
                })
            }
            Err(TryLockError::Error(e)) => return Err(io(e)),
        }
        let stale = read_holder(&mut file);
        describe(&mut file, &Holder::this_process()).map_err(io)?;
        Ok(DirLock {
            file,
            shard: None,
            stale,
        })
    }

    /// Take the lock of directory `dir` (which must exist) for shard `shard`: `DIR/.lock`
    /// shared with the other shards, `DIR/shards/K-of-N.lock` exclusively. Fails with
    /// [`StudyError::Busy`] while a whole run holds the directory or the same shard runs.
    pub fn acquire_shard(dir: &Path, shard: Shard) -> Result<Self, StudyError> {
        let path = dir.join(LOCK_FILE);
        let file = open_lock_file(&path)?;
        refused_if_busy(dir, &path, file.try_lock_shared())?;
        let shards = dir.join(SHARDS_DIR);
        std::fs::create_dir_all(&shards).map_err(|e| StudyError::io(&shards, e))?;
        let own_path = shards.join(format!("{}.lock", shard.stem()));
        let mut own = open_lock_file(&own_path)?;
        refused_if_busy(dir, &own_path, own.try_lock())?;
        let stale = read_holder(&mut own);
        let me = Holder {
            shard: Some(shard.to_string()),
            ..Holder::this_process()
        };
        describe(&mut own, &me).map_err(|e| StudyError::io(&own_path, e))?;
        Ok(DirLock {
            file,
            shard: Some(own),
            stale,
        })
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
        match &mut self.shard {
            Some(own) => {
                let _ = rewrite(own, RELEASED.as_bytes());
                let _ = own.unlock();
            }
            None => {
                let _ = rewrite(&mut self.file, RELEASED.as_bytes());
            }
        }
        let _ = self.file.unlock();
    }
}

/// The short lock under which a run compares its configuration with `study.json` or
/// writes it, so that two shards starting at once cannot both write theirs. Released on
/// drop.
#[derive(Debug)]
pub struct ConfigLock(File);

impl ConfigLock {
    /// Wait for the configuration lock of directory `dir` and take it.
    pub fn acquire(dir: &Path) -> Result<Self, StudyError> {
        let path = dir.join(CONFIG_LOCK_FILE);
        let file = open_lock_file(&path)?;
        file.lock().map_err(|e| StudyError::io(&path, e))?;
        Ok(ConfigLock(file))
    }
}

impl Drop for ConfigLock {
    fn drop(&mut self) {
        let _ = self.0.unlock();
    }
}

/// The outcome of trying the lock file at `path` of directory `dir`: busy is
/// [`StudyError::Busy`] naming the holder the file describes.
fn refused_if_busy(
    dir: &Path,
    path: &Path,
    tried: Result<(), TryLockError>,
) -> Result<(), StudyError> {
    match tried {
        Ok(()) => Ok(()),
        Err(TryLockError::WouldBlock) => Err(StudyError::Busy {
            dir: dir.to_path_buf(),
            holder: read_holder_patiently(path),
        }),
        Err(TryLockError::Error(e)) => Err(StudyError::io(path, e)),
    }
}

/// Open (create) the lock file at `path` for reading and writing, keeping its content.
fn open_lock_file(path: &Path) -> Result<File, StudyError> {
    OpenOptions::new()
        .create(true)
        .truncate(false)
        .read(true)
        .write(true)
        .open(path)
        .map_err(|e| StudyError::io(path, e))
}

/// Write the description of holder `h` into its lock file.
fn describe(file: &mut File, h: &Holder) -> std::io::Result<()> {
    let me = serde_json::to_string(h).map_err(std::io::Error::other)?;
    rewrite(file, me.as_bytes())
}

/// A shard running in directory `dir`: the holder of a shard lock file that cannot be
/// taken. (Probing takes each free one for an instant; a shard starting in that instant is
/// refused as busy and can simply be started again.)
fn running_shard(dir: &Path) -> Option<Holder> {
    let entries = std::fs::read_dir(dir.join(SHARDS_DIR)).ok()?;
    for e in entries.flatten() {
        let path = e.path();
        if path.extension().is_none_or(|x| x != "lock") {
            continue;
        }
        let Ok(file) = OpenOptions::new().read(true).write(true).open(&path) else {
            continue;
        };
        match file.try_lock_shared() {
            Ok(()) => {
                let _ = file.unlock();
            }
            Err(TryLockError::WouldBlock) => return read_holder_patiently(&path),
            Err(TryLockError::Error(_)) => {}
        }
    }
    None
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
            shard: None,
        };
        std::fs::write(dir.join(LOCK_FILE), serde_json::to_string(&ghost).unwrap()).unwrap();
        let taken = DirLock::acquire(&dir).unwrap();
        assert_eq!(taken.took_over(), Some(&ghost));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn shards_share_the_directory_but_not_themselves_or_a_whole_run() {
        let dir = std::env::temp_dir().join(format!("vdyn-lock-shards-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let one = DirLock::acquire_shard(&dir, Shard::new(1, 2).unwrap()).unwrap();
        let two = DirLock::acquire_shard(&dir, Shard::new(2, 2).unwrap()).unwrap();
        // The same shard again is refused, naming the first copy.
        let again = DirLock::acquire_shard(&dir, Shard::new(2, 2).unwrap()).unwrap_err();
        assert!(again.to_string().contains("shard 2/2"), "{again}");
        // A whole run is refused while shards run, naming one of them.
        let whole = DirLock::acquire(&dir).unwrap_err().to_string();
        assert!(whole.contains("computing shard"), "{whole}");
        drop((one, two));
        // With the shards gone, a whole run takes the directory and refuses any shard.
        let held = DirLock::acquire(&dir).unwrap();
        assert_eq!(
            held.took_over(),
            None,
            "shards leave no trace in the directory's lock"
        );
        let refused = DirLock::acquire_shard(&dir, Shard::new(1, 2).unwrap()).unwrap_err();
        assert!(
            matches!(refused, StudyError::Busy { holder: Some(ref h), .. } if h.shard.is_none()),
            "{refused}"
        );
        drop(held);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
