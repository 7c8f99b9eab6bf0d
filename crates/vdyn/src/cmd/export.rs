//! `vdyn export`: a compiled-in model, or the model of a `--spec` file, as C source
//! (`NAME.h`, `NAME.c`) or as an FMI 2.0 FMU (Model Exchange and Co-Simulation).
//!
//! A compiled-in model's spec is read from the source tree this binary was built from
//! (`model-spec/specs/`) and must still describe it (the same content hash, else the export
//! is refused naming both); a `--spec` file is exported as it is (includes and parts as for
//! `--spec` everywhere). A spec that fails to generate prints its located errors and nothing
//! is written. Files are written atomically.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use vdyn_codegen::export::{self, fmu, ExportError};
use vdyn_codegen::kernel::identity::content_hash;
use vdyn_codegen::kernel::KernelDesc;

use crate::error::CliError;

/// Where the shipped specs are.
const SPEC_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../model-spec/specs");

/// What to export.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Lang {
    /// `NAME.h` and `NAME.c`: self-contained C99.
    C,
    /// An FMI 2.0 FMU (Model Exchange and Co-Simulation) with its C sources, a linux64 binary
    /// (compiled with $CC, default cc) and a win64 one (with $VDYN_WIN64_CC, default
    /// x86_64-w64-mingw32-gcc, when installed).
    Fmu,
}

/// `vdyn export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// Model name (see `vdyn models`).
    #[arg(long, required_unless_present = "spec", conflicts_with = "spec")]
    pub model: Option<String>,
    /// Export the model of this spec file instead of a compiled-in one.
    #[arg(long, value_name = "FILE")]
    pub spec: Option<PathBuf>,
    /// Export format.
    #[arg(long, value_enum)]
    pub lang: Lang,
    /// Output: a directory for C (default .), the FMU file for fmu (default MODEL.fmu).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The description of the compiled-in model `model`, generated from its spec on disk and
/// refused unless it is the same model: equal content hashes (the kernel description and
/// every default), so an export is always of the model this binary runs.
fn describe(model: &str) -> Result<(KernelDesc, &'static str), CliError> {
    let compiled = crate::catalog::shipped()?.get(model)?.content_hash();
    let spec = Path::new(SPEC_DIR).join(format!("{model}.toml"));
    let d = export::describe(&spec).map_err(|e| failed(model, e))?;
    let on_disk = content_hash(&d);
    if on_disk != compiled {
        return Err(CliError::Usage(format!(
            "{} no longer describes the compiled-in model `{model}` (content hash {on_disk} on \
             disk, {compiled} compiled in): rebuild vdyn, or export the spec with vdyn-gen",
            spec.display()
        )));
    }
    Ok((d, compiled))
}

/// An export error as a command error; a spec's located errors are printed first.
fn failed(model: &str, e: ExportError) -> CliError {
    match e {
        ExportError::Spec(report) => {
            eprint!("{report}");
            CliError::Usage(format!(
                "the spec of `{model}` does not generate (errors above); nothing written"
            ))
        }
        ExportError::Io { path, source } => CliError::Write { path, source },
        other => CliError::Usage(other.to_string()),
    }
}

/// The description of spec file `path`, read as `--spec` reads it.
fn describe_file(path: &Path) -> Result<(KernelDesc, String), CliError> {
    let described = vdyn_spec::load_with(path, &crate::catalog::load_options())
        .and_then(|spec| vdyn_codegen::describe(&spec))
        .map_err(|r| CliError::Spec(r.to_string()))?;
    let hash = content_hash(&described.desc);
    Ok((described.desc, hash))
}

/// Run `vdyn export`.
pub fn run(a: &ExportArgs) -> Result<(), CliError> {
    let (d, hash) = match (&a.spec, &a.model) {
        (Some(path), _) => describe_file(path)?,
        (None, Some(model)) => describe(model).map(|(d, h)| (d, h.to_string()))?,
        (None, None) => return Err(CliError::Usage("give --model NAME or --spec FILE".into())),
    };
    let name = d.layout.name.clone();
    eprintln!("exporting `{name}` (content hash {hash})");
    match a.lang {
        Lang::C => {
            let dir = a.out.clone().unwrap_or_else(|| PathBuf::from("."));
            for p in export::write_c(&d, &dir).map_err(|e| failed(&name, e))? {
                eprintln!("wrote {}", p.display());
            }
        }
        Lang::Fmu => {
            let path = a
                .out
                .clone()
                .unwrap_or_else(|| PathBuf::from(format!("{name}.fmu")));
            let built =
                fmu::write(&d, &path, &fmu::Options::from_env()).map_err(|e| failed(&name, e))?;
            eprintln!(
                "wrote {} ({} bytes; Model Exchange and Co-Simulation; binaries for {}; GUID {})",
                path.display(),
                built.bytes,
                built.platforms.join(", "),
                built.guid
            );
            for s in &built.skipped {
                eprintln!("note: no binary for {s}");
            }
        }
    }
    Ok(())
}
