//! Vehicle numbers live in spec files only: no Rust source of the workspace contains a value
//! of the paper's Table A1 (distinctive ones are listed), so no vehicle equation or parameter
//! is written by hand in Rust.

use std::path::{Path, PathBuf};

const TABLE_A1: [&str; 17] = [
    "1.522", "1.528", "2.828", "1.918", "5.377", "2.493", "3.803", "5.113", "6490", "36210",
    "313700", "980000", "1960000", "1400000", "0.0483", "818000", "1.185",
];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if p.is_dir() {
            if !matches!(name, "target" | ".git") && !name.starts_with("target-") {
                rust_files(&p, out);
            }
        } else if name.ends_with(".rs") && name != "no_vehicle_numbers.rs" {
            out.push(p);
        }
    }
}

#[test]
fn table_a1_values_appear_in_no_rust_source() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut files = Vec::new();
    rust_files(&root, &mut files);
    // This file lists the values, so it is left out.
    assert!(
        files.len() > 30,
        "found only {} Rust files under {}",
        files.len(),
        root.display()
    );
    let mut hits = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap_or_default();
        // Digit-group underscores (36_210) must not hide a value.
        let text: String = text.replace('_', "");
        for (ln, line) in text.lines().enumerate() {
            for v in TABLE_A1 {
                if let Some(pos) = line.find(v) {
                    let before = line[..pos].chars().last();
                    let after = line[pos + v.len()..].chars().next();
                    let is_digit =
                        |c: Option<char>| c.is_some_and(|c| c.is_ascii_digit() || c == '.');
                    if !is_digit(before) && !is_digit(after) {
                        hits.push(format!("{}:{}: {v}", f.display(), ln + 1));
                    }
                }
            }
        }
    }
    assert!(
        hits.is_empty(),
        "Table A1 values in Rust sources:\n{}",
        hits.join("\n")
    );
}
