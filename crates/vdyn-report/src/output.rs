//! Write a study's tables: `dlc.csv`, `delta_dlc.csv`, `metrics.csv` and `report.md`.

use std::path::PathBuf;

use vdyn_study::{
    delta_rows, dlc_rows, engine::Outcome, metric_rows, model_axles, model_doc, pair_rows,
    sensitivity_csv, sensitivity_rows, slowest_decay, Catalog, Compared, DeltaRow, DlcRow, Method,
    MetricRow, Pair, Plan, SensitivityRow, SpectralOutcome, StudyConfig, StudyDir, StudyError,
    Variants,
};

use vdyn_sim::{sig, Decay, Num};

use crate::csv::{delta_csv, delta_csv_methods, dlc_csv, dlc_csv_methods, metrics_csv};
use crate::report::{report_md, sensitivity_md};
use crate::spectral_report::{comparison_md, spectral_md, spectral_sections};

/// The tables of a study and the files they were written to.
#[derive(Debug)]
pub struct Tables {
    /// DLC rows.
    pub dlc: Vec<DlcRow>,
    /// ΔDLC rows.
    pub delta: Vec<DeltaRow>,
    /// Road-damage metric rows.
    pub metrics: Vec<MetricRow>,
    /// When the study has models besides its pair with the compared axles (e.g. the other
    /// reading of the paper's leaf semi-trailer): the pair's baseline, then each of them,
    /// compared with the pair's variant; reported side by side. Else empty.
    pub also: Vec<Compared>,
    /// The slowest decaying mode of each model.
    pub decays: Vec<Decay>,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// Warnings about the settings (e.g. a transient shorter than 5 decay times).
    pub warnings: Vec<String>,
}

/// Smallest transient, in decay times of the slowest mode, that is not warned about.
pub const MIN_TRANSIENT_DECAYS: f64 = 5.0;

/// Longest transient the warning advises, s: one hour of model time (at 1 ms, 3.6 million
/// steps per scenario, which a study's time budget still takes). A mode that needs more is
/// practically undamped, and the advice is to damp it.
pub const MAX_ADVISED_TRANSIENT_S: f64 = 3600.0;

/// The warning for a transient shorter than [`MIN_TRANSIENT_DECAYS`] decay times of the
/// slowest mode `d`: a `--transient` that fixes it, or, for a mode too lightly damped for
/// any workable transient, that it needs damping.
fn transient_warning(c: &StudyConfig, d: &Decay) -> String {
    let needed = (MIN_TRANSIENT_DECAYS * d.tau_s).ceil();
    let mode = format!(
        "the slowest mode of `{}` ({} Hz, ζ = {}, {})",
        d.model,
        Num(sig(d.natural_hz, 3)),
        Num(sig(d.damping_ratio, 2)),
        d.dominant
    );
    if needed <= MAX_ADVISED_TRANSIENT_S {
        return format!(
            "the transient of {} s is shorter than {MIN_TRANSIENT_DECAYS} decay times of {mode}, whose decay time is {} s: use --transient {} or more",
            Num(c.transient_s),
            Num(sig(d.tau_s, 3)),
            Num(needed)
        );
    }
    let zeros: Vec<String> = c
        .overrides
        .iter()
        .filter(|o| o.value == 0.0)
        .map(|o| format!("`{}` = 0", o.name))
        .collect();
    format!(
        "{mode} is practically undamped: its decay time is {} s, so no transient lets it die out ({MIN_TRANSIENT_DECAYS} decay times would exceed {} s of model time), and its start-up oscillation stays in every record. Give it damping{}",
        Num(sig(d.tau_s, 3)),
        Num(MAX_ADVISED_TRANSIENT_S),
        if zeros.is_empty() {
            " in the spec".to_string()
        } else {
            format!(" (the overrides {} remove damping)", zeros.join(", "))
        }
    )
}

/// The rows of `o`, the slowest mode of each model and the warnings about the settings.
struct Computed {
    dlc: Vec<DlcRow>,
    delta: Vec<DeltaRow>,
    metrics: Vec<MetricRow>,
    decays: Vec<Decay>,
    warnings: Vec<String>,
}

/// [`Tables::also`] of `o` (`catalog`), the pair's rows being `delta`.
fn also_compared(
    catalog: &Catalog,
    o: &Outcome,
    delta: &[DeltaRow],
) -> Result<Vec<Compared>, StudyError> {
    let c = &o.config;
    let Some(pair) = &c.pair else {
        return Ok(Vec::new());
    };
    let mut out = vec![Compared {
        pair: pair.clone(),
        doc: model_doc(catalog, &pair.baseline)?,
        rows: delta.to_vec(),
    }];
    for m in &c.models {
        if *m == pair.baseline || *m == pair.variant {
            continue;
        }
        let axles = model_axles(catalog, m)?;
        if !c.compare_axles.iter().all(|a| axles.contains(a)) {
            continue;
        }
        let other = Pair {
            baseline: m.clone(),
            variant: pair.variant.clone(),
        };
        let rows = pair_rows(c, &other, &o.variants, &o.records);
        out.push(Compared {
            pair: other,
            doc: model_doc(catalog, m)?,
            rows,
        });
    }
    if out.len() < 2 {
        out.clear();
    }
    Ok(out)
}

/// The tables of `o` (models of `catalog`).
fn tables(catalog: &Catalog, o: &Outcome) -> Result<Computed, StudyError> {
    let c = &o.config;
    let dlc = dlc_rows(c, &o.variants, &o.records);
    let delta = delta_rows(c, &o.variants, &o.records);
    let metrics = metric_rows(c, &o.variants, &o.records);
    let mut decays = Vec::new();
    let mut warnings = Vec::new();
    for m in &c.models {
        if let Some(d) = slowest_decay(catalog, m, &c.overrides)? {
            if c.transient_s < MIN_TRANSIENT_DECAYS * d.tau_s {
                warnings.push(transient_warning(c, &d));
            }
            decays.push(d);
        }
    }
    Ok(Computed {
        dlc,
        delta,
        metrics,
        decays,
        warnings,
    })
}

/// Write `dlc.csv`, `delta_dlc.csv`, `metrics.csv` and the `more` files, each replaced
/// atomically.
fn write_files<const N: usize>(
    dir: &StudyDir,
    o: &Outcome,
    t: &Tables,
    more: [(&str, String); N],
) -> Result<Vec<PathBuf>, StudyError> {
    let tables = [
        ("dlc.csv", dlc_csv(&t.dlc, &o.variants)),
        ("delta_dlc.csv", delta_csv(&t.delta, &o.variants)),
        (
            "metrics.csv",
            metrics_csv(&[(Method::Time, &t.metrics)], false, &o.variants),
        ),
    ];
    write_named(dir, tables.into_iter().chain(more))
}

/// Write each `(name, text)` into `dir`, replaced atomically.
fn write_named<'a>(
    dir: &StudyDir,
    files: impl IntoIterator<Item = (&'a str, String)>,
) -> Result<Vec<PathBuf>, StudyError> {
    files
        .into_iter()
        .map(|(name, text)| dir.write(name, text.as_bytes()))
        .collect()
}

/// Every model's name and doc.
fn docs(catalog: &Catalog, c: &StudyConfig) -> Result<Vec<(String, &'static str)>, StudyError> {
    c.models
        .iter()
        .map(|m| Ok((m.clone(), model_doc(catalog, m)?)))
        .collect()
}

/// Write `dlc.csv`, `delta_dlc.csv`, `metrics.csv` (each with a first column `method`) and
/// `report.md` of the spectral study `sp` of `c` into `dir`, each replaced atomically.
pub fn write_spectral_tables(
    catalog: &Catalog,
    dir: &StudyDir,
    c: &StudyConfig,
    sp: &SpectralOutcome,
) -> Result<Vec<PathBuf>, StudyError> {
    let variants = Variants::of(catalog, c)?;
    let docs = docs(catalog, c)?;
    let docs: Vec<(&str, &str)> = docs.iter().map(|(m, d)| (m.as_str(), *d)).collect();
    write_named(
        dir,
        [
            (
                "dlc.csv",
                dlc_csv_methods(&[(Method::Spectral, &sp.dlc)], &variants),
            ),
            (
                "delta_dlc.csv",
                delta_csv_methods(&[(Method::Spectral, &sp.delta)], &variants),
            ),
            (
                "metrics.csv",
                metrics_csv(&[(Method::Spectral, &sp.metrics)], true, &variants),
            ),
            ("report.md", spectral_md(c, &variants, sp, &docs)),
        ],
    )
}

/// [`write_tables`] of a time-domain study `o` beside its spectral study `sp`: the tables
/// with a first column `method` (the time-domain rows, then the spectral ones), and
/// `report.md` with the spectral sections and the per-cell comparison after the
/// time-domain report. [`Tables`] holds the time-domain rows.
pub fn write_tables_both(
    catalog: &Catalog,
    dir: &StudyDir,
    o: &Outcome,
    sp: &SpectralOutcome,
) -> Result<Tables, StudyError> {
    let (mut tables, mut report) = time_tables(catalog, o)?;
    spectral_sections(&mut report, &o.config, &o.variants, sp);
    comparison_md(&mut report, &o.config, &tables.dlc, sp);
    tables.files = write_named(
        dir,
        [
            (
                "dlc.csv",
                dlc_csv_methods(
                    &[(Method::Time, &tables.dlc), (Method::Spectral, &sp.dlc)],
                    &o.variants,
                ),
            ),
            (
                "delta_dlc.csv",
                delta_csv_methods(
                    &[(Method::Time, &tables.delta), (Method::Spectral, &sp.delta)],
                    &o.variants,
                ),
            ),
            (
                "metrics.csv",
                metrics_csv(
                    &[
                        (Method::Time, &tables.metrics),
                        (Method::Spectral, &sp.metrics),
                    ],
                    true,
                    &o.variants,
                ),
            ),
            ("report.md", report),
        ],
    )?;
    Ok(tables)
}

/// The tables of a sensitivity and the files they were written to.
#[derive(Debug)]
pub struct SensitivityTables {
    /// The study's tables (every variant).
    pub tables: Tables,
    /// The sensitivity rows, ranked.
    pub rows: Vec<SensitivityRow>,
}

/// Compute the sensitivity of `o` (run with the variants of `plan`) and write `dlc.csv`,
/// `delta_dlc.csv`, `metrics.csv`, `sensitivity.csv` and `report.md` into `dir`, each
/// replaced atomically.
pub fn write_sensitivity(
    catalog: &Catalog,
    dir: &StudyDir,
    o: &Outcome,
    plan: &Plan,
) -> Result<SensitivityTables, StudyError> {
    let t = tables(catalog, o)?;
    let rows = sensitivity_rows(o, plan);
    let report = sensitivity_md(o, plan, &rows, &t.decays);
    let mut tables = Tables {
        dlc: t.dlc,
        delta: t.delta,
        metrics: t.metrics,
        also: Vec::new(),
        decays: t.decays,
        files: Vec::new(),
        warnings: t.warnings,
    };
    tables.files = write_files(
        dir,
        o,
        &tables,
        [
            ("sensitivity.csv", sensitivity_csv(&rows)),
            ("report.md", report),
        ],
    )?;
    Ok(SensitivityTables { tables, rows })
}

/// Compute the tables of `o` and write `dlc.csv`, `delta_dlc.csv`, `metrics.csv` and
/// `report.md` into its
/// directory `dir`, each replaced atomically. The files depend only on the configuration
/// and the journal; the models are those of `catalog`.
pub fn write_tables(catalog: &Catalog, dir: &StudyDir, o: &Outcome) -> Result<Tables, StudyError> {
    let (mut tables, report) = time_tables(catalog, o)?;
    tables.files = write_files(dir, o, &tables, [("report.md", report)])?;
    Ok(tables)
}

/// The time-domain tables of `o` (no files yet) and the text of its `report.md`.
fn time_tables(catalog: &Catalog, o: &Outcome) -> Result<(Tables, String), StudyError> {
    let t = tables(catalog, o)?;
    let also = also_compared(catalog, o, &t.delta)?;
    let docs = docs(catalog, &o.config)?;
    let docs: Vec<(&str, &str)> = docs.iter().map(|(m, d)| (m.as_str(), *d)).collect();
    let report = report_md(o, &t.dlc, &t.delta, &t.metrics, &also, &t.decays, &docs);
    let tables = Tables {
        dlc: t.dlc,
        delta: t.delta,
        metrics: t.metrics,
        also,
        decays: t.decays,
        files: Vec::new(),
        warnings: t.warnings,
    };
    Ok((tables, report))
}
