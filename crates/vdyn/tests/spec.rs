//! `--spec FILE`: a spec compiled while the command runs, with no rebuild. A study of a shipped
//! spec given as a file writes the compiled-in model's tables byte for byte (the JIT gives
//! the compiled kernels' bits); after a parameter edit in a copy of the specs, the same study
//! directory recomputes the edited model's scenarios and reuses the other's.

mod common;

use std::path::{Path, PathBuf};

use common::{scratch, stderr, vdyn};

/// A copy of the shipped specs (with their parts) in `dir`.
fn copy_specs(dir: &Path) -> PathBuf {
    let from = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../model-spec/specs");
    let to = dir.join("specs");
    for sub in ["", "parts"] {
        std::fs::create_dir_all(to.join(sub)).unwrap();
        for e in std::fs::read_dir(from.join(sub)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                std::fs::copy(&p, to.join(sub).join(p.file_name().unwrap())).unwrap();
            }
        }
    }
    to
}

/// A one-cell study of both semi-trailers into `out`, with `extra` flags.
fn study(out: &Path, extra: &[&str]) -> (String, String) {
    let mut args = vec![
        "study",
        "--out",
        out.to_str().unwrap(),
        "--roads",
        "C",
        "--speeds",
        "60,80",
        "--length",
        "300",
        "--transient",
        "5",
        "--no-plots",
        "--no-progress",
    ];
    args.extend_from_slice(extra);
    let o = vdyn(&args);
    let err = stderr(&o);
    assert!(o.status.success(), "vdyn {args:?}: {err}");
    let dlc = std::fs::read_to_string(out.join("dlc.csv")).unwrap();
    (dlc, err)
}

/// The entry of model `name` in `vdyn models --json --spec spec`.
fn listed(spec: &Path, name: &str) -> serde_json::Value {
    let o = vdyn(&["models", "--json", "--spec", spec.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let found = v
        .as_array()
        .and_then(|a| a.iter().find(|m| m["name"] == name).cloned());
    found.unwrap_or_else(|| panic!("`{name}` is not listed"))
}

/// The lines of `csv` for `model`.
fn rows<'a>(csv: &'a str, model: &str) -> Vec<&'a str> {
    csv.lines()
        .filter(|l| l.split(',').next() == Some(model))
        .collect()
}

#[test]
fn a_spec_file_runs_at_once_and_an_edit_recomputes_only_its_model() {
    let d = scratch("spec");
    let specs = copy_specs(&d);
    let (air, leaf) = (
        specs.join("tractor_semitrailer_air.toml"),
        specs.join("tractor_semitrailer_leaf.toml"),
    );
    // In the default study's order: leaf, then air.
    let spec_flags = [
        "--spec",
        leaf.to_str().unwrap(),
        "--spec",
        air.to_str().unwrap(),
    ];
    // The compiled-in models, then the same specs compiled at run time: the same bytes.
    let (compiled, _) = study(&d.join("compiled"), &[]);
    let (jit, _) = study(&d.join("jit"), &spec_flags);
    assert_eq!(
        jit, compiled,
        "the JIT's tables differ from the compiled kernels'"
    );
    // Edit one parameter of the air springs in the copy; resume the JIT study.
    let part = specs.join("parts/air_springs.toml");
    let text = std::fs::read_to_string(&part).unwrap();
    let edited = text.replacen("beta = { value = 1.8,", "beta = { value = 1.9,", 1);
    assert_ne!(edited, text, "the part sets beta = 1.8");
    std::fs::write(&part, edited).unwrap();
    let (after, err) = study(&d.join("jit"), &spec_flags);
    assert!(
        err.contains("model `tractor_semitrailer_air` changed since this study last ran"),
        "{err}"
    );
    assert!(err.contains("2 computed now"), "{err}");
    assert!(err.contains("2 from earlier runs"), "{err}");
    assert!(
        !err.contains("model `tractor_semitrailer_leaf` changed"),
        "{err}"
    );
    let (leaf_name, air_name) = ("tractor_semitrailer_leaf", "tractor_semitrailer_air");
    assert_eq!(rows(&after, leaf_name), rows(&compiled, leaf_name));
    assert_ne!(rows(&after, air_name), rows(&compiled, air_name));
    // `vdyn models --spec` lists the edited model with its new hash and its file.
    let m = listed(&air, air_name);
    assert!(m["source"]
        .as_str()
        .unwrap()
        .ends_with("tractor_semitrailer_air.toml"));
    let compiled_hash = vdyn_kernels::tractor_semitrailer_air::CONTENT_HASH;
    assert_ne!(m["content_hash"].as_str().unwrap(), compiled_hash);
}

#[test]
fn a_broken_spec_is_a_located_error() {
    let d = scratch("spec-broken");
    let f = d.join("broken.toml");
    std::fs::write(&f, "[model]\nname = \"x\"\ndoc = \"d\"\ngravity = \"g\"\n[params]\ng = { value = 9.81, unit = \"m/s^2\", source = \"assumed\", note = \"n\" }\n[bodies.b]\nmass = \"m_missing\"\n").unwrap();
    let o = vdyn(&["models", "--spec", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("broken.toml:"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let missing = d.join("no_such.toml");
    let o = vdyn(&["models", "--spec", missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no_such.toml"), "{}", stderr(&o));
}

#[test]
fn a_spec_anywhere_uses_the_shipped_parts() {
    // The shipped air vehicle alone in a directory of its own: its parts come from the
    // library, and it is the compiled-in model.
    let d = scratch("spec-library");
    let from = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../model-spec/specs/tractor_semitrailer_air.toml");
    let alone = d.join("my_air.toml");
    std::fs::copy(from, &alone).unwrap();
    let m = listed(&alone, "tractor_semitrailer_air");
    assert_eq!(
        m["content_hash"].as_str().unwrap(),
        vdyn_kernels::tractor_semitrailer_air::CONTENT_HASH
    );
    // A part in no directory is an error naming it.
    let text = std::fs::read_to_string(&alone).unwrap();
    std::fs::write(
        &alone,
        text.replacen("parts/air_springs.toml", "parts/no_such_part.toml", 1),
    )
    .unwrap();
    let o = vdyn(&["models", "--spec", alone.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("no_such_part.toml") && err.contains("my_air.toml:"),
        "{err}"
    );
}

#[test]
fn a_fifth_air_axle_without_relevelling_is_refused_naming_the_pressure() {
    // The levelling trap: an axle added to the 4-axle air trailer, `p0` left at the
    // pressure for eight springs. The statics would set the valve 0.269 m: beyond the
    // springs' stroke, outside `air_level`'s range.
    let d = scratch("spec-levelling");
    let from = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../model-spec/specs/tractor_semitrailer_air_4axle.toml");
    let text = std::fs::read_to_string(from).unwrap();
    let text = text
        .replace(
            "    { i = \"7\", x = \"l7\", offset = \"l1 + lk1 + lk2 + l7\" },\n",
            "    { i = \"7\", x = \"l7\", offset = \"l1 + lk1 + lk2 + l7\" },\n    { i = \"8\", x = \"l8\", offset = \"l1 + lk1 + lk2 + l8\" },\n",
        )
        .replace(
            "l7 = { expr",
            "l8 = { expr = \"l7 + (l6 - l5)\", unit = \"m\", note = \"an eighth axle\" }\nl7 = { expr",
        )
        .replace("name = \"tractor_semitrailer_air_4axle\"", "name = \"five_axles\"");
    let spec = d.join("five_axles.toml");
    std::fs::write(&spec, text).unwrap();
    let o = vdyn(&["check", spec.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains(
            "error: the statics solve `air_level` = 0.269 m, outside its range [-0.16, 0.16] m"
        ),
        "{err}"
    );
    assert!(err.contains("five_axles.toml:"), "{err}");
    assert!(err.contains("`p0` = pa + m2*g*lk2/"), "{err}");
    assert!(err.contains("(8*Ae)"), "{err}");
}

#[test]
fn millimetres_given_as_metres_are_reported_at_the_users_line() {
    // The wheelbase in mm with unit m: the implausible positions it makes in the axle
    // group part's `x = "{x}"` lines are reported once, at the user's `wheelbase` line.
    let d = scratch("spec-mm");
    let from =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../model-spec/specs/rigid_truck.toml");
    let text = std::fs::read_to_string(from).unwrap().replace(
        "wheelbase = { value = 4.5, unit = \"m\", source = \"typical\", range = [3.9, 5.1]",
        "wheelbase = { value = 4500, unit = \"m\", source = \"typical\", range = [3900, 5100]",
    );
    let line = text
        .lines()
        .position(|l| l.starts_with("wheelbase"))
        .unwrap()
        + 1;
    let spec = d.join("mm.toml");
    std::fs::write(&spec, text).unwrap();
    let o = vdyn(&["check", spec.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("warning: `wheelbase` = 4500 m, used as `x` of point"),
        "{err}"
    );
    assert!(err.contains(&format!("mm.toml:{line}:1")), "{err}");
    assert!(err.contains("axle_group.toml:"), "{err}");
    assert!(err.contains("probably written in mm"), "{err}");
    assert_eq!(err.matches("`wheelbase` = 4500 m").count(), 1, "{err}");
}

#[test]
fn check_and_export_take_spec_files() {
    let d = scratch("spec-check");
    let qc = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../model-spec/specs/quarter_car.toml");
    let o = vdyn(&["check", qc.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let hash = vdyn_kernels::quarter_car::CONTENT_HASH;
    assert!(
        out.contains("model `quarter_car`") && out.contains(hash),
        "{out}"
    );
    let o = vdyn(&[
        "export",
        "--spec",
        qc.to_str().unwrap(),
        "--lang",
        "c",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains(hash), "{}", stderr(&o));
    // The spec's C is the compiled-in model's C.
    let by_name = d.join("by_name");
    let o = vdyn(&[
        "export",
        "--model",
        "quarter_car",
        "--lang",
        "c",
        "--out",
        by_name.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["quarter_car.h", "quarter_car.c"] {
        assert_eq!(
            std::fs::read(d.join(f)).unwrap(),
            std::fs::read(by_name.join(f)).unwrap(),
            "{f}"
        );
    }
    let o = vdyn(&["check"]);
    assert_eq!(o.status.code(), Some(2), "clap refuses no file");
}

#[test]
fn the_rigid_truck_runs_from_its_file_and_the_default_axles_get_a_hint() {
    let d = scratch("spec-truck");
    let truck =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../model-spec/specs/rigid_truck.toml");
    let base = [
        "study",
        "--spec",
        truck.to_str().unwrap(),
        "--roads",
        "C",
        "--speeds",
        "60",
        "--length",
        "300",
        "--no-progress",
        "--out",
    ];
    // The default compared axles are the semi-trailer's 4, 5, 6: refused before any work,
    // naming the truck's.
    let out = d.join("default");
    let mut args = base.to_vec();
    args.push(out.to_str().unwrap());
    let o = vdyn(&args);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("its axles are 1, 2, 3") && err.contains("--axles 1,2,3"),
        "{err}"
    );
    assert!(
        !out.join("scenarios.jsonl").exists(),
        "nothing was computed"
    );
    let out = d.join("axles");
    let mut args = base.to_vec();
    args.extend_from_slice(&[out.to_str().unwrap(), "--axles", "1,2,3"]);
    let o = vdyn(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let dlc = std::fs::read_to_string(out.join("dlc.csv")).unwrap();
    assert_eq!(rows(&dlc, "rigid_truck").len(), 3);
    assert!(out.join("fig11_axle_forces.svg").is_file());
}
