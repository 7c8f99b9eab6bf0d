//! The study directory as a small database, end to end through the binary: one run at a
//! time (a second run, `--fresh` included, is refused naming the holder), journal lines of
//! another configuration are never used, and a failed write (a full disk) leaves the
//! previous files in place and exits non-zero naming the file.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use common::{bin, lines, scratch, spawn, stderr, study_args, wait_for, QUARTER, SLOW};

const TABLES: [&str; 4] = ["dlc.csv", "delta_dlc.csv", "metrics.csv", "report.md"];

fn slow(out: &Path, extra: &[&str]) -> Vec<String> {
    study_args(out, &[&SLOW[..], &["--threads", "1"], extra].concat())
}

fn run(args: &[String]) -> std::process::Output {
    bin().args(args).output().expect("run vdyn")
}

#[test]
fn a_busy_directory_refuses_a_second_run_and_fresh_naming_the_holder() {
    let d = scratch("busy").join("s");
    let first = spawn(&slow(&d, &[]));
    let journal = d.join("scenarios.jsonl");
    assert!(
        wait_for(Duration::from_secs(60), || lines(&journal) >= 1),
        "the first run never finished a scenario"
    );
    let holder = format!("pid {}", first.id());
    // The same settings (a duplicate resume), other settings, and --fresh: all refused while
    // the first run holds the directory, each naming it.
    for extra in [
        &[][..],
        &["--batches", "10"][..],
        &["--fresh", "--batches", "10"][..],
    ] {
        let o = run(&slow(&d, extra));
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{extra:?}: {err}");
        assert!(
            err.contains("is in use by another vdyn run") && err.contains(&holder),
            "{extra:?}: `{err}` should name the holder ({holder})"
        );
    }
    let o = first.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    // The first run's study is whole: its configuration, every scenario, nothing missing.
    let study = std::fs::read_to_string(d.join("study.json")).unwrap();
    assert!(study.contains("\"length_m\": 1000.0"), "{study}");
    assert_eq!(lines(&d.join("dlc.csv")), 1 + 24 * 6);
    assert_eq!(lines(&journal), 24);
    let report = std::fs::read_to_string(d.join("report.md")).unwrap();
    assert!(report.contains("24 of 24 scenarios finished"), "{report}");
}

/// A tiny study: 2 models × 2 speeds on road A, 200 m.
fn tiny(out: &Path, length: &str) -> Vec<String> {
    study_args(
        out,
        &[
            "--roads",
            "A",
            "--speeds",
            "60,80",
            "--length",
            length,
            "--transient",
            "5",
            "--threads",
            "1",
            "--no-plots",
            "--no-progress",
        ],
    )
}

fn read_tables(d: &Path) -> Vec<Vec<u8>> {
    TABLES
        .iter()
        .map(|f| std::fs::read(d.join(f)).unwrap_or_default())
        .collect()
}

/// The quarter car over `length` m.
fn smallest(out: &Path, length: &str) -> Vec<String> {
    study_args(
        out,
        &[&QUARTER[..], &["--length", length, "--transient", "5"]].concat(),
    )
}

#[test]
fn simultaneous_runs_with_different_settings_leave_one_consistent_study() {
    // Without the lock both runs can miss each other's study.json and both exit 0 with
    // mixed files, in about 1 of 25 simultaneous starts (measured: 2 of 50); 100 trials
    // meet that window with a probability of 98 % (on the code before the lock, trial 19
    // did).
    let base = scratch("race");
    let lengths = ["200", "300"];
    let reference: Vec<Vec<Vec<u8>>> = lengths
        .iter()
        .map(|l| {
            let d = base.join(format!("ref{l}"));
            let o = run(&smallest(&d, l));
            assert!(o.status.success(), "{}", stderr(&o));
            read_tables(&d)
        })
        .collect();
    for trial in 0..100 {
        let d = base.join(format!("trial{trial}"));
        let children: Vec<_> = lengths.iter().map(|l| spawn(&smallest(&d, l))).collect();
        let outputs: Vec<_> = children
            .into_iter()
            .map(|c| c.wait_with_output().unwrap())
            .collect();
        let winners: Vec<usize> = (0..2).filter(|&i| outputs[i].status.success()).collect();
        assert_eq!(
            winners.len(),
            1,
            "trial {trial}: exactly one of two runs into one directory may succeed: {:?}",
            outputs.iter().map(stderr).collect::<Vec<_>>()
        );
        let w = winners[0];
        let loser = stderr(&outputs[1 - w]);
        assert!(
            loser.contains("in use by another vdyn run")
                || loser.contains("holds a study with a different configuration"),
            "trial {trial}: {loser}"
        );
        assert!(
            read_tables(&d) == reference[w],
            "trial {trial}: the tables are not those of the {} m study that succeeded",
            lengths[w]
        );
        let study = std::fs::read_to_string(d.join("study.json")).unwrap();
        assert!(
            study.contains(&format!("\"length_m\": {}.0", lengths[w])),
            "{study}"
        );
        let _ = std::fs::remove_dir_all(&d);
    }
}

#[test]
fn a_journal_line_of_another_configuration_is_ignored_with_a_note() {
    let base = scratch("foreign");
    let (ours, theirs) = (base.join("ours"), base.join("theirs"));
    let args = |d: &Path, set: &str| {
        let mut a = tiny(d, "200");
        a.extend(["--set".to_string(), set.to_string()]);
        a
    };
    for (d, set) in [(&ours, "g=9.81"), (&theirs, "g=11")] {
        let o = run(&args(d, set));
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let before = read_tables(&ours);
    // Copy the air model's line at 60 km/h from the other study over ours.
    let pick = |d: &PathBuf| {
        std::fs::read_to_string(d.join("scenarios.jsonl"))
            .unwrap()
            .lines()
            .find(|l| l.contains("tractor_semitrailer_air") && l.contains("\"speed_kmh\":60"))
            .unwrap()
            .to_string()
    };
    let (mine, copied) = (pick(&ours), pick(&theirs));
    assert_ne!(
        mine, copied,
        "the two configurations give different results"
    );
    let journal = ours.join("scenarios.jsonl");
    let text = std::fs::read_to_string(&journal).unwrap();
    std::fs::write(&journal, text.replace(&mine, &copied)).unwrap();
    let o = run(&args(&ours, "g=9.81"));
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("1 line(s) in the journals of")
            && err.contains("another configuration")
            && err.contains("count as not done"),
        "{err}"
    );
    assert!(err.contains("1 computed now"), "{err}");
    assert!(
        read_tables(&ours) == before,
        "the copied line must not change the tables"
    );
}

#[test]
fn an_unreadable_journal_line_is_reported_as_not_done_not_as_recomputed() {
    let d = scratch("unreadable").join("s");
    let o = run(&tiny(&d, "200"));
    assert!(o.status.success(), "{}", stderr(&o));
    let journal = d.join("scenarios.jsonl");
    let mut text = std::fs::read_to_string(&journal).unwrap();
    text.push_str("{\"config\": not json}\n");
    std::fs::write(&journal, text).unwrap();
    // Nothing is missing, so nothing is computed: the note must not claim otherwise.
    let o = run(&tiny(&d, "200"));
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("0 computed now"), "{err}");
    assert!(
        err.contains("1 incomplete or unreadable line(s) in the journals of")
            && err.contains("scenarios.jsonl and shards/*.jsonl")
            && !err.contains("recomputed"),
        "{err}"
    );
}

/// A study of 24 scenarios whose tables (dlc.csv ≈ 10 KB) outgrow those of its first two
/// scenarios (`--limit 2`): a rerun after the full journal is put in place only rewrites the
/// tables, now larger.
fn growing(d: &Path, extra: &[&str]) -> Vec<String> {
    let mut a = vec![
        "--roads",
        "A,B,C,D",
        "--speeds",
        "40,60,80",
        "--length",
        "200",
        "--transient",
        "5",
        "--no-plots",
        "--no-progress",
    ];
    a.extend(extra);
    study_args(d, &a)
}

/// The journal of the whole [`growing`] study, computed in `base/full`.
fn full_journal(base: &Path) -> PathBuf {
    let full = base.join("full");
    let o = run(&growing(&full, &[]));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::read(full.join("dlc.csv")).unwrap().len() > 2 * 4096,
        "the full dlc.csv spans 3 pages"
    );
    full.join("scenarios.jsonl")
}

fn assert_previous_files_kept(dir: &Path, before: &[Vec<u8>], code: Option<i32>, err: &str) {
    assert_eq!(code, Some(1), "{err}");
    let dlc = dir.join("dlc.csv");
    assert!(
        err.contains(&format!("cannot write {}", dlc.display())),
        "the message names the file: {err}"
    );
    assert!(
        read_tables(dir) == before,
        "the previous tables are kept whole"
    );
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".tmp."))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

#[test]
fn a_file_size_limit_keeps_the_previous_tables_and_names_the_file() {
    // A real write failure from the kernel, with no privileges: RLIMIT_FSIZE (`ulimit -f`,
    // in 1024-byte blocks in bash) makes any write beyond 2 KiB fail with EFBIG after a
    // partial write, exactly as a disk that fills up mid-file.
    let base = scratch("fsize");
    let dir = base.join("s");
    let journal = full_journal(&base);
    let o = run(&growing(&dir, &["--limit", "2"]));
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::copy(journal, dir.join("scenarios.jsonl")).unwrap();
    let before = read_tables(&dir);
    let args = growing(&dir, &[]);
    let o = Command::new("bash")
        .arg("-c")
        .arg("trap '' XFSZ; ulimit -f 2; exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_vdyn"))
        .args(&args)
        .output()
        .expect("run bash");
    let err = stderr(&o);
    assert!(err.contains("File too large"), "{err}");
    assert_previous_files_kept(&dir, &before, o.status.code(), &err);
    // With the limit gone, the same command completes the tables.
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(lines(&dir.join("dlc.csv")), 1 + 24 * 6);
}

#[test]
fn a_full_disk_keeps_the_previous_tables_and_names_the_file() {
    // A real full disk: a 4 MiB tmpfs mounted in a private user and mount namespace
    // (`unshare -rm`, no root needed where unprivileged user namespaces are enabled), filled
    // to the last page before the rerun.
    let base = scratch("full-disk");
    if !Command::new("unshare")
        .args(["-rm", "true"])
        .status()
        .is_ok_and(|s| s.success())
    {
        eprintln!("skipped: `unshare -rm` is not available here (the file-size-limit test covers the same path)");
        return;
    }
    let mnt = base.join("mnt");
    std::fs::create_dir_all(&mnt).unwrap();
    let journal = full_journal(&base);
    let dir = mnt.join("s");
    let args = growing(&dir, &[]);
    // Inside the namespace: the small tables, the full journal, the disk filled to the last
    // page, the rerun; copies of the directory before and after are kept outside.
    let script = format!(
        r#"set -e
mount -t tmpfs -o size=4m vdyn-test "{mnt}"
"$0" "$@" --limit 2 2>/dev/null
cp -r "{mnt}/s" "{base}/before"
cp "{journal}" "{mnt}/s/scenarios.jsonl"
dd if=/dev/zero of="{mnt}/filler" bs=4096 2>/dev/null || true
set +e
"$0" "$@" 2>"{base}/stderr"
echo $? >"{base}/rc"
cp -r "{mnt}/s" "{base}/after"
"#,
        mnt = mnt.display(),
        base = base.display(),
        journal = journal.display()
    );
    let o = Command::new("unshare")
        .args(["-rm", "bash", "-c", &script])
        .arg(env!("CARGO_BIN_EXE_vdyn"))
        .args(&args)
        .output()
        .expect("run unshare");
    assert!(o.status.success(), "{}", stderr(&o));
    let err = std::fs::read_to_string(base.join("stderr")).unwrap();
    let code: i32 = std::fs::read_to_string(base.join("rc"))
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    assert!(err.contains("No space left on device"), "{err}");
    // The message names the file by its path inside the namespace's mount.
    let before = read_tables(&base.join("before"));
    let after = base.join("after");
    let renamed = err.replace(dir.to_str().unwrap(), after.to_str().unwrap());
    assert_previous_files_kept(&after, &before, Some(code), &renamed);
}
