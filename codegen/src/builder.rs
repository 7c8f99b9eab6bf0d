//! The `build.rs` front: compile spec files into `OUT_DIR`, one module file each.
//!
//! ```no_run
//! // build.rs, in `fn main`:
//! if let Err(e) = vdyn_codegen::Builder::new().spec("specs/quarter_car.toml").compile() {
//!     eprint!("{e}"); // the located diagnostics, as vdyn-gen prints them
//!     std::process::exit(1);
//! }
//! // src/lib.rs
//! // pub mod quarter_car { include!(concat!(env!("OUT_DIR"), "/quarter_car.rs")); }
//! ```
//! Each spec and every file it includes is reported with `cargo:rerun-if-changed`. A spec may
//! include files in its own directory or below; [`Builder::allow_includes_outside_spec_dir`]
//! lifts that. A [`BuildError`] displays (and debug-prints, so `.unwrap()` and
//! `main() -> Result` show the same) every spec's located diagnostics exactly as `vdyn-gen`
//! prints them.

use std::fmt;
use std::path::{Path, PathBuf};

use vdyn_spec::LoadOptions;

use crate::{generate, Generated};

/// Compiles a set of spec files.
#[derive(Default)]
pub struct Builder {
    specs: Vec<PathBuf>,
    out_dir: Option<PathBuf>,
    load: LoadOptions,
}

/// Why a build failed: every spec's report, rendered as `vdyn-gen` renders it.
pub struct BuildError(pub String);

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// The same text as [`fmt::Display`], not an escaped string: `unwrap()` on a failed build
/// shows the located diagnostics.
impl fmt::Debug for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BuildError {}

impl Builder {
    /// A builder with no specs.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a spec file.
    pub fn spec(mut self, path: impl AsRef<Path>) -> Self {
        self.specs.push(path.as_ref().to_path_buf());
        self
    }

    /// Add every `*.toml` directly in a directory (sorted by name).
    pub fn spec_dir(mut self, dir: impl AsRef<Path>) -> std::io::Result<Self> {
        let mut found: Vec<PathBuf> = std::fs::read_dir(dir.as_ref())?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        found.sort();
        println!("cargo:rerun-if-changed={}", dir.as_ref().display());
        self.specs.extend(found);
        Ok(self)
    }

    /// Let specs include files outside their own directory tree (refused by default, so that
    /// a spec cannot make the build read arbitrary files).
    pub fn allow_includes_outside_spec_dir(mut self) -> Self {
        self.load.includes_outside_spec_dir = true;
        self
    }

    /// Where to write (default: `$OUT_DIR`).
    pub fn out_dir(mut self, dir: impl AsRef<Path>) -> Self {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }

    /// Generate every spec; write `<name>.rs` per model. Returns the generated models.
    pub fn compile(self) -> Result<Vec<Generated>, BuildError> {
        let out = match self.out_dir {
            Some(d) => d,
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or_else(|| BuildError("OUT_DIR is not set (not in a build script?)".into()))?,
        };
        let mut done = Vec::new();
        let mut errors = String::new();
        for spec in &self.specs {
            println!("cargo:rerun-if-changed={}", spec.display());
            match vdyn_spec::load_with(spec, &self.load).and_then(|s| generate(&s)) {
                Ok(g) => {
                    for s in &g.sources {
                        println!("cargo:rerun-if-changed={}", s.display());
                    }
                    let path = out.join(format!("{}.rs", g.name));
                    if let Err(e) = crate::export::atomic::write(&path, g.items_source().as_bytes())
                    {
                        errors.push_str(&format!("cannot write {}: {e}\n", path.display()));
                    }
                    done.push(g);
                }
                Err(report) => errors.push_str(&report.to_string()),
            }
        }
        if errors.is_empty() {
            Ok(done)
        } else {
            Err(BuildError(errors))
        }
    }
}
