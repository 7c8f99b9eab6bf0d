//! Every spec input ends in a checked model or in located errors, never in a panic: 10 000
//! generated specs (valid vehicles, and vehicles broken in every position, see
//! `vdyn_tests::specgen`) through `vdyn_spec::load → assemble → program::lower → check`;
//! every [`JIT_EVERY`]-th case that passes the checks is also compiled by the JIT, started
//! from its defaults and stepped ten times (a compiled model stays in memory for the
//! process, so not every case).
//!
//! Reproduce or extend a run with `VDYN_SPECGEN_SEED` (default below), `VDYN_SPECGEN_FIRST`
//! (first case index, default 0) and `VDYN_SPECGEN_CASES` (default 10 000); each case `i` is
//! generated from its own seed ([`case_seed`]) alone. A failure prints the seed, the
//! case and its spec; `VDYN_SPECGEN_SHOW=1` prints every rejection's first message. Cases run
//! on up to four threads. Should the process abort instead (a stack overflow cannot be
//! caught), the last cases written are in `$TMPDIR/vdyn-specgen-<pid>/worker*/`.

use std::collections::{BTreeMap, BTreeSet};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use vdyn_tests::pipeline::{self, Outcome};
use vdyn_tests::specgen::{self, Case};

const DEFAULT_SEED: u64 = 0x00ad_5eed;
const DEFAULT_CASES: u64 = 10_000;

/// Cases `i` with `i % JIT_EVERY == 0` also run the JIT stage.
const JIT_EVERY: u64 = 20;

/// The seed of case `i` of a run: runs of different seeds share no cases.
fn case_seed(seed: u64, i: u64) -> u64 {
    seed.wrapping_mul(0x9e37_79b9_7f4a_7c15).rotate_left(29) ^ i
}

fn env_u64(name: &str) -> Option<u64> {
    let v = std::env::var(name).ok()?;
    Some(
        v.parse()
            .unwrap_or_else(|_| panic!("{name}={v:?} is not an unsigned integer")),
    )
}

/// Writes the case's files under `dir` (the top file is `dir/spec.toml`), removing the files
/// of the case before (`previous`) that this one does not have; touches the disk as little as
/// it can, since that is most of the test's time.
fn write_case(dir: &Path, case: &Case, previous: &mut Vec<PathBuf>) -> std::io::Result<()> {
    let paths: Vec<PathBuf> = case.files.iter().map(|(p, _)| dir.join(p)).collect();
    for old in previous.drain(..) {
        if !paths.contains(&old) {
            if old.is_dir() {
                std::fs::remove_dir_all(&old)?;
            } else if old.exists() {
                std::fs::remove_file(&old)?;
            }
        }
    }
    std::fs::create_dir_all(dir)?;
    std::fs::write(dir.join("spec.toml"), &case.top)?;
    for ((path, bytes), p) in case.files.iter().zip(&paths) {
        if path.ends_with('/') {
            std::fs::create_dir_all(p)?;
        } else {
            if let Some(parent) = p.parent() {
                std::fs::create_dir_all(parent)?;
            }
            std::fs::write(p, bytes)?;
        }
        previous.push(p.clone());
    }
    Ok(())
}

fn describe(seed: u64, i: u64, case: &Case) -> String {
    let text = String::from_utf8_lossy(&case.top);
    let shown: String = text.chars().take(6000).collect();
    let cut = if shown.len() < text.len() {
        "\n... (cut)"
    } else {
        ""
    };
    let files: Vec<&str> = case.files.iter().map(|(p, _)| p.as_str()).collect();
    format!(
        "case {i} of seed {seed} (rerun: VDYN_SPECGEN_SEED={seed} VDYN_SPECGEN_FIRST={i} VDYN_SPECGEN_CASES=1)\nmutations: {:?}\nother files: {files:?}\n--- spec.toml ---\n{shown}{cut}",
        case.mutations
    )
}

/// Runs one case in `dir` (the worker's own directory): from text when it reads no other
/// file, else from the files written to disk.
fn run_case(
    dir: &Path,
    case: &Case,
    previous: &mut Vec<PathBuf>,
    jit: bool,
) -> Result<Outcome, String> {
    let text = std::str::from_utf8(&case.top).ok();
    match text.filter(|t| case.files.is_empty() && !t.contains("include")) {
        Some(text) => pipeline::run_text("spec.toml", text, dir, jit),
        None => {
            write_case(dir, case, previous).expect("write the case's files");
            pipeline::run(&dir.join("spec.toml"), jit)
        }
    }
}

/// What the cases of one worker came to.
#[derive(Default)]
struct Tally {
    generated: u64,
    /// Generated models the JIT compiled and stepped.
    jitted: u64,
    stages: BTreeMap<&'static str, u64>,
    messages: BTreeSet<String>,
    failures: Vec<String>,
}

/// Runs cases `first + k·step` for `k = 0, 1, ...` below `end`, in `dir`.
fn run_cases(seed: u64, first: u64, end: u64, step: u64, dir: &Path) -> Tally {
    let mut t = Tally::default();
    let mut previous = Vec::new();
    std::fs::create_dir_all(dir).expect("create the case directory");
    let show = std::env::var_os("VDYN_SPECGEN_SHOW").is_some();
    for i in (first..end).step_by(step as usize) {
        let mut rng = ChaCha8Rng::seed_from_u64(case_seed(seed, i));
        let case = specgen::case(&mut rng);
        let jit = i % JIT_EVERY == 0;
        let result = catch_unwind(AssertUnwindSafe(|| {
            run_case(dir, &case, &mut previous, jit)
        }));
        match result {
            Ok(Ok(Outcome::Generated)) => {
                t.generated += 1;
                t.jitted += u64::from(jit);
            }
            Ok(Ok(Outcome::Rejected { stage, first })) => {
                *t.stages.entry(stage).or_default() += 1;
                if show {
                    eprintln!("{stage}: {first}");
                }
                // The message's shape, without the names and numbers in it.
                let shape: String = first
                    .split('`')
                    .step_by(2)
                    .collect::<Vec<_>>()
                    .join("_")
                    .chars()
                    .filter(|c| !c.is_ascii_digit())
                    .collect();
                t.messages.insert(shape);
            }
            Ok(Err(broken)) => t
                .failures
                .push(format!("{broken}\n{}", describe(seed, i, &case))),
            Err(panic) => {
                let msg = panic
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                t.failures
                    .push(format!("PANIC: {msg}\n{}", describe(seed, i, &case)));
            }
        }
        if t.failures.len() >= 3 {
            break;
        }
    }
    t
}

#[test]
fn generated_specs_end_in_a_checked_model_or_located_errors() {
    let seed = env_u64("VDYN_SPECGEN_SEED").unwrap_or(DEFAULT_SEED);
    let first = env_u64("VDYN_SPECGEN_FIRST").unwrap_or(0);
    let cases = env_u64("VDYN_SPECGEN_CASES").unwrap_or(DEFAULT_CASES);
    let root = std::env::temp_dir().join(format!("vdyn-specgen-{}", std::process::id()));
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get().min(4)) as u64;
    let started = std::time::Instant::now();
    let tallies: Vec<Tally> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|w| {
                let dir = root.join(format!("worker{w}")).join("spec");
                scope.spawn(move || run_cases(seed, first + w, first + cases, workers, &dir))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a worker's own code does not panic"))
            .collect()
    });
    let _ = std::fs::remove_dir_all(&root);
    let mut all = Tally::default();
    for t in tallies {
        all.generated += t.generated;
        all.jitted += t.jitted;
        for (k, v) in t.stages {
            *all.stages.entry(k).or_default() += v;
        }
        all.messages.extend(t.messages);
        all.failures.extend(t.failures);
    }
    let (generated, messages) = (all.generated, &all.messages);
    eprintln!(
        "{cases} cases on {workers} threads in {:.1} s: {generated} generated ({} of them compiled by the JIT and stepped), rejected by stage {:?}, {} distinct first messages",
        started.elapsed().as_secs_f64(),
        all.jitted,
        all.stages,
        messages.len()
    );
    assert!(all.failures.is_empty(), "{}", all.failures.join("\n\n"));
    if cases >= 1000 {
        // The generator must exercise both outcomes broadly, or the test proves little.
        assert!(
            generated * 5 >= cases,
            "only {generated} of {cases} generated specs are valid"
        );
        assert!(
            all.jitted * JIT_EVERY * 10 >= generated,
            "only {} of {generated} generated models ran through the JIT",
            all.jitted
        );
        assert!(
            messages.len() >= 60,
            "only {} kinds of error met: {messages:#?}",
            messages.len()
        );
    }
}
