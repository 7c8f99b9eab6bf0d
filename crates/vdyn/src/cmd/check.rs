//! `vdyn check FILE...`: each spec read, checked, generated and compiled exactly as `--spec`
//! does (warnings and errors located in the file), without running anything: the check of
//! an edit before a study, with no build.

use std::path::PathBuf;

use clap::Args;

use crate::error::CliError;

/// `vdyn check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Spec files.
    #[arg(required = true, value_name = "FILE")]
    pub specs: Vec<PathBuf>,
}

/// Run `vdyn check`: the first spec with errors ends it.
pub fn run(a: &CheckArgs) -> Result<(), CliError> {
    for path in &a.specs {
        let c = crate::catalog::compile(path)?;
        eprint!("{}", c.warnings);
        let m = c.model;
        println!(
            "{}: model `{}`: {} coordinates, {} states, {} road channels, {} outputs, {} operations per call; content hash {} (checked and compiled in {:.0} ms)",
            path.display(),
            m.name,
            m.n_coord,
            m.n_state,
            m.n_road,
            m.n_output,
            m.ops,
            m.content_hash,
            (c.generate_s + c.compile_s) * 1e3
        );
    }
    Ok(())
}
