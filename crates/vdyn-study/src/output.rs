//! Write a study's tables: `dlc.csv`, `delta_dlc.csv` and `report.md`.

use std::path::PathBuf;

use crate::csv::{delta_csv, dlc_csv};
use crate::delta::{delta_rows, dlc_rows, DeltaRow, DlcRow};
use crate::dir::StudyDir;
use crate::engine::Outcome;
use crate::error::StudyError;
use crate::modal::{slowest_decay, Decay};
use crate::report::report_md;

/// The tables of a study and the files they were written to.
#[derive(Debug)]
pub struct Tables {
    /// DLC rows.
    pub dlc: Vec<DlcRow>,
    /// ΔDLC rows.
    pub delta: Vec<DeltaRow>,
    /// The slowest decaying mode of each model.
    pub decays: Vec<Decay>,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// Warnings about the settings (e.g. a transient shorter than 5 decay times).
    pub warnings: Vec<String>,
}

/// Smallest transient, in decay times of the slowest mode, that is not warned about.
pub const MIN_TRANSIENT_DECAYS: f64 = 5.0;

/// Compute the tables of `o` and write `dlc.csv`, `delta_dlc.csv` and `report.md` into its
/// directory `dir`, each replaced atomically. The files depend only on the configuration
/// and the journal.
pub fn write_tables(dir: &StudyDir, o: &Outcome) -> Result<Tables, StudyError> {
    let c = &o.config;
    let dlc = dlc_rows(c, &o.records);
    let delta = delta_rows(c, &o.records);
    let mut decays = Vec::new();
    let mut warnings = Vec::new();
    for m in &c.models {
        if let Some(d) = slowest_decay(m, &c.overrides)? {
            if c.transient_s < MIN_TRANSIENT_DECAYS * d.tau_s {
                warnings.push(format!(
                    "the transient of {} s is shorter than {MIN_TRANSIENT_DECAYS} decay times of the slowest mode of `{m}` ({:.2} s at {:.3} Hz): use --transient {:.0} or more",
                    c.transient_s, d.tau_s, d.natural_hz, (MIN_TRANSIENT_DECAYS * d.tau_s).ceil()
                ));
            }
            decays.push(d);
        }
    }
    let report = report_md(o, &dlc, &delta, &decays);
    let mut files = Vec::new();
    for (name, text) in [
        ("dlc.csv", dlc_csv(&dlc)),
        ("delta_dlc.csv", delta_csv(&delta)),
        ("report.md", report),
    ] {
        files.push(dir.write(name, text.as_bytes())?);
    }
    Ok(Tables {
        dlc,
        delta,
        decays,
        files,
        warnings,
    })
}
