//! The C example, linked with the generated `quarter_car.c`, prints the same wheel loads as
//! the Rust example, to the last printed digit.

use std::path::Path;
use std::process::Command;

use vdyn_tests::embed::{build_program, workspace};

fn stdout(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn c_and_rust_examples_print_the_same_wheel_load() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("wheel_load");
    let spec = workspace().join("model-spec/specs/quarter_car.toml");
    let d = vdyn_codegen::export::describe(&spec).unwrap_or_else(|e| panic!("{e}"));
    let files = vdyn_codegen::export::write_c(&d, &dir).unwrap_or_else(|e| panic!("{e}"));
    let exe = dir.join("quarter_car_wheel_load");
    build_program(
        &exe,
        &[
            workspace().join("examples/c/quarter_car_wheel_load.c"),
            files[1].clone(),
        ],
        &[format!("-I{}", dir.display())],
    );
    let c = stdout(&mut Command::new(&exe));
    let rust = stdout(&mut Command::new(env!(
        "CARGO_BIN_EXE_quarter_car_wheel_load"
    )));
    eprint!("C:\n{c}Rust:\n{rust}");
    assert!(c.starts_with("wheel load at 1 s: "), "{c}");
    assert_eq!(c, rust);
}
