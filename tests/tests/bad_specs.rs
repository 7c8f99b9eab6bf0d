//! Bad spec files through the file path (`vdyn_codegen::generate_file`, as `build.rs` uses
//! it): every error names the file, line and column and the problem. The same fixtures feed
//! the proc-macro compile-fail tests in `tests/ui`.

use std::path::Path;

fn error_of(fixture: &str) -> String {
    let path = Path::new("tests/ui/specs").join(fixture);
    match vdyn_codegen::generate_file(&path) {
        Ok(_) => panic!("{fixture} generated without error"),
        Err(report) => report.to_string(),
    }
}

fn assert_error(fixture: &str, location: &str, problem: &str) {
    let msg = error_of(fixture);
    let want = format!("tests/ui/specs/{fixture}:{location}");
    assert!(
        msg.contains(&want),
        "{fixture}: expected location {want} in\n{msg}"
    );
    assert!(
        msg.contains(problem),
        "{fixture}: expected `{problem}` in\n{msg}"
    );
}

#[test]
fn the_base_fixture_is_valid() {
    vdyn_codegen::generate_file(Path::new("tests/ui/specs/base.toml"))
        .expect("base fixture generates");
}

#[test]
fn unknown_reference() {
    assert_error("unknown_body.toml", "30:8", "unknown body `whee1`");
}

#[test]
fn duplicate_name() {
    assert_error("duplicate_name.toml", "52:8", "duplicate name `top`");
}

#[test]
fn missing_parameter() {
    assert_error("missing_param.toml", "49:6", "unknown parameter `k_tire`");
}

#[test]
fn non_finite_parameter() {
    assert_error("non_finite_param.toml", "11:16", "non-finite value NaN");
}

#[test]
fn non_positive_mass() {
    assert_error(
        "negative_mass.toml",
        "21:8",
        "mass of body `wheel` must be positive, got -40 kg",
    );
}

#[test]
fn malformed_syntax() {
    assert_error("malformed_syntax.toml", "40:26", "TOML syntax error");
}

#[test]
fn malformed_expression() {
    assert_error(
        "bad_expression.toml",
        "41:10",
        "found the end of the expression",
    );
}

#[test]
fn coordinate_without_stiffness_path() {
    assert_error(
        "singular.toml",
        "51:1",
        "coordinate `loose.z` has no stiffness path",
    );
}

#[test]
fn missing_file() {
    let msg = error_of("no_such_spec.toml");
    assert!(msg.contains("no_such_spec.toml"), "{msg}");
}

#[test]
fn law_argument_out_of_bounds() {
    assert_error(
        "negative_rate.toml",
        "49:5",
        "argument `k` of element `tire` must be positive, got -200000",
    );
}
