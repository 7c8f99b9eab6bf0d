//! Print the kernel module generated from a spec: `vdyn-gen SPEC.toml [--stats | --ir]`.

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let mut spec: Option<PathBuf> = None;
    let mut stats = false;
    let mut ir = false;
    for a in args.by_ref() {
        match a.as_str() {
            "--stats" => stats = true,
            "--ir" => ir = true,
            "-h" | "--help" => {
                println!("usage: vdyn-gen SPEC.toml [--stats | --ir]\n\nPrints the Rust kernel module generated from SPEC.toml (formatted).\n--stats prints coordinate names and operation counts instead.\n--ir prints the kernel description: layout, mass-matrix sparsity, cache slots and\n     every function's schedule.");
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
        eprintln!("error: no spec file given (usage: vdyn-gen SPEC.toml [--stats | --ir])");
        return ExitCode::from(2);
    };
    if ir {
        return match vdyn_codegen::describe_file(&spec) {
            Ok(d) => {
                print!("{}", vdyn_codegen::kernel::dump::dump(&d));
                ExitCode::SUCCESS
            }
            Err(report) => {
                eprint!("{report}");
                ExitCode::FAILURE
            }
        };
    }
    match vdyn_codegen::generate_file(&spec) {
        Ok(g) if stats => {
            let s = &g.stats;
            println!(
                "model {}: {} coordinates, {} states",
                g.name, s.coordinates, s.states
            );
            for (c, q) in g.coordinates.iter().zip(&g.equilibrium) {
                println!("  {c:<28} static {q:+.6e}");
            }
            println!("derivatives: {} ops as trees, {} after CSE, {} per call after hoisting {} parameter-only ops", s.derivatives_tree_ops, s.derivatives_dag_ops, s.derivatives_kernel_ops, s.hoisted_ops);
            println!(
                "outputs: {} ops per call; IR nodes {}",
                s.outputs_kernel_ops, s.graph_nodes
            );
            ExitCode::SUCCESS
        }
        Ok(g) => {
            print!("{}", g.pretty());
            ExitCode::SUCCESS
        }
        Err(report) => {
            eprint!("{report}");
            ExitCode::FAILURE
        }
    }
}
