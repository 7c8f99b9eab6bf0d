//! `vdyn slurm` on a real Slurm cluster: a 4-task job array of a small study and its merge
//! job, submitted with the written `submit.sh`, give the files of a single-machine run byte
//! for byte, figures included. Runs when `VDYN_SLURM=1` (set by `.ci/run`, which starts a
//! one-node cluster on localhost with `.ci/slurm-up`); otherwise it prints why it is skipped.

mod common;

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use common::{assert_same_outputs, outputs, scratch, small, stderr, succeeds};

/// Longest wait for the jobs.
const PATIENCE: Duration = Duration::from_secs(600);

/// The jobs of `ids` still known to the queue, one `id state reason` line each.
fn queued(ids: &str) -> String {
    let o = Command::new("squeue")
        .args(["-h", "-o", "%i %T %r", "-j", ids])
        .output()
        .expect("run squeue");
    String::from_utf8_lossy(&o.stdout).trim().to_string()
}

/// Every job log in `dir`, for a failure message.
fn logs(dir: &Path) -> String {
    let mut s = String::new();
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        if e.path().extension().is_some_and(|x| x == "out") {
            let text = std::fs::read_to_string(e.path()).unwrap_or_default();
            s += &format!("--- {}\n{text}\n", e.path().display());
        }
    }
    s
}

#[test]
fn a_four_task_array_and_its_merge_equal_a_single_machine_run() {
    if std::env::var("VDYN_SLURM").as_deref() != Ok("1") {
        eprintln!(
            "skipped: the Slurm test needs a cluster and VDYN_SLURM=1 (.ci/run starts a one-node cluster with .ci/slurm-up and sets it)"
        );
        return;
    }
    let base = scratch("slurm");
    let single = base.join("single");
    let cluster = base.join("cluster");
    succeeds(&small("study", &single, &[]), "single");
    let own = ["--shards", "4", "--cpus-per-task", "1", "--time", "10"];
    succeeds(&small("slurm", &cluster, &own), "vdyn slurm");
    let scripts = cluster.join("slurm");
    let t0 = Instant::now();
    let submitted = Command::new("sh")
        .arg(scripts.join("submit.sh"))
        .output()
        .unwrap();
    assert!(
        submitted.status.success(),
        "submit.sh: {}",
        stderr(&submitted)
    );
    let jobs = std::fs::read_to_string(scripts.join("jobs")).unwrap();
    let ids = jobs.split_whitespace().collect::<Vec<_>>().join(",");
    let mut left = queued(&ids);
    while !left.is_empty() && t0.elapsed() < PATIENCE {
        assert!(
            !left.contains("DependencyNeverSatisfied"),
            "a shard failed: {left}\n{}",
            logs(&scripts)
        );
        std::thread::sleep(Duration::from_millis(200));
        left = queued(&ids);
    }
    assert!(
        left.is_empty(),
        "not done in {PATIENCE:?}: {left}\n{}",
        logs(&scripts)
    );
    let wall_s = t0.elapsed().as_secs_f64();
    for k in 1..=4 {
        let log = std::fs::read_to_string(scripts.join(format!("shard-{k}.out")));
        let expected = format!("shard {k}/4: 3 scenarios, 3 computed now");
        assert!(
            log.unwrap_or_default().contains(&expected),
            "{}",
            logs(&scripts)
        );
    }
    let merged = std::fs::read_to_string(scripts.join("merge.out")).unwrap_or_default();
    assert!(merged.contains("0 computed now"), "{}", logs(&scripts));
    let names = outputs(&single);
    assert!(names.iter().any(|n| n.ends_with(".png")), "{names:?}");
    assert_same_outputs(&single, &cluster);
    eprintln!(
        "slurm: a 4-task array and its merge, from submission to the end of the merge: {wall_s:.1} s; {} files identical",
        names.len()
    );
    let _ = std::fs::remove_dir_all(&base);
}
