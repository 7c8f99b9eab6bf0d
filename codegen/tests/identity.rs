//! A model's content hash: the same for the same spec, different when a default or the
//! equations change (what every study result is keyed on).

use std::path::{Path, PathBuf};

use vdyn_codegen::kernel::identity::content_hash;

fn spec_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs")
}

/// The hash of the quarter car's spec with `edit` applied to its text.
fn hash_of_edited(name: &str, edit: impl Fn(&str) -> String) -> String {
    let text = std::fs::read_to_string(spec_dir().join("quarter_car.toml")).unwrap();
    let dir = std::env::temp_dir().join(format!("vdyn-identity-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("quarter_car.toml");
    std::fs::write(&path, edit(&text)).unwrap();
    let d = vdyn_codegen::describe_file(&path).unwrap_or_else(|r| panic!("{r}"));
    content_hash(&d)
}

#[test]
fn the_hash_follows_the_content_not_the_file() {
    let same = hash_of_edited("same", str::to_string);
    assert_eq!(same.len(), 16);
    let shipped = vdyn_codegen::describe_file(&spec_dir().join("quarter_car.toml")).unwrap();
    assert_eq!(content_hash(&shipped), same, "another path, the same model");
    assert_eq!(
        hash_of_edited("again", str::to_string),
        same,
        "deterministic"
    );
    let stiffer = hash_of_edited("ks", |t| t.replace("value = 313700.0", "value = 313701.0"));
    assert_ne!(stiffer, same, "a default changes the hash");
    let law = hash_of_edited("law", |t| t.replacen("k = \"ks\"", "k = \"2*ks\"", 1));
    assert_ne!(law, same, "an equation changes the hash");
    assert_ne!(law, stiffer);
}

#[test]
fn the_generated_module_carries_its_hash() {
    let path = spec_dir().join("quarter_car.toml");
    let d = vdyn_codegen::describe_file(&path).unwrap();
    let g = vdyn_codegen::generate_file(&path).unwrap_or_else(|r| panic!("{r}"));
    let expected = format!("pub const CONTENT_HASH: &str = \"{}\";", content_hash(&d));
    assert!(g.pretty().contains(&expected), "{expected}");
}
