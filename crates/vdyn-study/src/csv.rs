//! `dlc.csv` and `delta_dlc.csv`. Numbers are written in Rust's shortest round-trip form,
//! so the files are exact and bit-reproducible.

use std::fmt::Write as _;

use crate::delta::{DeltaRow, DlcRow};

/// Header of `dlc.csv`.
pub const DLC_HEADER: &str = "model,road,speed_kmh,axle,dlc,dlc_stderr,liftoff_fraction";
/// Header of `delta_dlc.csv`.
pub const DELTA_HEADER: &str =
    "axle,road,speed_kmh,dlc_leaf,dlc_air,delta_dlc_pct,delta_dlc_stderr_pct";

/// The text of `dlc.csv`: one row per model, road, speed and axle (every axle of the model).
pub fn dlc_csv(rows: &[DlcRow]) -> String {
    let mut s = String::from(DLC_HEADER);
    s.push('\n');
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            r.model, r.road, r.speed_kmh, r.axle, r.dlc, r.dlc_stderr, r.liftoff_fraction
        );
    }
    s
}

/// The text of `delta_dlc.csv`: one row per compared axle, road and speed.
pub fn delta_csv(rows: &[DeltaRow]) -> String {
    let mut s = String::from(DELTA_HEADER);
    s.push('\n');
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            r.axle, r.road, r.speed_kmh, r.dlc_leaf, r.dlc_air, r.delta_pct, r.delta_stderr_pct
        );
    }
    s
}
