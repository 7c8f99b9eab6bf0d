//! Units: every unit string parses and is SI, every quantity has the unit it must have (a
//! located error showing both), and values outside their role's typical range are warned
//! about, never refused.

mod common;

use common::{report, shipped_specs, with, BASE};
use vdyn_spec::{load_str, Severity};

/// The rendered report of a spec that must fail.
fn errors(text: &str) -> String {
    report(text).to_string()
}

#[test]
fn a_body_field_of_the_wrong_unit_shows_both_units() {
    let text = with(BASE, "mass = \"m\"", "mass = \"k\"");
    let r = errors(&text);
    assert!(
        r.contains(
            "error: `mass` of body `car` must be in kg, got N/m from `k`\n  --> bad.toml:10:8"
        ),
        "{r}"
    );
}

#[test]
fn derived_parameters_have_their_declared_unit() {
    let text = with(
        BASE,
        "k = { value = 1e5, unit = \"N/m\", source = \"paper\", note = \"Table 1\" }",
        "k = { expr = \"m*g\", unit = \"N/m\", note = \"wrong\" }",
    );
    let r = errors(&text);
    assert!(
        r.contains("parameter `k` is declared in N/m, but its expression `m*g` is in N"),
        "{r}"
    );
    // A number takes the unit it is combined with.
    let ok = with(
        BASE,
        "k = { value = 1e5, unit = \"N/m\", source = \"paper\", note = \"Table 1\" }",
        "k = { expr = \"m*g*(1 + 0*m/m)\", unit = \"N\", note = \"x\" }\nl0 = { value = 0.025, unit = \"m\", source = \"assumed\", note = \"x\" }\nkk = { expr = \"k/l0 + 2e5\", unit = \"N/m\", note = \"x\" }",
    );
    let ok = with(&ok, "k = \"k\"", "k = \"kk\"");
    load_str("ok.toml", &ok, None).unwrap_or_else(|r| panic!("{r}"));
}

#[test]
fn units_must_be_si() {
    let text = with(BASE, "unit = \"kg\"", "unit = \"t\"");
    let r = errors(&text);
    assert!(
        r.contains("unit `t` of parameter `m` is not an SI unit: 1 t is 1000 kg"),
        "{r}"
    );
    assert!(
        r.contains("write `value = 250000` with `unit = \"kg\"`"),
        "{r}"
    );
    let text = with(
        BASE,
        "k = { value = 1e5, unit = \"N/m\"",
        "v = { value = 80, unit = \"km/h\", source = \"assumed\", note = \"speed\" }\nk = { value = 1e5, unit = \"N/m\"",
    );
    let r = errors(&text);
    assert!(
        r.contains("unit `km/h` of parameter `v` is not an SI unit"),
        "{r}"
    );
    assert!(r.contains("`value = 22.2"), "{r}");
}

#[test]
fn unit_strings_that_do_not_parse_are_located() {
    let text = with(BASE, "unit = \"N/m\"", "unit = \"N/mm*x\"");
    let r = errors(&text);
    assert!(
        r.contains("unit `N/mm*x` of parameter `k`: unknown unit `x`"),
        "{r}"
    );
    assert!(r.contains(" --> bad.toml:7:33\n"), "{r}");
    let text = with(BASE, "unit = \"N/m\"", "unit = \"Nm\"");
    let r = errors(&text);
    assert!(r.contains("join units with `*`"), "{r}");
    // `m/s2`: the fix is a power, not a product.
    let text = with(BASE, "unit = \"N/m\"", "unit = \"N/s2\"");
    let r = errors(&text);
    assert!(r.contains("write a power with `^`: `s^2`"), "{r}");
    // A 10 KB unit string is not repeated whole in the message.
    let long = "N/m*".repeat(2500) + "x";
    let r = errors(&with(BASE, "unit = \"N/m\"", &format!("unit = \"{long}\"")));
    let header = r.lines().next().unwrap_or_default();
    assert!(
        header.contains("N/m*N/m*N/m*N/m*N/m*N/m*N/m*N/m*N/m*N/m*… (10001 characters)"),
        "{header}"
    );
    assert!(header.len() < 200, "{header}");
}

#[test]
fn law_arguments_have_the_units_of_their_schema() {
    // A spring between heights: N/m; between angles: N*m (N*m/rad).
    let spring = |between: &str, k: &str| {
        format!(
            "{BASE}kr = {{ value = 3e5, unit = \"N*m/rad\", source = \"assumed\", note = \"roll\" }}\n"
        )
        .replace("[[body]]", &format!("[[element]]\nname = \"s\"\nlaw = \"spring\"\nbetween = {between}\nk = \"{k}\"\n[[body]]"))
    };
    // Keep the parameter inside [params]: put it before the first entry.
    let fix = |t: String| {
        let kr =
            "kr = { value = 3e5, unit = \"N*m/rad\", source = \"assumed\", note = \"roll\" }\n";
        let t = t.replace(kr, "");
        t.replacen("[[element]]", &format!("{kr}[[element]]"), 1)
    };
    let ok = fix(spring("[\"car.pitch\", \"0\"]", "kr"));
    let ok = ok.replace(
        "dofs = [\"z\"]",
        "pitch_inertia = \"J\"\ndofs = [\"z\", \"pitch\"]",
    );
    let ok = ok.replacen(
        "kr = ",
        "J = { value = 300, unit = \"kg*m^2\", source = \"assumed\", note = \"pitch\" }\nkr = ",
        1,
    );
    load_str("ok.toml", &ok, None).unwrap_or_else(|r| panic!("{r}"));
    let bad = ok.replacen("k = \"kr\"", "k = \"k\"", 1);
    let r = errors(&bad);
    assert!(
        r.contains("argument `k` of spring `s` must be in N*m, got N/m from `k`"),
        "{r}"
    );
    let bad = ok.replacen(
        "between = [\"car.pitch\", \"0\"]",
        "between = [\"car.pitch\", \"p\"]",
        1,
    );
    let r = errors(&bad);
    assert!(
        r.contains("the ends of element `s` are in different units: `car.pitch` is 1, `p` is m"),
        "{r}"
    );
}

#[test]
fn exponents_may_be_dimensionless_parameters() {
    // The air spring's orifice law: k_zb in N*(s/m)^beta.
    let base = with(
        BASE,
        "k = { value = 1e5, unit = \"N/m\", source = \"paper\", note = \"Table 1\" }",
        "k = { value = 1e5, unit = \"N/m\", source = \"paper\", note = \"Table 1\" }\nbeta = { value = 1.8, unit = \"1\", source = \"paper\", note = \"exponent\" }\nkzb = { value = 2e4, unit = \"N*(s/m)^beta\", source = \"paper\", note = \"orifice\" }\nks = { value = 2e4, unit = \"kg/m\", source = \"paper\", note = \"quadratic loss\" }\nvref = { value = 1, unit = \"m/s\", source = \"assumed\", note = \"reference\" }\nkq = { expr = \"ks*vref^(2 - beta)\", unit = \"N*(s/m)^beta\", note = \"for any beta\" }",
    );
    let air = |k_zb: &str| {
        base.replace(
            "[[body]]",
            &format!("[[element]]\nname = \"a\"\nlaw = \"air_spring\"\nbetween = [\"p\", \"0\"]\nc_ez = \"k\"\nc_vz = \"k\"\nmass = \"60\"\nk_zb = \"{k_zb}\"\nbeta = \"beta\"\npreload = \"0\"\n[[body]]"),
        )
    };
    load_str("ok.toml", &air("kzb"), None).unwrap_or_else(|r| panic!("{r}"));
    load_str("ok.toml", &air("kq"), None).unwrap_or_else(|r| panic!("{r}"));
    let r = errors(&air("ks"));
    assert!(
        r.contains("argument `k_zb` of air_spring `a` must be in kg*m^(1-beta)*s^(-2+beta), got kg/m from `ks`"),
        "{r}"
    );
    // An exponent with a unit is refused.
    let r = errors(&base.replace(
        "unit = \"N*(s/m)^beta\", source",
        "unit = \"N*(s/m)^k\", source",
    ));
    assert!(
        r.contains("exponent `k` must be a dimensionless parameter"),
        "{r}"
    );
}

#[test]
fn expressions_combine_units_by_the_rules() {
    let out = |expr: &str, unit: &str| {
        format!("{BASE}[[output]]\nname = \"o\"\nexpr = \"{expr}\"\nunit = \"{unit}\"\n")
    };
    load_str("ok.toml", &out("sqrt(k/m)", "1/s"), None).unwrap_or_else(|r| panic!("{r}"));
    load_str("ok.toml", &out("rate(p) + accel(car.z)*t", "m/s"), None)
        .unwrap_or_else(|r| panic!("{r}"));
    load_str("ok.toml", &out("tire.force/k + min(p, 0.1)", "m"), None)
        .unwrap_or_else(|r| panic!("{r}"));
    let r = errors(&out("sin(p)", "1"));
    assert!(
        r.contains("`sin` needs a dimensionless argument (an angle in rad is one), but `p` is m"),
        "{r}"
    );
    let r = errors(&out("p + m", "m"));
    assert!(r.contains("cannot add `p` (m) and `m` (kg)"), "{r}");
    let r = errors(&out("p", "m/s"));
    assert!(
        r.contains("output `o` is declared in m/s, but `p` is in m"),
        "{r}"
    );
    assert!(r.contains("write `unit = \"m\"`"), "{r}");
    let r = errors(&out("p^car.z", "m"));
    assert!(
        r.contains("the exponent `car.z` must be dimensionless, but it is m"),
        "{r}"
    );
}

#[test]
fn implausible_values_are_warnings_naming_the_likely_slip() {
    // A wheel mass of 0.04 "kg": probably 0.04 t. The spec loads; the warning is kept.
    let text = with(
        BASE,
        "value = 250, unit = \"kg\"",
        "value = 0.25, unit = \"kg\"",
    );
    let spec = load_str("slip.toml", &text, None).unwrap_or_else(|r| panic!("{r}"));
    let w: Vec<_> = spec.warnings.iter().collect();
    assert_eq!(w.len(), 1, "{w:?}");
    assert_eq!(w[0].severity, Severity::Warning);
    assert!(
        w[0].message.starts_with(
            "mass of body `car` is 0.25 kg, outside the typical 20 to 3000 kg of an unsprung mass"
        ),
        "{}",
        w[0].message
    );
    assert!(w[0]
        .help
        .as_deref()
        .unwrap_or("")
        .contains("probably written in t: 0.25 t = 250 kg"));
    let rendered = vdyn_spec::Report::new(spec.sources.clone(), spec.warnings.clone()).to_string();
    assert!(
        rendered.starts_with("warning: mass of body `car`"),
        "{rendered}"
    );
}

#[test]
fn values_off_by_orders_of_magnitude_are_errors_shown_short() {
    // A wheel of 1e-320 kg: far below any wheel; the number is shown in exponent form.
    let text = with(
        BASE,
        "value = 250, unit = \"kg\"",
        "value = 1e-320, unit = \"kg\"",
    );
    let r = errors(&text);
    assert!(
        r.contains("error: mass of body `car` is 1e-320 kg, more than a thousand times outside the typical 20 to 3000 kg of an unsprung mass"),
        "{r}"
    );
    assert!(r.len() < 600, "{r}");
    // 0.01 kg (10 g) for a wheel: 2000 times below its range's 20 kg, an error too; the
    // warning's boundary is kept at 1000: 0.025 kg (25 g) is a warning.
    assert!(errors(&with(
        BASE,
        "value = 250, unit = \"kg\"",
        "value = 0.01, unit = \"kg\""
    ))
    .contains("more than a thousand times outside"));
    let spec = load_str(
        "w.toml",
        &with(
            BASE,
            "value = 250, unit = \"kg\"",
            "value = 0.025, unit = \"kg\"",
        ),
        None,
    )
    .unwrap_or_else(|r| panic!("{r}"));
    assert_eq!(spec.warnings.len(), 1, "{:?}", spec.warnings);
}

#[test]
fn the_shipped_specs_have_consistent_units_and_no_warnings() {
    let specs = shipped_specs();
    for (path, spec) in &specs {
        assert!(
            spec.warnings.is_empty(),
            "{}: {:?}",
            path.display(),
            spec.warnings
        );
    }
    assert_eq!(specs.len(), 7);
}
