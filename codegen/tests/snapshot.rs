//! Snapshot of the generated quarter-car kernel: a change to the generator that changes the
//! emitted code shows up here as a diff. Regenerate with `UPDATE_SNAPSHOTS=1 cargo test -p vdyn-codegen`.

use std::path::Path;

#[test]
fn quarter_car_kernel_matches_snapshot() {
    let spec = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs/quarter_car.toml");
    let generated = vdyn_codegen::generate_file(&spec).unwrap_or_else(|r| panic!("{r}"));
    let source = generated.pretty();
    let snapshot = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/quarter_car.rs.snap");
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        std::fs::write(&snapshot, &source).unwrap();
        return;
    }
    let expected = std::fs::read_to_string(&snapshot).unwrap_or_default();
    if source != expected {
        let first = source
            .lines()
            .zip(expected.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(source.lines().count().min(expected.lines().count()));
        panic!(
            "generated quarter car differs from {} from line {} on:\n{}\n(set UPDATE_SNAPSHOTS=1 to accept)",
            snapshot.display(),
            first + 1,
            source.lines().skip(first).take(10).collect::<Vec<_>>().join("\n")
        );
    }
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

/// `vdyn-gen --ir` of every shipped spec: the kernel description (layout, mass-matrix
/// sparsity, cache slots, every function's schedule) as text, so a change of the assembler
/// or the scheduler shows up as a reviewed diff without reading emitted code.
#[test]
fn kernel_descriptions_match_snapshots() {
    let specs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs");
    let mut names: Vec<_> = std::fs::read_dir(&specs)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    names.sort();
    assert!(!names.is_empty());
    for spec in names {
        let d = vdyn_codegen::describe_file(&spec).unwrap_or_else(|r| panic!("{r}"));
        let text = vdyn_codegen::kernel::dump::dump(&d);
        let stem = spec.file_stem().unwrap().to_string_lossy().to_string();
        let snapshot = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data/ir")
            .join(format!("{stem}.ir"));
        if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
            std::fs::create_dir_all(snapshot.parent().unwrap()).unwrap();
            std::fs::write(&snapshot, &text).unwrap();
            continue;
        }
        let expected = std::fs::read_to_string(&snapshot).unwrap_or_default();
        if text != expected {
            let first = text
                .lines()
                .zip(expected.lines())
                .position(|(a, b)| a != b)
                .unwrap_or(text.lines().count().min(expected.lines().count()));
            panic!(
                "kernel description of {stem} differs from {} from line {} on:\n{}\n(set UPDATE_SNAPSHOTS=1 to accept)",
                snapshot.display(),
                first + 1,
                text.lines().skip(first).take(10).collect::<Vec<_>>().join("\n")
            );
        }
    }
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
