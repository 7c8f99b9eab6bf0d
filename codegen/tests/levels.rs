//! Parameters the statics solve for (`solve`): the build-time statics find them with the
//! coordinates, against a hand calculation, and a condition the parameter cannot move is a
//! located error.

/// A mass `m` on a tire of rate `k`, whose wheel point sits `h` below the body: at rest the
/// tire carries `m·g`, so `car.z + h = -m·g/k`; `solve = "car.z"` makes the body's height
/// zero, so `h = -m·g/k`.
fn spec(solve: &str) -> String {
    format!(
        r#"[model]
name = "lift"
gravity = "g"
[params]
g = {{ value = 9.81, unit = "m/s^2", source = "paper", note = "gravity" }}
m = {{ value = 250, unit = "kg", source = "paper", note = "Table 1" }}
k = {{ value = 1e5, unit = "N/m", source = "paper", note = "Table 1" }}
h = {{ value = 0.0, unit = "m", source = "derived", solve = "{solve}", note = "solved" }}
[[body]]
name = "car"
mass = "m"
dofs = ["z"]
[[point]]
name = "p"
body = "car"
plus = "h"
[[road]]
name = "r"
track = "left"
offset = "0"
[[element]]
name = "tire"
law = "tire"
wheel = "p"
road = "r"
axle = "1"
k = "k"
"#
    )
}

#[test]
fn the_statics_solve_a_parameter_with_the_coordinates() {
    let s =
        vdyn_spec::load_str("lift.toml", &spec("car.z"), None).unwrap_or_else(|r| panic!("{r}"));
    let d = vdyn_codegen::describe(&s).unwrap_or_else(|r| panic!("{r}"));
    assert_eq!(d.equilibrium.len(), 1);
    assert!(d.equilibrium[0].abs() < 1e-15, "{:?}", d.equilibrium);
    let (name, h) = &d.levels[0];
    assert_eq!(name, "h");
    let hand = -250.0 * 9.81 / 1e5;
    assert!((h - hand).abs() < 1e-15, "{h} vs {hand}");
    assert_eq!(d.desc.layout.n_static(), 2);
    // A condition with an offset: the body at 0.1 m.
    let s = vdyn_spec::load_str("lift.toml", &spec("car.z - 0.1"), None).unwrap();
    let d = vdyn_codegen::describe(&s).unwrap_or_else(|r| panic!("{r}"));
    assert!((d.equilibrium[0] - 0.1).abs() < 1e-15);
    assert!((d.levels[0].1 - (hand - 0.1)).abs() < 1e-15);
}

#[test]
fn a_condition_the_parameter_cannot_move_is_a_located_error() {
    // The tire holds the wheel point at p = -m·g/k whatever `h` is (`h` only trades places
    // with `car.z`), so a condition on `p` cannot decide `h`: the static Jacobian is singular.
    let text = spec("p + m*g/k");
    let s = vdyn_spec::load_str("lift.toml", &text, None).unwrap();
    let r = match vdyn_codegen::describe(&s) {
        Ok(_) => panic!("a condition `h` cannot move must fail"),
        Err(r) => r,
    };
    let shown = r.to_string();
    assert!(
        shown.contains("parameter `h` cannot satisfy its `solve` condition"),
        "{shown}"
    );
    let line = text.lines().position(|l| l.starts_with("h = ")).unwrap() + 1;
    assert!(shown.contains(&format!("lift.toml:{line}:")), "{shown}");
}
