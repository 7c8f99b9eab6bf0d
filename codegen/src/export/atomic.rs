//! Atomic file writes: the bytes go to a temporary file in the destination's directory, are
//! flushed to disk, then renamed over the destination. A reader (or an interrupted export)
//! sees the old file or the whole new one, never a part.

use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The temporary sibling of `dest` this process writes first (`.NAME.tmp-PID`).
pub fn temp_path(dest: &Path) -> PathBuf {
    let name = dest
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    dest.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Write `bytes` to `dest` atomically. On failure nothing is left behind but the old `dest`.
pub fn write(dest: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = temp_path(dest);
    let result = (|| {
        let mut f = File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        fs::rename(&tmp, dest)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_whole_files_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("vdyn-atomic-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let dest = dir.join("a.txt");
        write(&dest, b"first").unwrap();
        write(&dest, b"second").unwrap();
        assert_eq!(fs::read(&dest).unwrap(), b"second");
        assert!(!temp_path(&dest).exists());
        // A destination in a missing directory fails without leaving anything.
        let bad = dir.join("missing/b.txt");
        assert!(write(&bad, b"x").is_err());
        assert!(!temp_path(&bad).exists());
        fs::remove_dir_all(&dir).unwrap();
    }
}
