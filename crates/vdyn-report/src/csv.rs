//! `dlc.csv` and `delta_dlc.csv`. Numbers are written in Rust's shortest round-trip form,
//! so the files are exact and bit-reproducible. A study with parameter variants has a first
//! column `variant` ([`Variants::label`]). Every column is described in the crate's README
//! ("Output files").

use std::fmt::Write as _;

use vdyn_study::Method;
use vdyn_study::Variants;
use vdyn_study::{DeltaRow, DlcRow};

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
        dlc_line(&mut s, r, variants, false);
    }
    s
}

/// One `dlc.csv` row. `exponent`: a lift-off value below 1e-6 (a Gaussian probability)
/// in exponent form, shortest round-trip (`2.2e-272`, not 272 zeros).
fn dlc_line(s: &mut String, r: &DlcRow, variants: &Variants, exponent: bool) {
    let lift = r.liftoff_fraction;
    let lift = if exponent && lift > 0.0 && lift < 1e-6 {
        format!("{lift:e}")
    } else {
        lift.to_string()
    };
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
        lift
    );
}

/// The text of `dlc.csv` of a study by `--method spectral` or `both`: a first column
/// `method` (`time`, `spectral`), then [`dlc_csv`]'s, the rows of each method in turn. A
/// spectral row's `dlc_stderr` is 0 and its `liftoff_fraction` the Gaussian probability
/// (below 1e-6 in exponent form).
pub fn dlc_csv_methods(parts: &[(Method, &[DlcRow])], variants: &Variants) -> String {
    let mut s = format!("method,{}", header(DLC_HEADER, variants));
    for (m, rows) in parts {
        for r in *rows {
            let _ = write!(s, "{m},");
            dlc_line(&mut s, r, variants, true);
        }
    }
    s
}

/// The text of `delta_dlc.csv`: one row per variant, compared axle, road and speed.
pub fn delta_csv(rows: &[DeltaRow], variants: &Variants) -> String {
    let mut s = header(DELTA_HEADER, variants);
    for r in rows {
        delta_line(&mut s, r, variants);
    }
    s
}

fn delta_line(s: &mut String, r: &DeltaRow, variants: &Variants) {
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

/// The text of `delta_dlc.csv` of a study by `--method spectral` or `both`: a first column
/// `method`, then [`delta_csv`]'s (a spectral row's standard error is 0).
pub fn delta_csv_methods(parts: &[(Method, &[DeltaRow])], variants: &Variants) -> String {
    let mut s = format!("method,{}", header(DELTA_HEADER, variants));
    for (m, rows) in parts {
        for r in *rows {
            let _ = write!(s, "{m},");
            delta_line(&mut s, r, variants);
        }
    }
    s
}
