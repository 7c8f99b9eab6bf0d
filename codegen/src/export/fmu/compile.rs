//! The FMU's shared library: the generated C compiled with the system C compiler in a
//! scratch directory that is removed afterwards.

use std::io::ErrorKind;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::backend::c::EXACT_FLAGS;
use crate::export::ExportError;

/// How to compile.
#[derive(Clone, Debug)]
pub struct Options {
    /// The C compiler command.
    pub compiler: String,
}

impl Options {
    /// `$CC`, else `cc`.
    pub fn from_env() -> Self {
        Options {
            compiler: std::env::var("CC")
                .ok()
                .filter(|s| !s.trim().is_empty())
                .unwrap_or_else(|| "cc".into()),
        }
    }
}

/// Where an FMU keeps this platform's binary.
pub struct Platform {
    /// The FMI 2.0 platform directory (`linux64`, `darwin64`).
    pub dir: &'static str,
    /// The library's file extension.
    pub extension: &'static str,
}

/// This platform, or why no FMU binary can be built here.
pub fn platform() -> Result<Platform, ExportError> {
    match (std::env::consts::OS, cfg!(target_pointer_width = "64")) {
        ("linux", true) => Ok(Platform {
            dir: "linux64",
            extension: "so",
        }),
        ("macos", true) => Ok(Platform {
            dir: "darwin64",
            extension: "dylib",
        }),
        (os, _) => Err(ExportError::Model(format!(
            "FMU binaries are built on 64-bit Linux and macOS only, not on {os}"
        ))),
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
/// library `NAME.so`, and return its bytes.
pub fn shared_library(
    opts: &Options,
    name: &str,
    files: &[(String, &str)],
    sources: &[String],
) -> Result<Vec<u8>, ExportError> {
    let scratch = Scratch::new()?;
    for (file, text) in files {
        let p = scratch.0.join(file);
        std::fs::write(&p, text).map_err(|e| ExportError::io(&p, e))?;
    }
    let lib = scratch.0.join(format!("{name}.so"));
    compile(opts, &scratch.0, sources, &lib)?;
    std::fs::read(&lib).map_err(|e| ExportError::io(&lib, e))
}

fn compile(opts: &Options, dir: &Path, sources: &[String], lib: &Path) -> Result<(), ExportError> {
    let failed = |message: String| ExportError::Compiler {
        compiler: opts.compiler.clone(),
        message,
    };
    let out = Command::new(&opts.compiler)
        .current_dir(dir)
        .args(["-std=c99", "-fPIC", "-shared"])
        .args(EXACT_FLAGS)
        .args(sources)
        .arg("-o")
        .arg(lib)
        .arg("-lm")
        .output()
        .map_err(|e| match e.kind() {
            ErrorKind::NotFound => failed(
                "not found; an FMU needs a C compiler for its binary: install one (e.g. the \
                 `gcc` package) or name it in $CC"
                    .into(),
            ),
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
