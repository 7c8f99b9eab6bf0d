//! Parts with interfaces: `[part]` needs and provides, `[[use]]` with prefixes, set bindings
//! and name bindings, `[remove]` and `replace = true`, parameter overrides, and every
//! mistake in them as a located error.

use std::fs;
use std::path::{Path, PathBuf};

use vdyn_spec::{load, Report, Spec};

struct Dir(PathBuf);

impl Dir {
    fn new(name: &str) -> Self {
        let p = std::env::temp_dir().join(format!("vdyn-parts-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&p);
        fs::create_dir_all(p.join("parts")).unwrap();
        fs::write(p.join("parts/wheel.toml"), WHEEL).unwrap();
        Dir(p)
    }

    fn spec(&self, text: &str) -> PathBuf {
        let p = self.0.join("spec.toml");
        fs::write(&p, text).unwrap();
        p
    }

    fn part(&self, name: &str, text: &str) {
        fs::write(self.0.join("parts").join(name), text).unwrap();
    }

    fn load(&self, text: &str) -> Result<Spec, Report> {
        load(&self.spec(text))
    }

    /// The rendered errors, with file names relative to the spec's directory.
    fn fail(&self, text: &str) -> String {
        match self.load(text) {
            Ok(_) => panic!("expected errors:\n{text}"),
            Err(r) => r.to_string().replace(&format!("{}/", self.0.display()), ""),
        }
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// A wheel station: a wheel body under a frame on a spring, its tire on a road.
const WHEEL: &str = r#"
[part]
provides = ["k_spring", "wheel_{i}", "hub_{i}", "seat_{i}", "road_{i}", "spring_{i}", "tire_{i}"]

[part.needs]
sets = { station = ["i", "x"] }
bodies = ["frame"]
params = ["m_wheel", "k_tire"]

[params]
k_spring = { value = 20000.0, unit = "N/m", source = "assumed", note = "spring" }

[[body]]
for = ["station"]
name = "wheel_{i}"
mass = "m_wheel"
dofs = ["z"]

[[point]]
for = ["station"]
name = "hub_{i}"
body = "wheel_{i}"

[[point]]
for = ["station"]
name = "seat_{i}"
body = "frame"
x = "{x}"

[[road]]
for = ["station"]
name = "road_{i}"
track = "left"
offset = "{x} + 2"

[[element]]
for = ["station"]
name = "spring_{i}"
law = "spring"
between = ["hub_{i}", "seat_{i}"]
k = "k_spring"

[[element]]
for = ["station"]
name = "tire_{i}"
law = "tire"
wheel = "hub_{i}"
road = "road_{i}"
axle = "{i}"
k = "k_tire"

[[output]]
for = ["station"]
name = "travel_{i}"
expr = "hub_{i} - seat_{i}"
unit = "m"
"#;

/// A car body on two stations from two uses of the part, front and rear.
const CAR: &str = r#"[model]
name = "car"
gravity = "g"

[sets]
front = [{ i = "1", x = "-lf" }]
rear = [{ i = "1", x = "lr" }]

[params]
g = { value = 9.81, unit = "m/s^2", source = "assumed", note = "gravity" }
m = { value = 1200.0, unit = "kg", source = "assumed", note = "body" }
J = { value = 1800.0, unit = "kg*m^2", source = "assumed", note = "pitch inertia" }
lf = { value = 1.2, unit = "m", source = "assumed", note = "front axle ahead of the CG" }
lr = { value = 1.4, unit = "m", source = "assumed", note = "rear axle behind the CG" }
mw = { value = 40.0, unit = "kg", source = "assumed", note = "wheel" }
kt = { value = 200000.0, unit = "N/m", source = "assumed", note = "tire" }

[[body]]
name = "body"
mass = "m"
pitch_inertia = "J"
dofs = ["z", "pitch"]

[[use]]
part = "parts/wheel.toml"
prefix = "front_"
sets = { station = "front" }
bind = { frame = "body", m_wheel = "mw", k_tire = "kt" }

[[use]]
part = "parts/wheel.toml"
prefix = "rear_"
sets = { station = "rear" }
bind = { frame = "body", m_wheel = "mw", k_tire = "kt" }
"#;

fn names<T>(items: &[T], name: impl Fn(&T) -> &str) -> Vec<String> {
    items.iter().map(|i| name(i).to_string()).collect()
}

#[test]
fn a_part_used_twice_with_prefixes() {
    let d = Dir::new("twice");
    let s = d.load(CAR).unwrap_or_else(|r| panic!("{r}"));
    assert_eq!(
        names(&s.bodies, |b| &b.name),
        ["body", "front_wheel_1", "rear_wheel_1"]
    );
    assert_eq!(
        names(&s.elements, |e| &e.name),
        [
            "front_spring_1",
            "front_tire_1",
            "rear_spring_1",
            "rear_tire_1"
        ]
    );
    assert_eq!(
        names(&s.outputs, |o| &o.name),
        ["front_travel_1", "rear_travel_1"]
    );
    // Each use has its own copy of the part's parameters; the needs are the spec's.
    assert!(s.param_index("front_k_spring").is_some());
    assert!(s.param_index("rear_k_spring").is_some());
    let seat = &s.points[s.point_index("rear_seat_1").unwrap()];
    let vdyn_spec::PointDef::OnBody { body, x, .. } = &seat.def else {
        panic!("on a body")
    };
    assert_eq!(
        (*body, x.text.as_str()),
        (s.body_index("body").unwrap(), "lr")
    );
    let road = &s.roads[s.road_index("front_road_1").unwrap()];
    assert_eq!(road.offset.text, "-lf + 2");
}

#[test]
fn overriding_removing_and_replacing() {
    let d = Dir::new("edit");
    // A parameter of an instance, overridden by the spec in its place.
    let text = CAR.replace(
        "[[body]]",
        "rear_k_spring = { value = 30000.0, unit = \"N/m\", source = \"assumed\", note = \"stiffer\" }\n\n[[body]]",
    );
    let s = d.load(&text).unwrap_or_else(|r| panic!("{r}"));
    let v = s.param_values()[s.param_index("rear_k_spring").unwrap()];
    assert_eq!(v, 30000.0);
    // Remove an element of an instance, replace another where it stands.
    let text = format!(
        "{CAR}\n[remove]\nelement = [\"front_spring_1\"]\n\n[[element]]\nname = \"rear_spring_1\"\nreplace = true\nlaw = \"damper\"\nbetween = [\"rear_hub_1\", \"rear_seat_1\"]\nc = \"2000\"\n\n[[element]]\nname = \"front_damper\"\nlaw = \"damper\"\nbetween = [\"front_hub_1\", \"front_seat_1\"]\nc = \"2000\"\n"
    );
    let s = d.load(&text).unwrap_or_else(|r| panic!("{r}"));
    assert_eq!(
        names(&s.elements, |e| &e.name),
        [
            "front_tire_1",
            "rear_spring_1",
            "rear_tire_1",
            "front_damper"
        ]
    );
    assert_eq!(s.elements[1].law, vdyn_spec::Law::Damper);
    // What is not there cannot be removed or replaced; nor can a file's own entries.
    let r = d.fail(&format!(
        "{CAR}\n[remove]\nelement = [\"front_sprnig_1\"]\n"
    ));
    assert!(
        r.contains("there is no included [[element]] `front_sprnig_1` to remove"),
        "{r}"
    );
    assert!(r.contains("did you mean `front_spring_1`?"), "{r}");
    let r = d.fail(&format!("{CAR}\n[remove]\nbody = [\"body\"]\n"));
    assert!(
        r.contains("there is no included [[body]] `body` to remove"),
        "{r}"
    );
    let r = d.fail(&format!(
        "{CAR}\n[[element]]\nname = \"middle\"\nreplace = true\nlaw = \"damper\"\nbetween = [\"front_hub_1\", \"rear_hub_1\"]\nc = \"1\"\n"
    ));
    assert!(
        r.contains("has `replace = true`, but there is no included one"),
        "{r}"
    );
    // Removing or replacing one entry twice names the first edit, not "not there".
    let r = d.fail(&format!(
        "{CAR}\n[remove]\nelement = [\"front_spring_1\", \"front_spring_1\"]\n"
    ));
    assert!(
        r.contains("error: [[element]] `front_spring_1` is removed twice"),
        "{r}"
    );
    assert!(r.contains("it is already removed at "), "{r}");
    assert!(!r.contains("no included"), "{r}");
    let replacement = "[[element]]\nname = \"rear_spring_1\"\nreplace = true\nlaw = \"damper\"\nbetween = [\"rear_hub_1\", \"rear_seat_1\"]\nc = \"2000\"\n";
    let r = d.fail(&format!("{CAR}\n{replacement}\n{replacement}"));
    assert!(
        r.contains("error: [[element]] `rear_spring_1` is replaced twice"),
        "{r}"
    );
    assert!(r.contains("it is already replaced by the entry at "), "{r}");
}

#[test]
fn values_the_user_gives_stay_the_users() {
    // The part defines `k_spring`; a set value naming the user's own `k_spring` is the
    // user's, even under a prefix.
    let d = Dir::new("hygiene");
    let text = CAR
        .replace("rear = [{ i = \"1\", x = \"lr\" }]", "rear = [{ i = \"1\", x = \"k_spring/k_spring*lr\" }]")
        .replace(
            "[[body]]",
            "k_spring = { value = 1.0, unit = \"N/m\", source = \"assumed\", note = \"the spec's own\" }\n\n[[body]]",
        );
    let s = d.load(&text).unwrap_or_else(|r| panic!("{r}"));
    let seat = &s.points[s.point_index("rear_seat_1").unwrap()];
    let vdyn_spec::PointDef::OnBody { x, .. } = &seat.def else {
        panic!("on a body")
    };
    assert_eq!(x.text, "k_spring/k_spring*lr");
    let spring = &s.elements[s.element_index("rear_spring_1").unwrap()];
    assert_eq!(spring.args[0].1.text, "rear_k_spring");
}

#[test]
fn the_interface_is_checked() {
    let d = Dir::new("interface");
    // A need the spec does not define, at the use, with the pattern it comes from.
    let r = d.fail(&CAR.replace(
        "bind = { frame = \"body\", m_wheel = \"mw\", k_tire = \"kt\" }\n\n[[use]]",
        "bind = { frame = \"body\", m_wheel = \"mw\" }\n\n[[use]]",
    ));
    assert!(
        r.contains(
            "part `parts/wheel.toml` needs a parameter `k_tire`, which the spec does not define"
        ),
        "{r}"
    );
    // A need bound to something of another kind.
    let r = d.fail(&CAR.replacen("frame = \"body\"", "frame = \"lf\"", 1));
    assert!(
        r.contains("part `parts/wheel.toml` needs a body `lf` (`frame` in the part), but `lf` is a parameter"),
        "{r}"
    );
    // A misspelt name in `bind`: located at the bind value, not at the `[[use]]`.
    let text = CAR.replacen("m_wheel = \"mw\"", "m_wheel = \"mv\"", 1);
    let r = d.fail(&text);
    assert!(
        r.contains(
            "needs a parameter `mv` (`m_wheel` in the part), which the spec does not define"
        ),
        "{r}"
    );
    let line = text
        .lines()
        .position(|l| l.contains("m_wheel = \"mv\""))
        .unwrap()
        + 1;
    let col = text.lines().nth(line - 1).unwrap().find("\"mv\"").unwrap() + 1;
    assert!(
        r.contains(&format!(":{line}:{col}\n")),
        "{line}:{col} in\n{r}"
    );
    // Binding what the part does not need.
    let r = d.fail(&CAR.replacen("k_tire = \"kt\"", "k_tyre = \"kt\"", 1));
    assert!(
        r.contains("part `parts/wheel.toml` does not need `k_tyre`, so it cannot be bound"),
        "{r}"
    );
    assert!(r.contains("did you mean `k_tire`?"), "{r}");
    // A set with a key missing; a set that does not exist; a set the part does not need.
    let r = d.fail(&CAR.replace(
        "front = [{ i = \"1\", x = \"-lf\" }]",
        "front = [{ i = \"1\" }]",
    ));
    assert!(
        r.contains("needs set `station` with keys `i`, `x`; the set given has no `x`"),
        "{r}"
    );
    let r = d.fail(&CAR.replacen("station = \"front\"", "station = \"frnot\"", 1));
    assert!(
        r.contains("needs set `station`, but there is no set `frnot` to give it"),
        "{r}"
    );
    let r = d.fail(&CAR.replacen(
        "sets = { station = \"front\" }",
        "sets = { station = \"front\", side = \"rear\" }",
        1,
    ));
    assert!(
        r.contains("part `parts/wheel.toml` needs no set `side`"),
        "{r}"
    );
    // Rows may be given in the use itself.
    d.load(&CAR.replacen(
        "station = \"front\"",
        "station = [{ i = \"1\", x = \"-lf\" }]",
        1,
    ))
    .unwrap_or_else(|r| panic!("{r}"));
    // A name the spec uses that the part keeps to itself.
    d.part("wheel.toml", &WHEEL.replace(", \"spring_{i}\"", ""));
    let r = d.fail(&format!(
        "{CAR}\n[[output]]\nname = \"f\"\nexpr = \"front_spring_1.force\"\nunit = \"N\"\n"
    ));
    assert!(
        r.contains("`front_spring_1` is internal to part `parts/wheel.toml`"),
        "{r}"
    );
}

#[test]
fn mistakes_inside_a_part_are_located_in_it() {
    let d = Dir::new("inside");
    d.part(
        "wheel.toml",
        &WHEEL.replace("mass = \"m_wheel\"", "mass = \"m_wheeel\""),
    );
    let r = d.fail(CAR);
    assert!(
        r.contains("part `parts/wheel.toml` uses `m_wheeel`, which it neither defines nor needs")
            && r.contains("--> parts/wheel.toml:"),
        "{r}"
    );
    d.part(
        "wheel.toml",
        &WHEEL.replace(
            "provides = [\"k_spring\",",
            "provides = [\"k_sprung\", \"k_spring\",",
        ),
    );
    let r = d.fail(CAR);
    assert!(
        r.contains("part `parts/wheel.toml` provides `k_sprung`, which it does not define"),
        "{r}"
    );
    // Two uses without prefixes define the part's parameter twice.
    d.part("wheel.toml", WHEEL);
    let r = d.fail(
        &CAR.replace("prefix = \"front_\"\n", "")
            .replace("prefix = \"rear_\"\n", "")
            .replace("rear = [{ i = \"1\"", "rear = [{ i = \"2\""),
    );
    assert!(
        r.contains("parameter `k_spring` is defined by two parts"),
        "{r}"
    );
}

#[test]
fn parts_and_plain_files_are_not_mixed_up() {
    let d = Dir::new("kinds");
    fs::write(
        d.0.join("parts/plain.toml"),
        "[params]\nx = { value = 1.0, unit = \"m\", source = \"assumed\", note = \"x\" }\n",
    )
    .unwrap();
    let r = d.fail(&format!("{CAR}\n[[use]]\npart = \"parts/plain.toml\"\n"));
    assert!(
        r.contains("`parts/plain.toml` is not a part: it has no [part] table"),
        "{r}"
    );
    let r = d.fail(&CAR.replace(
        "gravity = \"g\"\n",
        "gravity = \"g\"\ninclude = [\"parts/wheel.toml\"]\n",
    ));
    assert!(
        r.contains(
            "`parts/wheel.toml` is a part (it has a [part] table), so it cannot be included"
        ),
        "{r}"
    );
    d.part("self.toml", "[part]\n[[use]]\npart = \"self.toml\"\n");
    let r = d.fail(&format!("{CAR}\n[[use]]\npart = \"parts/self.toml\"\n"));
    assert!(
        r.contains("a part uses itself: parts/self.toml -> parts/self.toml"),
        "{r}"
    );
    let r = d.fail(&format!("[part]\n{CAR}"));
    assert!(r.contains("a spec cannot be a part"), "{r}");
}

/// The leaf semi-trailer's part serves 2, 3 and 4 axles: the shipped specs have 3 and 4;
/// here is 2, written as a user would, next to the shipped specs.
#[test]
fn the_equalized_leaf_trailer_works_for_two_axles() {
    let specs = Path::new(env!("CARGO_MANIFEST_DIR")).join("specs");
    let text = r#"[model]
name = "two_axle_leaf"
gravity = "g"
include = ["parts/tractor.toml", "parts/trailer.toml"]

[sets]
trailer_axle = [
    { i = "4", x = "l4", offset = "l1 + lk1 + lk2 + l4", fore = "none", aft = "45" },
    { i = "5", x = "l5", offset = "l1 + lk1 + lk2 + l5", fore = "45", aft = "none" },
]
equalizer = [{ e = "45", front_x = "l4", rear_x = "l5" }]

[[use]]
part = "parts/trailer_leaf.toml"
sets = { axle = "trailer_axle" }
bind = { frame = "trailer", w = "w_t" }

[params]
m_attached = { expr = "2*m_eq", unit = "kg", note = "two equalizers" }
"#;
    let s = vdyn_spec::load_str("two_axle_leaf.toml", text, Some(&specs))
        .unwrap_or_else(|r| panic!("{r}"));
    let axles: Vec<&str> = s
        .elements
        .iter()
        .filter(|e| e.law == vdyn_spec::Law::Tire)
        .filter_map(|e| e.axle.as_deref())
        .collect();
    assert_eq!(axles, ["1", "1", "2", "2", "3", "3", "4", "4", "5", "5"]);
    assert_eq!(
        s.joints
            .iter()
            .filter(|j| j.name.starts_with("rocker_"))
            .count(),
        2
    );
    assert!(s.point_index("seat_6L").is_none());
}
