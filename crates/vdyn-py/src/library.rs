//! The shipped specs on disk for the JIT's parts library: the files embedded at build time
//! (`build.rs`) written once to a directory named by their content, so an installed package
//! resolves `include`s and `[[use]] part = "parts/..."` without the source tree.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

include!(concat!(env!("OUT_DIR"), "/specs.rs"));

/// FNV-1a (64 bit) of every embedded path and text: the library directory's name.
fn content_hash() -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for (name, text) in SPECS {
        for b in name.bytes().chain([0]).chain(text.bytes()).chain([0]) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

/// Where the library is written: `$VDYN_SPECS_DIR`, else `$XDG_CACHE_HOME/vdyn` or
/// `~/.cache/vdyn`, else the system's temporary directory; one subdirectory per content.
fn base() -> PathBuf {
    if let Some(dir) = std::env::var_os("VDYN_SPECS_DIR") {
        return PathBuf::from(dir);
    }
    let cache = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")));
    cache.map_or_else(std::env::temp_dir, |c| c.join("vdyn"))
}

/// Write `text` to `path` unless it already holds it (through a temporary file and a
/// rename, so a concurrent reader sees the old file or the new one).
fn ensure(path: &Path, text: &str) -> std::io::Result<()> {
    if std::fs::read_to_string(path).is_ok_and(|t| t == text) {
        return Ok(());
    }
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let tmp = path.with_extension(format!("toml.tmp-{}", std::process::id()));
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, path)
}

fn write_library() -> Result<PathBuf, String> {
    let dir = base().join(format!("specs-{}", content_hash()));
    for (name, text) in SPECS {
        let path = dir.join(name);
        ensure(&path, text).map_err(|e| {
            format!(
                "cannot write the shipped spec {} (set VDYN_SPECS_DIR to a writable directory): {e}",
                path.display()
            )
        })?;
    }
    Ok(dir)
}

/// The directory of the shipped specs (written on first use, checked file by file).
pub fn dir() -> Result<&'static Path, String> {
    static DIR: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    DIR.get_or_init(write_library)
        .as_ref()
        .map(PathBuf::as_path)
        .map_err(Clone::clone)
}

/// How spec files are read: includes and parts beside the file, then in the library (as
/// `vdyn --spec` reads them).
pub fn load_options() -> Result<vdyn_spec::LoadOptions, String> {
    Ok(vdyn_spec::LoadOptions {
        library: Some(dir()?.to_path_buf()),
        ..Default::default()
    })
}
