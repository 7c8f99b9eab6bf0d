//! Snapshots of the generator's output (`tests/snapshots/`): the quarter car's emitted module
//! and kernel description in full, and every shipped vehicle as a summary. A change to the
//! generator shows up as a reviewed diff; accept one with `cargo insta review` or
//! `INSTA_UPDATE=always cargo test -p vdyn-codegen --test snapshot`.

use std::path::{Path, PathBuf};

#[test]
fn quarter_car_kernel_matches_snapshot() {
    let spec = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs/quarter_car.toml");
    let generated = vdyn_codegen::generate_file(&spec).unwrap_or_else(|r| panic!("{r}"));
    insta::assert_snapshot!("quarter_car_kernel", generated.pretty());
}

#[test]
fn generated_code_is_deterministic() {
    let spec = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../model-spec/specs/tractor_semitrailer_leaf.toml");
    let a = vdyn_codegen::generate_file(&spec)
        .unwrap_or_else(|r| panic!("{r}"))
        .pretty();
    let b = vdyn_codegen::generate_file(&spec)
        .unwrap_or_else(|r| panic!("{r}"))
        .pretty();
    assert_eq!(a, b);
}

/// Every shipped spec in file-name order.
fn shipped_specs() -> Vec<PathBuf> {
    let specs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs");
    let mut names: Vec<_> = std::fs::read_dir(&specs)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    names.sort();
    assert!(!names.is_empty());
    names
}

/// Every shipped vehicle as a summary (sizes, mass-matrix sparsity, operations per function,
/// the content hash): a change of the assembler or the scheduler shows up as a diff of a few
/// lines, and the hash changes with any change of the full description.
#[test]
fn kernel_summaries_match_snapshots() {
    for spec in shipped_specs() {
        let d = vdyn_codegen::describe_file(&spec).unwrap_or_else(|r| panic!("{r}"));
        let stem = spec.file_stem().unwrap().to_string_lossy().to_string();
        insta::assert_snapshot!(
            format!("summary_{stem}"),
            vdyn_codegen::kernel::summary::summary(&d)
        );
    }
}

/// The quarter car's whole kernel description (`vdyn-gen --ir`): small enough to read, it
/// shows every function's schedule.
#[test]
fn quarter_car_description_matches_snapshot() {
    let spec = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs/quarter_car.toml");
    let d = vdyn_codegen::describe_file(&spec).unwrap_or_else(|r| panic!("{r}"));
    insta::assert_snapshot!("quarter_car_ir", vdyn_codegen::kernel::dump::dump(&d));
}

/// The spec's `range = [lo, hi]` reaches both backends: `PARAMS[i].range` in Rust and
/// `NAME_param_range_low/high(i)` in C (NAN without one), for the quarter car's tyre damping.
#[test]
fn parameter_ranges_reach_both_backends() {
    let spec = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs/quarter_car.toml");
    let rust = vdyn_codegen::generate_file(&spec)
        .unwrap_or_else(|r| panic!("{r}"))
        .pretty();
    assert!(
        rust.contains("name: \"ct\",") && rust.contains("range: Some([4000.0, 10000.0])"),
        "{rust}"
    );
    assert!(rust.contains("range: None"));
    let d = vdyn_codegen::describe_file(&spec).unwrap_or_else(|r| panic!("{r}"));
    let ct = d.layout.params.iter().position(|p| p.name == "ct").unwrap();
    let c = vdyn_codegen::export::c_source(&d);
    let low = c
        .source
        .split("double quarter_car_param_range_low(int i)")
        .nth(1)
        .expect("the accessor is defined");
    let body = &low[..low.find("\n}\n").unwrap()];
    assert!(
        body.contains(&format!("case {ct}: return 4000.0;")),
        "{body}"
    );
    assert!(body.contains("default: return NAN;"));
    assert!(c
        .header
        .contains("double quarter_car_param_range_high(int i);"));
}
