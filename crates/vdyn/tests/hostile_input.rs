//! Hostile but realistic input through the binary: a numerical blow-up is refused before it
//! is called physics, work that cannot fit in memory or time is refused before it starts,
//! and every message names the value, the place and a fix that works.

mod common;

use std::process::Stdio;
use std::time::{Duration, Instant};

use common::{bin, fails_with, scratch, stderr, vdyn, QUARTER};

const TINY: [&str; 8] = [
    "--roads",
    "A",
    "--speeds",
    "60",
    "--length",
    "200",
    "--no-plots",
    "--no-progress",
];

fn study(out: &str, extra: &[&str]) -> Vec<String> {
    ["study", "--out", out]
        .iter()
        .chain(&TINY)
        .chain(extra)
        .map(|s| s.to_string())
        .collect()
}

/// `simulate` of the quarter car on road A at `speed` km/h into `out`, then `extra`.
fn simulate(speed: &str, out: &str, extra: &[&str]) -> Vec<String> {
    [
        "simulate",
        "--model",
        "quarter_car",
        "--road",
        "A",
        "--speed",
        speed,
        "--out",
        out,
    ]
    .iter()
    .chain(extra)
    .map(|s| s.to_string())
    .collect()
}

fn run(args: &[String]) -> std::process::Output {
    bin().args(args).output().expect("run vdyn")
}

#[test]
fn an_axle_mass_in_tonnes_is_refused_as_an_unstable_step_not_called_physics() {
    // Today's study integrates, blows up at t = 0.003 s and reports the vehicle "thrown off
    // the road", exit 0.
    let d = scratch("tonnes").join("s");
    let o = run(&study(d.to_str().unwrap(), &["--set", "mA_t=0.75"]));
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    for needle in [
        "RK4 with dt = 0.001 s is unstable",
        "axle_",
        "needs dt ≤ 5.32e-5 s",
        "Use --dt 2e-5 or smaller",
        "`mA_t` = 0.75 kg is 0.001 × its spec default 750 kg",
    ] {
        assert!(err.contains(needle), "`{err}` should contain `{needle}`");
    }
    assert!(!err.contains("thrown off the road") && !d.join("study.json").exists());
    // The suggested step works (the physics is fine at 20 µs: a short run shows it).
    let o = run(&study(
        d.to_str().unwrap(),
        &["--set", "mA_t=0.75", "--dt", "2e-5", "--transient", "2"],
    ));
    assert!(o.status.success(), "{}", stderr(&o));
    // The bump scenario refuses it the same way.
    fails_with(
        &["bump", "--set", "mA_t=0.75", "--speeds", "10"],
        1,
        "RK4 with dt = 0.001 s is unstable",
    );
}

/// `vdyn args` ends within `limit`; its output.
fn within(limit: Duration, args: &[String]) -> std::process::Output {
    let mut child = bin()
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("vdyn {args:?} still runs after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    child.wait_with_output().unwrap()
}

/// `vdyn args` is refused (exit 1) within 20 s with every one of `needles` in its message.
fn refused_quickly(args: &[String], needles: &[&str]) {
    let o = within(Duration::from_secs(20), args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{err}` should contain `{n}`");
    }
}

#[test]
fn work_beyond_memory_or_time_is_refused_before_it_starts() {
    let base = scratch("bounds");
    let out = |n: &str| base.join(n).to_str().unwrap().to_string();
    let quick = Duration::from_secs(20);
    // A billion seeds, as the issue typed them: today `1e9` is refused by the parser and
    // 1000000000 allocates until the kernel kills the process.
    refused_quickly(
        &["study", "--out", &out("seeds"), "--seeds", "1e9"].map(String::from),
        &[
            "1000000000 seed(s) make 1.08e11 scenarios",
            "of memory",
            "use --seeds",
        ],
    );
    // A tenth of a nanosecond step: ≈ 10¹² steps, far beyond the default 24 h, and the
    // record's 1.2e11 samples would need terabytes for the aggregate force's positions:
    // refused for the memory first.
    refused_quickly(
        &study(&out("dt"), &["--dt", "1e-10"]),
        &[
            "integration steps",
            "TB of memory",
            "of memory are available",
        ],
    );
    // A transient of three years: 10¹¹ steps within the memory, beyond the default 24 h.
    refused_quickly(
        &study(&out("long"), &["--transient", "1e8"]),
        &["integration steps", "--max-hours"],
    );
    // A speed so low that a record never ends.
    refused_quickly(
        &study(&out("slow"), &["--speeds", "1e-300"]),
        &["at 1e-300 km/h", "2^53"],
    );
    // A hundred thousand threads for two scenarios: never more threads than scenarios.
    let o = within(quick, &study(&out("threads"), &["--threads", "100000"]));
    assert!(o.status.success(), "{}", stderr(&o));
    fails_with(
        &["study", "--seeds", "2.5"],
        2,
        "expected a whole number ≥ 0 (e.g. 20 or 1e6), got `2.5`",
    );
    fails_with(
        &study(&out("t0"), &["--threads", "0"])
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
        1,
        "--threads must be at least 1",
    );
    // simulate: a 200-hour record at a microsecond step, 58 TB of CSV.
    refused_quickly(
        &simulate("0.01", &out("run.csv"), &["--dt", "1e-6"]),
        &["≈ 58 TB of disk, but", "--every N"],
    );
}

#[test]
fn an_output_path_of_the_wrong_kind_is_named_with_a_fix() {
    let d = scratch("out-kind");
    let file = d.join("afile");
    std::fs::write(&file, "not a study").unwrap();
    let f = file.to_str().unwrap();
    // Today: "File exists (os error 17)".
    fails_with(
        &study(f, &[]).iter().map(String::as_str).collect::<Vec<_>>(),
        1,
        &format!("the study directory {f} is an existing file, not a directory"),
    );
    let dir = d.to_str().unwrap();
    fails_with(
        &simulate("60", dir, &[])
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
        1,
        &format!("--out {dir} is a directory: give the name of the CSV file to write"),
    );
    fails_with(
        &["bump", "--out", dir],
        1,
        &format!("--out {dir} is a directory"),
    );
}

#[test]
fn measured_files_from_spreadsheets_are_read_or_named() {
    let d = scratch("measured");
    let sim = d.join("sim.csv");
    let o = vdyn(&["bump", "--speeds", "10", "--out", sim.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&sim).unwrap();
    let again = d.join("again.csv");
    let compare = |measured: &std::path::Path| {
        vdyn(&[
            "bump",
            "--speeds",
            "10",
            "--measured",
            measured.to_str().unwrap(),
            "--out",
            again.to_str().unwrap(),
        ])
    };
    // A byte-order mark and Windows line ends, as a spreadsheet saves them. Today: "no
    // column `speed_kmh`".
    let bom = d.join("bom.csv");
    std::fs::write(&bom, format!("\u{feff}{}", text.replace('\n', "\r\n"))).unwrap();
    let o = compare(&bom);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("| 10 | 1.0000 | 1.0000 | 1.0000 |"),
        "{stdout}"
    );
    // Semicolons: named, with the export that works.
    let semi = d.join("semi.csv");
    std::fs::write(&semi, text.replace(',', ";")).unwrap();
    let o = compare(&semi);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        err.contains("line 1: the header is separated by `;`") && err.contains("comma delimited"),
        "{err}"
    );
    // A constant channel: no correlation, said so. Today: "0.0000" or a number made of
    // rounding noise.
    let constant = d.join("constant.csv");
    let mut c = String::from("speed_kmh,t,xi4,xi4_minus_z4,z4_acc\n");
    for i in 0..=50 {
        c.push_str(&format!("10,{},0.1,0.1,0.1\n", -1.0 + 0.1 * i as f64));
    }
    std::fs::write(&constant, c).unwrap();
    let o = compare(&constant);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("| 10 | – (1) | – (2) | – (3) |")
            && stdout.contains(
                "(1) r(ξ4−z4) at 10 km/h: the measured values are constant, so r is undefined"
            ),
        "{stdout}"
    );
    assert!(!stdout.contains("0.0000"), "{stdout}");
}

#[test]
fn the_transient_advice_is_a_value_the_command_accepts() {
    // An undamped quarter car: the advice used to be `--transient inf` (refused) or a
    // transient of 4.6 million years.
    let d = scratch("transient");
    let args = |out: &std::path::Path, extra: &[&str]| -> Vec<String> {
        common::study_args(out, &[&QUARTER[..], &["--length", "200"], extra].concat())
    };
    let o = run(&args(
        &d.join("undamped"),
        &["--set", "cs=0", "--set", "ct=0"],
    ));
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("is practically undamped")
            && err.contains("the overrides `cs` = 0, `ct` = 0 remove damping")
            && !err.contains("--transient"),
        "{err}"
    );
    // A lightly damped one: the advised transient, taken as advised, silences the warning.
    let o = run(&args(&d.join("light"), &["--set", "cs=3"]));
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    let advised = err
        .split("use --transient ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .unwrap_or_else(|| panic!("no advice in `{err}`"));
    let o = run(&args(
        &d.join("advised"),
        &["--set", "cs=3", "--transient", advised],
    ));
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(!err.contains("warning: the transient"), "{err}");
}

#[test]
fn a_parameter_the_statics_cannot_take_names_its_coordinate_and_default() {
    // Today: "stiffness matrix singular at coordinate #1", and 1e308 written with 308 zeros.
    let d = scratch("statics").join("s");
    let o = run(&[
        "study",
        "--out",
        d.to_str().unwrap(),
        "--models",
        "quarter_car",
        "--set",
        "ks=1e308",
    ]
    .map(String::from));
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cannot set `ks` = 1e308 N/m in model `quarter_car` (spec default ")
            && err.contains(" N/m): with it the statics fail")
            && err.contains("coordinate `wheel.z`")
            && !err.contains("#1"),
        "{err}"
    );
}

#[test]
fn setting_errors_name_the_flag_and_no_unrelated_speed() {
    let d = scratch("flags").join("s");
    let out = d.to_str().unwrap();
    for (extra, needle) in [
        (
            &["--ramp", "-1"][..],
            "road fade-in (--ramp, s) must be zero or positive, got -1",
        ),
        (
            &["--transient", "-3"][..],
            "discarded transient (--transient, s) must be zero or positive, got -3",
        ),
        (
            &["--integrator", "dp45", "--rtol", "-1"][..],
            "DP45 tolerances --rtol -1 --atol 1e-9",
        ),
        (
            &["--dt", "0"][..],
            "time step (--dt, s) must be positive, got 0",
        ),
        (&["--runaway", "-5"][..], "runaway bound (--runaway, m)"),
    ] {
        let o = run(&study(out, extra));
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{extra:?}: {err}");
        assert!(
            err.contains(needle) && !err.contains("km/h"),
            "{extra:?}: `{err}` should contain `{needle}` and name no speed"
        );
    }
    // A bench that would run for days is refused before it starts.
    refused_quickly(
        &["bench", "--model", "quarter_car", "--steps", "100000000000"].map(String::from),
        &["use --steps 50331648 or fewer"],
    );
}

#[test]
fn an_orifice_exponent_that_would_overflow_is_refused_before_any_run() {
    // `beta = 1e6` used to run until |w'|^beta overflowed (t = 3.649 s: "diverged").
    let d = scratch("beta").join("s");
    let o = run(&[
        "study",
        "--out",
        d.to_str().unwrap(),
        "--models",
        "tractor_semitrailer_air",
        "--set",
        "beta=1e6",
    ]
    .map(String::from));
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains(
            "cannot set `beta` = 1000000 in model `tractor_semitrailer_air` (spec default 1.8): argument `beta` of element `air_4L` must be at most 4"
        ),
        "{err}"
    );
}
