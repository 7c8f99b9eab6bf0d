//! The ΔDLC pair on the command line: --baseline/--variant, with --leaf/--air as the paper's
//! names; a pair outside the study's models is an error, not an empty table.

mod common;

use common::{fails_with, scratch, stderr, vdyn, QUARTER};

#[test]
fn a_pair_outside_the_models_is_refused_naming_it() {
    let out = scratch("pair").join("s");
    let out = out.to_str().unwrap();
    // Before, `--leaf X` without `--models` exited 0 with an empty delta_dlc.csv.
    fails_with(
        &["study", "--leaf", "quarter_car", "--out", out],
        1,
        "the ΔDLC baseline `quarter_car` is not one of the study's models (tractor_semitrailer_leaf, tractor_semitrailer_air)",
    );
    fails_with(
        &["study", "--variant", "no_such_model", "--out", out],
        1,
        "unknown model `no_such_model`",
    );
    fails_with(
        &[
            "study",
            "--models",
            "quarter_car",
            "--baseline",
            "quarter_car",
            "--variant",
            "quarter_car",
            "--out",
            out,
        ],
        1,
        "both `quarter_car`",
    );
    fails_with(
        &["study", "--baseline", "a", "--leaf", "b", "--out", out],
        2,
        "cannot be used with",
    );
    assert!(!std::path::Path::new(out).join("delta_dlc.csv").exists());
}

#[test]
fn a_study_without_the_paper_s_pair_has_no_delta_and_says_so() {
    let out = scratch("no-pair").join("s");
    let mut args = vec![
        "study",
        "--length",
        "200",
        "--transient",
        "5",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(QUARTER);
    let o = vdyn(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let delta = std::fs::read_to_string(out.join("delta_dlc.csv")).unwrap();
    assert_eq!(delta.lines().count(), 1, "only the header: {delta}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("No ΔDLC: the study compares no pair of models."),
        "{report}"
    );
}

#[test]
fn every_other_model_is_compared_side_by_side_with_its_spec_doc() {
    let out = scratch("side-by-side").join("s");
    let o = vdyn(&[
        "study",
        "--models",
        "tractor_semitrailer_leaf,tractor_semitrailer_leaf_frame_dampers,tractor_semitrailer_air,quarter_car",
        "--roads",
        "C",
        "--speeds",
        "60",
        "--length",
        "200",
        "--transient",
        "5",
        "--no-plots",
        "--no-progress",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains(
            "## ΔDLC against `tractor_semitrailer_air`, side by side: `tractor_semitrailer_leaf` / `tractor_semitrailer_leaf_frame_dampers`"
        ),
        "{report}"
    );
    // Each reading in its spec's words; the quarter car has no axle 4 and is left out.
    assert!(report.contains("- `tractor_semitrailer_leaf`: Six-axle tractor semi-trailer"));
    assert!(report.contains(
        "- `tractor_semitrailer_leaf_frame_dampers`: Variant of tractor_semitrailer_leaf with the semi-trailer's dampers between frame and axle"
    ));
    assert!(!report.contains("`quarter_car` /"), "{report}");
    let row = report
        .lines()
        .skip_while(|l| !l.starts_with("| axle | `tractor_semitrailer_leaf` |"))
        .nth(2)
        .unwrap_or_default()
        .to_string();
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    assert_eq!(cells[1], "4", "{row}");
    assert!(
        cells[2].parse::<f64>().is_ok() && cells[3].parse::<f64>().is_ok(),
        "{row}"
    );
}
