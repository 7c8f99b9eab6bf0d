//! The README's figures that the code can compute cannot drift: each is tagged
//! `<!-- figure KEY -->` right before its number, and this test recomputes every tagged
//! figure and fails when one differs by more than 2 % (the message gives the value to write).
//! A key the test does not know, or a known key the README no longer tags, fails too.
//!
//! Keys (`MODEL` is a shipped spec's name):
//! - `ops/MODEL`: operations per `derivatives` call (after CSE and hoisting);
//! - `cse_ops/MODEL`: operations of `derivatives` after CSE, hoisting nothing;
//! - `tree_Mops/MODEL`: millions of operations of `derivatives` as expression trees;
//! - `hoisted/MODEL`: parameter-only operations hoisted out of the kernel;
//! - `fmu_kB/MODEL`: size of the model's FMU in kB (1000 bytes), as `vdyn export` writes it;
//! - `scenarios/study`, `scenarios/sensitivity`: the scenarios of `vdyn study` and
//!   `vdyn sensitivity` with their defaults (`--plan`); `params/sensitivity`: the parameters
//!   the latter perturbs.

use std::collections::BTreeMap;

use vdyn_codegen::export::fmu;
use vdyn_codegen::kernel::KernelDesc;
use vdyn_tests::embed::workspace;

/// Every key the README must tag.
const REQUIRED: &[&str] = &[
    "ops/tractor_semitrailer_air",
    "ops/tractor_semitrailer_leaf",
    "cse_ops/tractor_semitrailer_leaf",
    "tree_Mops/tractor_semitrailer_leaf",
    "hoisted/tractor_semitrailer_leaf",
    "fmu_kB/quarter_car",
    "fmu_kB/tractor_semitrailer_air",
    "scenarios/sensitivity",
    "params/sensitivity",
];

/// Relative tolerance.
const TOLERANCE: f64 = 0.02;

/// `(key, number as written)` of every tag in `text`, in order.
fn tags(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find("<!-- figure ") {
        rest = &rest[at + "<!-- figure ".len()..];
        let Some(end) = rest.find("-->") else { break };
        let key = rest[..end].trim().to_string();
        rest = &rest[end + 3..];
        // The number: digits, with spaces or commas grouping thousands, and a decimal point.
        let number: String = rest
            .chars()
            .take_while(|c| c.is_ascii_digit() || matches!(c, '.' | ',' | ' ' | '\u{202f}'))
            .collect();
        out.push((key, number.trim_end_matches([' ', '.', ',']).to_string()));
    }
    out
}

/// A number as the README writes it (`1 491`, `8.2`).
fn parse(written: &str) -> Option<f64> {
    written
        .chars()
        .filter(|c| c.is_ascii_digit() || *c == '.')
        .collect::<String>()
        .parse()
        .ok()
}

fn describe(model: &str) -> KernelDesc {
    let path = workspace().join(format!("model-spec/specs/{model}.toml"));
    vdyn_codegen::export::describe(&path).unwrap_or_else(|e| panic!("{model}: {e}"))
}

/// `(stdout, stderr)` of `vdyn COMMAND --plan` with the command's defaults.
fn plan(command: &str) -> (String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args([command, "--plan"])
        .output()
        .unwrap_or_else(|e| panic!("vdyn {command} --plan: {e}"));
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    );
    assert!(out.status.success(), "vdyn {command} --plan: {stderr}");
    (stdout, stderr)
}

/// The number right after `prefix` in `text`.
fn number_after(text: &str, prefix: &str) -> Option<f64> {
    let at = text.find(prefix)? + prefix.len();
    text[at..]
        .split(|c: char| !c.is_ascii_digit())
        .next()?
        .parse()
        .ok()
}

/// What the figures are computed from, each made once.
#[derive(Default)]
struct Sources {
    models: BTreeMap<String, KernelDesc>,
    plans: BTreeMap<&'static str, (String, String)>,
}

impl Sources {
    fn plan(&mut self, command: &'static str) -> &(String, String) {
        self.plans.entry(command).or_insert_with(|| plan(command))
    }
}

/// The value of `key`, or `None` for a key this test does not know.
fn compute(key: &str, sources: &mut Sources) -> Option<f64> {
    match key {
        "scenarios/study" => return number_after(&sources.plan("study").0, "plan: "),
        "scenarios/sensitivity" => return number_after(&sources.plan("sensitivity").0, "plan: "),
        "params/sensitivity" => {
            return number_after(&sources.plan("sensitivity").1, "sensitivity: ")
        }
        _ => {}
    }
    let (what, model) = key.split_once('/')?;
    let d = sources
        .models
        .entry(model.to_string())
        .or_insert_with(|| describe(model));
    let s = &d.stats;
    Some(match what {
        "ops" => s.derivatives_kernel_ops as f64,
        "cse_ops" => s.derivatives_dag_ops as f64,
        "tree_Mops" => s.derivatives_tree_ops / 1e6,
        "hoisted" => s.hoisted_ops as f64,
        "fmu_kB" => {
            let (bytes, _) = fmu::package(d, &fmu::Options::from_env())
                .unwrap_or_else(|e| panic!("FMU of {model}: {e}"));
            bytes.len() as f64 / 1000.0
        }
        _ => return None,
    })
}

#[test]
fn every_tagged_readme_figure_is_what_the_code_gives() {
    let readme = std::fs::read_to_string(workspace().join("README.md")).unwrap();
    let found = tags(&readme);
    let mut sources = Sources::default();
    let mut problems = Vec::new();
    for (key, written) in &found {
        let Some(actual) = compute(key, &mut sources) else {
            problems.push(format!("unknown figure key `{key}`"));
            continue;
        };
        match parse(written) {
            Some(v) if ((v - actual) / actual).abs() <= TOLERANCE => {
                eprintln!("{key}: README {written}, code {actual}");
            }
            Some(_) => problems.push(format!(
                "{key}: README says {written}, the code gives {actual}"
            )),
            None => problems.push(format!(
                "{key}: no number after the tag (found `{written}`)"
            )),
        }
    }
    for key in REQUIRED {
        if !found.iter().any(|(k, _)| k == key) {
            problems.push(format!("README does not tag `{key}`"));
        }
    }
    assert!(
        problems.is_empty(),
        "README figures:\n{}",
        problems.join("\n")
    );
}

#[test]
fn tags_and_numbers_are_read_as_written() {
    let t = tags("a <!-- figure ops/x -->1 491 operations, <!-- figure fmu_kB/y -->95 kB.");
    assert_eq!(
        t,
        vec![
            ("ops/x".to_string(), "1 491".to_string()),
            ("fmu_kB/y".to_string(), "95".to_string())
        ]
    );
    assert_eq!(parse("1 491"), Some(1491.0));
    assert_eq!(parse("8.2"), Some(8.2));
    assert_eq!(parse(""), None);
}
