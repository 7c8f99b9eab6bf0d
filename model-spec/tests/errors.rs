//! Every error class, through `load_str`: exact message and `file:line:col`.

mod common;
use common::*;

#[test]
fn base_spec_is_valid() {
    let spec = vdyn_spec::load_str("ok.toml", BASE, None).unwrap();
    assert_eq!(spec.bodies.len(), 1);
}

// ---- TOML and structure -------------------------------------------------------------------

#[test]
fn toml_syntax_error_is_located_and_stops_the_pipeline() {
    let text = with(
        &with(BASE, "mass = \"m\"", "mass = \"m"),
        "axle = \"1\"",
        "axel = \"1\"",
    );
    let r = report(&text);
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    assert!(
        r.diagnostics[0].message.starts_with("TOML syntax error"),
        "{r}"
    );
    assert_eq!(r.first_location().as_deref(), Some("bad.toml:10:10"));
}

#[test]
fn duplicate_key_is_a_toml_error() {
    let text = with(BASE, "mass = \"m\"", "mass = \"m\"\nmass = \"k\"");
    let r = report(&text);
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    assert_eq!(r.first_location().as_deref(), Some("bad.toml:11:1"));
}

#[test]
fn wrong_types() {
    assert_error(
        &with(BASE, "dofs = [\"z\"]", "dofs = \"z\""),
        "bad.toml:11:8",
        "`dofs` must be an array of strings, found a string",
    );
    assert_error(
        &with(BASE, "mass = \"m\"", "mass = true"),
        "bad.toml:10:8",
        "`mass` must be a string, found a boolean",
    );
    assert_error(
        &with(BASE, "dofs = [\"z\"]", "dofs = [\"z\", 3.5e0, false]"),
        "bad.toml:11:21",
        "each item of `dofs` must be a string, found a boolean",
    );
    assert_error(
        &with(BASE, "[[body]]", "[body]"),
        "bad.toml:8:2",
        "`body` must be an array of tables",
    );
    assert_error(
        &with(
            BASE,
            "k = { value = 1e5, unit = \"N/m\", source = \"paper\", note = \"Table 1\" }",
            "k = 5",
        ),
        "bad.toml:7:5",
        "parameter `k` must be a table",
    );
    assert_error(
        &with(BASE, "value = 250", "value = \"250\""),
        "bad.toml:6:15",
        "`value` of parameter `m` must be a number, found a string",
    );
    assert_error(
        &with(BASE, "value = 250", "value = 2024-01-01"),
        "bad.toml:6:15",
        "`value` of parameter `m` must be a number, found a datetime",
    );
}

#[test]
fn missing_fields() {
    assert_error(
        &with(BASE, "mass = \"m\"\n", ""),
        "bad.toml:8:1",
        "missing field `mass` in body `car`",
    );
    assert_error(
        &with(BASE, "track = \"left\"\n", ""),
        "bad.toml:15:1",
        "missing field `track` in road `r`",
    );
    assert_error(
        &with(BASE, "name = \"car\"\n", ""),
        "bad.toml:8:1",
        "missing field `name` in this [[body]] entry",
    );
    assert_error(
        &with(BASE, "gravity = \"g\"\n", ""),
        "bad.toml:1:1",
        "missing field `gravity` in [model]",
    );
    let no_model = BASE.replacen("[model]\nname = \"q\"\ngravity = \"g\"\n", "", 1);
    assert_error(&no_model, "bad.toml:1:1", "missing [model] table");
    assert_error(
        &with(BASE, "dofs = [\"z\"]\n", ""),
        "bad.toml:8:1",
        "missing field `dofs` in body `car`",
    );
}

#[test]
fn unknown_fields_with_suggestions() {
    let r = assert_error(
        &with(BASE, "mass = \"m\"", "mas = \"m\""),
        "bad.toml:10:1",
        "unknown field `mas` in body `car`",
    );
    assert!(r.contains("   = help: did you mean `mass`?\n"), "{r}");
    let r = assert_error(
        &with(BASE, "gravity = \"g\"", "gravity = \"g\"\ngravty = 1"),
        "bad.toml:4:1",
        "unknown field `gravty` in the [model] table",
    );
    assert!(r.contains("did you mean `gravity`?"), "{r}");
    let text = format!("{BASE}[extra]\nx = 1\n");
    assert_error(
        &text,
        "bad.toml:26:2",
        "unknown field `extra` in a spec file",
    );
    let r = assert_error(
        &with(BASE, "track = \"left\"", "track = \"left\"\nofset = 1"),
        "bad.toml:18:1",
        "unknown field `ofset` in road `r`",
    );
    assert!(r.contains("did you mean `offset`?"), "{r}");
    let r = assert_error(
        &with(BASE, "note = \"Table 1\" }\nk", "nte = \"Table 1\" }\nk"),
        "bad.toml:6:51",
        "unknown field `nte` in parameter `m`",
    );
    assert!(r.contains("did you mean `note`?"), "{r}");
}

#[test]
fn all_errors_of_a_stage_are_collected() {
    let text = with(
        &with(BASE, "mass = \"m\"", "mas = \"m\""),
        "offset = \"0\"",
        "offset = \"0\"\nbogus = 1",
    );
    let r = report(&text);
    let msgs: Vec<&str> = r.diagnostics.iter().map(|d| d.message.as_str()).collect();
    assert_eq!(
        msgs,
        [
            "unknown field `mas` in body `car`",
            "missing field `mass` in body `car`",
            "unknown field `bogus` in road `r`"
        ]
    );
}

// ---- names --------------------------------------------------------------------------------

#[test]
fn duplicate_names_across_kinds() {
    let text = with(BASE, "name = \"p\"", "name = \"m\"");
    let r = assert_error(
        &text,
        "bad.toml:13:8",
        "duplicate name `m`: first defined at bad.toml:6:1",
    );
    assert!(r.contains("the first `m` is a parameter"), "{r}");
    let text = format!("{BASE}[[output]]\nname = \"o\"\nexpr = \"tire.force\"\nunit = \"N\"\n[[output]]\nname = \"o\"\nexpr = \"1\"\nunit = \"N\"\n");
    assert_error(
        &text,
        "bad.toml:31:8",
        "duplicate output name `o`: first defined at bad.toml:27:8",
    );
    // Outputs have their own namespace: an output may share a name with a parameter.
    let text = format!("{BASE}[[output]]\nname = \"m\"\nexpr = \"m\"\nunit = \"kg\"\n");
    vdyn_spec::load_str("ok.toml", &text, None).unwrap();
}

#[test]
fn unknown_names_point_into_the_string() {
    let text = with(BASE, "mass = \"m\"", "mass = \"m2 + km\"");
    let r = report(&text);
    assert_eq!(r.diagnostics.len(), 2, "{r}");
    let rendered = assert_report(&r, "bad.toml:10:9", "unknown parameter `m2`");
    assert!(
        rendered.contains("10 | mass = \"m2 + km\"\n   |         ^^\n"),
        "{rendered}"
    );
    assert_report(&r, "bad.toml:10:14", "unknown parameter `km`");
}

#[test]
fn names_allowed_by_context() {
    assert_error(
        &with(BASE, "mass = \"m\"", "mass = \"m + p\""),
        "bad.toml:10:13",
        "`p` is a point, which cannot be used here",
    );
    assert_error(
        &with(BASE, "mass = \"m\"", "mass = \"m*t\""),
        "bad.toml:10:11",
        "time `t` cannot be used here",
    );
    assert_error(
        &with(BASE, "mass = \"m\"", "mass = \"rate(m)\""),
        "bad.toml:10:9",
        "`rate()` is only allowed in outputs",
    );
    assert_error(
        &with(BASE, "k = \"k\"", "k = \"k*car.z\""),
        "bad.toml:25:8",
        "`car` is a body, which cannot be used here",
    );
    let point = "[[point]]\nname = \"q\"\nz = \"tire.force + p + car.z + r + t\"\n";
    let text = format!("{BASE}{point}");
    assert_error(
        &text,
        "bad.toml:28:6",
        "`tire` is an element, which cannot be used here",
    );
    let out = |e: &str| format!("{BASE}[[output]]\nname = \"o\"\nexpr = \"{e}\"\nunit = \"1\"\n");
    assert_error(&out("car"), "bad.toml:28:9", "`car` is a body, not a value");
    let r = assert_error(
        &out("car.yaw"),
        "bad.toml:28:9",
        "body `car` has no field `yaw`",
    );
    assert!(r.contains("a body's fields are z, pitch and roll"), "{r}");
    assert_error(
        &out("tire.internal"),
        "bad.toml:28:9",
        "element `tire` (law `tire`) has no internal coordinate",
    );
    assert_error(
        &out("m.x"),
        "bad.toml:28:9",
        "`m` is a parameter and has no field `x`",
    );
    assert_error(
        &out("2*accel(car.pitch) + rate(rate(p)) + tire.forc"),
        "bad.toml:28:46",
        "element `tire` has no field `forc`",
    );
    vdyn_spec::load_str(
        "ok.toml",
        &out("(accel(car.z)*t^2 + tire.force*tire.deflection/(k*p) + p + r)/p"),
        None,
    )
    .unwrap();
}

#[test]
fn joint_references() {
    let text = format!(
        "{BASE}[[body]]\nname = \"b\"\nmass = \"m\"\ndofs = [\"pitch\"]\npitch_inertia = \"m\"\n[[joint]]\nname = \"j\"\nkind = \"pin\"\nparent = \"px\"\nchild = \"p\"\n"
    );
    let r = report(&text);
    assert_report(&r, "bad.toml:34:10", "unknown point `px`");
    assert_report(
        &r,
        "bad.toml:35:9",
        "a pin's `child` must be a body, but `p` is a point",
    );
    let text = with(
        &text,
        "parent = \"px\"\nchild = \"p\"",
        "parent = \"p\"\nchild = \"b\"",
    );
    let text = format!("{text}[[output]]\nname = \"o\"\nexpr = \"j.angle\"\nunit = \"rad\"\n");
    assert_error(
        &text,
        "bad.toml:38:9",
        "`j` is a pin joint, which has no value",
    );
}

#[test]
fn reserved_and_invalid_names() {
    assert_error(
        &with(BASE, "name = \"p\"", "name = \"t\""),
        "bad.toml:13:8",
        "`t` is reserved for time",
    );
    assert_error(
        &with(BASE, "name = \"p\"", "name = \"frame 1\""),
        "bad.toml:13:8",
        "`frame 1` is not a valid name",
    );
    assert_error(
        &with(BASE, "name = \"p\"", "name = \"type\""),
        "bad.toml:13:8",
        "`type` is a Rust keyword and cannot be a name",
    );
    assert_error(
        &with(BASE, "name = \"q\"", "name = \"QuarterCar\""),
        "bad.toml:2:8",
        "model name `QuarterCar` is not a snake_case Rust identifier",
    );
    assert_error(
        &with(BASE, "name = \"q\"", "name = \"fn\""),
        "bad.toml:2:8",
        "model name `fn` is a Rust keyword",
    );
    assert_error(
        &with(BASE, "name = \"q\"", "name = \"1car\""),
        "bad.toml:2:8",
        "model name `1car` is not a snake_case Rust identifier",
    );
    assert_error(
        &with(BASE, "gravity = \"g\"", "gravity = \"gg\""),
        "bad.toml:3:11",
        "unknown parameter `gg`",
    );
    assert_error(
        &with(BASE, "gravity = \"g\"", "gravity = \"car\""),
        "bad.toml:3:11",
        "the gravity parameter must be a parameter, but `car` is a body",
    );
}

// ---- expressions ----------------------------------------------------------------------------

#[test]
fn syntax_errors_point_at_the_character() {
    let r = assert_error(
        &with(BASE, "mass = \"m\"", "mass = \"m +* 2\""),
        "bad.toml:10:12",
        "expected a number, a name or `(`, found `*`",
    );
    assert!(
        r.contains("10 | mass = \"m +* 2\"\n   |            ^\n"),
        "{r}"
    );
    assert_error(
        &with(BASE, "mass = \"m\"", "mass = 'm*(2'"),
        "bad.toml:10:13",
        "expected `)`, found the end of the expression",
    );
    assert_error(
        &with(BASE, "mass = \"m\"", "mass = \"m ** 2\""),
        "bad.toml:10:12",
        "expected a number, a name or `(`, found `*`",
    );
    assert_error(
        &with(BASE, "mass = \"m\"", "mass = \"sqr(m)\""),
        "bad.toml:10:9",
        "unknown function `sqr`",
    );
    assert_error(
        &with(BASE, "mass = \"m\"", "mass = \"max(m)\""),
        "bad.toml:10:9",
        "`max` takes 2 arguments, got 1",
    );
    assert_error(
        &with(BASE, "mass = \"m\"", "mass = \"\""),
        "bad.toml:10:9",
        "expected a number, a name or `(`, found an empty expression",
    );
    assert_error(
        &with(BASE, "mass = \"m\"", "mass = \"m é\""),
        "bad.toml:10:11",
        "unexpected character `é`",
    );
    assert_error(
        &with(BASE, "mass = \"m\"", "mass = \"é + m m\""),
        "bad.toml:10:9",
        "unexpected character `é`",
    );
}

#[test]
fn syntax_errors_in_escaped_strings_point_at_the_string() {
    assert_error(
        &with(BASE, "mass = \"m\"", "mass = \"m +\\u002a 2\""),
        "bad.toml:10:8",
        "expected a number, a name or `(`, found `*`",
    );
}

#[test]
fn numbers_where_strings_are_expected() {
    let spec =
        vdyn_spec::load_str("ok.toml", &with(BASE, "mass = \"m\"", "mass = 750"), None).unwrap();
    assert_eq!(spec.bodies[0].mass.text, "750");
    assert_error(
        &with(BASE, "mass = \"m\"", "mass = -750"),
        "bad.toml:10:8",
        "mass of body `car` must be positive, got -750 kg",
    );
    assert_error(
        &with(BASE, "mass = \"m\"", "mass = nan"),
        "bad.toml:10:8",
        "`mass` must be a finite number, got NaN",
    );
}

// ---- templates ------------------------------------------------------------------------------

const TEMPLATED: &str = r#"[model]
name = "q"
gravity = "g"
[sets]
side = [ { s = "L", sign = "1" }, { s = "R", sign = -1 } ]
[params]
g = { value = 9.81, unit = "m/s^2", source = "typical", note = "standard gravity" }
m = { value = 250, unit = "kg", source = "paper", note = "Table 1" }
w = { value = 0.8, unit = "m", source = "paper", note = "half track" }
[[body]]
name = "car"
mass = "m"
dofs = ["z"]
[[point]]
name = "p_{s}"
for = ["side"]
body = "car"
y = "{sign}*w"
"#;

#[test]
fn templated_spec_is_valid() {
    let spec = vdyn_spec::load_str("ok.toml", TEMPLATED, None).unwrap();
    let names: Vec<&str> = spec.points.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["p_L", "p_R"]);
}

#[test]
fn unknown_set() {
    let r = assert_error(
        &with(TEMPLATED, "for = [\"side\"]", "for = [\"sid\"]"),
        "bad.toml:16:8",
        "unknown set `sid`",
    );
    assert!(r.contains("did you mean `side`?"), "{r}");
    assert_error(
        &with(TEMPLATED, "for = [\"side\"]", "for = [\"side\", \"side\"]"),
        "bad.toml:16:16",
        "set `side` is listed twice in `for`",
    );
}

#[test]
fn bad_placeholders() {
    let r = assert_error(
        &with(TEMPLATED, "y = \"{sign}*w\"", "y = \"{sgn}*w\""),
        "bad.toml:18:6",
        "placeholder `{sgn}` is not defined by the sets in `for`",
    );
    assert!(r.contains("did you mean `sign`?"), "{r}");
    let text = with(TEMPLATED, "for = [\"side\"]\n", "");
    let r = report(&text);
    assert_eq!(r.diagnostics.len(), 2, "{r}");
    assert_report(
        &r,
        "bad.toml:15:11",
        "placeholder `{s}` in an entry without `for`",
    );
    assert_report(
        &r,
        "bad.toml:17:6",
        "placeholder `{sign}` in an entry without `for`",
    );
    assert_error(
        &with(TEMPLATED, "y = \"{sign}*w\"", "y = \"{sign*w\""),
        "bad.toml:18:6",
        "malformed placeholder",
    );
}

#[test]
fn errors_in_substituted_strings_point_at_the_string_once() {
    let text = with(TEMPLATED, "y = \"{sign}*w\"", "y = \"{sign}*w +\"");
    let r = report(&text);
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    assert_report(
        &r,
        "bad.toml:18:5",
        "expected a number, a name or `(`, found the end of the expression",
    );
    let r = report(&with(TEMPLATED, "y = \"{sign}*w\"", "y = \"{sign}*ww\""));
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    assert_report(&r, "bad.toml:18:5", "unknown parameter `ww`");
    // A missing field in a template entry is reported once, naming the entry as written.
    let r = report(&with(TEMPLATED, "body = \"car\"\n", ""));
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    assert_report(&r, "bad.toml:14:1", "point `p_{s}` needs `body` or `z`");
}

#[test]
fn bad_sets() {
    let r = report(&with(
        TEMPLATED,
        "{ s = \"R\", sign = -1 }",
        "{ s = \"R\" }",
    ));
    assert_report(
        &r,
        "bad.toml:5:35",
        "row 2 of set `side` has different keys from its first row",
    );
    assert_error(
        &with(TEMPLATED, "side = [", "empty = []\nside = ["),
        "bad.toml:5:9",
        "set `empty` is empty",
    );
}

// ---- parameters -----------------------------------------------------------------------------

#[test]
fn parameter_definitions() {
    let kp = "k = { value = 1e5, unit = \"N/m\", source = \"paper\", note = \"Table 1\" }";
    let both = with(
        BASE,
        kp,
        "k = { value = 1, expr = \"m\", unit = \"N/m\", note = \"x\" }",
    );
    assert_error(
        &both,
        "bad.toml:7:7",
        "parameter `k` has both `value` and `expr`; give one",
    );
    let neither = with(
        BASE,
        kp,
        "k = { unit = \"N/m\", source = \"paper\", note = \"x\" }",
    );
    assert_error(
        &neither,
        "bad.toml:7:1",
        "parameter `k` has neither `value` nor `expr`",
    );
    let no_unit = with(
        BASE,
        kp,
        "k = { value = 1, source = \"paper\", note = \"x\" }",
    );
    assert_error(&no_unit, "bad.toml:7:1", "parameter `k` has no `unit`");
    let no_note = with(
        BASE,
        kp,
        "k = { value = 1, unit = \"N/m\", source = \"paper\" }",
    );
    assert_error(&no_note, "bad.toml:7:1", "parameter `k` has no `note`");
    let empty_note = with(
        BASE,
        kp,
        "k = { value = 1, unit = \"N/m\", source = \"paper\", note = \" \" }",
    );
    assert_error(
        &empty_note,
        &loc(&empty_note, 7, "\" \""),
        "parameter `k` has an empty `note`",
    );
    let no_source = with(BASE, kp, "k = { value = 1, unit = \"N/m\", note = \"x\" }");
    assert_error(&no_source, "bad.toml:7:1", "parameter `k` has no `source`");
    let bad_source = with(
        BASE,
        kp,
        "k = { value = 1, unit = \"N/m\", source = \"papr\", note = \"x\" }",
    );
    assert_error(
        &bad_source,
        &loc(&bad_source, 7, "\"papr\""),
        "unknown source `papr` for parameter `k`",
    );
    let expr_source = with(
        BASE,
        kp,
        "k = { expr = \"2e5\", unit = \"N/m\", source = \"paper\", note = \"x\" }",
    );
    let r = assert_error(
        &expr_source,
        "bad.toml:7:44",
        "parameter `k` is an expression, so its source must be `derived`, not `paper`",
    );
    assert!(r.contains("7 | k = { expr"), "{r}");
    let derived = with(
        BASE,
        kp,
        "k = { expr = \"2e5\", unit = \"N/m\", source = \"derived\", note = \"x\" }",
    );
    vdyn_spec::load_str("ok.toml", &derived, None).unwrap();
}

#[test]
fn non_finite_parameters() {
    assert_error(
        &with(BASE, "value = 250", "value = inf"),
        "bad.toml:6:15",
        "parameter `m` has a non-finite value inf",
    );
    assert_error(
        &with(BASE, "value = 250", "value = -nan"),
        "bad.toml:6:15",
        "parameter `m` has a non-finite value NaN",
    );
    let kp = "k = { value = 1e5, unit = \"N/m\", source = \"paper\", note = \"Table 1\" }";
    let div = with(
        BASE,
        kp,
        "k = { expr = \"m/(g - g)\", unit = \"N/m\", note = \"x\" }",
    );
    assert_error(
        &div,
        "bad.toml:7:14",
        "parameter `k` evaluates to inf with the default values",
    );
    let root = with(
        BASE,
        kp,
        "k = { expr = \"sqrt(-m)\", unit = \"N/m\", note = \"x\" }",
    );
    assert_error(
        &root,
        "bad.toml:7:14",
        "parameter `k` evaluates to NaN with the default values",
    );
}

#[test]
fn parameter_cycles() {
    let kp = "k = { value = 1e5, unit = \"N/m\", source = \"paper\", note = \"Table 1\" }";
    let text = with(
        BASE,
        kp,
        "k = { expr = \"a + 1\", unit = \"N/m\", note = \"x\" }\na = { expr = \"2*b\", unit = \"N/m\", note = \"x\" }\nb = { expr = \"k\", unit = \"N/m\", note = \"x\" }\nself_ref = { expr = \"self_ref\", unit = \"1\", note = \"x\" }",
    );
    let r = report(&text);
    assert_eq!(r.diagnostics.len(), 2, "{r}");
    assert_report(
        &r,
        "bad.toml:7:14",
        "parameters form a cycle: k -> a -> b -> k",
    );
    assert_report(
        &r,
        "bad.toml:10:21",
        "parameters form a cycle: self_ref -> self_ref",
    );
}

// ---- bodies ---------------------------------------------------------------------------------

#[test]
fn body_values() {
    let r = assert_error(
        &with(BASE, "mass = \"m\"", "mass = \"-m\""),
        "bad.toml:10:8",
        "mass of body `car` must be positive, got -250 kg",
    );
    assert!(r.contains("10 | mass = \"-m\"\n   |        ^^^^\n"), "{r}");
    let pitch = with(BASE, "dofs = [\"z\"]", "dofs = [\"z\", \"pitch\"]");
    let r = assert_error(
        &pitch,
        "bad.toml:11:14",
        "body `car` has a pitch coordinate but no pitch_inertia",
    );
    assert!(
        r.contains("add `pitch_inertia = \"...\"` to body `car`"),
        "{r}"
    );
    let roll = with(BASE, "dofs = [\"z\"]", "dofs = [\"roll\", \"z\"]");
    assert_error(
        &roll,
        "bad.toml:11:9",
        "body `car` has a roll coordinate but no roll_inertia",
    );
    let zero = with(
        BASE,
        "dofs = [\"z\"]",
        "dofs = [\"z\", \"pitch\"]\npitch_inertia = \"m - 250\"",
    );
    assert_error(
        &zero,
        "bad.toml:12:17",
        "pitch_inertia of body `car` must be positive, got 0 kg·m²",
    );
    let yaw = with(BASE, "dofs = [\"z\"]", "dofs = [\"z\", \"yaw\", \"z\"]");
    let r = report(&yaw);
    assert_report(&r, "bad.toml:11:14", "unknown coordinate `yaw`");
    assert_report(&r, "bad.toml:11:21", "coordinate `z` is listed twice");
    let none = with(BASE, "dofs = [\"z\"]", "dofs = []");
    assert_error(
        &none,
        "bad.toml:8:1",
        "body `car` has no coordinates and no joint positions it",
    );
}

// ---- joints ---------------------------------------------------------------------------------

const JOINTS: &str = r#"[model]
name = "q"
gravity = "g"
[params]
g = { value = 9.81, unit = "m/s^2", source = "typical", note = "standard gravity" }
m = { value = 250, unit = "kg", source = "paper", note = "Table 1" }
J = { value = 100, unit = "kg*m^2", source = "paper", note = "Table 1" }
[[body]]
name = "a"
mass = "m"
pitch_inertia = "J"
dofs = ["z", "pitch"]
[[body]]
name = "b"
mass = "m"
pitch_inertia = "J"
dofs = ["pitch"]
[[point]]
name = "pa"
body = "a"
x = "1"
[[point]]
name = "pb"
body = "b"
x = "2"
[[joint]]
name = "pin"
kind = "pin"
parent = "pa"
child = "b"
"#;

#[test]
fn joint_rules() {
    vdyn_spec::load_str("ok.toml", JOINTS, None).unwrap();
    let r = assert_error(
        &with(JOINTS, "dofs = [\"pitch\"]", "dofs = [\"pitch\", \"z\"]"),
        "bad.toml:17:18",
        "body `b` is positioned by pin joint `pin`, which sets its z: not a coordinate of its own",
    );
    assert!(r.contains("remove \"z\" from its dofs"), "{r}");
    assert_error(
        &with(JOINTS, "parent = \"pa\"", "parent = \"pb\""),
        "bad.toml:26:1",
        "pin joint `pin`: `parent` point `pb` is on body `b`, the body the joint positions",
    );
    let twice = format!(
        "{JOINTS}[[joint]]\nname = \"pin2\"\nkind = \"pin\"\nparent = \"pa\"\nchild = \"b\"\n"
    );
    assert_error(
        &twice,
        "bad.toml:31:1",
        "body `b` is positioned by two joints, `pin` and `pin2`",
    );
    let beam = format!("{JOINTS}[[body]]\nname = \"c\"\nmass = \"m\"\ndofs = [\"z\"]\n[[joint]]\nname = \"bm\"\nkind = \"beam\"\nbody = \"c\"\nfront = \"pa\"\nrear = \"pa\"\nlength = \"-1\"\n");
    let r = report(&beam);
    assert_report(
        &r,
        "bad.toml:34:9",
        "body `c` is positioned by beam joint `bm`, so it has no coordinates of its own",
    );
    assert_report(
        &r,
        "bad.toml:35:1",
        "beam joint `bm` has point `pa` as both `front` and `rear`",
    );
    assert_report(
        &r,
        "bad.toml:41:10",
        "length of beam joint `bm` must be positive, got -1 m",
    );
    let hinge = format!("{JOINTS}[[body]]\nname = \"c\"\nmass = \"m\"\ndofs = []\n[[joint]]\nname = \"h\"\nkind = \"hinge\"\nbody = \"c\"\nparent = \"a\"\npivot = \"pb\"\n");
    assert_error(
        &hinge,
        "bad.toml:35:1",
        "hinge joint `h`: pivot `pb` is on body `b`, not on the parent `a`",
    );
    let hinge_ok = with(&hinge, "pivot = \"pb\"", "pivot = \"pa\"");
    let hinge_ok =
        format!("{hinge_ok}[[output]]\nname = \"angle\"\nexpr = \"h.angle\"\nunit = \"rad\"\n");
    let spec = vdyn_spec::load_str("ok.toml", &hinge_ok, None).unwrap();
    assert!(matches!(
        spec.outputs[0].expr.node,
        vdyn_spec::ExprNode::Ref(vdyn_spec::Ref::JointCoord(1))
    ));
}

#[test]
fn joint_fields_depend_on_kind() {
    let r = assert_error(
        &with(JOINTS, "child = \"b\"", "child = \"b\"\nfront = \"pa\""),
        "bad.toml:31:1",
        "unknown field `front` in a pin joint",
    );
    assert!(
        r.contains("the fields of a pin joint are: name, kind, parent, child, x, y"),
        "{r}"
    );
    let r = assert_error(
        &with(JOINTS, "kind = \"pin\"", "kind = \"pinn\""),
        "bad.toml:28:8",
        "unknown joint kind `pinn`",
    );
    assert!(r.contains("did you mean `pin`?"), "{r}");
    let r = assert_error(
        &with(JOINTS, "kind = \"pin\"", "kind = \"axle\""),
        "bad.toml:28:8",
        "unknown joint kind `axle`",
    );
    assert!(r.contains("the joint kinds are pin, beam, hinge"), "{r}");
    assert_error(
        &with(JOINTS, "child = \"b\"\n", ""),
        "bad.toml:26:1",
        "missing field `child` in joint `pin`",
    );
}

#[test]
fn point_cycles() {
    let text = format!(
        "{JOINTS}[[point]]\nname = \"u\"\nz = \"v + 1\"\n[[point]]\nname = \"v\"\nz = \"pa + u\"\n"
    );
    assert_error(
        &text,
        "bad.toml:32:8",
        "point `u` depends on itself: u -> v -> u",
    );
    // Through a joint: the pin's parent point defined from a point on the child body.
    let text = with(
        JOINTS,
        "name = \"pa\"\nbody = \"a\"\nx = \"1\"",
        "name = \"pa\"\nz = \"pb\"",
    );
    assert_error(
        &text,
        "bad.toml:19:8",
        "point `pa` depends on itself: pa -> pb -> body b -> pa",
    );
}

// ---- roads, elements, outputs ---------------------------------------------------------------

#[test]
fn roads_and_tires() {
    let r = assert_error(
        &with(BASE, "track = \"left\"", "track = \"middle\""),
        "bad.toml:17:9",
        "unknown track `middle`",
    );
    assert!(r.contains("\"left\" or \"right\""), "{r}");
    assert_error(
        &with(BASE, "axle = \"1\"\n", ""),
        "bad.toml:19:1",
        "missing field `axle` in element `tire`",
    );
    assert_error(
        &with(BASE, "road = \"r\"", "road = \"p\""),
        "bad.toml:23:8",
        "a tire's `road` must be a road channel, but `p` is a point",
    );
    assert_error(
        &with(BASE, "offset = \"0\"", "offset = \"p\""),
        "bad.toml:18:11",
        "`p` is a point, which cannot be used here",
    );
    let r = assert_error(
        &with(
            BASE,
            "axle = \"1\"",
            "axle = \"1\"\nbetween = [\"p\", \"r\"]",
        ),
        "bad.toml:25:1",
        "a tire does not take `between`",
    );
    assert!(r.contains("give `wheel"), "{r}");
}

const SPRING: &str = r#"[[element]]
name = "s"
law = "spring"
between = ["p", "r"]
k = "k"
"#;

#[test]
fn law_arguments() {
    let text = format!("{BASE}{SPRING}");
    vdyn_spec::load_str("ok.toml", &text, None).unwrap();
    let kk = format!("{BASE}{}", with(SPRING, "k = \"k\"", "kk = \"k\""));
    let r = report(&kk);
    let rendered = assert_report(
        &r,
        "bad.toml:30:1",
        "unknown argument `kk` for law `spring`",
    );
    assert!(rendered.contains("did you mean `k`?"), "{rendered}");
    let unknown = format!(
        "{BASE}{}",
        with(SPRING, "k = \"k\"", "k = \"k\"\nstiffness = 1")
    );
    let r = assert_error(
        &unknown,
        "bad.toml:31:1",
        "unknown argument `stiffness` for law `spring`",
    );
    assert!(
        r.contains("law `spring` takes: k, stop_compression, stop_rebound, k_stop"),
        "{r}"
    );
    let missing = format!(
        "{BASE}{}",
        with(SPRING, "k = \"k\"", "stop_rebound = \"k\"")
    );
    let r = report(&missing);
    assert_report(
        &r,
        "bad.toml:28:7",
        "law `spring` needs argument `k`, missing in element `s`",
    );
    assert_report(&r, "bad.toml:30:1", "arguments `stop_compression`, `stop_rebound`, `k_stop` of law `spring` go together: missing `stop_compression`, `k_stop`");
    let wheel = format!(
        "{BASE}{}",
        with(SPRING, "k = \"k\"", "k = \"k\"\nwheel = \"p\"")
    );
    assert_error(&wheel, "bad.toml:31:1", "`wheel` is only for tires");
    let r = assert_error(
        &format!("{BASE}{}", with(SPRING, "\"spring\"", "\"sprng\"")),
        "bad.toml:28:7",
        "unknown law `sprng`",
    );
    assert!(r.contains("did you mean `spring`?"), "{r}");
    let three = format!(
        "{BASE}{}",
        with(SPRING, "[\"p\", \"r\"]", "[\"p\", \"r\", 0]")
    );
    assert_error(
        &three,
        "bad.toml:29:11",
        "`between` must list exactly two ends, found 3",
    );
    let arg_kind = format!("{BASE}{}", with(SPRING, "k = \"k\"", "k = \"k*p\""));
    assert_error(
        &arg_kind,
        "bad.toml:30:8",
        "`p` is a point, which cannot be used here",
    );
    let end_kind = format!(
        "{BASE}{}",
        with(SPRING, "[\"p\", \"r\"]", "[\"p\", \"tire.force\"]")
    );
    assert_error(
        &end_kind,
        "bad.toml:29:18",
        "`tire` is an element, which cannot be used here",
    );
}

#[test]
fn outputs() {
    let out = "[[output]]\nname = \"o\"\nexpr = \"tire.force\"\n";
    assert_error(
        &format!("{BASE}{out}"),
        "bad.toml:26:1",
        "missing field `unit` in output `o`",
    );
}

// ---- no follow-on errors ------------------------------------------------------------------

#[test]
fn a_broken_set_is_reported_once_not_at_every_entry_using_it() {
    let r = report(&with(
        TEMPLATED,
        "{ s = \"R\", sign = -1 }",
        "{ s = \"R\" }",
    ));
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    assert_report(
        &r,
        "bad.toml:5:35",
        "row 2 of set `side` has different keys from its first row",
    );
}

#[test]
fn a_bad_for_does_not_report_its_placeholders() {
    let r = report(&with(TEMPLATED, "for = [\"side\"]", "for = [\"sid\"]"));
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    assert_report(&r, "bad.toml:16:8", "unknown set `sid`");
}

#[test]
fn an_unknown_reference_does_not_make_a_cycle_up() {
    // `r` is on an unknown body. Standing in for it, body 0 (`c`, which the pin positions from
    // `pp`, which uses `r`) would make a cycle that is not in the spec.
    let text = r#"[model]
name = "q"
gravity = "g"
[params]
g = { value = 9.81, unit = "m/s^2", source = "typical", note = "standard gravity" }
m = { value = 250, unit = "kg", source = "paper", note = "Table 1" }
[[body]]
name = "c"
mass = "m"
pitch_inertia = "m"
dofs = ["pitch"]
[[body]]
name = "p"
mass = "m"
dofs = ["z"]
[[point]]
name = "pp"
z = "r + p.z"
[[point]]
name = "r"
body = "nobody"
[[joint]]
name = "pin"
kind = "pin"
parent = "pp"
child = "c"
"#;
    let r = report(text);
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    assert_report(&r, "bad.toml:21:8", "unknown body `nobody`");
}

// ---- limits -------------------------------------------------------------------------------

#[test]
fn ten_thousand_nested_parentheses_end_in_the_depth_limit() {
    let deep = format!("{}m{}", "(".repeat(10_000), ")".repeat(10_000));
    let text = with(BASE, "mass = \"m\"", &format!("mass = \"{deep}\""));
    let r = report(&text);
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    assert_report(
        &r,
        "bad.toml:10:73",
        "expression nests too deeply: more than 64 levels of parentheses, signs, powers and calls (the limit of vdyn-spec)",
    );
    // The rendering shows the line around the caret, not all 20 000 characters of it.
    assert!(r.to_string().len() < 1000, "{r}");
    for deep in [
        format!("{}m", "-".repeat(100)),
        format!("{}m", "2^".repeat(100)),
        format!("{}m{}", "sin(".repeat(100), ")".repeat(100)),
    ] {
        let r = report(&with(BASE, "mass = \"m\"", &format!("mass = \"{deep}\"")));
        assert!(
            r.diagnostics[0]
                .message
                .starts_with("expression nests too deeply"),
            "{r}"
        );
    }
}

#[test]
fn a_sixty_thousand_term_sum_ends_in_the_operator_limit() {
    let long = vec!["m"; 60_000].join(" + ");
    let text = with(BASE, "mass = \"m\"", &format!("mass = \"{long}\""));
    let r = report(&text);
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    // The 1001st operator: after 1001 terms of `m + `.
    let col = 9 + 1000 * 4 + 2;
    assert_report(
        &r,
        &format!("bad.toml:10:{col}"),
        "expression is too long: more than 1000 operators and calls (the limit of vdyn-spec)",
    );
    // At the limit it loads.
    let ok = vec!["m"; 1001].join(" + ");
    vdyn_spec::load_str(
        "ok.toml",
        &with(BASE, "mass = \"m\"", &format!("mass = \"{ok}\"")),
        None,
    )
    .unwrap_or_else(|r| panic!("{r}"));
}

#[test]
fn a_hundred_thousand_template_instances_end_in_the_entry_limit() {
    let rows: Vec<String> = (0..317).map(|i| format!("{{ i = \"{i}\" }}")).collect();
    let more: Vec<String> = (0..317).map(|i| format!("{{ j = \"{i}\" }}")).collect();
    let text = format!(
        "{}[sets]\na = [{}]\nb = [{}]\n[[point]]\nfor = [\"a\", \"b\"]\nname = \"p_{{i}}_{{j}}\"\nbody = \"car\"\n",
        BASE,
        rows.join(", "),
        more.join(", ")
    );
    let r = report(&text);
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    let rendered = assert_report(
        &r,
        "bad.toml:30:1",
        "too many [[point]] entries: more than 4096 [[point]] entries (the limit of vdyn-spec)",
    );
    assert!(
        rendered.contains("this entry expands to 100489 entries, after 1 before it"),
        "{rendered}"
    );
}

#[test]
fn more_bodies_or_coordinates_than_the_limits() {
    let body = |i: usize| format!("[[body]]\nname = \"b{i}\"\nmass = \"m\"\ndofs = [\"z\"]\n");
    let many: String = (0..256).map(body).collect();
    let r = report(&format!("{BASE}{many}"));
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    // BASE has one body: the 256th added is one too many.
    assert_report(
        &r,
        &format!("bad.toml:{}:1", BASE.lines().count() + 255 * 4 + 1),
        "too many [[body]] entries: more than 256 [[body]] entries (the limit of vdyn-spec)",
    );
    // 86 bodies with three coordinates each: 258 coordinates.
    let body3 = |i: usize| {
        format!("[[body]]\nname = \"b{i}\"\nmass = \"m\"\npitch_inertia = \"m\"\nroll_inertia = \"m\"\ndofs = [\"z\", \"pitch\", \"roll\"]\n")
    };
    let many: String = (0..86).map(body3).collect();
    let r = report(&format!("{BASE}{many}"));
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    let line = BASE.lines().count() + 85 * 6 + 1;
    let rendered = assert_report(
        &r,
        &format!("bad.toml:{line}:1"),
        "the model has too many coordinates: more than 256 coordinates (the limit of vdyn-spec)",
    );
    assert!(rendered.contains("grows with their square"), "{rendered}");
}

#[test]
fn long_set_values_and_kinematic_chains_have_limits() {
    let long = "x".repeat(2000);
    let text = TEMPLATED.replace("sign = \"1\"", &format!("sign = \"{long}\""));
    let r = report(&text);
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    assert_report(
        &r,
        "bad.toml:5:28",
        "set value is too long: more than 1024 bytes (the limit of vdyn-spec)",
    );
    // A chain of 4000 points each six levels deeper than the one before.
    let chain: String = (1..4000)
        .map(|i| {
            format!(
                "[[point]]\nname = \"c{i}\"\nz = \"c{} + 1*(1 + 1*(1 + 1))\"\n",
                i - 1
            )
        })
        .collect();
    let text = format!("{BASE}[[point]]\nname = \"c0\"\nz = \"0\"\n{chain}");
    let r = report(&text);
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    assert!(
        r.diagnostics[0].message.ends_with(
            "nests too deeply through the points and joints it uses: more than 20000 levels (the limit of vdyn-spec)"
        ),
        "{r}"
    );
}

#[test]
fn a_chain_of_parameters_as_long_as_the_limit_loads() {
    // Ordering and cycle detection are iterative: 10 000 parameters each derived from the
    // previous one, listed last first.
    let mut params = String::new();
    for i in (1..9990).rev() {
        params.push_str(&format!(
            "c{i} = {{ expr = \"c{} + 1\", unit = \"\", note = \"chain\" }}\n",
            i - 1
        ));
    }
    params.push_str("c0 = { value = 0, unit = \"\", source = \"assumed\", note = \"start\" }\n");
    let text = BASE.replace("[params]\n", &format!("[params]\n{params}"));
    let handle = std::thread::Builder::new()
        .stack_size(256 << 10)
        .spawn(move || vdyn_spec::load_str("ok.toml", &text, None).map(|s| s.param_values()))
        .unwrap();
    let values = handle.join().unwrap().unwrap_or_else(|r| panic!("{r}"));
    assert!(values.contains(&9989.0));
}

#[test]
fn varying_exponents_are_refused_where_they_are_differentiated() {
    let r = assert_error(
        &with(
            BASE,
            "body = \"car\"",
            "body = \"car\"\nplus = \"2 ^ car.z\"",
        ),
        "bad.toml:15:13",
        "the exponent `car.z` varies in time, and a varying exponent cannot be differentiated",
    );
    assert!(r.contains("exp(x*ln(b))"), "{r}");
    let out = "[[output]]\nname = \"o\"\nexpr = \"rate(2 ^ car.z) + 2 ^ car.z\"\nunit = \"\"\n";
    let r = report(&format!("{BASE}{out}"));
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    assert_report(
        &r,
        "bad.toml:28:18",
        "the exponent `car.z` varies in time, and a varying exponent cannot be differentiated",
    );
    // Outside rate() an output may use one; constant exponents are fine everywhere.
    let ok = "[[output]]\nname = \"o\"\nexpr = \"2 ^ car.pitch + rate(car.pitch ^ (k/k))*t\"\nunit = \"\"\n";
    vdyn_spec::load_str("ok.toml", &format!("{BASE}{ok}"), None).unwrap_or_else(|r| panic!("{r}"));
}
