//! Sharded studies end to end through the binary: `vdyn study --shard K/N` computes its
//! part into the shared directory, concurrently with the other shards, and a study run
//! without `--shard` over their journals computes nothing and writes the files of a
//! single-machine run, byte for byte. `vdyn slurm` writes job scripts that do exactly that
//! (run here with bash, as Slurm would run them; `slurm.rs` submits them to a real cluster).

mod common;

use std::process::{Child, Command, Stdio};

use common::{assert_same_outputs, fails_with, scratch, small, stderr, succeeds};

/// Wait for `child`, which must succeed; its standard error.
fn finished(child: Child, what: &str) -> String {
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{what}: {}", stderr(&o));
    stderr(&o)
}

fn strs(a: &[String]) -> Vec<&str> {
    a.iter().map(String::as_str).collect()
}

#[test]
fn concurrent_shards_then_a_merge_equal_a_single_machine_run() {
    let base = scratch("shards");
    let single = base.join("single");
    succeeds(&small("study", &single, &["--no-plots"]), "single");
    let shared = base.join("shared");
    let shards: Vec<Child> = (1..=4)
        .map(|k| {
            let shard = format!("{k}/4");
            common::bin()
                .args(small(
                    "study",
                    &shared,
                    &["--no-plots", "--threads", "1", "--shard", &shard],
                ))
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for (k, s) in shards.into_iter().enumerate() {
        let err = finished(s, &format!("shard {}/4", k + 1));
        assert!(err.contains("without --shard"), "{err}");
    }
    assert!(!shared.join("dlc.csv").exists(), "a shard writes no tables");
    for k in 1..=4 {
        let journal = shared.join(format!("shards/{k}-of-4.jsonl"));
        let lines = std::fs::read_to_string(journal).unwrap();
        assert_eq!(
            lines.lines().count(),
            3,
            "shard {k}/4 has 3 of the 12 scenarios"
        );
    }
    let merge = succeeds(&small("study", &shared, &["--no-plots"]), "merge");
    assert!(
        stderr(&merge).contains("0 computed now"),
        "{}",
        stderr(&merge)
    );
    assert_same_outputs(&single, &shared);
    // A shard run again finds its part done.
    let again = succeeds(
        &small("study", &shared, &["--no-plots", "--shard", "2/4"]),
        "again",
    );
    assert!(
        stderr(&again).contains("0 computed now"),
        "{}",
        stderr(&again)
    );
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn a_shard_of_another_configuration_or_with_fresh_is_refused() {
    let base = scratch("shards-refused");
    let d = base.join("s");
    succeeds(
        &small("study", &d, &["--shard", "1/2", "--no-plots"]),
        "first shard",
    );
    let other = small("study", &d, &["--shard", "2/2", "--batches", "10"]);
    fails_with(&strs(&other), 1, "batches");
    let fresh = small("study", &d, &["--shard", "2/2", "--fresh"]);
    fails_with(&strs(&fresh), 1, "--fresh");
    for bad in ["0/2", "3/2", "2", "a/b"] {
        fails_with(&strs(&small("study", &d, &["--shard", bad])), 2, "--shard");
    }
    let _ = std::fs::remove_dir_all(&base);
}

/// `vdyn slurm` flags are checked before any script is written.
#[test]
fn slurm_flags_are_checked_with_the_flag_named() {
    let base = scratch("slurm-flags");
    let out = base.join("s");
    for (extra, code, needle) in [
        (&["--shards", "0"][..], 1, "--shards 0"),
        (&["--shards", "13"][..], 1, "12 scenarios"),
        (&["--shards", "2", "--shard", "1/2"][..], 1, "--shard"),
        (&["--shards", "2", "--fresh"][..], 1, "--fresh"),
        (
            &["--shards", "2", "--threads", "2"][..],
            1,
            "--cpus-per-task",
        ),
        (&["--shards", "2", "--time", "2h"][..], 1, "--time 2h"),
        (&["--shards", "2", "--mem", "4GB"][..], 1, "--mem 4GB"),
        (
            &["--shards", "2", "--partition", "a b"][..],
            1,
            "--partition",
        ),
        (&["--shards", "2", "--speeds", "-5"][..], 1, "speed"),
        (
            &["--shards", "2", "--leaf", "quarter_car"][..],
            1,
            "not one of the study's models",
        ),
        (&[][..], 2, "--shards"),
    ] {
        fails_with(&strs(&small("slurm", &out, extra)), code, needle);
    }
    assert!(!out.join("slurm").exists(), "nothing written");
    let _ = std::fs::remove_dir_all(&base);
}

/// The scripts `vdyn slurm` writes, run with bash as Slurm would run them (the array tasks
/// at once, then the merge), give the single-machine files.
#[test]
fn the_slurm_scripts_run_by_hand_give_the_single_machine_files() {
    let base = scratch("slurm-scripts");
    let single = base.join("single");
    succeeds(&small("study", &single, &["--no-plots"]), "single");
    let cluster = base.join("cluster");
    let own = [
        "--no-plots",
        "--shards",
        "4",
        "--cpus-per-task",
        "1",
        "--time",
        "10",
    ];
    succeeds(&small("slurm", &cluster, &own), "vdyn slurm");
    let scripts = cluster.join("slurm");
    let text = std::fs::read_to_string(scripts.join("shards.sbatch")).unwrap();
    for line in [
        "#SBATCH --array=1-4",
        "#SBATCH --cpus-per-task=1",
        "#SBATCH --time=10",
        "--shard \"$SLURM_ARRAY_TASK_ID/4\"",
    ] {
        assert!(text.contains(line), "{line} missing in:\n{text}");
    }
    assert!(
        !text.contains("--shards") && !text.contains("--time 10"),
        "{text}"
    );
    let submit = std::fs::read_to_string(scripts.join("submit.sh")).unwrap();
    assert!(submit.contains("--dependency=afterok:"), "{submit}");
    let job = |script: &str, task: Option<usize>| {
        let mut c = Command::new("bash");
        c.arg(scripts.join(script)).env("SLURM_CPUS_PER_TASK", "1");
        if let Some(k) = task {
            c.env("SLURM_ARRAY_TASK_ID", k.to_string());
        }
        c.stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let tasks: Vec<Child> = (1..=4).map(|k| job("shards.sbatch", Some(k))).collect();
    for t in tasks {
        finished(t, "array task");
    }
    let merged = finished(job("merge.sbatch", None), "merge job");
    assert!(merged.contains("0 computed now"), "{merged}");
    assert_same_outputs(&single, &cluster);
    let _ = std::fs::remove_dir_all(&base);
}
