//! The `vdyn` binary end to end: errors name the problem and exit non-zero; `models --json`
//! parses; a tiny study writes every file without NaN; `simulate` and `bump` write their
//! CSVs; a killed study resumes to the same files as a straight one.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{fails_with, scratch, stderr, study_args, vdyn, SLOW};

#[test]
fn bad_input_is_named_and_exits_non_zero() {
    let d = scratch("bad");
    let out = d.join("s");
    let out = out.to_str().unwrap();
    fails_with(&["study", "--bogus"], 2, "--bogus");
    fails_with(&["frobnicate"], 2, "frobnicate");
    fails_with(
        &["study", "--out", out, "--models", "nope"],
        1,
        "unknown model `nope`",
    );
    fails_with(
        &["study", "--out", out, "--roads", "A,Z"],
        1,
        "unknown road class `Z`",
    );
    fails_with(
        &["study", "--out", out, "--speeds", "-10"],
        1,
        "speed (--speeds, km/h) must be positive, got -10",
    );
    fails_with(
        &["study", "--out", out, "--length", "0"],
        1,
        "road length (--length, m) must be positive, got 0",
    );
    fails_with(
        &["study", "--out", out, "--set", "no_such=1"],
        1,
        "unknown parameter `no_such`",
    );
    // Two values for one parameter: refused, not the last silently kept.
    fails_with(
        &["study", "--out", out, "--set", "g=9.81", "--set", "g=11"],
        1,
        "parameter override `g` is listed twice",
    );
    fails_with(
        &[
            "simulate",
            "--model",
            "quarter_car",
            "--road",
            "C",
            "--speed",
            "60",
            "--set",
            "ks=3e5",
            "--set",
            "ks=4e5",
        ],
        1,
        "parameter override `ks` is listed twice",
    );
    fails_with(
        &[
            "simulate", "--model", "nope", "--road", "C", "--speed", "60",
        ],
        1,
        "unknown model `nope`",
    );
    fails_with(
        &[
            "simulate",
            "--model",
            "quarter_car",
            "--road",
            "C",
            "--speed",
            "-60",
        ],
        1,
        "--speed must be positive, got -60 km/h",
    );
    fails_with(
        &[
            "simulate",
            "--model",
            "quarter_car",
            "--road",
            "X",
            "--speed",
            "60",
        ],
        1,
        "unknown road class `X`",
    );
    fails_with(
        &[
            "simulate",
            "--model",
            "quarter_car",
            "--road",
            "C",
            "--speed",
            "60",
            "--length",
            "0",
        ],
        1,
        "road length (--length, m) must be positive, got 0",
    );
    fails_with(
        &["bump", "--speeds", "10,-5"],
        1,
        "speed must be positive, got -5",
    );
    fails_with(&["bump", "--model", "nope"], 1, "unknown model `nope`");
    assert!(
        !Path::new(out).exists(),
        "invalid settings create no output"
    );
}

#[test]
fn models_json_parses() {
    let o = vdyn(&["models", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("valid JSON");
    let models = v.as_array().expect("an array");
    let leaf = models
        .iter()
        .find(|m| m["name"] == "tractor_semitrailer_leaf")
        .expect("the leaf model is listed");
    let n = leaf["coordinates"].as_u64().unwrap();
    assert_eq!(leaf["states"].as_u64().unwrap(), 2 * n);
    assert!(models
        .iter()
        .any(|m| m["name"] == "tractor_semitrailer_air"));
    let table = vdyn(&["models"]);
    assert!(String::from_utf8_lossy(&table.stdout).contains("quarter_car"));
}

const TABLES: [&str; 4] = ["dlc.csv", "delta_dlc.csv", "metrics.csv", "report.md"];

#[test]
fn a_tiny_study_writes_every_file_without_nan() {
    let d = scratch("tiny").join("study");
    let out = d.to_str().unwrap();
    let o = vdyn(&[
        "study",
        "--out",
        out,
        "--roads",
        "A,C",
        "--speeds",
        "40,80",
        "--length",
        "200",
        "--transient",
        "5",
        "--threads",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in TABLES.iter().chain(&["study.json", "scenarios.jsonl"]) {
        assert!(d.join(f).is_file(), "{f} missing");
    }
    for fig in [
        "fig11_axle_forces",
        "fig12_dlc_vs_speed",
        "fig13_delta_dlc_map",
    ] {
        for ext in ["svg", "png"] {
            let p = d.join(format!("{fig}.{ext}"));
            assert!(
                std::fs::metadata(&p)
                    .map(|m| m.len() > 1000)
                    .unwrap_or(false),
                "{}",
                p.display()
            );
        }
    }
    for f in TABLES {
        let text = std::fs::read_to_string(d.join(f)).unwrap();
        assert!(
            !text.contains("NaN") && !text.contains("inf"),
            "{f} has a non-finite value"
        );
    }
    let dlc = std::fs::read_to_string(d.join("dlc.csv")).unwrap();
    assert!(dlc.starts_with("model,road,speed_kmh,axle,dlc,dlc_stderr,liftoff_fraction\n"));
    let delta = std::fs::read_to_string(d.join("delta_dlc.csv")).unwrap();
    assert!(delta.starts_with(
        "axle,road,speed_kmh,baseline_model,variant_model,dlc_baseline,dlc_variant,delta_dlc_pct,delta_dlc_stderr_pct\n"
    ));
    let metrics = std::fs::read_to_string(d.join("metrics.csv")).unwrap();
    assert!(metrics.starts_with("model,road,speed_kmh,axle,metric,estimate,value\n"));
    assert!(metrics.contains(",vehicle,aggregate_p95,sample,"));
    assert_eq!(delta.lines().count(), 1 + 3 * 2 * 2);
    for row in delta.lines().skip(1) {
        assert!(
            row.contains(",tractor_semitrailer_leaf,tractor_semitrailer_air,"),
            "each row names the baseline, then the variant: {row}"
        );
    }
    let report = std::fs::read_to_string(d.join("report.md")).unwrap();
    for needle in [
        "# Dynamic load coefficient: leaf vs air suspension",
        "- baseline `tractor_semitrailer_leaf`",
        "- variant `tractor_semitrailer_air`",
        "### Axle 4",
        "### Axle 5",
        "### Axle 6",
        "**mean**",
        "DLC ranges",
    ] {
        assert!(report.contains(needle), "report.md lacks {needle}");
    }
}

#[test]
fn simulate_writes_the_outputs_as_deviations() {
    let d = scratch("simulate");
    let csv = d.join("run.csv");
    let o = vdyn(&[
        "simulate",
        "--model",
        "tractor_semitrailer_air",
        "--road",
        "C",
        "--speed",
        "60",
        "--length",
        "200",
        "--transient",
        "3",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let models: serde_json::Value =
        serde_json::from_slice(&vdyn(&["models", "--json"]).stdout).unwrap();
    let air = models
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "tractor_semitrailer_air")
        .unwrap();
    let mut expected = String::from("t");
    for n in air["outputs"].as_array().unwrap() {
        expected.push_str(&format!(",{}_dev", n.as_str().unwrap()));
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(expected.as_str()));
    // 200 m at 60 km/h is 12 s: 12000 steps of 1 ms.
    assert_eq!(lines.clone().count(), 12_000);
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(first.len(), air["outputs"].as_array().unwrap().len() + 1);
    assert!(
        (first[0] - 3.001).abs() < 1e-9,
        "rows start after the transient"
    );
    assert!(first.iter().all(|v| v.is_finite()));
}

#[test]
fn bump_runs_and_compares_with_measurements() {
    let d = scratch("bump");
    let sim = d.join("bump.csv");
    let o = vdyn(&["bump", "--speeds", "10,30", "--out", sim.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&sim).unwrap();
    assert!(text.starts_with("speed_kmh,t,xi4,xi4_minus_z4,z4_acc\n"));
    // Compared with itself: r = 1, error of the highest value 0.
    let again = d.join("again.csv");
    let o = vdyn(&[
        "bump",
        "--speeds",
        "10,30",
        "--measured",
        sim.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("| 10 | 1.0000 | 1.0000 | 1.0000 |"),
        "{stdout}"
    );
    assert!(stdout.contains("| 30 | 0.00 | 0.00 | 0.00 |"), "{stdout}");
    let bad = d.join("bad.csv");
    std::fs::write(&bad, "speed_kmh,t,xi4\n10,0,1\n").unwrap();
    fails_with(
        &[
            "bump",
            "--measured",
            bad.to_str().unwrap(),
            "--out",
            again.to_str().unwrap(),
        ],
        1,
        "xi4_minus_z4",
    );
}

#[test]
fn a_killed_study_resumes_to_the_same_files() {
    let base = scratch("kill");
    let args =
        |out: &Path, threads: &str| study_args(out, &[&SLOW[..], &["--threads", threads]].concat());
    let killed = base.join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args(args(&killed, "2"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let journal = killed.join("scenarios.jsonl");
    let t0 = Instant::now();
    loop {
        let lines = std::fs::read_to_string(&journal)
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if lines >= 2 || t0.elapsed() > Duration::from_secs(30) {
            break;
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let _ = child.kill();
    let _ = child.wait();
    let done_before = std::fs::read_to_string(&journal)
        .unwrap_or_default()
        .lines()
        .count();
    println!("killed after {done_before} of 24 scenarios");

    let resumed = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args(args(&killed, "2"))
        .output()
        .unwrap();
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    let msg = stderr(&resumed);
    assert!(msg.contains("from earlier runs"), "{msg}");
    // The killed run could not release its lock: the rerun takes it over and says whose.
    assert!(
        msg.contains("took over the lock of a run that ended without releasing it (pid "),
        "{msg}"
    );

    let straight = base.join("straight");
    let o = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args(args(&straight, "1"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    for f in TABLES {
        let a = std::fs::read(killed.join(f)).unwrap();
        let b = std::fs::read(straight.join(f)).unwrap();
        assert!(
            a == b,
            "{f} differs between the killed-and-resumed and the straight study"
        );
    }
    // Resuming with different settings is refused, naming the setting.
    let mut other = args(&killed, "2");
    let i = other.iter().position(|a| a == "1000").unwrap();
    other[i] = "900".into();
    let o = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args(&other)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("length_m"), "{}", stderr(&o));
}
