//! Support for the embedding tests: the C compiler, generated C built into programs, and a
//! Python with FMPy in a virtual environment (created on first use, from the package index).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;

/// The workspace root.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

/// The C compiler: `$CC`, else `cc`.
pub fn c_compiler() -> String {
    std::env::var("CC").unwrap_or_else(|_| "cc".into())
}

/// Flags every test build uses: strict C99, every warning an error, and the flags under
/// which the C kernel reproduces the Rust kernel bit for bit.
pub fn strict_flags() -> Vec<String> {
    let mut f: Vec<String> = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    f.extend(
        vdyn_codegen::backend::c::EXACT_FLAGS
            .iter()
            .map(|s| s.to_string()),
    );
    f
}

/// Compile and link `sources` into the program `exe` with `args` added (include paths,
/// defines); panics with the compiler's output when it fails.
pub fn build_program(exe: &Path, sources: &[PathBuf], args: &[String]) {
    let cc = c_compiler();
    let out = Command::new(&cc)
        .args(strict_flags())
        .args(args)
        .args(sources)
        .arg("-o")
        .arg(exe)
        .arg("-lm")
        .output()
        .unwrap_or_else(|e| {
            panic!("cannot run the C compiler `{cc}`: {e} (install gcc or set CC)")
        });
    assert!(
        out.status.success(),
        "`{cc}` failed on {sources:?}:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The FMPy version the tests install.
pub const FMPY_VERSION: &str = "0.3.32";

/// A Python interpreter that imports FMPy: `$VDYN_FMPY_PYTHON`, else the virtual
/// environment `target/fmpy-venv` (created with `python3 -m venv` and FMPy from the package
/// index on first use). Panics with what failed when neither can be had.
pub fn fmpy_python() -> PathBuf {
    static PYTHON: OnceLock<PathBuf> = OnceLock::new();
    PYTHON
        .get_or_init(|| {
            if let Some(p) = std::env::var_os("VDYN_FMPY_PYTHON") {
                return PathBuf::from(p);
            }
            let venv = workspace().join("target/fmpy-venv");
            let python = venv.join("bin/python");
            if imports_fmpy(&python) {
                return python;
            }
            run(Command::new("python3").arg("-m").arg("venv").arg(&venv));
            run(Command::new(&python).args([
                "-m",
                "pip",
                "install",
                "--quiet",
                "--disable-pip-version-check",
                &format!("fmpy=={FMPY_VERSION}"),
            ]));
            assert!(imports_fmpy(&python), "FMPy installed but does not import");
            python
        })
        .clone()
}

fn imports_fmpy(python: &Path) -> bool {
    python.exists()
        && Command::new(python)
            .args(["-c", "import fmpy"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
}

fn run(cmd: &mut Command) {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The 16 hex digits of a double's bits.
pub fn hex(v: f64) -> String {
    format!("{:016x}", v.to_bits())
}

/// A double from its 16 hex digits.
pub fn unhex(s: &str) -> f64 {
    f64::from_bits(u64::from_str_radix(s, 16).unwrap_or_else(|e| panic!("bits `{s}`: {e}")))
}
