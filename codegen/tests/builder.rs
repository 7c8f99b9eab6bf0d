//! `Builder` writes, for any set of specs, one module file per model and an index declaring
//! the modules, `MODEL_NAMES`, `MODELS` and (when asked for) the dispatch macro.

use std::path::{Path, PathBuf};

fn specs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vdyn-builder-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_index_declares_modules_names_tables_and_macro() {
    let out = temp("index");
    let built = vdyn_codegen::Builder::new()
        .spec(specs().join("quarter_car.toml"))
        .out_dir(&out)
        .index_file("vehicles.rs")
        .dispatch_macro("with_vehicle")
        .compile()
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(built.len(), 1);
    assert!(out.join("quarter_car.rs").is_file());
    let index = std::fs::read_to_string(out.join("vehicles.rs")).unwrap();
    let module = format!("include!(\"{}\")", out.join("quarter_car.rs").display());
    for want in [
        "pub mod quarter_car",
        module.as_str(),
        "pub const MODEL_NAMES: [&str; 1] = [\"quarter_car\"];",
        "pub static MODELS: [&::vdyn_model::ModelAbi; 1] = [&quarter_car::ABI];",
        "macro_rules! with_vehicle",
        "$crate::quarter_car::Kernel",
    ] {
        assert!(index.contains(want), "no `{want}` in\n{index}");
    }
    // Without a macro name there is no macro.
    vdyn_codegen::Builder::new()
        .spec(specs().join("quarter_car.toml"))
        .out_dir(&out)
        .compile()
        .unwrap_or_else(|e| panic!("{e}"));
    let index = std::fs::read_to_string(out.join("models.rs")).unwrap();
    assert!(index.contains("pub static MODELS") && !index.contains("macro_rules!"));
}

#[test]
fn two_specs_of_one_model_and_a_missing_directory_are_errors() {
    let out = temp("errors");
    let e = vdyn_codegen::Builder::new()
        .spec(specs().join("quarter_car.toml"))
        .spec(specs().join("quarter_car.toml"))
        .out_dir(&out)
        .compile()
        .err()
        .expect("a model defined twice");
    assert!(
        e.to_string().contains("both define model `quarter_car`"),
        "{e}"
    );
    let e = vdyn_codegen::Builder::new()
        .spec_dir(out.join("no_such_dir"))
        .out_dir(&out)
        .compile()
        .err()
        .expect("a missing directory");
    assert!(
        e.to_string().starts_with("cannot list spec directory"),
        "{e}"
    );
}
