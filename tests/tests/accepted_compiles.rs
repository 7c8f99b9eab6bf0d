//! "Accepted" means "compiles": the first [`SAMPLE`] generated specs (`vdyn_tests::specgen`,
//! the generator of the never-panics test, a seed of its own) that pass every check are
//! emitted as Rust and as C, and both are compiled: the C files each with the system C
//! compiler, the Rust modules together in one crate over `vdyn-model` (`cargo check`). A
//! spec the generator accepts whose code does not compile (a `solve` reading time once
//! did) fails here, naming the case.

use std::path::{Path, PathBuf};
use std::process::Command;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use vdyn_codegen::backend::Backend;
use vdyn_tests::specgen;

/// How many accepted specs are compiled.
const SAMPLE: usize = 8;

/// The generator's seed (not the never-panics test's: other cases).
const SEED: u64 = 0x0c0d_e5ee;

/// Most cases tried before the sample is full.
const MOST_CASES: u64 = 400;

/// An accepted case: its index, its spec text, its Rust module and C files.
struct Accepted {
    case: u64,
    spec: String,
    name: String,
    rust: String,
    c: vdyn_codegen::backend::c::CSource,
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// The first `SAMPLE` self-contained generated specs that load and pass every check.
fn accepted() -> Vec<Accepted> {
    let mut out = Vec::new();
    for case in 0..MOST_CASES {
        let mut rng = ChaCha8Rng::seed_from_u64(SEED ^ case.wrapping_mul(0x9e37_79b9_7f4a_7c15));
        let c = specgen::case(&mut rng);
        let Ok(text) = std::str::from_utf8(&c.top) else {
            continue;
        };
        if !c.files.is_empty() || text.contains("include") || text.contains("[[use]]") {
            continue;
        }
        let Ok(spec) = vdyn_spec::load_str("spec.toml", text, None) else {
            continue;
        };
        let Ok(generated) = vdyn_codegen::generate(&spec) else {
            continue;
        };
        let described = vdyn_codegen::describe(&spec).expect("a generated spec describes");
        out.push(Accepted {
            case,
            spec: text.to_string(),
            name: generated.name.clone(),
            rust: generated.pretty(),
            c: vdyn_codegen::backend::c::C.emit(&described.desc),
        });
        if out.len() == SAMPLE {
            break;
        }
    }
    assert_eq!(
        out.len(),
        SAMPLE,
        "only {} of {MOST_CASES} cases were accepted",
        out.len()
    );
    out
}

fn scratch() -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("accepted-compiles");
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn failed(what: &str, a: &Accepted, out: &std::process::Output) -> String {
    format!(
        "{what} of accepted case {} (model `{}`) does not compile:\n{}\n--- spec ---\n{}",
        a.case,
        a.name,
        String::from_utf8_lossy(&out.stderr),
        a.spec
    )
}

#[test]
fn accepted_generated_specs_compile_as_rust_and_c() {
    let sample = accepted();
    let dir = scratch();

    // C: each model's two files, compiled as C99 by the system compiler.
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    for (k, a) in sample.iter().enumerate() {
        let d = dir.join(format!("c{k}"));
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join(a.c.header_file()), &a.c.header).unwrap();
        std::fs::write(d.join(a.c.source_file()), &a.c.source).unwrap();
        let out = Command::new(&cc)
            .current_dir(&d)
            .args(["-std=c99", "-O0", "-c"])
            .arg(a.c.source_file())
            .output()
            .unwrap_or_else(|e| panic!("run {cc}: {e}"));
        assert!(out.status.success(), "{}", failed("the C", a, &out));
    }

    // Rust: every module in one crate over vdyn-model, type- and borrow-checked.
    let krate = dir.join("rust");
    std::fs::create_dir_all(krate.join("src")).unwrap();
    let model = root().join("crates/vdyn-model");
    std::fs::write(
        krate.join("Cargo.toml"),
        format!(
            "[package]\nname = \"accepted\"\nversion = \"0.0.0\"\nedition = \"2021\"\n\n[workspace]\n\n[dependencies]\nvdyn-model = {{ path = {:?} }}\n",
            model.display().to_string()
        ),
    )
    .unwrap();
    let mut lib = String::from("#![allow(warnings)]\n");
    for (k, a) in sample.iter().enumerate() {
        std::fs::write(krate.join(format!("src/m{k}.rs")), &a.rust).unwrap();
        lib.push_str(&format!("pub mod m{k};\n"));
    }
    std::fs::write(krate.join("src/lib.rs"), lib).unwrap();
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| root().join("target"), PathBuf::from)
        .join("accepted-compiles");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(cargo)
        .args(["check", "--quiet", "--offline", "--manifest-path"])
        .arg(krate.join("Cargo.toml"))
        .env("CARGO_TARGET_DIR", &target)
        .output()
        .expect("run cargo");
    if !out.status.success() {
        // Name the module (and so the case) the first error is in.
        let err = String::from_utf8_lossy(&out.stderr);
        let k = (0..sample.len())
            .find(|k| err.contains(&format!("src/m{k}.rs")))
            .unwrap_or(0);
        panic!("{}", failed("the Rust", &sample[k], &out));
    }
    eprintln!(
        "{} accepted specs compiled as C and Rust: {}",
        sample.len(),
        sample
            .iter()
            .map(|a| format!("case {} `{}`", a.case, a.name))
            .collect::<Vec<_>>()
            .join(", ")
    );
}
