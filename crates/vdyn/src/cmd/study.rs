//! `vdyn study`: the paper's study end to end, or one shard of it (`--shard K/N`).

use std::path::PathBuf;
use std::time::Instant;

use vdyn_report::{write_spectral_tables, write_tables, write_tables_both};
use vdyn_study::engine::{self, Outcome, RunOptions};
use vdyn_study::{
    budget, grid, spectral_study, Catalog, Method, Pair, StudyConfig, StudyDir, AIR_MODEL,
    LEAF_MODEL,
};

use crate::catalog::Models;
use crate::cli::{LanesArg, StudyArgs, StudyCommand};
use crate::error::CliError;
use crate::progress::Bar;
use crate::settings::{apply_road, apply_sim, max_wall_s};
use crate::ExitStatus;

/// The configuration of the flags, checked against the models of `catalog`. The number of
/// seeds is checked against the memory before their list is built.
pub fn config(a: &StudyArgs, models: &Models) -> Result<StudyConfig, CliError> {
    let catalog = &models.catalog;
    let studied = studied_models(a, models);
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
        models: studied.clone(),
        roads: a.roads.clone(),
        speeds_kmh: a.speeds.clone(),
        seeds: vec![a.seed],
        batches: a.batches,
        pair: pair(a, &studied),
        compare_axles: a.axles.clone(),
        ..StudyConfig::default()
    };
    apply_road(&mut c, &a.road)?;
    apply_sim(&mut c, &a.sim)?;
    c.variants = grid(&a.sweep)?;
    budget::check_scenario_count(catalog, &c, a.seeds)?;
    c.seeds = (a.seed..=last).collect();
    c.validate(catalog)?;
    Ok(c)
}

/// The models of the flags: --models, else the specs' models when --spec is given, else
/// the paper's two vehicles.
fn studied_models(a: &StudyArgs, models: &Models) -> Vec<String> {
    match &a.models {
        Some(m) => m.clone(),
        None if !models.from_specs.is_empty() => models
            .from_specs
            .iter()
            .map(|m| m.name.to_string())
            .collect(),
        None => vec![LEAF_MODEL.to_string(), AIR_MODEL.to_string()],
    }
}

/// The ΔDLC pair of the flags: --baseline (--leaf) and --variant (--air) ([`Pair::choose`]).
fn pair(a: &StudyArgs, models: &[String]) -> Option<Pair> {
    let baseline = a.baseline.clone().or_else(|| a.leaf.clone());
    let variant = a.variant.clone().or_else(|| a.air.clone());
    Pair::choose(baseline, variant, models)
}

/// Run the study by the method of `cmd` and write its tables and plots.
pub fn run(cmd: &StudyCommand) -> Result<ExitStatus, CliError> {
    let a = &cmd.study;
    let models = crate::catalog::with_specs(&a.spec)?;
    let catalog = &models.catalog;
    let c = config(a, &models)?;
    if !a.no_plots && c.pair.is_none() {
        // The figures show the compared axles of every model.
        for m in &c.models {
            c.check_axles(catalog, m)?;
        }
    }
    // The tables of the method, then the time-domain figures (and the spectral method's,
    // `crate::plots::spectral_plots`).
    let written = |dir: &StudyDir, outcome: &Outcome, tables: vdyn_report::Tables| {
        for w in &tables.warnings {
            eprintln!("warning: {w}");
        }
        let mut files = tables.files.clone();
        if !a.no_plots {
            files.extend(crate::plots::study_plots(catalog, dir, outcome, &tables)?);
        }
        Ok(files)
    };
    match cmd.method {
        Method::Time => execute(a, &c, catalog, &|dir, outcome| {
            written(dir, outcome, write_tables(catalog, dir, outcome)?)
        }),
        Method::Both => execute(a, &c, catalog, &|dir, outcome| {
            let sp = spectral_study(catalog, &outcome.config)?;
            eprintln!("spectral: {} cells in {:.3} s", sp.cells.len(), sp.seconds);
            let mut files = written(dir, outcome, write_tables_both(catalog, dir, outcome, &sp)?)?;
            if !a.no_plots {
                files.extend(crate::plots::spectral_plots(
                    catalog,
                    dir,
                    &outcome.config,
                    &sp,
                )?);
            }
            Ok(files)
        }),
        Method::Spectral => run_spectral(a, &c, catalog),
    }
}

/// `--method spectral`: the spectral study of `c` into the study directory (held for the
/// run like any study); no scenario is simulated, so --shard, --limit and --fresh do not
/// apply.
fn run_spectral(a: &StudyArgs, c: &StudyConfig, catalog: &Catalog) -> Result<ExitStatus, CliError> {
    if a.shard.is_some() {
        return Err(CliError::Usage(
            "--shard splits simulated scenarios: --method spectral computes every cell in milliseconds, leave --shard out".into(),
        ));
    }
    let variants = vdyn_study::Variants::of(catalog, c)?;
    let cells = c.models.len() * variants.len() * c.roads.len() * c.speeds_kmh.len();
    if a.plan {
        println!(
            "plan: {cells} spectral cells: {} models × {} parameter variants × {} roads × {} speeds (seeds do not enter); nothing is simulated",
            c.models.len(),
            variants.len(),
            c.roads.len(),
            c.speeds_kmh.len()
        );
        return Ok(ExitStatus::Success);
    }
    let dir = StudyDir::open(&a.out)?;
    let sp = spectral_study(catalog, c)?;
    let mut files = write_spectral_tables(catalog, &dir, c, &sp)?;
    eprintln!("spectral: {} cells in {:.3} s", sp.cells.len(), sp.seconds);
    if !a.no_plots {
        files.extend(crate::plots::spectral_plots(catalog, &dir, c, &sp)?);
    }
    for f in &files {
        eprintln!("wrote {}", f.display());
    }
    Ok(ExitStatus::Success)
}

/// `--plan`: the scenarios the study `c` would have (a shard's part with --shard), and the
/// estimated cost of all of them on the threads asked for; nothing is run or written.
fn print_plan(a: &StudyArgs, c: &StudyConfig, catalog: &Catalog) -> Result<(), CliError> {
    let variants = vdyn_study::Variants::of(catalog, c)?;
    let all = vdyn_study::scenarios(c, &variants);
    let mine: Vec<&vdyn_study::ScenarioKey> = match a.shard {
        Some(shard) => all
            .iter()
            .enumerate()
            .filter_map(|(i, k)| shard.owns(i).then_some(k))
            .collect(),
        None => all.iter().collect(),
    };
    println!(
        "plan: {} scenarios: {} models × {} parameter variants × {} roads × {} speeds × {} seeds{}",
        mine.len(),
        c.models.len(),
        variants.len(),
        c.roads.len(),
        c.speeds_kmh.len(),
        c.seeds.len(),
        a.shard
            .map_or(String::new(), |s| format!(" (shard {s} of these)"))
    );
    for m in &c.models {
        println!(
            "  {m}: {} scenarios",
            mine.iter().filter(|k| &k.model == m).count()
        );
    }
    let threads = a.threads.unwrap_or_else(rayon::current_num_threads);
    let e = vdyn_study::budget::study_estimate(catalog, c, &mine, threads)?;
    println!("  {e}");
    Ok(())
}

/// Writes a finished (or partly finished) study's files, returning their paths.
pub type WriteFiles<'a> = &'a dyn Fn(&StudyDir, &Outcome) -> Result<Vec<PathBuf>, CliError>;

/// Run (or resume) the study `c` of models in `catalog` with the run flags of `a`
/// (directory, shard, threads, lanes, limit), write its files with `write` (not for a shard)
/// and say what was done.
pub fn execute(
    a: &StudyArgs,
    c: &StudyConfig,
    catalog: &Catalog,
    write: WriteFiles<'_>,
) -> Result<ExitStatus, CliError> {
    if a.plan {
        print_plan(a, c, catalog)?;
        return Ok(ExitStatus::Success);
    }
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
    let dir = match a.shard {
        Some(shard) => StudyDir::open_shard(&a.out, shard)?,
        None => StudyDir::open(&a.out)?,
    };
    if let Some(h) = dir.took_over() {
        eprintln!(
            "note: {}: took over the lock of a run that ended without releasing it ({h}; killed?); its finished scenarios are kept",
            dir.path().display()
        );
    }
    let outcome = engine::run(catalog, &dir, c, &opts, &bar);
    bar.finish();
    let outcome = outcome?;
    let compute_s = t0.elapsed().as_secs_f64();
    if let Some(shard) = a.shard {
        journal_notes(&dir, &outcome);
        return Ok(shard_summary(&dir, shard, &outcome, compute_s));
    }
    let files = write(&dir, &outcome)?;
    let total = outcome.records.len() + outcome.failures.len() + outcome.missing.len();
    eprintln!(
        "study: {total} scenarios, {} computed now ({compute_s:.1} s), {} from earlier runs, {} outside the model's range, {} failed, {} not yet computed",
        outcome.computed,
        outcome.reused,
        outcome.failures.iter().filter(|f| f.out_of_range).count(),
        outcome.failures.iter().filter(|f| !f.out_of_range).count(),
        outcome.missing.len()
    );
    journal_notes(&dir, &outcome);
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

/// What a shard did. A shard writes no tables; it succeeds when its part is done, failed
/// scenarios included (they are in its journal, and the merge reports them).
/// What the run found in the directory's journals and did not use, and why.
fn journal_notes(dir: &StudyDir, outcome: &Outcome) {
    let journals = format!(
        "the journals of {} ({} and {}/*.jsonl)",
        dir.path().display(),
        vdyn_study::JOURNAL_FILE,
        vdyn_study::SHARDS_DIR
    );
    if outcome.ignored_lines > 0 {
        eprintln!(
            "note: {} incomplete or unreadable line(s) in {journals} (a run interrupted while writing?) were ignored: their scenarios count as not done",
            outcome.ignored_lines
        );
    }
    if outcome.foreign_lines > 0 {
        eprintln!(
            "note: {} line(s) in {journals} were written by another configuration (or before lines carried one) and were ignored: their scenarios count as not done",
            outcome.foreign_lines
        );
    }
    if outcome.other_format_lines > 0 {
        eprintln!(
            "note: {} line(s) in {journals} were written in an earlier journal format (before the road-damage metrics) and were not used: their scenarios count as not done and are computed again",
            outcome.other_format_lines
        );
    }
    for (model, old, new) in &outcome.changed_models {
        let lines = outcome.changed_lines.get(model).copied().unwrap_or(0);
        eprintln!(
            "note: model `{model}` changed since this study last ran (content hash {} → {new}): its {lines} earlier result(s) were not used and its scenarios count as not done",
            old.as_deref().unwrap_or("not recorded")
        );
    }
}

fn shard_summary(
    dir: &StudyDir,
    shard: vdyn_study::Shard,
    o: &Outcome,
    compute_s: f64,
) -> ExitStatus {
    eprintln!(
        "shard {shard}: {} scenarios, {} computed now ({compute_s:.1} s), {} from earlier runs, {} failed or outside the model's range, {} not yet computed; journal {}",
        o.records.len() + o.failures.len() + o.missing.len(),
        o.computed,
        o.reused,
        o.failures.len(),
        o.missing.len(),
        dir.journal_path().display()
    );
    if !o.missing.is_empty() {
        eprintln!("run the same command again to compute the remaining scenarios of this shard");
        return ExitStatus::ScenariosFailed;
    }
    eprintln!(
        "when every shard is done, run the same command without --shard to merge the shards' journals and write the tables"
    );
    ExitStatus::Success
}
