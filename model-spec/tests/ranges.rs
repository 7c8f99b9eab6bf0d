//! `range = [lo, hi]` of a parameter: read in the parameter's unit, located errors, and every
//! `assumed` or `typical` parameter of the shipped specs has one; and `solve`, a parameter
//! the statics choose, read with its condition.

mod common;
use common::*;
use vdyn_spec::Provenance;

const K: &str = r#"k = { value = 1e5, unit = "N/m", source = "paper", note = "Table 1" }"#;

fn k_with(fields: &str) -> String {
    with(
        BASE,
        K,
        &format!(
            r#"k = {{ value = 1e5, unit = "N/m", source = "paper", {fields}note = "Table 1" }}"#
        ),
    )
}

#[test]
fn a_range_is_read_in_the_parameters_unit() {
    let spec = vdyn_spec::load_str("ok.toml", &k_with("range = [8e4, 2e5], "), None).unwrap();
    let k = spec.params.iter().find(|p| p.name == "k").unwrap();
    let r = k.range.expect("k has a range");
    assert_eq!((r.lo, r.hi), (8e4, 2e5));
    let text = k_with("range = [8e4, 2e5], ");
    assert_eq!(
        spec.sources.location(r.span),
        loc(&text, 7, "[8e4").replace("bad.toml", "ok.toml")
    );
    // Integers are numbers too, and the value may sit at an end.
    let spec = vdyn_spec::load_str("ok.toml", &k_with("range = [100000, 200000], "), None).unwrap();
    let k = spec.params.iter().find(|p| p.name == "k").unwrap();
    assert_eq!(k.range.map(|r| (r.lo, r.hi)), Some((1e5, 2e5)));
    let m = spec.params.iter().find(|p| p.name == "m").unwrap();
    assert!(m.range.is_none());
}

#[test]
fn bad_ranges_are_located_errors() {
    let cases = [
        (
            "range = 5, ",
            "5, n",
            "`range` of parameter `k` must be an array of two numbers, found an integer",
        ),
        (
            "range = [1e5], ",
            "[1e5]",
            "`range` of parameter `k` must have two numbers, low and high; it has 1",
        ),
        (
            "range = [2e5, 8e4], ",
            "[2e5",
            "`range` of parameter `k` is [200000, 80000]: the low end must be below the high end",
        ),
        (
            "range = [1e5, 1e5], ",
            "[1e5",
            "`range` of parameter `k` is [100000, 100000]: the low end must be below the high end",
        ),
        (
            "range = [2e5, 3e5], ",
            "[2e5",
            "value 100000 N/m of parameter `k` lies outside its `range` [200000, 300000]",
        ),
        (
            "range = [\"8e4\", 2e5], ",
            "\"8e4",
            "an end of the `range` of parameter `k` must be a finite number, found a string",
        ),
        (
            "range = [nan, 2e5], ",
            "nan",
            "an end of the `range` of parameter `k` must be a finite number, found a non-finite number",
        ),
    ];
    for (fields, at, message) in cases {
        let text = k_with(fields);
        assert_error(&text, &loc(&text, 7, at), message);
    }
}

#[test]
fn a_derived_parameter_has_no_range_of_its_own() {
    let text = with(
        BASE,
        K,
        r#"k = { expr = "2*m*1e2", unit = "N/m", range = [1e4, 1e6], note = "derived" }"#,
    );
    // `m` is in kg, so the unit check would also complain; the range error comes first.
    let r = report(&text);
    assert_report(
        &r,
        &loc(&text, 7, "[1e4"),
        "parameter `k` is an expression, so it has no `range` of its own",
    );
}

#[test]
fn every_assumed_or_typical_parameter_of_the_shipped_specs_has_a_range() {
    let mut checked = 0;
    for (path, spec) in shipped_specs() {
        for p in &spec.params {
            if matches!(p.provenance, Provenance::Assumed | Provenance::Typical) {
                let r = p.range.unwrap_or_else(|| {
                    panic!(
                        "{}: `{}` is {:?} without a range",
                        path.display(),
                        p.name,
                        p.provenance
                    )
                });
                assert!(
                    p.note.contains("range"),
                    "{}: note of `{}` gives no reason for its range",
                    path.display(),
                    p.name
                );
                assert!(r.lo < r.hi);
                checked += 1;
            }
        }
    }
    assert!(checked > 50, "{checked}");
}

// ---- `solve`: a parameter the statics choose ----------------------------------------------

#[test]
fn a_solved_parameter_reads_its_condition_as_kinematics() {
    let text = k_with("solve = \"car.z\", ");
    let spec = vdyn_spec::load_str("ok.toml", &text, None).unwrap_or_else(|r| panic!("{r}"));
    let k = spec.params.iter().find(|p| p.name == "k").unwrap();
    assert_eq!(k.solve.as_ref().map(|e| e.text.as_str()), Some("car.z"));
    assert!(spec
        .params
        .iter()
        .filter(|p| p.name != "k")
        .all(|p| p.solve.is_none()));
}

#[test]
fn bad_solve_conditions_are_located_errors() {
    // A solved parameter may have a range: where the statics must put it (checked by the
    // generator).
    let text = k_with("solve = \"car.z\", range = [8e4, 2e5], ");
    let spec = vdyn_spec::load_str("ok.toml", &text, None).unwrap_or_else(|r| panic!("{r}"));
    let k = spec.params.iter().find(|p| p.name == "k").unwrap();
    assert!(k.solve.is_some() && k.range.is_some());
    let text = with(
        BASE,
        K,
        r#"k = { expr = "4e2*m", unit = "N/m", solve = "car.z", note = "derived" }"#,
    );
    let r = report(&text);
    assert_report(
        &r,
        &loc(&text, 7, "solve"),
        "parameter `k` is an expression, so the statics cannot solve for it",
    );
    let text = k_with("solve = \"car.zz\", ");
    assert_error(
        &text,
        &loc(&text, 7, "car.zz"),
        "body `car` has no field `zz`",
    );
    let text = k_with("solve = \"car.z + g\", ");
    let r = report(&text);
    assert!(
        r.diagnostics
            .iter()
            .any(|d| d.message.starts_with("`solve` of parameter `k`:")),
        "{r}"
    );
}
