//! Helpers shared by the integration tests.
#![allow(dead_code)]

use vdyn_spec::{load_str, Report};

/// A minimal valid spec; tests edit it with [`with`]. Line numbers are referred to by tests.
pub const BASE: &str = r#"[model]
name = "q"
gravity = "g"
[params]
g = { value = 9.81, unit = "m/s^2", source = "typical", note = "standard gravity" }
m = { value = 250, unit = "kg", source = "paper", note = "Table 1" }
k = { value = 1e5, unit = "N/m", source = "paper", note = "Table 1" }
[[body]]
name = "car"
mass = "m"
dofs = ["z"]
[[point]]
name = "p"
body = "car"
[[road]]
name = "r"
track = "left"
offset = "0"
[[element]]
name = "tire"
law = "tire"
wheel = "p"
road = "r"
axle = "1"
k = "k"
"#;

/// `text` with the single occurrence of `from` replaced by `to`.
pub fn with(text: &str, from: &str, to: &str) -> String {
    assert_eq!(
        text.matches(from).count(),
        1,
        "`{from}` must occur exactly once"
    );
    text.replace(from, to)
}

/// The report of a spec that must fail to load.
pub fn report(text: &str) -> Report {
    match load_str("bad.toml", text, None) {
        Ok(_) => panic!("expected errors, but the spec loaded:\n{text}"),
        Err(r) => r,
    }
}

/// `bad.toml:<line>:<col>` where `col` is the 1-based char column of `needle` in line `line`.
pub fn loc(text: &str, line: usize, needle: &str) -> String {
    let l = text.lines().nth(line - 1).expect("line exists");
    let byte = l
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` not in line {line}: {l}"));
    format!("bad.toml:{line}:{}", l[..byte].chars().count() + 1)
}

/// Asserts that loading `text` reports exactly `message` at `location`, and that the rendered
/// report shows it as `error: <message>` followed by `--> <location>`. Returns the rendering.
pub fn assert_error(text: &str, location: &str, message: &str) -> String {
    let r = report(text);
    assert_report(&r, location, message)
}

/// As [`assert_error`], on a report at hand.
pub fn assert_report(r: &Report, location: &str, message: &str) -> String {
    let rendered = r.to_string();
    let found = r.diagnostics.iter().any(|d| {
        d.message == message && d.span.map(|s| r.sources.location(s)).as_deref() == Some(location)
    });
    assert!(
        found,
        "expected `{message}` at {location}, got:\n{rendered}"
    );
    assert!(
        rendered.contains(&format!("error: {message}\n"))
            && rendered.contains(&format!("--> {location}\n")),
        "rendering lacks the message or location:\n{rendered}"
    );
    rendered
}

/// Every shipped spec (`specs/*.toml`) with its path, loaded; panics with the report of one
/// that fails.
pub fn shipped_specs() -> Vec<(std::path::PathBuf, vdyn_spec::Spec)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs");
    let mut specs = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let spec = vdyn_spec::load(&path).unwrap_or_else(|r| panic!("{r}"));
            specs.push((path, spec));
        }
    }
    specs
}
