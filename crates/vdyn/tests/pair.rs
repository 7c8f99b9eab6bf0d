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
