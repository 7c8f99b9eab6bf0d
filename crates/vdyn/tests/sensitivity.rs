//! `vdyn study --sweep` and `vdyn sensitivity` end to end: a parameter variant gives the
//! numbers of the same study run with `--set`, bit for bit; a model without the varied
//! parameter runs its nominal scenarios only; the sensitivity's changes are those of two
//! plain studies, and a second run resumes without computing anything.

mod common;

use std::collections::HashMap;
use std::path::Path;

use common::{fails_with, lines, scratch, stderr, vdyn};

/// A small paired study: the paper's pair on road C at 60 km/h, 200 m of road.
const CELL: [&str; 12] = [
    "--roads",
    "C",
    "--speeds",
    "60",
    "--length",
    "200",
    "--transient",
    "5",
    "--no-progress",
    "--threads",
    "2",
    "--no-plots",
];

fn run(args: &[&str]) -> String {
    let o = vdyn(args);
    assert!(o.status.success(), "vdyn {args:?}: {}", stderr(&o));
    stderr(&o)
}

fn study(out: &Path, extra: &[&str]) {
    let mut args = vec!["study", "--out", out.to_str().unwrap()];
    args.extend(CELL);
    args.extend(extra);
    run(&args);
}

/// `delta_dlc.csv` rows by (variant label or "", axle): the ΔDLC column as text.
fn delta(dir: &Path) -> HashMap<(String, String), String> {
    let text = std::fs::read_to_string(dir.join("delta_dlc.csv")).unwrap();
    let mut rows = text.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (axle, pct) = (col("axle"), col("delta_dlc_pct"));
    let variant = header.iter().position(|h| *h == "variant");
    rows.map(|l| {
        let f: Vec<&str> = l.split(',').collect();
        let v = variant.map_or(String::new(), |i| f[i].to_string());
        ((v, f[axle].to_string()), f[pct].to_string())
    })
    .collect()
}

#[test]
fn a_sweep_variant_is_the_study_with_that_set_and_runs_a_model_only_where_it_changes() {
    let d = scratch("sweep");
    study(&d.join("sweep"), &["--sweep", "c_pivot=25,200"]);
    study(&d.join("lo"), &["--set", "c_pivot=25"]);
    study(&d.join("hi"), &["--set", "c_pivot=200"]);
    let sweep = delta(&d.join("sweep"));
    for (label, plain) in [("c_pivot=25", "lo"), ("c_pivot=200", "hi")] {
        let plain = delta(&d.join(plain));
        for a in ["4", "5", "6"] {
            assert_eq!(
                sweep[&(label.to_string(), a.to_string())],
                plain[&(String::new(), a.to_string())],
                "{label}, axle {a}"
            );
        }
    }
    // c_pivot is a leaf parameter: the leaf model runs both values, the air model once.
    assert_eq!(lines(&d.join("sweep").join("scenarios.jsonl")), 3);
    let report = std::fs::read_to_string(d.join("sweep").join("report.md")).unwrap();
    assert!(report.contains("variant `c_pivot=25`") && report.contains("variant `c_pivot=200`"));
}

#[test]
fn bad_sweeps_and_sensitivity_flags_are_refused_naming_them() {
    let d = scratch("bad-sweep");
    let out = d.join("s");
    let out = out.to_str().unwrap();
    fails_with(
        &["study", "--sweep", "c_pivot=1,x", "--out", out],
        2,
        "`x` is not a number",
    );
    fails_with(
        &["study", "--sweep", "no_such=1,2", "--out", out],
        1,
        "no_such",
    );
    fails_with(
        &[
            "study",
            "--sweep",
            "c_pivot=1",
            "--sweep",
            "c_pivot=2",
            "--out",
            out,
        ],
        1,
        "`c_pivot` is swept twice",
    );
    fails_with(
        &["sensitivity", "--sweep", "c_pivot=1,2", "--out", out],
        1,
        "leave out --sweep",
    );
    fails_with(
        &["sensitivity", "--param", "no_such", "--only", "--out", out],
        1,
        "no_such",
    );
    fails_with(
        &["sensitivity", "--param", "c_pivot=5,1", "--out", out],
        2,
        "the low end must be below the high end",
    );
    fails_with(
        &["sensitivity", "--models", "quarter_car", "--out", out],
        1,
        "needs a pair",
    );
    assert!(!Path::new(out).join("sensitivity.csv").exists());
}

/// `sensitivity.csv` as rows of named fields.
fn sensitivity(dir: &Path) -> Vec<HashMap<String, String>> {
    let text = std::fs::read_to_string(dir.join("sensitivity.csv")).unwrap();
    let mut rows = text.lines();
    let header: Vec<String> = rows.next().unwrap().split(',').map(String::from).collect();
    rows.map(|l| {
        header
            .iter()
            .cloned()
            .zip(l.split(',').map(String::from))
            .collect()
    })
    .collect()
}

#[test]
fn a_sensitivity_is_two_plain_studies_per_parameter_and_resumes() {
    let d = scratch("sensitivity");
    let out = d.join("sens");
    let mut args = vec![
        "sensitivity",
        "--only",
        "--param",
        "c_pivot",
        "--param",
        "c_tyre=1500,3000",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(CELL.iter().filter(|a| **a != "--no-plots"));
    let first = run(&args);
    let rows = sensitivity(&out);
    assert_eq!(rows.len(), 6, "two parameters × three axles");
    // c_pivot is the leaf model's only: the air model's DLC does not move at all.
    for r in rows.iter().filter(|r| r["parameter"] == "c_pivot") {
        assert_eq!(r["dlc_variant_change_low"], "0");
        assert_eq!(r["dlc_variant_change_high"], "0");
        assert_eq!((r["low"].as_str(), r["high"].as_str()), ("25", "200"));
    }
    // Every change is the difference of two plain studies' ΔDLC.
    study(&d.join("nominal"), &[]);
    study(&d.join("tyre_lo"), &["--set", "c_tyre=1500"]);
    study(&d.join("tyre_hi"), &["--set", "c_tyre=3000"]);
    let nominal = delta(&d.join("nominal"));
    for (end, dir) in [("low", "tyre_lo"), ("high", "tyre_hi")] {
        let plain = delta(&d.join(dir));
        for a in ["4", "5", "6"] {
            let key = (String::new(), a.to_string());
            let expected: f64 =
                plain[&key].parse::<f64>().unwrap() - nominal[&key].parse::<f64>().unwrap();
            let r = rows
                .iter()
                .find(|r| r["parameter"] == "c_tyre" && r["axle"] == a)
                .unwrap();
            let got: f64 = r[&format!("delta_dlc_change_{end}_pct")].parse().unwrap();
            assert!(
                (got - expected).abs() <= 1e-12 * expected.abs().max(1.0),
                "c_tyre {end}, axle {a}: {got} vs {expected}"
            );
            let se: f64 = r[&format!("delta_dlc_change_{end}_stderr_pct")]
                .parse()
                .unwrap();
            assert!(se.is_finite() && se >= 0.0, "{se}");
        }
    }
    // Ranked: the first parameter's largest change is at least the second's.
    let effect = |name: &str| {
        rows.iter()
            .filter(|r| r["parameter"] == name)
            .flat_map(|r| {
                ["low", "high"].map(|e| {
                    r[&format!("delta_dlc_change_{e}_pct")]
                        .parse::<f64>()
                        .unwrap()
                        .abs()
                })
            })
            .fold(0.0, f64::max)
    };
    let (top, second) = (&rows[0]["parameter"], &rows[3]["parameter"]);
    assert!(effect(top) >= effect(second), "{top} ranks above {second}");
    for f in [
        "tornado_delta_dlc.svg",
        "tornado_delta_dlc.png",
        "report.md",
    ] {
        assert!(out.join(f).exists(), "{f}: {first}");
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("## Parameters ranked by effect"),
        "{report}"
    );
    // Again: everything is in the journal.
    let csv = std::fs::read_to_string(out.join("sensitivity.csv")).unwrap();
    let again = run(&args);
    assert!(again.contains(" 0 computed now"), "{again}");
    assert_eq!(
        std::fs::read_to_string(out.join("sensitivity.csv")).unwrap(),
        csv
    );
}
