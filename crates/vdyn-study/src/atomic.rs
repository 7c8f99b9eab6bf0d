//! Atomic file replacement: a file is either its previous version or its new one, whole,
//! never a mixture or a truncated copy — also when the disk fills up or the process dies.
//!
//! The new content goes to a temporary file in the same directory (so the rename never
//! crosses file systems), is flushed to the disk (`fsync`), renamed over the target
//! (atomic on POSIX file systems), and the directory is flushed so that the rename itself
//! survives a power loss. On any failure the temporary file is removed and the target is
//! untouched.

use std::fs::File;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Prefix of the temporary files (`.tmp.<pid>.<name>`: the name's extension is kept, so
/// writers that pick a format by extension, such as a PNG encoder, still work).
pub const TEMP_PREFIX: &str = ".tmp.";

/// The temporary path used while replacing `path`.
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "file".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!("{TEMP_PREFIX}{}.{name}", std::process::id()))
}

/// Replace `path` with `bytes`, atomically.
pub fn write(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_with(path, |tmp| {
        let mut f = File::create(tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })
}

/// Replace `path` with the file that `fill` writes at the temporary path it is given,
/// atomically. `fill` may write the file any way it likes; it is flushed to the disk here.
pub fn write_with(path: &Path, fill: impl FnOnce(&Path) -> io::Result<()>) -> io::Result<()> {
    let tmp = temp_path(path);
    let result = fill(&tmp)
        .and_then(|()| File::open(&tmp)?.sync_all())
        .and_then(|()| std::fs::rename(&tmp, path));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    sync_dir(path.parent().unwrap_or(Path::new(".")))
}

/// Flush a directory's entries (the renames in it) to the disk.
pub fn sync_dir(dir: &Path) -> io::Result<()> {
    #[cfg(unix)]
    {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        File::open(dir)?.sync_all()
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        Ok(())
    }
}

/// Remove temporary files left in `dir` by a writer that was killed mid-write.
pub fn remove_leftovers(dir: &Path) -> io::Result<usize> {
    let mut removed = 0;
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        if entry.file_name().to_string_lossy().starts_with(TEMP_PREFIX) {
            std::fs::remove_file(entry.path())?;
            removed += 1;
        }
    }
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_fill_leaves_the_previous_file_and_no_temporary() {
        let dir = std::env::temp_dir().join(format!("vdyn-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("table.csv");
        write(&f, b"good\n").unwrap();
        let err = write_with(&f, |tmp| {
            std::fs::write(tmp, b"half")?;
            Err(io::Error::other("disk full"))
        })
        .unwrap_err();
        assert_eq!(err.to_string(), "disk full");
        assert_eq!(std::fs::read(&f).unwrap(), b"good\n");
        assert!(!temp_path(&f).exists());
        write(&f, b"new\n").unwrap();
        assert_eq!(std::fs::read(&f).unwrap(), b"new\n");
        std::fs::write(temp_path(&f), b"left by a kill").unwrap();
        assert_eq!(remove_leftovers(&dir).unwrap(), 1);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
