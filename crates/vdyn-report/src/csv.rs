//! `dlc.csv`, `delta_dlc.csv` and `metrics.csv`. Numbers are written in Rust's shortest round-trip form,
//! so the files are exact and bit-reproducible. A study with parameter variants has a first
//! column `variant` ([`Variants::label`]). Every column is described in the crate's README
//! ("Output files").

use std::fmt::Write as _;

use vdyn_study::{DeltaRow, DlcRow, Method, MetricRow, Variants};

/// Header of `dlc.csv`.
pub const DLC_HEADER: &str = "model,road,speed_kmh,axle,dlc,dlc_stderr,liftoff_fraction";
/// Header of `delta_dlc.csv`: the compared models by name (`baseline_model` is the
/// reference of ΔDLC), then per axle, road and speed their DLCs and
/// `delta_dlc_pct = (dlc_baseline − dlc_variant)/dlc_baseline·100` with its standard error.
pub const DELTA_HEADER: &str = "axle,road,speed_kmh,baseline_model,variant_model,dlc_baseline,dlc_variant,delta_dlc_pct,delta_dlc_stderr_pct";

/// Header of `metrics.csv`: one road-damage metric (`vdyn_sim::METRICS`) of one axle, or of
/// the `vehicle`, per row; `estimate` says how it was formed (`sample`: from the simulated
/// force history; `gaussian`: the Gaussian formula of a DLC).
pub const METRICS_HEADER: &str = "model,road,speed_kmh,axle,metric,estimate,value";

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

/// The text of a table with `header`: the rows of each part by `line`, each after a column
/// `method` when `methods` (the rows of each method in turn).
fn table<R>(
    header_text: &str,
    parts: &[(Method, &[R])],
    methods: bool,
    variants: &Variants,
    line: impl Fn(&mut String, &R),
) -> String {
    let mut s = header(header_text, variants);
    if methods {
        s.insert_str(0, "method,");
    }
    for (m, rows) in parts {
        for r in *rows {
            if methods {
                let _ = write!(s, "{m},");
            }
            line(&mut s, r);
        }
    }
    s
}

/// The text of `dlc.csv`: one row per model, variant, road, speed and axle (every axle of
/// the model).
pub fn dlc_csv(rows: &[DlcRow], variants: &Variants) -> String {
    table(
        DLC_HEADER,
        &[(Method::Time, rows)],
        false,
        variants,
        |s, r| {
            dlc_line(s, r, variants, false);
        },
    )
}

/// One `dlc.csv` row. `methods` (a file of [`dlc_csv_methods`]): probabilities below 1e-6
/// (Gaussian ones) in exponent form, shortest round-trip (`2.2e-272`, not 272 zeros), and
/// the `stop_contact` column (empty for a simulated row).
fn dlc_line(s: &mut String, r: &DlcRow, variants: &Variants, methods: bool) {
    let probability = |p: f64| {
        if methods && p > 0.0 && p < 1e-6 {
            format!("{p:e}")
        } else {
            p.to_string()
        }
    };
    let lift = probability(r.liftoff_fraction);
    let stop = match (methods, r.stop_contact) {
        (false, _) => String::new(),
        (true, None) => ",".to_string(),
        (true, Some(p)) => format!(",{}", probability(p)),
    };
    let _ = writeln!(
        s,
        "{}{},{},{},{},{},{},{}{}",
        variant_cell(variants, r.variant),
        r.model,
        r.road,
        r.speed_kmh,
        r.axle,
        r.dlc,
        r.dlc_stderr,
        lift,
        stop
    );
}

/// The text of `dlc.csv` of a study by `--method spectral` or `both`: a first column
/// `method` (`time`, `spectral`), then [`dlc_csv`]'s, the rows of each method in turn. A
/// spectral row's `dlc_stderr` is 0, its `liftoff_fraction` the Gaussian probability, and a
/// last column `stop_contact` the Gaussian probability that a travel stop moving with the
/// axle is in contact (empty for a time-domain row; both below 1e-6 in exponent form).
pub fn dlc_csv_methods(parts: &[(Method, &[DlcRow])], variants: &Variants) -> String {
    table(
        &format!("{DLC_HEADER},stop_contact"),
        parts,
        true,
        variants,
        |s, r| {
            dlc_line(s, r, variants, true);
        },
    )
}

/// The text of `delta_dlc.csv`: one row per variant, compared axle, road and speed.
pub fn delta_csv(rows: &[DeltaRow], variants: &Variants) -> String {
    table(
        DELTA_HEADER,
        &[(Method::Time, rows)],
        false,
        variants,
        |s, r| {
            delta_line(s, r, variants);
        },
    )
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
    table(DELTA_HEADER, parts, true, variants, |s, r| {
        delta_line(s, r, variants);
    })
}

/// The text of `metrics.csv`, with a first column `method` when `methods` (a study by
/// `--method spectral` or `both`): one row per model, variant, road, speed, axle (then the
/// vehicle) and metric, in table order.
pub fn metrics_csv(parts: &[(Method, &[MetricRow])], methods: bool, variants: &Variants) -> String {
    table(METRICS_HEADER, parts, methods, variants, |s, r| {
        let _ = writeln!(
            s,
            "{}{},{},{},{},{},{},{}",
            variant_cell(variants, r.variant),
            r.model,
            r.road,
            r.speed_kmh,
            r.axle_label(),
            r.metric.name,
            r.estimate,
            r.value
        );
    })
}
