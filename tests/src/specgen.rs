//! Random vehicle specs, valid and broken, for the never-panics test and the fuzz target.
//!
//! [`case`] builds a plausible vehicle (1-4 wheel stations under a body that heaves and may
//! pitch and roll, with springs, stops, dampers, air springs, tires, a pinned semi-trailer, a
//! walking beam, a hinged rocker, derived parameters, templates, an included parts file and
//! outputs with `rate`/`accel`), then applies a few random [`Mutation`]s that break it in every
//! position: parameters, kinematics, laws, outputs, templates, includes, the TOML itself, and
//! the limits (deep, long and numerous inputs). Everything comes from the given RNG, so a seed
//! reproduces a case.

use rand::seq::SliceRandom;
use rand::Rng;

/// One TOML entry: `[[section]]` with its fields (values as TOML text).
#[derive(Clone, Debug)]
pub struct Entry {
    /// `body`, `point`, ...
    pub section: String,
    /// `(key, TOML value text)`.
    pub fields: Vec<(String, String)>,
}

/// A spec file as data.
#[derive(Clone, Debug, Default)]
pub struct Doc {
    /// `[model]` fields; none: no `[model]` table.
    pub model: Vec<(String, String)>,
    /// `[sets]`.
    pub sets: Vec<(String, String)>,
    /// `[params]`.
    pub params: Vec<(String, String)>,
    /// `[[...]]` entries in order.
    pub entries: Vec<Entry>,
}

impl Doc {
    /// The TOML text.
    pub fn render(&self) -> String {
        let mut out = String::new();
        let table = |out: &mut String, name: &str, fields: &[(String, String)]| {
            out.push_str(&format!("[{name}]\n"));
            for (k, v) in fields {
                out.push_str(&format!("{k} = {v}\n"));
            }
            out.push('\n');
        };
        if !self.model.is_empty() {
            table(&mut out, "model", &self.model);
        }
        if !self.sets.is_empty() {
            table(&mut out, "sets", &self.sets);
        }
        if !self.params.is_empty() {
            table(&mut out, "params", &self.params);
        }
        for e in &self.entries {
            out.push_str(&format!("[[{}]]\n", e.section));
            for (k, v) in &e.fields {
                out.push_str(&format!("{k} = {v}\n"));
            }
            out.push('\n');
        }
        out
    }
}

/// A generated case: the top spec and the other files it may read.
#[derive(Clone, Debug)]
pub struct Case {
    /// The top file's text (bytes: a mutation may make it invalid UTF-8).
    pub top: Vec<u8>,
    /// Other files by path relative to the top file's directory (`../x` lands outside it); a
    /// path ending in `/` is a directory.
    pub files: Vec<(String, Vec<u8>)>,
    /// What was done to the vehicle, for the failure report.
    pub mutations: Vec<String>,
}

/// A TOML string value.
pub fn q(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if (c as u32) < 0x20 || c == '\u{7f}' => {
                out.push_str(&format!("\\u{:04x}", c as u32))
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn param(value: f64, unit: &str) -> String {
    format!(
        "{{ value = {value:?}, unit = {}, source = \"assumed\", note = \"generated\" }}",
        q(unit)
    )
}

fn derived(expr: &str, unit: &str) -> String {
    format!(
        "{{ expr = {}, unit = {}, note = \"generated\" }}",
        q(expr),
        q(unit)
    )
}

fn entry(section: &str, fields: &[(&str, String)]) -> Entry {
    Entry {
        section: section.into(),
        fields: fields
            .iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect(),
    }
}

/// Names a vehicle defines, by what they are (for expressions and references).
#[derive(Clone, Debug, Default)]
pub struct Names {
    /// Parameters.
    pub params: Vec<String>,
    /// Each parameter's unit (as [`Names::params`]).
    pub param_units: Vec<String>,
    /// Bodies.
    pub bodies: Vec<String>,
    /// Points.
    pub points: Vec<String>,
    /// Roads.
    pub roads: Vec<String>,
    /// Elements.
    pub elements: Vec<String>,
    /// Hinge joints.
    pub hinges: Vec<String>,
}

/// A plausible vehicle and its names.
pub fn vehicle(rng: &mut impl Rng) -> (Doc, Names) {
    let mut d = Doc::default();
    let mut n = Names::default();
    d.model = vec![("name".into(), q("generated")), ("gravity".into(), q("g"))];
    if rng.gen_bool(0.3) {
        d.model.push(("doc".into(), q("A generated vehicle.")));
    }
    let p = |d: &mut Doc, n: &mut Names, name: &str, v: (String, &str)| {
        d.params.push((name.into(), v.0));
        n.params.push(name.into());
        n.param_units.push(v.1.into());
    };
    p(&mut d, &mut n, "g", (param(9.81, "m/s^2"), "m/s^2"));
    let wheels = rng.gen_range(1..=4usize);
    let pitch = wheels >= 2 && rng.gen_bool(0.5);
    let roll = wheels >= 3 && rng.gen_bool(0.4);
    p(
        &mut d,
        &mut n,
        "m_body",
        (param(rng.gen_range(300.0..5000.0f64).round(), "kg"), "kg"),
    );
    let mut dofs = vec![q("z")];
    let mut body = vec![("name", q("body")), ("mass", q("m_body"))];
    if pitch {
        p(
            &mut d,
            &mut n,
            "j_pitch",
            (
                param(rng.gen_range(500.0..20000.0f64).round(), "kg*m^2"),
                "kg*m^2",
            ),
        );
        body.push(("pitch_inertia", q("j_pitch")));
        dofs.push(q("pitch"));
    }
    if roll {
        p(
            &mut d,
            &mut n,
            "j_roll",
            (
                param(rng.gen_range(200.0..5000.0f64).round(), "kg*m^2"),
                "kg*m^2",
            ),
        );
        body.push(("roll_inertia", q("j_roll")));
        dofs.push(q("roll"));
    }
    body.push(("dofs", format!("[{}]", dofs.join(", "))));
    d.entries.push(entry("body", &body));
    n.bodies.push("body".into());
    p(
        &mut d,
        &mut n,
        "k_s",
        (param(rng.gen_range(2e4..4e5f64).round(), "N/m"), "N/m"),
    );
    p(
        &mut d,
        &mut n,
        "c_s",
        (param(rng.gen_range(1e3..2e4f64).round(), "N*s/m"), "N*s/m"),
    );
    p(
        &mut d,
        &mut n,
        "k_t",
        (param(rng.gen_range(2e5..2e6f64).round(), "N/m"), "N/m"),
    );
    if rng.gen_bool(0.5) {
        p(&mut d, &mut n, "k_t2", (derived("2*k_t", "N/m"), "N/m"));
    }
    p(
        &mut d,
        &mut n,
        "m_wheel",
        (param(rng.gen_range(30.0..600.0f64).round(), "kg"), "kg"),
    );
    let xs = [-1.4, 1.6, -1.4, 1.6];
    let ys = [0.8, 0.8, -0.8, -0.8];
    let templated = rng.gen_bool(0.3);
    if templated {
        // The wheel stations through a set.
        let rows: Vec<String> = (0..wheels)
            .map(|i| {
                format!(
                    "{{ i = \"{i}\", x = \"{}\", y = \"{}\", track = \"{}\" }}",
                    xs[i],
                    ys[i],
                    if ys[i] > 0.0 { "left" } else { "right" }
                )
            })
            .collect();
        d.sets
            .push(("wheel".into(), format!("[{}]", rows.join(", "))));
        for mut e in station("{i}", "{x}", "{y}", "{track}", "{x} + 2") {
            e.fields.insert(0, ("for".into(), "[\"wheel\"]".into()));
            d.entries.push(e);
        }
    } else {
        for i in 0..wheels {
            let track = if ys[i] > 0.0 { "left" } else { "right" };
            let (x, y, offset) = (
                xs[i].to_string(),
                ys[i].to_string(),
                (xs[i] + 2.0).to_string(),
            );
            let mut entries = station(&i.to_string(), &x, &y, track, &offset);
            // Vary the tire and the suspension.
            let tire = &mut entries[4].fields;
            if n.params.iter().any(|p| p == "k_t2") {
                tire.retain(|(k, _)| k != "k");
                tire.push(("k".into(), q("k_t2")));
            }
            if rng.gen_bool(0.5) {
                tire.push(("c".into(), q("c_s/10")));
            }
            let spring = &mut entries[5].fields;
            match rng.gen_range(0..3) {
                0 => spring.extend([
                    ("stop_compression".into(), q("0.08")),
                    ("stop_rebound".into(), q("0.1")),
                    ("k_stop".into(), q("10*k_s")),
                ]),
                1 => {
                    spring.retain(|(k, _)| k != "k" && k != "law");
                    spring.extend(
                        [
                            ("law", "air_spring"),
                            ("c_ez", "k_s/2"),
                            ("c_vz", "k_s/2"),
                            ("mass", "0.5"),
                            ("k_zb", "1000"),
                            ("beta", "1.5"),
                            ("preload", "0"),
                        ]
                        .map(|(k, v)| (k.to_string(), q(v))),
                    );
                }
                _ => {}
            }
            if rng.gen_bool(0.6) {
                entries.push(entry(
                    "element",
                    &[
                        ("name", q(&format!("damper_{i}"))),
                        ("law", q("damper")),
                        ("between", format!("[\"hub_{i}\", \"frame_{i}\"]")),
                        ("c", q("c_s")),
                    ],
                ));
                n.elements.push(format!("damper_{i}"));
            }
            d.entries.extend(entries);
        }
    }
    for i in 0..wheels {
        n.bodies.push(format!("wheel_{i}"));
        n.points.extend([format!("hub_{i}"), format!("frame_{i}")]);
        n.roads.push(format!("road_{i}"));
        n.elements
            .extend([format!("tire_{i}"), format!("spring_{i}")]);
    }
    if rng.gen_bool(0.25) {
        trailer(rng, &mut d, &mut n);
    }
    if !templated && wheels >= 2 && rng.gen_bool(0.2) {
        // A walking beam between the first two hubs.
        d.entries.push(entry(
            "body",
            &[
                ("name", q("beam")),
                ("mass", q("50")),
                ("pitch_inertia", q("20")),
                ("dofs", "[]".into()),
            ],
        ));
        d.entries.push(entry(
            "joint",
            &[
                ("name", q("beam_joint")),
                ("kind", q("beam")),
                ("body", q("beam")),
                ("front", q("hub_0")),
                ("rear", q("hub_1")),
                ("length", q("3")),
            ],
        ));
        d.entries.push(entry(
            "point",
            &[
                ("name", q("beam_mid")),
                ("body", q("beam")),
                ("x", q("0.5")),
            ],
        ));
        n.bodies.push("beam".into());
        n.points.push("beam_mid".into());
    }
    if rng.gen_bool(0.2) {
        // A rocker hinged on the body, held by a spring to the first hub.
        d.entries.push(entry(
            "point",
            &[("name", q("pivot")), ("body", q("body")), ("x", q("0.3"))],
        ));
        d.entries.push(entry(
            "body",
            &[
                ("name", q("rocker")),
                ("mass", q("20")),
                ("pitch_inertia", q("5")),
                ("dofs", "[]".into()),
            ],
        ));
        d.entries.push(entry(
            "joint",
            &[
                ("name", q("rocker_joint")),
                ("kind", q("hinge")),
                ("body", q("rocker")),
                ("parent", q("body")),
                ("pivot", q("pivot")),
            ],
        ));
        d.entries.push(entry(
            "point",
            &[
                ("name", q("rocker_end")),
                ("body", q("rocker")),
                ("x", q("0.4")),
            ],
        ));
        d.entries.push(entry(
            "element",
            &[
                ("name", q("rocker_spring")),
                ("law", q("spring")),
                ("between", "[\"hub_0\", \"rocker_end\"]".into()),
                ("k", q("k_s")),
            ],
        ));
        n.bodies.push("rocker".into());
        n.points
            .extend(["pivot".to_string(), "rocker_end".to_string()]);
        n.elements.push("rocker_spring".into());
        n.hinges.push("rocker_joint".into());
    }
    if rng.gen_bool(0.3) {
        p(&mut d, &mut n, "l_ref", (param(1.0, "m"), "m"));
        d.entries.push(entry(
            "point",
            &[
                ("name", q("seat")),
                (
                    "z",
                    q("0.5*(frame_0 + hub_0) + 0.1*l_ref*sin(body.z/l_ref)"),
                ),
            ],
        ));
        n.points.push("seat".into());
    }
    for k in 0..rng.gen_range(0..4) {
        let (e, unit) = output_expr(rng, &n);
        d.entries.push(entry(
            "output",
            &[
                ("name", q(&format!("out_{k}"))),
                ("expr", q(&e)),
                ("unit", q(&unit)),
            ],
        ));
    }
    (d, n)
}

/// One wheel station `i` (placeholders or values): the wheel body, its hub, the frame point
/// above it at (`x`, `y`), its road, the tire and a linear spring, in that order.
fn station(i: &str, x: &str, y: &str, track: &str, offset: &str) -> Vec<Entry> {
    let (wheel, hub, frame, road) = (
        format!("wheel_{i}"),
        format!("hub_{i}"),
        format!("frame_{i}"),
        format!("road_{i}"),
    );
    vec![
        entry(
            "body",
            &[
                ("name", q(&wheel)),
                ("mass", q("m_wheel")),
                ("dofs", "[\"z\"]".into()),
            ],
        ),
        entry("point", &[("name", q(&hub)), ("body", q(&wheel))]),
        entry(
            "point",
            &[
                ("name", q(&frame)),
                ("body", q("body")),
                ("x", q(x)),
                ("y", q(y)),
            ],
        ),
        entry(
            "road",
            &[
                ("name", q(&road)),
                ("track", q(track)),
                ("offset", q(offset)),
            ],
        ),
        entry(
            "element",
            &[
                ("name", q(&format!("tire_{i}"))),
                ("law", q("tire")),
                ("wheel", q(&hub)),
                ("road", q(&road)),
                ("axle", q(i)),
                ("k", q("k_t")),
            ],
        ),
        entry(
            "element",
            &[
                ("name", q(&format!("spring_{i}"))),
                ("law", q("spring")),
                ("between", format!("[{}, {}]", q(&hub), q(&frame))),
                ("k", q("k_s")),
            ],
        ),
    ]
}

/// A semi-trailer pinned to the body's rear, on one axle.
fn trailer(rng: &mut impl Rng, d: &mut Doc, n: &mut Names) {
    d.params.push((
        "m_trailer".into(),
        param(rng.gen_range(1000.0..20000.0f64).round(), "kg"),
    ));
    d.params.push((
        "j_trailer".into(),
        param(rng.gen_range(5000.0..90000.0f64).round(), "kg*m^2"),
    ));
    d.entries.push(entry(
        "point",
        &[("name", q("kingpin")), ("body", q("body")), ("x", q("1.0"))],
    ));
    let dofs = "[\"pitch\"]";
    d.entries.push(entry(
        "body",
        &[
            ("name", q("trailer")),
            ("mass", q("m_trailer")),
            ("pitch_inertia", q("j_trailer")),
            ("dofs", dofs.into()),
        ],
    ));
    d.entries.push(entry(
        "joint",
        &[
            ("name", q("fifth_wheel")),
            ("kind", q("pin")),
            ("parent", q("kingpin")),
            ("child", q("trailer")),
            ("x", q("-4")),
        ],
    ));
    d.entries.push(entry(
        "body",
        &[
            ("name", q("t_axle")),
            ("mass", q("m_wheel")),
            ("dofs", "[\"z\"]".into()),
        ],
    ));
    d.entries.push(entry(
        "point",
        &[("name", q("t_hub")), ("body", q("t_axle"))],
    ));
    d.entries.push(entry(
        "point",
        &[
            ("name", q("t_frame")),
            ("body", q("trailer")),
            ("x", q("3")),
        ],
    ));
    d.entries.push(entry(
        "road",
        &[
            ("name", q("t_road")),
            ("track", q("left")),
            ("offset", q("9")),
        ],
    ));
    d.entries.push(entry(
        "element",
        &[
            ("name", q("t_tire")),
            ("law", q("tire")),
            ("wheel", q("t_hub")),
            ("road", q("t_road")),
            ("axle", q("t")),
            ("k", q("k_t")),
        ],
    ));
    d.entries.push(entry(
        "element",
        &[
            ("name", q("t_spring")),
            ("law", q("spring")),
            ("between", "[\"t_hub\", \"t_frame\"]".into()),
            ("k", q("k_s")),
        ],
    ));
    n.params
        .extend(["m_trailer".to_string(), "j_trailer".to_string()]);
    n.param_units
        .extend(["kg".to_string(), "kg*m^2".to_string()]);
    n.bodies
        .extend(["trailer".to_string(), "t_axle".to_string()]);
    n.points.extend([
        "kingpin".to_string(),
        "t_hub".to_string(),
        "t_frame".to_string(),
    ]);
    n.roads.push("t_road".into());
    n.elements
        .extend(["t_tire".to_string(), "t_spring".to_string()]);
}

/// A valid output expression over the vehicle's names.
fn output_expr(rng: &mut impl Rng, n: &Names) -> (String, String) {
    let (base, unit) = match rng.gen_range(0..5) {
        0 => match n.points.choose(rng) {
            Some(p) => (p.clone(), "m".to_string()),
            None => ("t".into(), "s".into()),
        },
        1 => (
            format!("{}.z", n.bodies.choose(rng).map_or("body", String::as_str)),
            "m".into(),
        ),
        // Every generated element acts between heights: its force is in N.
        2 => (
            format!(
                "{}.force",
                n.elements.choose(rng).map_or("x", String::as_str)
            ),
            "N".into(),
        ),
        3 => (
            format!(
                "{}.deflection",
                n.elements.choose(rng).map_or("x", String::as_str)
            ),
            "m".into(),
        ),
        _ => {
            let i = rng.gen_range(0..n.params.len().max(1));
            let name = n.params.get(i).map_or("g", String::as_str);
            let unit = n.param_units.get(i).map_or("m/s^2", String::as_str);
            (format!("{name} * t"), format!("({unit})*s"))
        }
    };
    match rng.gen_range(0..4) {
        0 => (format!("rate({base})"), format!("({unit})/s")),
        1 => (format!("accel({base})"), format!("({unit})/s^2")),
        2 => (format!("rate(rate({base}))"), format!("({unit})/s^2")),
        _ => (base, unit),
    }
}

/// A random expression, mostly well formed, over known and unknown names.
pub fn expr(rng: &mut impl Rng, n: &Names, depth: usize) -> String {
    if depth == 0 || rng.gen_bool(0.3) {
        return atom(rng, n);
    }
    match rng.gen_range(0..10) {
        0..=3 => {
            let op = ["+", "-", "*", "/", "^"]
                .choose(rng)
                .copied()
                .unwrap_or("+");
            format!(
                "{} {op} {}",
                expr(rng, n, depth - 1),
                expr(rng, n, depth - 1)
            )
        }
        4 => format!("-{}", expr(rng, n, depth - 1)),
        5 => format!("({})", expr(rng, n, depth - 1)),
        6 | 7 => {
            let f = [
                "sin", "cos", "tan", "asin", "acos", "atan", "sqrt", "exp", "ln", "abs", "sign",
                "rate", "accel", "foo",
            ]
            .choose(rng)
            .copied()
            .unwrap_or("sin");
            format!("{f}({})", expr(rng, n, depth - 1))
        }
        8 => {
            let f = ["min", "max", "sin"].choose(rng).copied().unwrap_or("min");
            format!(
                "{f}({}, {})",
                expr(rng, n, depth - 1),
                expr(rng, n, depth - 1)
            )
        }
        _ => {
            // Syntax noise.
            let noise = [
                "", "(", ")", ",", "+", "*", "^^", "#", "{i}", "a.b.c", "1e", ".", "é", "1.2.3",
            ];
            format!(
                "{}{}",
                expr(rng, n, depth - 1),
                noise.choose(rng).copied().unwrap_or("")
            )
        }
    }
}

fn atom(rng: &mut impl Rng, n: &Names) -> String {
    let pick = |v: &[String], rng: &mut dyn rand::RngCore| {
        v.choose(rng).cloned().unwrap_or_else(|| "nothing".into())
    };
    match rng.gen_range(0..12) {
        0 => [
            "0", "1", "2.5", "1e-3", ".5", "1e308", "1e-308", "0.0", "3", "16", "17.5", "1e999",
        ]
        .choose(rng)
        .copied()
        .unwrap_or("1")
        .to_string(),
        1..=3 => pick(&n.params, rng),
        4 => pick(&n.points, rng),
        5 => format!(
            "{}.{}",
            pick(&n.bodies, rng),
            ["z", "pitch", "roll", "yaw"]
                .choose(rng)
                .copied()
                .unwrap_or("z")
        ),
        6 => format!(
            "{}.{}",
            pick(&n.elements, rng),
            ["force", "deflection", "internal", "x"]
                .choose(rng)
                .copied()
                .unwrap_or("force")
        ),
        7 => pick(&n.roads, rng),
        8 => "t".into(),
        9 => format!("{}.angle", pick(&n.hinges, rng)),
        10 => ["unknown_name", "m_bodyy", "body", "_", "t.x", "g.z"]
            .choose(rng)
            .copied()
            .unwrap_or("x")
            .to_string(),
        _ => pick(&n.params, rng),
    }
}

/// The kinds of damage a case may get.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mutation {
    /// Replace a string field by a random expression.
    Expression,
    /// Remove a field.
    DeleteField,
    /// Add a field no schema knows.
    UnknownField,
    /// Give a field a value of another TOML type.
    WrongType,
    /// Repeat an entry.
    DuplicateEntry,
    /// Remove an entry.
    DeleteEntry,
    /// Point a reference at an unknown name or a name of another kind.
    BadReference,
    /// Give a parameter an odd value, a cycle or a bad expression.
    ParamValue,
    /// An expression nested far too deeply.
    DeepExpression,
    /// An expression with far too many operators.
    LongExpression,
    /// A varying exponent where it is differentiated.
    VaryingExponent,
    /// Break a template set or a `for`.
    Template,
    /// Far too many entries, directly or through a template.
    TooMany,
    /// Include something wrong.
    Include,
    /// Damage the text itself.
    Text,
    /// Break the file's section structure.
    Structure,
    /// A name that cannot be a name.
    BadName,
    /// Misuse a joint.
    Joint,
    /// Extreme parameter values that defeat the statics.
    Extreme,
    /// A unit of the wrong dimension, not SI, or not a unit at all.
    Unit,
}

impl Mutation {
    /// Every mutation.
    pub const ALL: [Mutation; 20] = [
        Mutation::Expression,
        Mutation::DeleteField,
        Mutation::UnknownField,
        Mutation::WrongType,
        Mutation::DuplicateEntry,
        Mutation::DeleteEntry,
        Mutation::BadReference,
        Mutation::ParamValue,
        Mutation::DeepExpression,
        Mutation::LongExpression,
        Mutation::VaryingExponent,
        Mutation::Template,
        Mutation::TooMany,
        Mutation::Include,
        Mutation::Text,
        Mutation::Structure,
        Mutation::BadName,
        Mutation::Joint,
        Mutation::Extreme,
        Mutation::Unit,
    ];
}

/// A random case: a vehicle, possibly split into an included part, with up to three mutations
/// (none in about a third of the cases).
pub fn case(rng: &mut impl Rng) -> Case {
    let (mut doc, names) = vehicle(rng);
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    let mut part: Option<Doc> = None;
    if rng.gen_bool(0.25) {
        // Move the wheel parameters and some entries into a part.
        let mut p = Doc::default();
        let split = doc.params.len() / 2;
        p.params = doc.params.split_off(split);
        let take = doc.entries.len() / 3;
        p.entries = doc.entries.drain(..take).collect();
        doc.model
            .push(("include".into(), "[\"parts/part.toml\"]".into()));
        part = Some(p);
    }
    let count = match rng.gen_range(0..10) {
        0..=2 => 0,
        3..=6 => 1,
        7 | 8 => 2,
        _ => 3,
    };
    let mut mutations = Vec::new();
    let mut text_damage: Vec<fn(&mut Vec<u8>, &mut dyn rand::RngCore)> = Vec::new();
    for _ in 0..count {
        let m = *Mutation::ALL.choose(rng).unwrap_or(&Mutation::Expression);
        let target = match part.as_mut() {
            Some(p) if rng.gen_bool(0.3) => p,
            _ => &mut doc,
        };
        let what = mutate(rng, m, target, &names, &mut files, &mut text_damage);
        mutations.push(format!("{m:?}: {what}"));
    }
    if let Some(p) = part {
        files.push(("parts/part.toml".into(), p.render().into_bytes()));
    }
    let mut top = doc.render().into_bytes();
    for damage in text_damage {
        damage(&mut top, rng);
    }
    Case {
        top,
        files,
        mutations,
    }
}

/// A random string field of a random entry (or of a parameter table).
fn string_field(rng: &mut impl Rng, doc: &mut Doc) -> Option<(usize, usize)> {
    let candidates: Vec<(usize, usize)> = doc
        .entries
        .iter()
        .enumerate()
        .flat_map(|(i, e)| {
            e.fields
                .iter()
                .enumerate()
                .filter(|(_, (k, v))| v.starts_with('"') && k != "for")
                .map(move |(j, _)| (i, j))
        })
        .collect();
    candidates.choose(rng).copied()
}

fn any_field(rng: &mut impl Rng, doc: &Doc) -> Option<(usize, usize)> {
    let candidates: Vec<(usize, usize)> = doc
        .entries
        .iter()
        .enumerate()
        .flat_map(|(i, e)| (0..e.fields.len()).map(move |j| (i, j)))
        .collect();
    candidates.choose(rng).copied()
}

/// Applies one mutation; returns what it did.
fn mutate(
    rng: &mut impl Rng,
    m: Mutation,
    doc: &mut Doc,
    names: &Names,
    files: &mut Vec<(String, Vec<u8>)>,
    text_damage: &mut Vec<fn(&mut Vec<u8>, &mut dyn rand::RngCore)>,
) -> String {
    match m {
        Mutation::Expression => match string_field(rng, doc) {
            Some((i, j)) => {
                let depth = rng.gen_range(1..5);
                let e = expr(rng, names, depth);
                doc.entries[i].fields[j].1 = q(&e);
                format!(
                    "{}.{} = {e:?}",
                    doc.entries[i].section, doc.entries[i].fields[j].0
                )
            }
            None => "nothing".into(),
        },
        Mutation::DeleteField => match any_field(rng, doc) {
            Some((i, j)) => {
                let (k, _) = doc.entries[i].fields.remove(j);
                format!("removed {k} from a [[{}]]", doc.entries[i].section)
            }
            None => "nothing".into(),
        },
        Mutation::UnknownField => {
            if let Some(e) = doc.entries.choose_mut(rng) {
                let k = [
                    "masss", "nme", "x", "k", "law", "for", "between", "z", "plus",
                ]
                .choose(rng)
                .copied()
                .unwrap_or("x");
                e.fields.push((k.into(), q("1")));
                format!("added {k} to a [[{}]]", e.section)
            } else {
                "nothing".into()
            }
        }
        Mutation::WrongType => match any_field(rng, doc) {
            Some((i, j)) => {
                let v = [
                    "1",
                    "1.5",
                    "true",
                    "[]",
                    "[\"a\", 1]",
                    "{ a = 1 }",
                    "1979-05-27T07:32:00Z",
                    "\"\"",
                    "nan",
                    "inf",
                    "-inf",
                    "[[1]]",
                    "\"x\"",
                    "9223372036854775807",
                ]
                .choose(rng)
                .copied()
                .unwrap_or("1");
                doc.entries[i].fields[j].1 = v.into();
                format!("{} = {v}", doc.entries[i].fields[j].0)
            }
            None => "nothing".into(),
        },
        Mutation::DuplicateEntry => match doc.entries.choose(rng).cloned() {
            Some(e) => {
                let s = e.section.clone();
                let at = rng.gen_range(0..=doc.entries.len());
                doc.entries.insert(at, e);
                format!("duplicated a [[{s}]]")
            }
            None => "nothing".into(),
        },
        Mutation::DeleteEntry => {
            if doc.entries.is_empty() {
                return "nothing".into();
            }
            let i = rng.gen_range(0..doc.entries.len());
            let e = doc.entries.remove(i);
            format!("removed a [[{}]]", e.section)
        }
        Mutation::BadReference => {
            let keys = [
                "body", "wheel", "road", "between", "parent", "child", "pivot", "front", "rear",
                "mass", "k",
            ];
            let candidates: Vec<(usize, usize)> = doc
                .entries
                .iter()
                .enumerate()
                .flat_map(|(i, e)| {
                    e.fields
                        .iter()
                        .enumerate()
                        .filter(|(_, (k, _))| keys.contains(&k.as_str()))
                        .map(move |(j, _)| (i, j))
                })
                .collect();
            let Some(&(i, j)) = candidates.choose(rng) else {
                return "nothing".into();
            };
            let all: Vec<&String> = names
                .params
                .iter()
                .chain(&names.bodies)
                .chain(&names.points)
                .chain(&names.roads)
                .chain(&names.elements)
                .collect();
            let name = match rng.gen_range(0..3) {
                0 => "no_such_thing".to_string(),
                1 => all.choose(rng).map_or("x".to_string(), |s| s.to_string()),
                _ => format!("{}x", all.choose(rng).map_or("x", |s| s.as_str())),
            };
            let v = if doc.entries[i].fields[j].0 == "between" {
                format!("[{}, {}]", q(&name), q("hub_0"))
            } else {
                q(&name)
            };
            doc.entries[i].fields[j].1 = v.clone();
            format!("{} = {v}", doc.entries[i].fields[j].0)
        }
        Mutation::ParamValue => {
            if doc.params.is_empty() {
                return "nothing".into();
            }
            let i = rng.gen_range(0..doc.params.len());
            let name = doc.params[i].0.clone();
            let unit = names
                .params
                .iter()
                .position(|p| *p == name)
                .and_then(|k| names.param_units.get(k))
                .map_or("1", String::as_str);
            let v = match rng.gen_range(0..9) {
                0 => param(0.0, unit),
                1 => param(-1.0, unit),
                2 => param(1e308, unit),
                3 => param(1e-308, unit),
                4 => derived(&name, unit),
                5 => derived(
                    &format!(
                        "{} / 0",
                        names.params.choose(rng).map_or("g", String::as_str)
                    ),
                    unit,
                ),
                6 => derived(&expr(rng, names, 3), unit),
                7 => "{ value = nan, unit = \"\", source = \"assumed\", note = \"n\" }".into(),
                _ => "{ value = 1, expr = \"2\", unit = \"\", note = \"\" }".into(),
            };
            doc.params[i].1 = v.clone();
            format!("param {name} = {v}")
        }
        Mutation::DeepExpression => match string_field(rng, doc) {
            Some((i, j)) => {
                // Mostly just past the limit; now and then as deep as the inputs that used to
                // overflow the stack.
                let depth = if rng.gen_bool(0.02) {
                    rng.gen_range(5_000..12_000)
                } else {
                    rng.gen_range(40..200)
                };
                let e = match rng.gen_range(0..4) {
                    0 => format!("{}1{}", "(".repeat(depth), ")".repeat(depth)),
                    1 => format!("{}1", "-".repeat(depth)),
                    2 => vec!["2"; depth].join("^"),
                    _ => format!("{}1{}", "sin(".repeat(depth), ")".repeat(depth)),
                };
                doc.entries[i].fields[j].1 = q(&e);
                format!("{} nested {depth} deep", doc.entries[i].fields[j].0)
            }
            None => "nothing".into(),
        },
        Mutation::LongExpression => match string_field(rng, doc) {
            Some((i, j)) => {
                let terms = if rng.gen_bool(0.02) {
                    rng.gen_range(20_000..70_000)
                } else {
                    rng.gen_range(500..3_000)
                };
                let atom = names
                    .params
                    .choose(rng)
                    .cloned()
                    .unwrap_or_else(|| "1".into());
                let e = vec![atom; terms].join(" + ");
                doc.entries[i].fields[j].1 = q(&e);
                format!("{} with {terms} terms", doc.entries[i].fields[j].0)
            }
            None => "nothing".into(),
        },
        Mutation::VaryingExponent => {
            let e = match rng.gen_range(0..3) {
                0 => "2 ^ body.z",
                1 => "hub_0 ^ t",
                _ => "rate(2 ^ body.z)",
            };
            if e.starts_with("rate") {
                doc.entries.push(entry(
                    "output",
                    &[("name", q("vexp")), ("expr", q(e)), ("unit", q("1"))],
                ));
            } else {
                // On a point a spring uses (so that it is differentiated), else a new one.
                let frame = doc.entries.iter_mut().find(|x| {
                    x.section == "point"
                        && x.fields
                            .iter()
                            .any(|(k, v)| k == "name" && v.starts_with("\"frame_"))
                });
                match frame {
                    Some(p) if rng.gen_bool(0.7) => p.fields.push(("plus".into(), q(e))),
                    _ => doc.entries.push(entry(
                        "point",
                        &[("name", q("vexp")), ("body", q("body")), ("plus", q(e))],
                    )),
                }
            }
            e.to_string()
        }
        Mutation::Template => {
            let v = match rng.gen_range(0..7) {
                0 => ("side", "[{ s = \"L\" }, { t = \"R\" }]", "[\"side\"]"),
                1 => ("side", "[]", "[\"side\"]"),
                2 => ("side", "[{ s = [1] }]", "[\"side\"]"),
                3 => ("side", "[{ s = \"L\" }]", "[\"sides\"]"),
                4 => ("side", "[{ s = \"L\" }]", "[\"side\", \"side\"]"),
                5 => ("side", "\"L\"", "[\"side\"]"),
                _ => ("side", "[{ s = \"L\", \"bad key\" = \"x\" }]", "[\"side\"]"),
            };
            doc.sets.push((v.0.into(), v.1.into()));
            doc.entries.push(entry(
                "point",
                &[
                    ("for", v.2.into()),
                    ("name", q("p_{s}")),
                    ("body", q("body")),
                    ("x", q("{s}{zz}")),
                ],
            ));
            format!("set {} = {} used by for = {}", v.0, v.1, v.2)
        }
        Mutation::TooMany => {
            let rows = rng.gen_range(60..400);
            let row: Vec<String> = (0..rows).map(|i| format!("{{ n = \"{i}\" }}")).collect();
            doc.sets
                .push(("many".into(), format!("[{}]", row.join(", "))));
            doc.sets.push((
                "more".into(),
                format!(
                    "[{}]",
                    row.iter()
                        .map(|r| r.replace('n', "k"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
            let section = ["body", "point", "element", "output"]
                .choose(rng)
                .copied()
                .unwrap_or("point");
            let fields: Vec<(&str, String)> = match section {
                "body" => vec![
                    ("name", q("b_{n}_{k}")),
                    ("mass", q("1")),
                    ("dofs", "[\"z\"]".into()),
                ],
                "element" => vec![
                    ("name", q("e_{n}_{k}")),
                    ("law", q("damper")),
                    ("between", "[\"hub_0\", \"frame_0\"]".into()),
                    ("c", q("1")),
                ],
                "output" => vec![
                    ("name", q("o_{n}_{k}")),
                    ("expr", q("hub_0*{n}")),
                    ("unit", q("m")),
                ],
                _ => vec![
                    ("name", q("p_{n}_{k}")),
                    ("body", q("body")),
                    ("x", q("{n}")),
                ],
            };
            let mut fields = fields;
            fields.insert(0, ("for", "[\"many\", \"more\"]".into()));
            doc.entries.push(entry(section, &fields));
            format!("{} [[{section}]] entries", rows * rows)
        }
        Mutation::Include => {
            let (inc, file): (&str, Option<(&str, Vec<u8>)>) = match rng.gen_range(0..9) {
                0 => ("missing.toml", None),
                1 => ("spec.toml", None),
                2 => ("../outside.toml", Some(("../outside.toml", b"[params]\n".to_vec()))),
                3 => ("parts/", Some(("parts/", Vec::new()))),
                4 => ("bad.toml", Some(("bad.toml", vec![0xff, 0xfe, b'[', b']']))),
                5 => ("/dev/zero", None),
                6 => ("header.toml", Some(("header.toml", b"[model]\nname = \"x\"\n".to_vec()))),
                7 => ("loop.toml", Some(("loop.toml", b"[model]\ninclude = [\"spec.toml\"]\n".to_vec()))),
                _ => ("dup.toml", Some(("dup.toml", b"[params]\ng = { value = 1.0, unit = \"\", source = \"assumed\", note = \"n\" }\n".to_vec()))),
            };
            if let Some((path, bytes)) = file {
                if !files.iter().any(|(p, _)| p == path) {
                    files.push((path.into(), bytes));
                }
            }
            let list = match doc.model.iter_mut().find(|(k, _)| k == "include") {
                Some((_, v)) => v,
                None => {
                    doc.model.push(("include".into(), "[]".into()));
                    &mut doc.model.last_mut().expect("just pushed").1
                }
            };
            let inner = list
                .trim_start_matches('[')
                .trim_end_matches(']')
                .trim()
                .to_string();
            *list = if inner.is_empty() {
                format!("[{}]", q(inc))
            } else {
                format!("[{inner}, {}]", q(inc))
            };
            format!("include {inc}")
        }
        Mutation::Text => {
            let f: fn(&mut Vec<u8>, &mut dyn rand::RngCore) = match rng.gen_range(0..4) {
                0 => |t, rng| {
                    let at = rng.gen_range(0..=t.len());
                    t.truncate(at);
                },
                1 => |t, rng| {
                    let at = rng.gen_range(0..=t.len());
                    let junk = [
                        b"\"".as_slice(),
                        b"[",
                        b"]]",
                        b"=",
                        b"\n[[",
                        b"\xff",
                        b"\0",
                        b"{",
                        b"#",
                    ];
                    let j = junk[rng.gen_range(0..junk.len())];
                    t.splice(at..at, j.iter().copied());
                },
                2 => |t, rng| {
                    if !t.is_empty() {
                        let at = rng.gen_range(0..t.len());
                        t[at] = rng.gen_range(0x20..0x7f);
                    }
                },
                _ => |t, rng| {
                    let lines: Vec<&[u8]> = t.split(|&c| c == b'\n').collect();
                    let mut lines: Vec<Vec<u8>> = lines.into_iter().map(<[u8]>::to_vec).collect();
                    if lines.len() > 2 {
                        let a = rng.gen_range(0..lines.len());
                        let b = rng.gen_range(0..lines.len());
                        lines.swap(a, b);
                    }
                    *t = lines.join(&b'\n');
                },
            };
            text_damage.push(f);
            "text damaged".into()
        }
        Mutation::Structure => {
            let v = rng.gen_range(0..4);
            match v {
                0 => doc.model.clear(),
                1 => doc.model.push(("colour".into(), q("red"))),
                2 => doc.params.push(("orphan".into(), "5".into())),
                _ => doc.sets.push(("loose".into(), "{ a = 1 }".into())),
            }
            format!("structure #{v}")
        }
        Mutation::BadName => {
            if rng.gen_bool(0.4) {
                // A parameter whose name is valid in a spec but may collide in generated code.
                let name = [
                    "_",
                    "cache",
                    "ride",
                    "equilibrium",
                    "iterations",
                    "p",
                    "q",
                    "x",
                    "u",
                    "y",
                    "m",
                    "Params",
                    "N_COORD",
                    "__",
                ]
                .choose(rng)
                .copied()
                .unwrap_or("_");
                doc.params.push((name.into(), param(1.0, "")));
                if let Some(e) = doc.entries.iter_mut().find(|e| e.section == "body") {
                    if let Some(f) = e.fields.iter_mut().find(|(k, _)| k == "mass") {
                        f.1 = q(&format!("{} * {name}", f.1.trim_matches('"')));
                    }
                }
                return format!("parameter named {name:?}");
            }
            let bad = ["fn", "t", "1x", "a-b", "", "_", "self", "ünï", "loop"]
                .choose(rng)
                .copied()
                .unwrap_or("fn");
            if rng.gen_bool(0.3) {
                doc.model.retain(|(k, _)| k != "name");
                doc.model.push(("name".into(), q(bad)));
            } else if let Some(e) = doc.entries.choose_mut(rng) {
                if let Some(f) = e.fields.iter_mut().find(|(k, _)| k == "name") {
                    f.1 = q(bad);
                }
            }
            format!("name {bad:?}")
        }
        Mutation::Joint => {
            let j = match rng.gen_range(0..4) {
                0 => entry(
                    "joint",
                    &[
                        ("name", q("j_bad")),
                        ("kind", q("pin")),
                        ("parent", q("hub_0")),
                        ("child", q("body")),
                    ],
                ),
                1 => entry(
                    "joint",
                    &[
                        ("name", q("j_bad")),
                        ("kind", q("hinge")),
                        ("body", q("body")),
                        ("parent", q("body")),
                        ("pivot", q("frame_0")),
                    ],
                ),
                2 => entry(
                    "joint",
                    &[
                        ("name", q("j_bad")),
                        ("kind", q("beam")),
                        ("body", q("body")),
                        ("front", q("hub_0")),
                        ("rear", q("hub_0")),
                        ("length", q("0")),
                    ],
                ),
                _ => entry(
                    "joint",
                    &[
                        ("name", q("j_bad")),
                        ("kind", q("slider")),
                        ("body", q("body")),
                    ],
                ),
            };
            doc.entries.push(j);
            "bad joint".into()
        }
        Mutation::Extreme => {
            let (name, unit) = [
                ("k_s", "N/m"),
                ("k_t", "N/m"),
                ("m_body", "kg"),
                ("m_wheel", "kg"),
                ("c_s", "N*s/m"),
            ]
            .choose(rng)
            .copied()
            .unwrap_or(("k_s", "N/m"));
            let v = [1e308, 1e300, 1e200, 1e-300, 1e30, 5e-324]
                .choose(rng)
                .copied()
                .unwrap_or(1e308);
            if let Some(p) = doc.params.iter_mut().find(|(k, _)| k == name) {
                p.1 = param(v, unit);
            }
            format!("{name} = {v:e}")
        }
        Mutation::Unit => {
            let unit = [
                "kg",
                "N/m",
                "m",
                "s",
                "t",
                "km/h",
                "mm",
                "N*(s/m)^g",
                "N*(s/m)^m_body",
                "Nm",
                "kg*m^",
                "m^(a*b)",
                "((m",
                "1/s",
                "",
            ]
            .choose(rng)
            .copied()
            .unwrap_or("kg");
            if rng.gen_bool(0.7) && !doc.params.is_empty() {
                let i = rng.gen_range(0..doc.params.len());
                let v = rng.gen_range(0.5..5000.0f64).round();
                doc.params[i].1 = param(v, unit);
                format!("param {} in {unit:?}", doc.params[i].0)
            } else if let Some(o) = doc.entries.iter_mut().find(|e| e.section == "output") {
                if let Some(f) = o.fields.iter_mut().find(|(k, _)| k == "unit") {
                    f.1 = q(unit);
                }
                format!("an output in {unit:?}")
            } else {
                "nothing".into()
            }
        }
    }
}
