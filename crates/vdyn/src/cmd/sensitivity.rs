//! `vdyn sensitivity`: what moves the ΔDLC. Every parameter with a range in the compared
//! models' specs (and any `--param`) is set to each end of its range alone, the study's
//! cells are run again on the batched engine as parameter variants of one study (resumable
//! and shardable like `vdyn study`), and `sensitivity.csv`, report.md and a tornado chart
//! rank the parameters by their effect ([`vdyn_study::sensitivity_rows`]).

use vdyn_report::write_sensitivity;
use vdyn_study::{budget, sensitivity_plan};

use crate::cli::SensitivityArgs;
use crate::error::CliError;
use crate::ExitStatus;

/// Run the sensitivity study and write its tables, report and chart.
pub fn run(a: &SensitivityArgs) -> Result<ExitStatus, CliError> {
    let s = &a.study;
    if !s.sweep.is_empty() {
        return Err(CliError::Usage(
            "vdyn sensitivity: leave out --sweep: the perturbations are the study's parameter variants (run a sweep with vdyn study)".into(),
        ));
    }
    let models = crate::catalog::with_specs(&s.spec)?;
    let catalog = &models.catalog;
    let mut c = crate::cmd::study::config(s, &models)?;
    if c.pair.is_none() {
        return Err(CliError::Usage(format!(
            "vdyn sensitivity ranks parameters by their effect on ΔDLC, which needs a pair: give --baseline and --variant among --models ({})",
            c.models.join(", ")
        )));
    }
    let plan = sensitivity_plan(catalog, &c, &a.param, a.only)?;
    for (name, why) in &plan.skipped {
        eprintln!("note: `{name}` is not perturbed: {why}");
    }
    if plan.params.is_empty() {
        return Err(CliError::Usage(
            "vdyn sensitivity: no parameter to perturb (the models' specs give no ranges, and --param names none that can run)".into(),
        ));
    }
    c.variants = plan.variants();
    budget::check_scenario_count(catalog, &c, c.seeds.len() as u64)?;
    c.validate(catalog)?;
    eprintln!(
        "sensitivity: {} parameters at both ends of their ranges, {} cells, pair `{}` vs `{}`",
        plan.params.len(),
        c.roads.len() * c.speeds_kmh.len(),
        c.pair.as_ref().map_or("", |p| p.baseline.as_str()),
        c.pair.as_ref().map_or("", |p| p.variant.as_str()),
    );
    crate::cmd::study::execute(s, &c, catalog, &|dir, outcome| {
        let t = write_sensitivity(catalog, dir, outcome, &plan)?;
        for w in &t.tables.warnings {
            eprintln!("warning: {w}");
        }
        let mut files = t.tables.files.clone();
        if !s.no_plots {
            files.extend(crate::plots::sensitivity_plots(dir, outcome, &t.rows)?);
        }
        for r in t.rows.iter().take(10) {
            eprintln!(
                "  {:<24} axle {}: ΔDLC {:+.2} pp at {} {}, {:+.2} pp at {} {}",
                r.param.name,
                r.axle,
                r.ends[0].delta_pct.value,
                vdyn_sim::Num(r.param.low),
                r.param.unit,
                r.ends[1].delta_pct.value,
                vdyn_sim::Num(r.param.high),
                r.param.unit
            );
        }
        Ok(files)
    })
}
