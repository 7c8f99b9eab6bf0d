//! Embeds the shipped specs (`model-spec/specs`, the JIT's parts library) in the extension,
//! so an installed package finds them without the source tree: `OUT_DIR/specs.rs` lists
//! every file as (path relative to the library, text), sorted.

use std::path::{Path, PathBuf};

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for entry in entries {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            walk(&path, out);
        } else if path.extension().is_some_and(|e| e == "toml") {
            out.push(path);
        }
    }
}

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let library = manifest.join("../../model-spec/specs");
    println!("cargo:rerun-if-changed={}", library.display());
    let mut files = Vec::new();
    walk(&library, &mut files);
    files.sort();
    let mut code = String::from("/// The shipped specs: (path in the library, text).\npub const SPECS: &[(&str, &str)] = &[\n");
    for f in &files {
        println!("cargo:rerun-if-changed={}", f.display());
        let relative = f.strip_prefix(&library).expect("below the library");
        let name = relative
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join("/");
        let absolute = f.canonicalize().expect("an existing file");
        code.push_str(&format!(
            "    ({name:?}, include_str!({:?})),\n",
            absolute.display().to_string()
        ));
    }
    code.push_str("];\n");
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it")).join("specs.rs");
    std::fs::write(&out, code).unwrap_or_else(|e| panic!("{}: {e}", out.display()));
}
