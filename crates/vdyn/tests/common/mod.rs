//! Helpers shared by the end-to-end tests of the `vdyn` binary.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_vdyn"))
}

/// Run `vdyn args` to completion.
pub fn vdyn(args: &[&str]) -> Output {
    bin().args(args).output().expect("run vdyn")
}

/// Start `vdyn args` in the background, output discarded.
pub fn spawn(args: &[String]) -> Child {
    bin()
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start vdyn")
}

/// The standard error of a finished run.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh, empty scratch directory for test `name`.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vdyn-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `vdyn args` exits with `code` and its standard error contains `needle`.
pub fn fails_with(args: &[&str], code: i32, needle: &str) {
    let o = vdyn(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(code), "vdyn {args:?}: {err}");
    assert!(
        err.contains(needle),
        "vdyn {args:?}: `{err}` should contain `{needle}`"
    );
}

/// Lines in the file at `path` (0 if it does not exist).
pub fn lines(path: &Path) -> usize {
    std::fs::read_to_string(path)
        .map(|t| t.lines().count())
        .unwrap_or(0)
}

/// Wait until `cond` holds (polling every 2 ms), at most `limit`; true if it did.
pub fn wait_for(limit: Duration, mut cond: impl FnMut() -> bool) -> bool {
    let t0 = Instant::now();
    while t0.elapsed() < limit {
        if cond() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    cond()
}

/// A study of 24 scenarios (both semi-trailers, roads A–D, 20–40 km/h, 1 km) that runs for a
/// few seconds: long enough to be interrupted or found busy.
pub const SLOW: [&str; 11] = [
    "--roads",
    "A,B,C,D",
    "--speeds",
    "20,30,40",
    "--length",
    "1000",
    "--transient",
    "5",
    "--no-plots",
    "--no-progress",
    "--seed=1",
];

/// The smallest study: the quarter car on road A at 60 km/h (with `--length 200`, ≈ 30 ms a
/// run).
pub const QUARTER: [&str; 10] = [
    "--models",
    "quarter_car",
    "--roads",
    "A",
    "--speeds",
    "60",
    "--no-plots",
    "--no-progress",
    "--threads",
    "1",
];

/// `study` arguments into `out`: `extra` then `--out out`.
pub fn study_args(out: &Path, extra: &[&str]) -> Vec<String> {
    std::iter::once("study")
        .chain(extra.iter().copied())
        .map(String::from)
        .chain(["--out".to_string(), out.to_str().unwrap().to_string()])
        .collect()
}

/// A small study with the ΔDLC pair: 12 scenarios of both semi-trailers (roads A and C at
/// 40, 60 and 80 km/h on 400 m), about a second in all.
pub const SMALL: [&str; 9] = [
    "--roads",
    "A,C",
    "--speeds",
    "40,60,80",
    "--length",
    "400",
    "--transient",
    "5",
    "--no-progress",
];

/// `vdyn command` with the [`SMALL`] study, `extra`, then `--out out`.
pub fn small(command: &str, out: &Path, extra: &[&str]) -> Vec<String> {
    std::iter::once(command)
        .chain(SMALL)
        .chain(extra.iter().copied())
        .map(String::from)
        .chain(["--out".to_string(), out.display().to_string()])
        .collect()
}

/// Run `vdyn args`, which must succeed (`what` names it in the failure).
pub fn succeeds(args: &[String], what: &str) -> Output {
    let o = bin().args(args).output().expect("run vdyn");
    assert!(o.status.success(), "{what}: {}", stderr(&o));
    o
}

/// The output files of study directory `d` (journals, locks and folders aside), sorted.
pub fn outputs(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .flatten()
        .filter(|e| e.path().is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.') && n != "scenarios.jsonl")
        .collect();
    v.sort();
    v
}

/// Study directory `b` has the output files of `a`, the tables and `study.json` among them,
/// byte for byte, and no other.
pub fn assert_same_outputs(a: &Path, b: &Path) {
    let names = outputs(a);
    assert_eq!(names, outputs(b));
    for must in ["study.json", "dlc.csv", "delta_dlc.csv", "report.md"] {
        assert!(
            names.iter().any(|n| n == must),
            "{must} missing in {}",
            a.display()
        );
    }
    for n in &names {
        let (x, y) = (
            std::fs::read(a.join(n)).unwrap(),
            std::fs::read(b.join(n)).unwrap(),
        );
        assert!(
            x == y,
            "{n} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}
