//! A crate outside the workspace runs a study of its own specs through the library:
//! `examples/own-study` (its own `[workspace]`, `vdyn_codegen::Builder` in its build script,
//! path dependencies on vdyn-model and vdyn-study) is built and run, and its ΔDLC table is
//! checked. It is built into `target/own-study`, a target directory of its own (a build
//! into the one `cargo test` holds would wait for it), kept between runs.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

#[test]
fn a_crate_outside_the_workspace_runs_a_study_of_its_own_specs() {
    let root = root();
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| root.join("target"), PathBuf::from)
        .join("own-study");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let built = Command::new(cargo)
        .args(["build", "--quiet", "--locked", "--manifest-path"])
        .arg(root.join("examples/own-study/Cargo.toml"))
        .env("CARGO_TARGET_DIR", &target)
        .output()
        .expect("run cargo");
    assert!(
        built.status.success(),
        "{}",
        String::from_utf8_lossy(&built.stderr)
    );
    let out = std::env::temp_dir().join(format!("vdyn-own-study-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let run = || {
        let o = Command::new(target.join("debug/own-study"))
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).unwrap()
    };
    let table = run();
    let rows: Vec<Vec<&str>> = table
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    // Roads A and C at 40 and 80 km/h, axle 1 of the two wheel stations.
    assert_eq!(rows.len(), 4, "{table}");
    for r in &rows {
        let (leaf, air, delta): (f64, f64, f64) = (
            r[2].parse().unwrap(),
            r[3].parse().unwrap(),
            r[4].parse().unwrap(),
        );
        assert!(leaf > 0.0 && air > 0.0, "{table}");
        // The softer air spring loads the road less: ΔDLC > 0.
        assert!(delta > 0.0 && delta < 100.0, "{table}");
    }
    let csv = std::fs::read_to_string(out.join("delta_dlc.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("## ΔDLC per axle (`station_leaf` vs `station_air`)"),
        "{report}"
    );
    // Run again: resumed from the journal, the same tables.
    let before = std::fs::read(out.join("dlc.csv")).unwrap();
    assert_eq!(run(), table);
    assert_eq!(std::fs::read(out.join("dlc.csv")).unwrap(), before);
    let _ = std::fs::remove_dir_all(&out);
}
