//! The study engine: bit-identical results whatever the thread count and interruption
//! history, resume without recomputation, configuration checks, failures recorded.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use vdyn_report::write_tables;
use vdyn_study::{
    engine::{self, Progress, Quiet, RunOptions, JOURNAL_FILE},
    Pair, ScenarioKey, StudyConfig, StudyDir, StudyError,
};

use crate::common::paper;

/// A short study: both semi-trailer variants, roads A and C, two speeds, 200 m of road.
fn tiny() -> StudyConfig {
    StudyConfig {
        roads: vec!["A".into(), "C".into()],
        speeds_kmh: vec![40.0, 80.0],
        length_m: 200.0,
        transient_s: 5.0,
        ..StudyConfig::default()
    }
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vdyn-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn opts(threads: usize) -> RunOptions<'static> {
    RunOptions {
        threads: Some(threads),
        ..RunOptions::default()
    }
}

const OUTPUTS: [&str; 4] = ["dlc.csv", "delta_dlc.csv", "metrics.csv", "report.md"];

fn run_and_write(dir: &Path, c: &StudyConfig, o: &RunOptions<'_>) -> engine::Outcome {
    let dir = StudyDir::open(dir).unwrap();
    let out = engine::run(&paper(), &dir, c, o, &Quiet).unwrap();
    write_tables(&paper(), &dir, &out).unwrap();
    out
}

fn run(dir: &Path, c: &StudyConfig, o: &RunOptions<'_>) -> Result<engine::Outcome, StudyError> {
    engine::run(&paper(), &StudyDir::open(dir)?, c, o, &Quiet)
}

fn assert_same_files(a: &Path, b: &Path) {
    for f in OUTPUTS {
        let x = std::fs::read(a.join(f)).unwrap();
        let y = std::fs::read(b.join(f)).unwrap();
        assert!(
            x == y,
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

#[test]
fn one_and_two_threads_give_identical_files() {
    let c = tiny();
    let (d1, d2) = (scratch("t1"), scratch("t2"));
    let o1 = run_and_write(&d1, &c, &opts(1));
    let o2 = run_and_write(&d2, &c, &opts(2));
    assert!(o1.complete() && o2.complete());
    assert_eq!(o1.computed, 8);
    assert_same_files(&d1, &d2);
    let dlc = std::fs::read_to_string(d1.join("dlc.csv")).unwrap();
    assert_eq!(dlc.lines().count(), 1 + 2 * 2 * 2 * 6);
    let text: String = OUTPUTS
        .iter()
        .map(|f| std::fs::read_to_string(d1.join(f)).unwrap())
        .collect();
    assert!(!text.contains("NaN") && !text.contains("inf"));
    // A second run finds everything done.
    let again = run_and_write(&d1, &c, &opts(2));
    assert_eq!((again.computed, again.reused), (0, 8));
    assert_same_files(&d1, &d2);
}

struct CancelAfter<'a> {
    n: usize,
    seen: AtomicUsize,
    flag: &'a AtomicBool,
}

impl Progress for CancelAfter<'_> {
    fn finished(&self, _key: &ScenarioKey, _error: Option<&str>) {
        if self.seen.fetch_add(1, Ordering::SeqCst) + 1 >= self.n {
            self.flag.store(true, Ordering::SeqCst);
        }
    }
}

/// Every lane width gives the same files: 8 lanes of AVX-512, 4 of AVX2 and one portable
/// lane (whichever this CPU has), with one and two threads, so neither the batch a scenario
/// shares nor how many scenarios run at once changes a number.
#[test]
fn every_lane_width_and_thread_count_gives_identical_files() {
    let c = tiny();
    let reference = scratch("lanes-single");
    let one = RunOptions {
        threads: Some(1),
        isa: Some(vdyn_sim::Isa::Single),
        ..RunOptions::default()
    };
    assert!(run_and_write(&reference, &c, &one).complete());
    for isa in vdyn_sim::Isa::ALL.into_iter().filter(|i| i.available()) {
        for threads in [1, 2] {
            let d = scratch(&format!("lanes-{}-{threads}", isa.name()));
            let o = RunOptions {
                threads: Some(threads),
                isa: Some(isa),
                ..RunOptions::default()
            };
            assert!(run_and_write(&d, &c, &o).complete());
            assert_same_files(&reference, &d);
        }
    }
}

#[test]
fn interrupted_then_resumed_equals_straight() {
    let c = tiny();
    let straight = scratch("straight");
    run_and_write(&straight, &c, &opts(1));

    let resumed = scratch("resumed");
    // First part: stop starting new scenarios after three have finished.
    let flag = AtomicBool::new(false);
    let cancel = CancelAfter {
        n: 3,
        seen: AtomicUsize::new(0),
        flag: &flag,
    };
    let o = RunOptions {
        threads: Some(2),
        cancel: Some(&flag),
        ..RunOptions::default()
    };
    let first = engine::run(
        &paper(),
        &StudyDir::open(&resumed).unwrap(),
        &c,
        &o,
        &cancel,
    )
    .unwrap();
    assert!(
        first.computed >= 3 && first.computed < 8,
        "{}",
        first.computed
    );
    assert!(!first.missing.is_empty());
    // A kill in the middle of a write leaves a truncated last line.
    let journal = resumed.join(JOURNAL_FILE);
    let text = std::fs::read_to_string(&journal).unwrap();
    let first_line = text.lines().next().unwrap();
    std::fs::write(
        &journal,
        format!("{text}{}", &first_line[..first_line.len() / 2]),
    )
    .unwrap();

    let second = run_and_write(&resumed, &c, &opts(2));
    assert!(second.complete());
    assert_eq!(
        second.reused, first.computed,
        "done scenarios are not recomputed"
    );
    assert_eq!(second.computed, 8 - first.computed);
    assert_eq!(second.ignored_lines, 1, "the truncated line is ignored");
    assert_same_files(&straight, &resumed);
    // The journal holds exactly one line per scenario.
    let lines = std::fs::read_to_string(&journal).unwrap();
    assert_eq!(lines.lines().count(), 8);

    // Limit: compute a few, then the rest.
    let limited = scratch("limited");
    let o = RunOptions {
        threads: Some(2),
        limit: Some(5),
        ..RunOptions::default()
    };
    let part = run_and_write(&limited, &c, &o);
    assert_eq!((part.computed, part.missing.len()), (5, 3));
    run_and_write(&limited, &c, &opts(1));
    assert_same_files(&straight, &limited);
}

#[test]
fn a_different_configuration_is_refused_unless_fresh() {
    let c = tiny();
    let d = scratch("mismatch");
    let limit = RunOptions {
        threads: Some(2),
        limit: Some(1),
        ..RunOptions::default()
    };
    run(&d, &c, &limit).unwrap();
    let other = StudyConfig {
        length_m: 300.0,
        ..tiny()
    };
    let err = run(&d, &other, &limit).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, StudyError::Mismatch { .. }), "{msg}");
    assert!(
        msg.contains("length_m") && msg.contains("200") && msg.contains("300"),
        "{msg}"
    );
    let fresh = RunOptions {
        fresh: true,
        ..limit
    };
    let o = run(&d, &other, &fresh).unwrap();
    assert_eq!((o.computed, o.reused), (1, 0));
}

#[test]
fn an_rk4_step_beyond_the_stability_limit_is_refused_naming_the_mode() {
    let d = scratch("unstable-step");
    // 40 ms is beyond the limit of the leaf equalizers' rocker modes, which the dampers at
    // the spring seats (Eqs. A7, A10) overdamp into a fast relaxation (rate 2290 1/s).
    let c = StudyConfig {
        dt_s: 0.04,
        ..tiny()
    };
    let msg = run(&d, &c, &opts(1)).unwrap_err().to_string();
    println!("{msg}");
    assert!(
        msg.contains("RK4 with dt = 0.04 s is unstable for model `tractor_semitrailer_leaf`")
            && msg.contains("rocker_")
            && msg.contains("a relaxation mode, rate 2290 1/s")
            && msg.contains("needs dt ≤ 0.00122 s")
            && msg.contains("Use --dt 0.001 or smaller"),
        "{msg}"
    );
    // The case: an axle mass typed in tonnes. Today's study would call the blow-up
    // at t = 0.003 s the vehicle leaving the model's range.
    let tonnes = StudyConfig {
        overrides: vec!["mA_t=0.75".parse().unwrap()],
        ..tiny()
    };
    let msg = run(&d, &tonnes, &opts(1)).unwrap_err().to_string();
    println!("{msg}");
    assert!(
        msg.contains("RK4 with dt = 0.001 s is unstable")
            && msg.contains("axle_")
            && msg.contains("`mA_t` = 0.75 kg is 0.001 × its spec default 750 kg")
            && msg.contains("with the spec defaults the largest stable step is 0.00122 s"),
        "{msg}"
    );
    assert!(
        !d.join("study.json").exists(),
        "a refused study writes nothing"
    );
    // The suggested step passes the check.
    let step: f64 = msg
        .split("Use --dt ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .expect("a suggested step");
    vdyn_study::check_rk4_steps(
        &paper(),
        &StudyConfig {
            dt_s: step,
            ..tonnes
        },
    )
    .unwrap();
}

#[test]
fn a_step_that_blows_up_is_refined_and_named() {
    // 13.3 ms is within the linear stability limit of the air model (at the equilibrium),
    // but on road F at 100 km/h the air columns blow up within a second. The engine re-runs
    // with finer steps until one stays in range and records that run, with a note naming
    // what happened.
    let c = StudyConfig {
        models: vec!["tractor_semitrailer_air".into()],
        pair: None,
        roads: vec!["F".into()],
        speeds_kmh: vec![100.0],
        length_m: 200.0,
        dt_s: 0.0133,
        transient_s: 5.0,
        batches: 4,
        ..StudyConfig::default()
    };
    let d = scratch("diverge");
    let o = run_and_write(&d, &c, &opts(2));
    assert!(o.failures.is_empty(), "{:?}", o.failures);
    let r = &o.records[0];
    let note = r.refined.as_deref().expect("refined");
    println!("{}: {note}", r.key);
    assert!(
        note.starts_with("with RK4, dt = 13.3 ms: blew up at t = ")
            && note.contains("the run stays in range: this record"),
        "{note}"
    );
    assert!(r.axles.iter().all(|a| a.dlc.is_finite()));
    let report = std::fs::read_to_string(d.join("report.md")).unwrap();
    assert!(report.contains("Recomputed with a finer step") && !report.contains("NaN"));
    // Nothing is recomputed on resume.
    let again = run(&d, &c, &opts(2)).unwrap();
    assert_eq!((again.computed, again.records.len()), (0, 1));
}

#[test]
fn a_vehicle_thrown_off_the_road_is_outside_the_model_range_not_a_failure() {
    // Road F at 100 km/h: the road's vertical acceleration is far above g and the tractor is
    // thrown; the finer-step confirmation run leaves the bounds too.
    let c = StudyConfig {
        models: vec!["tractor_semitrailer_leaf".into()],
        pair: None,
        roads: vec!["F".into()],
        speeds_kmh: vec![100.0],
        // The default 2 km realisation (seed 1): the tractor is thrown within 4 s, so the
        // run is short.
        ..StudyConfig::default()
    };
    let d = scratch("thrown");
    let o = run_and_write(&d, &c, &opts(2));
    assert_eq!(o.failures.len(), 1, "{:?}", o.records.len());
    let f = &o.failures[0];
    println!("{}: {}", f.key, f.error);
    assert!(f.out_of_range, "{}", f.error);
    assert!(
        f.error.starts_with("left the model's range")
            && f.error
                .contains("(confirmed with RK4, dt = 0.25 ms: left the model's range"),
        "{}",
        f.error
    );
    let report = std::fs::read_to_string(d.join("report.md")).unwrap();
    assert!(report.contains("outside the model's range"));
}

#[test]
fn invalid_configurations_are_rejected_with_the_setting_named() {
    let d = scratch("invalid");
    let cases: Vec<(StudyConfig, &str)> = vec![
        (
            StudyConfig {
                models: vec!["no_such_model".into()],
                ..tiny()
            },
            "no_such_model",
        ),
        (
            StudyConfig {
                models: vec!["tractor_semitrailer_leaf".into(), "quarter_car".into()],
                ..tiny()
            },
            "the ΔDLC variant `tractor_semitrailer_air` is not one of the study's models",
        ),
        (
            StudyConfig {
                pair: Some(Pair {
                    baseline: "tractor_semitrailer_leaf".into(),
                    variant: "tractor_semitrailer_leaf".into(),
                }),
                ..tiny()
            },
            "both `tractor_semitrailer_leaf`",
        ),
        (
            StudyConfig {
                models: vec!["tractor_semitrailer_leaf".into(), "quarter_car".into()],
                pair: Some(Pair {
                    baseline: "tractor_semitrailer_leaf".into(),
                    variant: "quarter_car".into(),
                }),
                ..tiny()
            },
            "model `quarter_car` has no axle `4` to compare",
        ),
        (
            StudyConfig {
                roads: vec!["Q".into()],
                ..tiny()
            },
            "road class `Q`",
        ),
        (
            StudyConfig {
                speeds_kmh: vec![-10.0],
                ..tiny()
            },
            "speed",
        ),
        (
            StudyConfig {
                length_m: 0.0,
                ..tiny()
            },
            "road length",
        ),
        (
            StudyConfig {
                length_m: 50.0,
                ..tiny()
            },
            "longest wavelength",
        ),
        (
            StudyConfig {
                dt_s: 0.0,
                ..tiny()
            },
            "time step",
        ),
        (
            StudyConfig {
                overrides: vec!["no_param=1".parse().unwrap()],
                ..tiny()
            },
            "unknown parameter `no_param`",
        ),
        (
            StudyConfig {
                overrides: vec!["c_tire_dual=1".parse().unwrap()],
                ..tiny()
            },
            "derived",
        ),
    ];
    for (c, needle) in cases {
        let err = run(&d, &c, &opts(1)).unwrap_err().to_string();
        assert!(err.contains(needle), "`{err}` should name `{needle}`");
    }
}

/// Rewrite every journal line of `model` in `dir` as if an earlier build of it (content
/// hash `hash`) had computed it, and `study.json`'s record of its hash likewise: what a
/// spec edit and a rebuild leave behind.
fn as_if_computed_by_another_build(dir: &Path, model: &str, hash: &str) {
    let journal = dir.join(JOURNAL_FILE);
    let text = std::fs::read_to_string(&journal).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let mut v: serde_json::Value = serde_json::from_str(line).unwrap();
        if v["key"]["model"] == model {
            v["model_hash"] = hash.into();
        }
        out.push_str(&v.to_string());
        out.push('\n');
    }
    std::fs::write(&journal, out).unwrap();
    let study = dir.join("study.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&study).unwrap()).unwrap();
    assert!(
        v["model_hashes"][model].is_string(),
        "study.json records the hash"
    );
    v["model_hashes"][model] = hash.into();
    std::fs::write(&study, v.to_string()).unwrap();
}

#[test]
fn a_changed_model_is_recomputed_and_an_unchanged_one_reused() {
    let c = tiny();
    let (d, fresh) = (scratch("changed"), scratch("changed-fresh"));
    let first = run_and_write(&d, &c, &opts(2));
    assert_eq!(first.computed, 8);
    // Every journal line carries its model's content hash and the line format.
    let journal = std::fs::read_to_string(d.join(JOURNAL_FILE)).unwrap();
    for line in journal.lines() {
        let v: serde_json::Value = serde_json::from_str(line).unwrap();
        assert_eq!(v["format"], vdyn_study::identity::JOURNAL_FORMAT);
        assert_eq!(v["model_hash"].as_str().map(str::len), Some(16));
    }
    let leaf = vdyn_study::LEAF_MODEL;
    as_if_computed_by_another_build(&d, leaf, "0123456789abcdef");
    let again = run_and_write(&d, &c, &opts(2));
    // The leaf's 4 scenarios again, the air model's 4 reused.
    assert_eq!((again.computed, again.reused), (4, 4));
    assert_eq!(again.changed_lines.get(leaf), Some(&4));
    assert_eq!(again.changed_models.len(), 1);
    assert_eq!(again.changed_models[0].0, leaf);
    assert_eq!(
        again.changed_models[0].1.as_deref(),
        Some("0123456789abcdef")
    );
    // The tables are those of a fresh study: the old lines were not used.
    run_and_write(&fresh, &c, &opts(1));
    assert_same_files(&d, &fresh);
    // study.json records the hashes now, so the next run reuses everything.
    let third = run_and_write(&d, &c, &opts(2));
    assert_eq!((third.computed, third.reused), (0, 8));
    assert!(third.changed_models.is_empty());
}

/// Rewrite every journal line of `dir` as vdyn wrote it before the road-damage metrics:
/// line format 2, no `metrics` of the axles or the vehicle.
fn as_if_written_before_the_metrics(dir: &Path) {
    let journal = dir.join(JOURNAL_FILE);
    let text = std::fs::read_to_string(&journal).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let mut v: serde_json::Value = serde_json::from_str(line).unwrap();
        v["format"] = 2.into();
        if let Some(o) = v.as_object_mut() {
            o.remove("metrics");
        }
        for a in v["axles"].as_array_mut().into_iter().flatten() {
            if let Some(o) = a.as_object_mut() {
                o.remove("metrics");
            }
        }
        out.push_str(&v.to_string());
        out.push('\n');
    }
    std::fs::write(&journal, out).unwrap();
}

#[test]
fn a_study_written_before_the_metrics_resumes_and_recomputes_its_lines() {
    let c = tiny();
    let (d, fresh) = (scratch("format2"), scratch("format2-fresh"));
    let first = run_and_write(&d, &c, &opts(2));
    assert_eq!(first.computed, 8);
    // Every line has the metrics: each axle its two, the vehicle its aggregate force.
    let journal = std::fs::read_to_string(d.join(JOURNAL_FILE)).unwrap();
    for line in journal.lines() {
        let v: serde_json::Value = serde_json::from_str(line).unwrap();
        assert!(
            v["metrics"]["aggregate_p95"]
                .as_f64()
                .is_some_and(|x| x > 1.0),
            "{line}"
        );
        for a in v["axles"].as_array().unwrap() {
            assert!(a["metrics"]["fourth_power"].as_f64().is_some(), "{line}");
            assert!(a["metrics"]["stress_factor"].as_f64().is_some(), "{line}");
        }
    }
    as_if_written_before_the_metrics(&d);
    // The study.json of the earlier vdyn is this one's (its fingerprint is unchanged), so the
    // study resumes; its lines of format 2 are not used but computed again, and counted.
    let again = run_and_write(&d, &c, &opts(2));
    assert_eq!((again.computed, again.reused), (8, 0));
    assert_eq!(again.other_format_lines, 8);
    run_and_write(&fresh, &c, &opts(1));
    assert_same_files(&d, &fresh);
    // Computed again, the old lines stay in the journal but are no longer reported.
    let third = run_and_write(&d, &c, &opts(2));
    assert_eq!(
        (third.computed, third.reused, third.other_format_lines),
        (0, 8, 0)
    );
}

#[test]
fn a_shard_refuses_a_study_whose_model_changed_naming_it() {
    let c = tiny();
    let d = scratch("changed-shard");
    let shard = |k| {
        let dir = StudyDir::open_shard(&d, format!("{k}/2").parse().unwrap()).unwrap();
        engine::run(&paper(), &dir, &c, &opts(1), &Quiet)
    };
    let first = shard(1).unwrap();
    assert_eq!(first.computed, 4);
    let air = vdyn_study::AIR_MODEL;
    let path = d.join("study.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    v["model_hashes"][air] = "fedcba9876543210".into();
    std::fs::write(&path, v.to_string()).unwrap();
    let Err(e) = shard(2) else {
        panic!("a shard of a changed model must be refused");
    };
    let msg = e.to_string();
    assert!(
        matches!(e, StudyError::ModelChanged(_))
            && msg.contains(air)
            && msg.contains("fedcba9876543210")
            && msg.contains("2/2"),
        "{msg}"
    );
}
