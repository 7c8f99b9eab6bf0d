//! `dlc.csv` and `delta_dlc.csv`. Numbers are written in Rust's shortest round-trip form,
//! so the files are exact and bit-reproducible. A study with parameter variants has a first
//! column `variant` ([`Variants::label`]). Every column is described in the crate's README
//! ("Output files").

use std::fmt::Write as _;

use crate::delta::{DeltaRow, DlcRow};
use crate::variants::Variants;

/// Header of `dlc.csv`.
pub const DLC_HEADER: &str = "model,road,speed_kmh,axle,dlc,dlc_stderr,liftoff_fraction";
/// Header of `delta_dlc.csv`: the compared models by name (`baseline_model` is the
/// reference of ΔDLC), then per axle, road and speed their DLCs and
/// `delta_dlc_pct = (dlc_baseline − dlc_variant)/dlc_baseline·100` with its standard error.
pub const DELTA_HEADER: &str = "axle,road,speed_kmh,baseline_model,variant_model,dlc_baseline,dlc_variant,delta_dlc_pct,delta_dlc_stderr_pct";

/// The header `header`, with the `variant` column first when the study varies parameters.
fn header(header: &str, variants: &Variants) -> String {
    if variants.varied() {
        format!("variant,{header}\n")
    } else {
        format!("{header}\n")
    }
}

/// The `variant` cell of variant `k` (with its comma), or nothing.
fn variant_cell(variants: &Variants, k: usize) -> String {
    if variants.varied() {
        format!("{},", variants.label(k))
    } else {
        String::new()
    }
}

/// The text of `dlc.csv`: one row per model, variant, road, speed and axle (every axle of
/// the model).
pub fn dlc_csv(rows: &[DlcRow], variants: &Variants) -> String {
    let mut s = header(DLC_HEADER, variants);
    for r in rows {
        let _ = writeln!(
            s,
            "{}{},{},{},{},{},{},{}",
            variant_cell(variants, r.variant),
            r.model,
            r.road,
            r.speed_kmh,
            r.axle,
            r.dlc,
            r.dlc_stderr,
            r.liftoff_fraction
        );
    }
    s
}

/// The text of `delta_dlc.csv`: one row per variant, compared axle, road and speed.
pub fn delta_csv(rows: &[DeltaRow], variants: &Variants) -> String {
    let mut s = header(DELTA_HEADER, variants);
    for r in rows {
        let _ = writeln!(
            s,
            "{}{},{},{},{},{},{},{},{},{}",
            variant_cell(variants, r.variant),
            r.axle,
            r.road,
            r.speed_kmh,
            r.baseline_model,
            r.variant_model,
            r.dlc_baseline,
            r.dlc_variant,
            r.delta_pct,
            r.delta_stderr_pct
        );
    }
    s
}
