//! `vdyn-gen --emit` and the `Builder` on bad input: a spec that fails to generate prints its
//! located diagnostics (the same text from every front: `vdyn-gen`, each `--emit`, and a
//! failed `Builder`'s `Display` and `Debug`) and nothing is written; a missing or failing C
//! compiler is named, and the FMU already at the destination is left whole.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn gen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_vdyn-gen"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(cmd: &mut Command) -> Output {
    cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"))
}

/// Everything in a directory, recursively.
fn listing(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(listing(&p));
        }
        out.push(p);
    }
    out.sort();
    out
}

#[test]
fn a_spec_that_fails_to_generate_prints_located_errors_and_writes_nothing() {
    let spec = root().join("tests/tests/ui/specs/negative_mass.toml");
    let report = vdyn_spec::load(&spec)
        .and_then(|s| vdyn_codegen::generate(&s))
        .err()
        .expect("the fixture fails")
        .to_string();
    assert!(
        report.contains("-->") && report.contains("negative_mass.toml:"),
        "{report}"
    );
    let dir = scratch("bad_spec");
    for (emit, out) in [
        ("rust", dir.join("m.rs")),
        ("c", dir.join("c_out")),
        ("fmu", dir.join("m.fmu")),
    ] {
        let o = run(gen().arg(&spec).args(["--emit", emit, "--out"]).arg(&out));
        assert!(!o.status.success(), "--emit {emit} succeeded");
        assert_eq!(String::from_utf8_lossy(&o.stderr), report, "--emit {emit}");
        assert!(!out.exists(), "--emit {emit} wrote {}", out.display());
    }
    assert!(listing(&dir).is_empty(), "{:?}", listing(&dir));

    // The Builder renders the same diagnostics, in Display and Debug (what `unwrap` shows).
    let e = vdyn_codegen::Builder::new()
        .spec(&spec)
        .out_dir(&dir)
        .compile()
        .err()
        .expect("the build fails");
    assert_eq!(e.to_string(), report);
    assert_eq!(format!("{e:?}"), report);
    assert!(listing(&dir).is_empty(), "{:?}", listing(&dir));
}

#[test]
fn a_missing_or_failing_compiler_is_named_and_the_old_fmu_stays_whole() {
    let spec = root().join("model-spec/specs/quarter_car.toml");
    let dir = scratch("fmu_compiler");
    let fmu = dir.join("quarter_car.fmu");
    let ok = run(gen().arg(&spec).args(["--emit", "fmu", "--out"]).arg(&fmu));
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let good = std::fs::read(&fmu).unwrap();
    assert_eq!(&good[..4], b"PK\x03\x04");
    for (cc, expect) in [
        (
            "vdyn-no-such-compiler",
            "C compiler `vdyn-no-such-compiler`: not found",
        ),
        ("false", "C compiler `false`: failed"),
    ] {
        let o = run(gen()
            .env("CC", cc)
            .arg(&spec)
            .args(["--emit", "fmu", "--out"])
            .arg(&fmu));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains(expect),
            "CC={cc}: {err}"
        );
        assert_eq!(
            std::fs::read(&fmu).unwrap(),
            good,
            "CC={cc} touched the FMU"
        );
        assert_eq!(
            listing(&dir),
            vec![fmu.clone()],
            "CC={cc} left files behind"
        );
    }
    // The same model gives the same FMU, byte for byte.
    let again = run(gen().arg(&spec).args(["--emit", "fmu", "--out"]).arg(&fmu));
    assert!(again.status.success());
    assert_eq!(std::fs::read(&fmu).unwrap(), good);
}

#[test]
fn an_fmu_name_clash_names_both_variables_and_writes_nothing() {
    // An output named like a parameter: the FMU would have two variables `ks`.
    let dir = scratch("fmu_clash");
    let text = std::fs::read_to_string(root().join("model-spec/specs/quarter_car.toml")).unwrap()
        + "\n[[output]]\nname = \"ks\"\nexpr = \"spring.deflection\"\nunit = \"m\"\n";
    let spec = dir.join("clash.toml");
    std::fs::write(&spec, &text).unwrap();
    let fmu = dir.join("clash.fmu");
    let o = run(gen().arg(&spec).args(["--emit", "fmu", "--out"]).arg(&fmu));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    // Both located at their lines of the spec.
    let lines: Vec<&str> = text.lines().collect();
    let param = lines.iter().position(|l| l.starts_with("ks ")).unwrap() + 1;
    let output = lines.iter().rposition(|l| *l == "[[output]]").unwrap() + 1;
    let expected = format!(
        "two FMU variables would be named `ks`: the parameter ({}:{param}:1) and the output ({}:{output}:1) of that name",
        spec.display(),
        spec.display()
    );
    assert!(err.contains(&expected), "{err}\nexpected: {expected}");
    assert_eq!(
        listing(&dir),
        vec![spec.clone()],
        "the export wrote something"
    );
}
