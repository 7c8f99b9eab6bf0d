//! Compile every spec shipped in `model-spec/specs` into a kernel module in `OUT_DIR`.

use std::fmt::Write as _;
use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let specs = manifest.join("../model-spec/specs");
    let builder = match vdyn_codegen::Builder::new().spec_dir(&specs) {
        Ok(b) => b,
        Err(e) => panic!("cannot list {}: {e}", specs.display()),
    };
    let models = match builder.compile() {
        Ok(m) => m,
        // The located diagnostics (spec file, line, column), exactly as vdyn-gen prints them;
        // Cargo shows a failed build script's standard error.
        Err(e) => {
            eprint!("{e}");
            std::process::exit(1);
        }
    };
    let mut index = String::new();
    let mut names = Vec::new();
    for g in &models {
        let doc = format!(
            "{}\n\nGenerated from `model-spec/specs/{}.toml`: {} coordinates, {} states; {} operations per `derivatives` call ({} as expression trees, {} after CSE).",
            g.doc, g.name, g.stats.coordinates, g.stats.states, g.stats.derivatives_kernel_ops,
            g.stats.derivatives_tree_ops, g.stats.derivatives_dag_ops
        );
        writeln!(
            index,
            "#[doc = {doc:?}]\npub mod {name} {{ include!(concat!(env!(\"OUT_DIR\"), \"/{name}.rs\")); }}\n",
            name = g.name
        )
        .expect("write to a String");
        names.push(g.name.clone());
    }
    writeln!(
        index,
        "/// Names of every compiled-in model.\npub const MODEL_NAMES: [&str; {}] = {:?};\n",
        names.len(),
        names
    )
    .expect("write to a String");
    let arms: String = names
        .iter()
        .map(|n| format!("            {n:?} => {{ type $M = $crate::{n}::Kernel; ::core::option::Option::Some($body) }}\n"))
        .collect();
    writeln!(
        index,
        "/// Run generic code on the model named at run time: `with_model!(name, |M| f::<M>())`\n/// gives `Some(result)`, or `None` for an unknown name.\n#[macro_export]\nmacro_rules! with_model {{\n    ($name:expr, |$M:ident| $body:expr) => {{\n        match $name {{\n{arms}            _ => ::core::option::Option::None,\n        }}\n    }};\n}}"
    )
    .expect("write to a String");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("set by cargo"));
    std::fs::write(out.join("models.rs"), index).expect("write models.rs");
}
