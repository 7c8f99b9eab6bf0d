//! The FMU's shared libraries: the generated C compiled, for each platform, in a scratch
//! directory that is removed afterwards: `linux64` (or `darwin64`) with the system C
//! compiler, `win64` cross-compiled with MinGW-w64 when it is installed.

use std::io::ErrorKind;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::backend::c::EXACT_FLAGS;
use crate::export::ExportError;

/// How to compile.
#[derive(Clone, Debug)]
pub struct Options {
    /// The C compiler command for this platform's binary.
    pub compiler: String,
    /// The MinGW-w64 cross compiler for the `win64` binary; `None`: no `win64` binary.
    pub win64_compiler: Option<String>,
}

/// The MinGW-w64 cross compiler Debian's `gcc-mingw-w64-x86-64` package installs.
pub const MINGW: &str = "x86_64-w64-mingw32-gcc";

impl Options {
    /// `$CC`, else `cc`; for `win64`, `$VDYN_WIN64_CC` (empty: none), else [`MINGW`].
    pub fn from_env() -> Self {
        let win64_compiler = match std::env::var("VDYN_WIN64_CC") {
            Ok(cc) if cc.trim().is_empty() => None,
            Ok(cc) => Some(cc),
            Err(_) => Some(MINGW.into()),
        };
        Options {
            compiler: std::env::var("CC")
                .ok()
                .filter(|s| !s.trim().is_empty())
                .unwrap_or_else(|| "cc".into()),
            win64_compiler,
        }
    }
}

/// A platform an FMU holds a binary for.
#[derive(Clone, Debug)]
pub struct Platform {
    /// The FMI 2.0 platform directory (`linux64`, `darwin64`, `win64`).
    pub dir: &'static str,
    /// The library's file extension.
    pub extension: &'static str,
    /// The compiler command.
    pub compiler: String,
    /// Flags besides [`EXACT_FLAGS`], before the sources.
    flags: &'static [&'static str],
    /// Flags after the sources (libraries).
    libs: &'static [&'static str],
}

impl Platform {
    /// This machine's platform, compiled with `opts.compiler`, or why no FMU binary can be
    /// built here.
    pub fn native(opts: &Options) -> Result<Platform, ExportError> {
        let (dir, extension) = match (std::env::consts::OS, cfg!(target_pointer_width = "64")) {
            ("linux", true) => ("linux64", "so"),
            ("macos", true) => ("darwin64", "dylib"),
            (os, _) => {
                return Err(ExportError::Model(format!(
                    "FMU binaries are built on 64-bit Linux and macOS only, not on {os}"
                )))
            }
        };
        Ok(Platform {
            dir,
            extension,
            compiler: opts.compiler.clone(),
            // See `GLIBC_COMPAT` (the FMU module): loadable on glibc before 2.29.
            flags: &["-std=c99", "-fPIC", "-shared", "-DVDYN_OLD_GLIBC"],
            libs: &["-lm"],
        })
    }

    /// 64-bit Windows, cross-compiled by `compiler` (MinGW-w64): a DLL that needs only the
    /// system's C runtime (`msvcrt.dll`; libgcc linked in), without a link timestamp and at
    /// the default image base (not one hashed from the scratch directory's name), so the
    /// same model gives the same bytes.
    pub fn win64(compiler: &str) -> Platform {
        Platform {
            dir: "win64",
            extension: "dll",
            compiler: compiler.into(),
            flags: &[
                "-std=c99",
                "-shared",
                "-static-libgcc",
                "-Wl,--no-insert-timestamp",
                "-Wl,--disable-auto-image-base",
            ],
            libs: &["-lm"],
        }
    }
}

/// A fresh scratch directory, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new() -> Result<Self, ExportError> {
        static COUNT: AtomicUsize = AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!(
            "vdyn-fmu-{}-{}",
            std::process::id(),
            COUNT.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).map_err(|e| ExportError::io(&dir, e))?;
        Ok(Scratch(dir))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Write `files` into a scratch directory, compile `sources` of them into the shared
/// library `NAME.EXT` of `platform`, and return its bytes.
pub fn shared_library(
    platform: &Platform,
    name: &str,
    files: &[(String, &str)],
    sources: &[String],
) -> Result<Vec<u8>, ExportError> {
    let scratch = Scratch::new()?;
    for (file, text) in files {
        let p = scratch.0.join(file);
        std::fs::write(&p, text).map_err(|e| ExportError::io(&p, e))?;
    }
    let lib = scratch.0.join(format!("{name}.{}", platform.extension));
    compile(platform, &scratch.0, sources, &lib)?;
    std::fs::read(&lib).map_err(|e| ExportError::io(&lib, e))
}

fn compile(p: &Platform, dir: &Path, sources: &[String], lib: &Path) -> Result<(), ExportError> {
    let failed = |message: String| ExportError::Compiler {
        compiler: p.compiler.clone(),
        message,
    };
    let out = Command::new(&p.compiler)
        .current_dir(dir)
        .args(p.flags)
        .args(EXACT_FLAGS)
        .args(sources)
        .arg("-o")
        .arg(lib)
        .args(p.libs)
        .output()
        .map_err(|e| match e.kind() {
            ErrorKind::NotFound => failed(format!(
                "not found; the FMU's {} binary needs it: install it (for linux64 e.g. the \
                 `gcc` package, for win64 Debian's `gcc-mingw-w64-x86-64`) or name another \
                 in $CC (linux64) or $VDYN_WIN64_CC (win64; empty for none)",
                p.dir
            )),
            _ => failed(format!("cannot run: {e}")),
        })?;
    if !out.status.success() {
        return Err(failed(format!(
            "failed ({}):\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        )));
    }
    Ok(())
}

/// True when `compiler` can be run (`--version` succeeds).
pub fn available(compiler: &str) -> bool {
    Command::new(compiler)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}
