//! The models a command can name: the compiled-in models (`vdyn_kernels::MODELS`) and every
//! `--spec` file, compiled while the command runs (`vdyn-jit`). A spec's model replaces a
//! compiled-in model of the same name; each is known by its content hash, so a study of an
//! edited spec recomputes what the edit changes.

use std::path::PathBuf;

use clap::Args;
use vdyn_model::ModelAbi;
use vdyn_study::Catalog;

use crate::error::CliError;

/// `--spec FILE`: specs to compile and run at once.
#[derive(Debug, Default, Args)]
pub struct SpecArgs {
    /// A spec file to compile while the command runs (repeatable): its model joins the
    /// compiled-in ones under its name (replacing a compiled-in model of that name), with
    /// the same diagnostics as at build time and the same numbers as a compiled kernel.
    #[arg(long = "spec", value_name = "FILE")]
    pub specs: Vec<PathBuf>,
}

/// A catalog and the models its `--spec` files gave, in order.
pub struct Models {
    /// Every model a command can name.
    pub catalog: Catalog,
    /// The models of the `--spec` files.
    pub from_specs: Vec<&'static ModelAbi>,
    /// Milliseconds to read, generate and compile each spec.
    pub compile_ms: Vec<f64>,
}

/// The shipped specs' directory (in the source tree this binary was built from): an include
/// or a `[[use]] part = "parts/..."` of a spec that names no file beside it is read from
/// there.
pub fn parts_library() -> PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../model-spec/specs")
}

/// The compiled-in models.
pub fn shipped() -> Result<Catalog, CliError> {
    Ok(Catalog::new(vdyn_kernels::MODELS)?)
}

/// How `--spec` files are read: includes and parts beside the file, then in the library.
pub fn load_options() -> vdyn_jit::LoadOptions {
    vdyn_jit::LoadOptions {
        library: Some(parts_library()),
        ..Default::default()
    }
}

/// Read, check, generate and compile the spec at `path`.
pub fn compile(path: &std::path::Path) -> Result<vdyn_jit::Compiled, CliError> {
    vdyn_jit::compile_file_with(path, &load_options()).map_err(|e| match e {
        vdyn_jit::JitError::Spec(report) => CliError::Spec(report),
        e => CliError::Usage(format!("--spec {}: {e}", path.display())),
    })
}

/// The compiled-in models and those of `specs`.
pub fn with_specs(specs: &SpecArgs) -> Result<Models, CliError> {
    let mut catalog = shipped()?;
    let mut from_specs: Vec<&'static ModelAbi> = Vec::new();
    let mut compile_ms = Vec::new();
    for path in &specs.specs {
        let c = compile(path)?;
        eprint!("{}", c.warnings);
        let m = c.model;
        if let Some(other) = from_specs.iter().find(|o| o.name == m.name) {
            return Err(CliError::Usage(format!(
                "--spec {}: model `{}` is defined by two --spec files (content hashes {} and {}): give each model once",
                path.display(),
                m.name,
                other.content_hash,
                m.content_hash
            )));
        }
        if let Ok(old) = catalog.get(m.name) {
            if old.content_hash() != m.content_hash {
                eprintln!(
                    "note: --spec {} defines model `{}` ({}), which replaces the compiled-in model of that name ({})",
                    path.display(),
                    m.name,
                    m.content_hash,
                    old.content_hash()
                );
            }
        }
        catalog.replace(m);
        from_specs.push(m);
        compile_ms.push((c.generate_s + c.compile_s) * 1e3);
    }
    Ok(Models {
        catalog,
        from_specs,
        compile_ms,
    })
}

impl Models {
    /// The model a one-model command runs: `given` (`--model`), else the model of the one
    /// `--spec`, else `default`.
    pub fn pick(
        &self,
        given: Option<&str>,
        default: Option<&str>,
    ) -> Result<&'static ModelAbi, CliError> {
        let name = match (given, self.from_specs.as_slice(), default) {
            (Some(n), _, _) => n,
            (None, [one], _) => one.name,
            (None, [], Some(d)) => d,
            (None, [], None) => {
                return Err(CliError::Usage(
                    "give --model NAME (see `vdyn models`) or --spec FILE".into(),
                ))
            }
            (None, many, _) => {
                let names: Vec<_> = many.iter().map(|m| m.name).collect();
                return Err(CliError::Usage(format!(
                    "--spec gave {} models ({}): say which with --model",
                    names.len(),
                    names.join(", ")
                )));
            }
        };
        Ok(self.catalog.get(name)?.0)
    }
}
