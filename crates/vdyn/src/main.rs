//! `vdyn`: the paper's dynamic-load study and friends on the compiled-in vehicle models.
//!
//! Exit codes: 0 success; 1 an error (invalid value, unknown model or road, I/O, a diverged
//! `simulate` or `bump` run); 2 invalid command line (clap); 3 `study` finished but some
//! scenarios failed (listed on stderr and in report.md, left out of the tables).
#![warn(missing_docs)]

mod catalog;
mod cli;
mod cmd;
mod error;
mod measured;
mod plots;
mod progress;
mod settings;

use std::process::ExitCode;

use clap::Parser;

use crate::cli::{Cli, Command};
use crate::error::CliError;

/// How a successful command ended.
pub enum ExitStatus {
    /// Everything done.
    Success,
    /// The study finished, but some scenarios failed.
    ScenariosFailed,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Study(a) => cmd::study::run(a),
        Command::Sensitivity(a) => cmd::sensitivity::run(a),
        Command::Simulate(a) => cmd::simulate::run(a).map(|()| ExitStatus::Success),
        Command::Bump(a) => cmd::bump::run(a).map(|()| ExitStatus::Success),
        Command::Models(a) => cmd::models::run(a).map(|()| ExitStatus::Success),
        Command::Bench(a) => cmd::bench::run(a).map(|()| ExitStatus::Success),
        Command::Check(a) => cmd::check::run(a).map(|()| ExitStatus::Success),
        Command::Export(a) => cmd::export::run(a).map(|()| ExitStatus::Success),
        Command::Slurm(a) => {
            // The study flags as given, for the job scripts (after `vdyn slurm`).
            let argv: Vec<_> = std::env::args_os().skip(2).collect();
            cmd::slurm::run(a, &argv).map(|()| ExitStatus::Success)
        }
    };
    match result {
        Ok(ExitStatus::Success) => ExitCode::SUCCESS,
        Ok(ExitStatus::ScenariosFailed) => ExitCode::from(3),
        Err(CliError::Spec(report)) => {
            eprint!("{report}");
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
