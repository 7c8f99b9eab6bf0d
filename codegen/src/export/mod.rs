//! Exports to disk: the C files and the FMU of a spec, written atomically, nothing written
//! when the spec fails to generate.

pub mod atomic;
pub mod fmu;

use std::fmt;
use std::path::{Path, PathBuf};

use vdyn_spec::Report;

use crate::backend::c::{CSource, C};
use crate::backend::Backend;
use crate::kernel::KernelDesc;

/// Why an export failed. `Spec` displays the spec's located diagnostics (each line starting
/// `error:`); the others display one message without that prefix.
#[derive(Debug)]
pub enum ExportError {
    /// The spec does not generate: its located errors.
    Spec(Report),
    /// A file could not be written or read.
    Io {
        /// The file.
        path: PathBuf,
        /// The system error.
        source: std::io::Error,
    },
    /// The C compiler is missing or rejected the generated code.
    Compiler {
        /// The compiler command.
        compiler: String,
        /// What went wrong (its output, or why it could not run).
        message: String,
    },
    /// The model cannot be packaged as asked (the message says why).
    Model(String),
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExportError::Spec(r) => write!(f, "{r}"),
            ExportError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            ExportError::Compiler { compiler, message } => {
                write!(f, "C compiler `{compiler}`: {message}")
            }
            ExportError::Model(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for ExportError {}

impl ExportError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        ExportError::Io {
            path: path.into(),
            source,
        }
    }
}

/// Load and describe a spec, or its located errors.
pub fn describe(spec: &Path) -> Result<KernelDesc, ExportError> {
    crate::describe_file(spec).map_err(ExportError::Spec)
}

/// The C files of a model.
pub fn c_source(d: &KernelDesc) -> CSource {
    C.emit(d)
}

/// Write `NAME.h` and `NAME.c` into `dir` (created if missing), each atomically. Returns
/// the paths written.
pub fn write_c(d: &KernelDesc, dir: &Path) -> Result<Vec<PathBuf>, ExportError> {
    let src = c_source(d);
    std::fs::create_dir_all(dir).map_err(|e| ExportError::io(dir, e))?;
    let mut written = Vec::new();
    for (file, text) in [
        (src.header_file(), &src.header),
        (src.source_file(), &src.source),
    ] {
        let path = dir.join(file);
        atomic::write(&path, text.as_bytes()).map_err(|e| ExportError::io(&path, e))?;
        written.push(path);
    }
    Ok(written)
}
