//! Print or export the kernel generated from a spec:
//! `vdyn-gen SPEC.toml [--stats | --ir | --emit rust|c|fmu --out PATH]`.

use std::path::PathBuf;
use std::process::ExitCode;

use vdyn_codegen::export::{self, fmu, ExportError};

const USAGE: &str = "usage: vdyn-gen SPEC.toml [--stats | --ir | --emit rust|c|fmu [--out PATH]]

Prints the Rust kernel module generated from SPEC.toml (formatted).
--stats        prints coordinate names and operation counts instead.
--ir           prints the kernel description: layout, mass-matrix sparsity, cache slots and
               every function's schedule.
--emit rust    the Rust module (to --out FILE, or standard output).
--emit c       NAME.h and NAME.c into the directory --out DIR (default: .).
--emit fmu     an FMI 2.0 FMU (Model Exchange and Co-Simulation) to --out FILE.fmu (default:
               NAME.fmu), with its C sources, a linux64 binary compiled with $CC (default:
               cc) and a win64 one with $VDYN_WIN64_CC (default: x86_64-w64-mingw32-gcc,
               when installed).
A spec that fails to generate prints its located errors and writes nothing.";

/// What to produce.
enum Mode {
    Rust,
    Stats,
    Ir,
    C,
    Fmu,
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let mut spec: Option<PathBuf> = None;
    let mut out: Option<PathBuf> = None;
    let mut mode = Mode::Rust;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--stats" => mode = Mode::Stats,
            "--ir" => mode = Mode::Ir,
            "--emit" => {
                mode = match args.next().as_deref() {
                    Some("rust") => Mode::Rust,
                    Some("c") => Mode::C,
                    Some("fmu") => Mode::Fmu,
                    other => {
                        eprintln!(
                            "error: --emit takes rust, c or fmu, got {}",
                            other.map_or("nothing".into(), |s| format!("`{s}`"))
                        );
                        return ExitCode::from(2);
                    }
                }
            }
            "--out" => match args.next() {
                Some(p) => out = Some(PathBuf::from(p)),
                None => {
                    eprintln!("error: --out needs a path");
                    return ExitCode::from(2);
                }
            },
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            s if s.starts_with('-') => {
                eprintln!("error: unknown flag `{s}` (try --help)");
                return ExitCode::from(2);
            }
            s => spec = Some(PathBuf::from(s)),
        }
    }
    let Some(spec) = spec else {
        eprintln!("error: no spec file given\n\n{USAGE}");
        return ExitCode::from(2);
    };
    match run(&spec, mode, out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(ExportError::Spec(report)) => {
            eprint!("{report}");
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The kernel description, its warnings on standard error (warnings never fail).
fn describe(spec: &std::path::Path) -> Result<vdyn_codegen::kernel::KernelDesc, ExportError> {
    let d = vdyn_codegen::describe_file_with_warnings(spec).map_err(ExportError::Spec)?;
    eprint!("{}", d.warnings);
    Ok(d.desc)
}

/// The generated module, its warnings on standard error.
fn generate(spec: &std::path::Path) -> Result<vdyn_codegen::Generated, ExportError> {
    let g = vdyn_codegen::generate_file(spec).map_err(ExportError::Spec)?;
    eprint!("{}", g.warnings);
    Ok(g)
}

fn run(spec: &std::path::Path, mode: Mode, out: Option<PathBuf>) -> Result<(), ExportError> {
    match mode {
        Mode::Ir => {
            let d = describe(spec)?;
            print!("{}", vdyn_codegen::kernel::dump::dump(&d));
        }
        Mode::Stats => {
            let g = generate(spec)?;
            let s = &g.stats;
            println!(
                "model {}: {} coordinates, {} states",
                g.name, s.coordinates, s.states
            );
            for (c, q) in g.coordinates.iter().zip(&g.equilibrium) {
                println!("  {c:<28} static {q:+.6e}");
            }
            for (name, v) in &g.levels {
                println!("  {name:<28} solved {v:+.6e}");
            }
            println!("derivatives: {} ops as trees, {} after CSE, {} per call after hoisting {} fixed (parameter- or ride-only) ops", s.derivatives_tree_ops, s.derivatives_dag_ops, s.derivatives_kernel_ops, s.hoisted_ops);
            println!(
                "outputs: {} ops per call; IR nodes {}",
                s.outputs_kernel_ops, s.graph_nodes
            );
        }
        Mode::Rust => {
            let g = generate(spec)?;
            match out {
                Some(path) => export::atomic::write(&path, g.pretty().as_bytes())
                    .map_err(|e| ExportError::io(&path, e))?,
                None => print!("{}", g.pretty()),
            }
        }
        Mode::C => {
            let d = describe(spec)?;
            let dir = out.unwrap_or_else(|| PathBuf::from("."));
            for p in export::write_c(&d, &dir)? {
                eprintln!("wrote {}", p.display());
            }
        }
        Mode::Fmu => {
            let d = describe(spec)?;
            let path = out.unwrap_or_else(|| PathBuf::from(format!("{}.fmu", d.layout.name)));
            let built = fmu::write(&d, &path, &fmu::Options::from_env())?;
            eprintln!(
                "wrote {} ({} bytes; binaries for {})",
                path.display(),
                built.bytes,
                built.platforms.join(", ")
            );
            for s in &built.skipped {
                eprintln!("note: no binary for {s}");
            }
        }
    }
    Ok(())
}
