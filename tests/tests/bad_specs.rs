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

// ---- inputs that used to crash, hang or be silently wrong (issue 8) ----------------------

#[test]
fn varying_exponent_in_kinematics() {
    // Used to panic in the generator.
    assert_error(
        "varying_exponent.toml",
        "28:13",
        "the exponent `sprung.z` varies in time, and a varying exponent cannot be differentiated",
    );
}

#[test]
fn rate_of_a_varying_exponent() {
    // Used to generate `f64::NAN` for the output without a word.
    assert_error(
        "rate_varying_exponent.toml",
        "54:18",
        "the exponent `sprung.z` varies in time",
    );
}

#[test]
fn ten_thousand_nested_parentheses() {
    // Used to overflow the stack (SIGABRT).
    assert_error(
        "deep_nesting.toml",
        "17:73",
        "expression nests too deeply: more than 64 levels",
    );
}

#[test]
fn a_hundred_thousand_template_elements() {
    // Used to overflow the stack.
    assert_error(
        "many_elements.toml",
        "57:1",
        "too many [[element]] entries: more than 4096",
    );
}

#[test]
fn include_of_a_device() {
    // Used to read /dev/zero until memory ran out.
    assert_error(
        "include_dev_zero.toml",
        "7:12",
        "cannot include `/dev/zero`: it is outside the spec's directory `tests/ui/specs`",
    );
}

#[test]
fn a_huge_spring_rate_names_the_parameter() {
    // Used to say "coordinate `wheel.z` has no stiffness path to the ground", then that the
    // statics are ill-conditioned; now refused where the rate is used, as no vehicle has it.
    assert_error(
        "huge_rate.toml",
        "42:5",
        "argument `k` of spring `spring` is 1e308 N/m, more than a thousand times outside the typical 1000 to 100000000 N/m of a suspension spring rate",
    );
}

#[test]
fn the_acceleration_of_a_road_is_not_an_input() {
    // Used to be taken as zero.
    assert_error(
        "road_acceleration.toml",
        "54:8",
        "output `tire_jerk`: cannot take the time derivative: it needs the acceleration of road `road`, which is not an input",
    );
}

#[test]
fn overflowing_static_forces_name_the_parameters() {
    // Used to be an unlocated "check parameters that divide", then the overflowing static
    // force; now refused at the gravity's line, as no vehicle has it.
    assert_error(
        "overflow.toml",
        "9:1",
        "gravity `g` is 1e308 m/s^2, more than a thousand times outside the typical 9.7 to 9.9 m/s^2",
    );
}

/// A temporary copy of the base fixture with `mass = "ms"` replaced by `mass = "<expr>"`.
fn with_sprung_mass(name: &str, expr: &str) -> std::path::PathBuf {
    let base = std::fs::read_to_string("tests/ui/specs/base.toml").unwrap();
    let text = base.replacen("mass = \"ms\"", &format!("mass = \"{expr}\""), 1);
    let dir = std::env::temp_dir().join(format!("vdyn-bad-specs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_sixty_thousand_term_sum() {
    // Used to overflow the stack.
    let path = with_sprung_mass("long_sum.toml", &vec!["ms/60000"; 60_000].join(" + "));
    let msg = match vdyn_codegen::generate_file(&path) {
        Ok(_) => panic!("a 60 000-term sum generated"),
        Err(report) => report.to_string(),
    };
    assert!(
        msg.contains("expression is too long: more than 1000 operators and calls")
            && msg.contains("long_sum.toml:16:5511"),
        "{msg}"
    );
}

#[test]
fn rate_of_a_rate_is_the_acceleration() {
    // `rate()` of an expression with velocities used to drop their rates: rate(rate(x)) was 0.
    let base = std::fs::read_to_string("tests/ui/specs/base.toml").unwrap();
    let outputs = "\n[[output]]\nname = \"a1\"\nexpr = \"accel(top - hub)\"\nunit = \"m/s^2\"\n\n[[output]]\nname = \"a2\"\nexpr = \"rate(rate(top - hub))\"\nunit = \"m/s^2\"\n\n[[output]]\nname = \"a3\"\nexpr = \"rate(spring.deflection)\"\nunit = \"m/s\"\n\n[[output]]\nname = \"a4\"\nexpr = \"-rate(top) + rate(hub)\"\nunit = \"m/s\"\n";
    let spec = vdyn_spec::load_str("rates.toml", &format!("{base}{outputs}"), None)
        .unwrap_or_else(|r| panic!("{r}"));
    let sys = vdyn_codegen::assemble::assemble(&spec).unwrap_or_else(|_| panic!("assembles"));
    let prog = vdyn_codegen::program::lower(sys);
    let params = spec.param_values();
    let leaf = |l: vdyn_codegen::ir::Leaf| match l {
        vdyn_codegen::ir::Leaf::Param(i) => params[i as usize],
        vdyn_codegen::ir::Leaf::Coord(k) => [-0.21, -0.02][k as usize],
        vdyn_codegen::ir::Leaf::Vel(k) => [0.3, -1.1][k as usize],
        vdyn_codegen::ir::Leaf::Road(_) => 0.01,
        vdyn_codegen::ir::Leaf::RoadRate(_) => 0.2,
        _ => 0.0,
    };
    let value = |name: &str| {
        let i = prog
            .sys
            .outputs
            .iter()
            .position(|o| o.name == name)
            .unwrap();
        vdyn_codegen::eval::eval(&prog.sys.graph, prog.outputs[i], &leaf)
    };
    let (a1, a2) = (value("a1"), value("a2"));
    assert!(
        a1.abs() > 1.0 && (a1 - a2).abs() <= 1e-12 * a1.abs(),
        "{a1} vs {a2}"
    );
    // The deflection is hub - top: its rate is the rate difference.
    assert_eq!(value("a3"), value("a4"));
    assert_eq!(value("a3"), -1.1 - 0.3);
}

#[test]
fn a_three_thousand_term_sum() {
    // 2 000 terms used to overflow a test thread's stack.
    assert_error(
        "long_sum.toml",
        "17:5011",
        "expression is too long: more than 1000 operators and calls",
    );
}

#[test]
fn a_file_that_is_not_utf8_is_located() {
    // Used to be "stream did not contain valid UTF-8", without a location.
    assert_error(
        "not_utf8.toml",
        "1:83",
        "it is not UTF-8 text (invalid byte at line 1, column 83)",
    );
}

#[test]
fn a_solve_condition_that_moves_with_time() {
    assert_error(
        "solve_on_time.toml",
        "11:",
        "the `solve` condition of parameter `ks` depends on time `t`",
    );
}

#[test]
fn a_range_end_where_the_model_cannot_run() {
    // A study perturbs `mu` to both ends: at 0 kg the wheel has no mass.
    assert_error(
        "range_end_breaks.toml",
        "11:",
        "with `mu` at the low end of its range (0 kg) the model cannot run: mass of body `wheel` must be at least 1 g (0.001 kg), got 0",
    );
}
