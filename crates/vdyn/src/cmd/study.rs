//! `vdyn study`: the paper's study end to end.

use std::time::Instant;

use vdyn_study::engine::{self, RunOptions};
use vdyn_study::{budget, write_tables, StudyConfig, StudyDir};

use crate::cli::{LanesArg, StudyArgs};
use crate::error::CliError;
use crate::progress::Bar;
use crate::settings::{apply_road, apply_sim, max_wall_s};
use crate::ExitStatus;

/// The configuration of the flags. The number of seeds is checked against the memory
/// before their list is built.
pub fn config(a: &StudyArgs) -> Result<StudyConfig, CliError> {
    if a.seeds == 0 {
        return Err(CliError::Usage("--seeds must be at least 1".into()));
    }
    let last = a.seed.checked_add(a.seeds - 1).ok_or_else(|| {
        CliError::Usage(format!(
            "--seed {} with --seeds {} passes the largest seed {}: use a smaller --seed",
            a.seed,
            a.seeds,
            u64::MAX
        ))
    })?;
    if a.threads == Some(0) {
        return Err(CliError::Usage(
            "--threads must be at least 1 (leave it out for one per CPU)".into(),
        ));
    }
    let mut c = StudyConfig {
        models: a.models.clone(),
        roads: a.roads.clone(),
        speeds_kmh: a.speeds.clone(),
        seeds: vec![a.seed],
        batches: a.batches,
        leaf_model: a.leaf.clone(),
        air_model: a.air.clone(),
        compare_axles: a.axles.clone(),
        ..StudyConfig::default()
    };
    apply_road(&mut c, &a.road)?;
    apply_sim(&mut c, &a.sim)?;
    budget::check_scenario_count(&c, a.seeds)?;
    c.seeds = (a.seed..=last).collect();
    c.validate()?;
    Ok(c)
}

/// Run the study and write its tables and plots.
pub fn run(a: &StudyArgs) -> Result<ExitStatus, CliError> {
    let c = config(a)?;
    let t0 = Instant::now();
    let bar = Bar::new(!a.no_progress);
    let opts = RunOptions {
        threads: a.threads,
        fresh: a.fresh,
        limit: a.limit,
        cancel: None,
        max_wall_s: Some(max_wall_s(&a.sim)?),
        isa: a.lanes.map(LanesArg::isa),
    };
    let dir = StudyDir::open(&a.out)?;
    if let Some(h) = dir.took_over() {
        eprintln!(
            "note: {}: took over the lock of a run that ended without releasing it ({h}; killed?); its finished scenarios are kept",
            dir.path().display()
        );
    }
    let outcome = engine::run(&dir, &c, &opts, &bar);
    bar.finish();
    let outcome = outcome?;
    let compute_s = t0.elapsed().as_secs_f64();
    let tables = write_tables(&dir, &outcome)?;
    for w in &tables.warnings {
        eprintln!("warning: {w}");
    }
    let mut files = tables.files.clone();
    if !a.no_plots {
        files.extend(crate::plots::study_plots(&dir, &outcome, &tables)?);
    }
    let total = outcome.records.len() + outcome.failures.len() + outcome.missing.len();
    eprintln!(
        "study: {total} scenarios, {} computed now ({compute_s:.1} s), {} from earlier runs, {} outside the model's range, {} failed, {} not yet computed",
        outcome.computed,
        outcome.reused,
        outcome.failures.iter().filter(|f| f.out_of_range).count(),
        outcome.failures.iter().filter(|f| !f.out_of_range).count(),
        outcome.missing.len()
    );
    if outcome.ignored_lines > 0 {
        eprintln!(
            "note: {} incomplete journal line(s) from an interrupted run were ignored and recomputed",
            outcome.ignored_lines
        );
    }
    if outcome.foreign_lines > 0 {
        eprintln!(
            "note: {} journal line(s) in {} were written by another configuration (or before lines carried one) and were ignored; their scenarios were computed from this configuration",
            outcome.foreign_lines,
            dir.file(vdyn_study::JOURNAL_FILE).display()
        );
    }
    for f in &files {
        eprintln!("wrote {}", f.display());
    }
    if !outcome.missing.is_empty() {
        eprintln!("run the same command again to compute the remaining scenarios");
    }
    let (out_of_range, failed): (Vec<_>, Vec<_>) =
        outcome.failures.iter().partition(|f| f.out_of_range);
    if !out_of_range.is_empty() {
        eprintln!(
            "note: {} scenario(s) left the model's range (the vehicle is thrown off the road); they are listed in report.md and shown as – in the tables:",
            out_of_range.len()
        );
        for f in &out_of_range {
            eprintln!("  {}: {}", f.key, f.error);
        }
    }
    if failed.is_empty() {
        return Ok(ExitStatus::Success);
    }
    eprintln!(
        "error: {} scenario(s) failed (they are listed in report.md and left out of the tables):",
        failed.len()
    );
    for f in &failed {
        eprintln!("  {}: {}", f.key, f.error);
    }
    Ok(ExitStatus::ScenariosFailed)
}
