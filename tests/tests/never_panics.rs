//! Every spec input ends in a checked model or in located errors, never in a panic: 10 000
//! generated specs (valid vehicles, and vehicles broken in every position, see
//! `vdyn_tests::specgen`) through `vdyn_spec::load → assemble → program::lower → check`.
//!
//! Reproduce or extend a run with `VDYN_SPECGEN_SEED` (default below), `VDYN_SPECGEN_FIRST`
//! (first case index, default 0) and `VDYN_SPECGEN_CASES` (default 10 000); each case `i` is
//! generated from its own seed ([`case_seed`]) alone. A failure prints the seed, the
//! case and its spec. Should the process abort instead (a stack overflow cannot be caught), the
//! case being run is in `$TMPDIR/vdyn-specgen-<pid>/current/`.

use std::collections::{BTreeMap, BTreeSet};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use vdyn_tests::pipeline::{self, Outcome};
use vdyn_tests::specgen::{self, Case};

const DEFAULT_SEED: u64 = 0x00ad_5eed;
const DEFAULT_CASES: u64 = 10_000;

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

/// Writes the case's files under `dir` (the top file is `dir/spec.toml`).
fn write_case(dir: &Path, case: &Case) -> std::io::Result<()> {
    if dir.exists() {
        std::fs::remove_dir_all(dir.parent().unwrap_or(dir))?;
    }
    std::fs::create_dir_all(dir)?;
    std::fs::write(dir.join("spec.toml"), &case.top)?;
    for (path, bytes) in &case.files {
        let p = dir.join(path);
        if path.ends_with('/') {
            std::fs::create_dir_all(&p)?;
            continue;
        }
        if let Some(parent) = p.parent() {
            std::fs::create_dir_all(parent)?;
        }
        std::fs::write(&p, bytes)?;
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

#[test]
fn generated_specs_end_in_a_checked_model_or_located_errors() {
    let seed = env_u64("VDYN_SPECGEN_SEED").unwrap_or(DEFAULT_SEED);
    let first = env_u64("VDYN_SPECGEN_FIRST").unwrap_or(0);
    let cases = env_u64("VDYN_SPECGEN_CASES").unwrap_or(DEFAULT_CASES);
    let root = std::env::temp_dir().join(format!("vdyn-specgen-{}", std::process::id()));
    let dir = root.join("current").join("spec");
    let mut generated = 0u64;
    let mut stages: BTreeMap<&str, u64> = BTreeMap::new();
    let mut messages: BTreeSet<String> = BTreeSet::new();
    let mut failures = Vec::new();
    let started = std::time::Instant::now();
    for i in first..first + cases {
        let mut rng = ChaCha8Rng::seed_from_u64(case_seed(seed, i));
        let case = specgen::case(&mut rng);
        write_case(&dir, &case).expect("write the case's files");
        let result = catch_unwind(AssertUnwindSafe(|| pipeline::run(&dir.join("spec.toml"))));
        match result {
            Ok(Ok(Outcome::Generated)) => generated += 1,
            Ok(Ok(Outcome::Rejected { stage, first })) => {
                *stages.entry(stage).or_default() += 1;
                // The message's shape, without the names and numbers in it.
                let shape: String = first
                    .split('`')
                    .step_by(2)
                    .collect::<Vec<_>>()
                    .join("_")
                    .chars()
                    .filter(|c| !c.is_ascii_digit())
                    .collect();
                if std::env::var_os("VDYN_SPECGEN_SHOW").is_some() {
                    eprintln!("{stage}: {first}");
                }
                messages.insert(shape);
            }
            Ok(Err(broken)) => failures.push(format!("{broken}\n{}", describe(seed, i, &case))),
            Err(panic) => {
                let msg = panic
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                failures.push(format!("PANIC: {msg}\n{}", describe(seed, i, &case)));
            }
        }
        if failures.len() >= 3 {
            break;
        }
    }
    let _ = std::fs::remove_dir_all(&root);
    eprintln!(
        "{cases} cases in {:.1} s: {generated} generated, rejected by stage {stages:?}, {} distinct first messages",
        started.elapsed().as_secs_f64(),
        messages.len()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    if cases >= 1000 {
        // The generator must exercise both outcomes broadly, or the test proves little.
        assert!(
            generated * 5 >= cases,
            "only {generated} of {cases} generated specs are valid"
        );
        assert!(
            messages.len() >= 60,
            "only {} kinds of error met: {messages:#?}",
            messages.len()
        );
    }
}
