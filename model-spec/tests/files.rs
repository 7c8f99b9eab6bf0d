//! Specs on disk: includes, merging and overrides, and errors that name the included file.

mod common;

use std::fs;
use std::path::{Path, PathBuf};

use vdyn_spec::{load, load_str, ParamValue};

/// A fresh directory under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> Self {
        let p = std::env::temp_dir().join(format!("vdyn-spec-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&p);
        fs::create_dir_all(&p).unwrap();
        TempDir(p)
    }

    fn write(&self, rel: &str, text: &str) -> PathBuf {
        let p = self.0.join(rel);
        fs::create_dir_all(p.parent().unwrap()).unwrap();
        fs::write(&p, text).unwrap();
        p
    }

    /// The directory as messages show it.
    fn shown(&self) -> String {
        self.0.display().to_string()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

const PARAMS: &str = r#"[params]
g = { value = 9.81, unit = "m/s^2", source = "typical", note = "standard gravity" }
m = { value = 250, unit = "kg", source = "paper", note = "Table 1" }
"#;

fn top(includes: &str) -> String {
    format!("[model]\nname = \"v\"\ngravity = \"g\"\ninclude = [{includes}]\n{PARAMS}")
}

#[test]
fn error_in_a_nested_include_names_that_file() {
    let d = TempDir::new("nested");
    let path = d.write("top.toml", &top("\"parts/body.toml\""));
    d.write(
        "parts/body.toml",
        "[model]\ninclude = [\"wheels/../wheels/w.toml\"]\n",
    );
    d.write(
        "parts/wheels/w.toml",
        "# a body\n[[body]]\nname = \"car\"\nmass = \"-m\"\ndofs = [\"z\"]\n",
    );
    let r = load(&path).unwrap_err();
    let at = format!("{}/parts/wheels/w.toml:4:8", d.shown());
    let rendered =
        common::assert_report(&r, &at, "mass of body `car` must be positive, got -250 kg");
    assert!(
        rendered.contains("4 | mass = \"-m\"\n  |        ^^^^\n"),
        "{rendered}"
    );
    assert_eq!(r.diagnostics.len(), 1, "{rendered}");
    assert_eq!(
        r.sources.files[0].display,
        format!("{}/top.toml", d.shown())
    );
}

#[test]
fn syntax_error_in_an_include() {
    let d = TempDir::new("syntax");
    let path = d.write("top.toml", &top("\"part.toml\""));
    d.write("part.toml", "[[body]]\nname = \"car\nmass = \"m\"\n");
    let r = load(&path).unwrap_err();
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    assert!(
        r.diagnostics[0].message.starts_with("TOML syntax error"),
        "{r}"
    );
    assert_eq!(
        r.first_location(),
        Some(format!("{}/part.toml:2:12", d.shown()))
    );
}

#[test]
fn include_problems() {
    let d = TempDir::new("problems");
    // A cycle.
    let a = d.write("a.toml", &top("\"b.toml\""));
    d.write("b.toml", "[model]\ninclude = [\"a.toml\"]\n");
    let r = load(&a).unwrap_err();
    let s = d.shown();
    common::assert_report(
        &r,
        &format!("{s}/b.toml:2:12"),
        &format!("include cycle: {s}/a.toml -> {s}/b.toml -> {s}/a.toml"),
    );
    // A missing file.
    let c = d.write("c.toml", &top("\"nope.toml\""));
    let r = load(&c).unwrap_err();
    assert!(
        r.diagnostics[0]
            .message
            .starts_with(&format!("cannot read included file `{s}/nope.toml`: ")),
        "{r}"
    );
    assert_eq!(r.first_location(), Some(format!("{s}/c.toml:4:12")));
    // The same file twice.
    d.write("x.toml", "");
    d.write("y.toml", "[model]\ninclude = [\"x.toml\"]\n");
    let e = d.write("e.toml", &top("\"x.toml\", \"y.toml\""));
    let r = load(&e).unwrap_err();
    let rendered = common::assert_report(
        &r,
        &format!("{s}/y.toml:2:12"),
        &format!("`{s}/x.toml` is included more than once"),
    );
    assert!(
        rendered.contains(&format!("it is already included at {s}/e.toml:4:12")),
        "{rendered}"
    );
    // An included file's [model] may only include.
    d.write("named.toml", "[model]\nname = \"other\"\n");
    let f = d.write("f.toml", &top("\"named.toml\""));
    let r = load(&f).unwrap_err();
    common::assert_report(
        &r,
        &format!("{s}/named.toml:2:1"),
        "`name` is not allowed in the [model] table of an included file",
    );
    // A spec given as a string has no directory to include from.
    let r = load_str("inline.toml", &top("\"x.toml\""), None).unwrap_err();
    common::assert_report(
        &r,
        "inline.toml:4:12",
        "cannot include `x.toml`: the spec has no base directory",
    );
    // No such top file.
    let r = load(&d.0.join("missing.toml")).unwrap_err();
    assert_eq!(r.first_location(), None);
    assert!(
        r.to_string()
            .starts_with(&format!("error: cannot read spec `{s}/missing.toml`: ")),
        "{r}"
    );
}

const TRAILER: &str = r#"[sets]
trailer_axle = [ { i = "4" }, { i = "5" } ]

[params]
g = { value = 9.81, unit = "m/s^2", source = "typical", note = "standard gravity" }
m2 = { value = 1000, unit = "kg", source = "paper", note = "base trailer" }
m_axle = { value = 700, unit = "kg", source = "typical", note = "axle" }

[[body]]
name = "trailer"
mass = "m2"
dofs = ["z"]

[[body]]
name = "axle_{i}"
for = ["trailer_axle"]
mass = "m_axle"
dofs = ["z"]
"#;

const VARIANT: &str = r#"[model]
name = "variant"
gravity = "g"
include = ["parts/trailer.toml"]

[sets]
trailer_axle = [ { i = "4" }, { i = "5" }, { i = "6" } ]

[params]
m2 = { value = 2000, unit = "kg", source = "assumed", note = "heavier variant" }

[[body]]
name = "cab"
mass = "m2"
dofs = ["z"]
"#;

#[test]
fn including_file_overrides_sets_and_params() {
    let d = TempDir::new("override");
    d.write("parts/trailer.toml", TRAILER);
    let path = d.write("variant.toml", VARIANT);
    let s = load(&path).unwrap_or_else(|r| panic!("{r}"));
    let names: Vec<&str> = s.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["trailer", "axle_4", "axle_5", "axle_6", "cab"]);
    let m2 = &s.params[s.param_index("m2").unwrap()];
    assert!(matches!(m2.value, ParamValue::Value(v) if v == 2000.0));
    assert_eq!(
        s.sources.location(m2.span),
        format!("{}/variant.toml:10:1", d.shown())
    );
    assert_eq!(s.param_values()[s.param_index("m2").unwrap()], 2000.0);
    let shown: Vec<&str> = s.sources.files.iter().map(|f| f.display.as_str()).collect();
    assert_eq!(
        shown,
        [
            format!("{}/variant.toml", d.shown()),
            format!("{}/parts/trailer.toml", d.shown())
        ]
    );
    assert_eq!(
        s.sources.location(s.bodies[3].span),
        format!("{}/parts/trailer.toml:14:1", d.shown())
    );

    // The same through load_str with a base directory: includes are shown relative to it.
    let s = load_str("variant.toml", VARIANT, Some(&d.0)).unwrap_or_else(|r| panic!("{r}"));
    assert_eq!(s.sources.files[1].display, "parts/trailer.toml");
    assert_eq!(s.bodies.len(), 5);
}

#[test]
fn sibling_includes_may_not_both_define_a_param() {
    let d = TempDir::new("siblings");
    let one = "[params]\nk = { value = 1, unit = \"N/m\", source = \"paper\", note = \"one\" }\n";
    let two = "[params]\nk = { value = 2, unit = \"N/m\", source = \"paper\", note = \"two\" }\n";
    d.write("one.toml", one);
    d.write("two.toml", two);
    let body = "[[body]]\nname = \"car\"\nmass = \"m\"\ndofs = [\"z\"]\n";
    let path = d.write(
        "top.toml",
        &format!("{}{body}", top("\"one.toml\", \"two.toml\"")),
    );
    let r = load(&path).unwrap_err();
    let s = d.shown();
    let rendered = common::assert_report(
        &r,
        &format!("{s}/two.toml:2:1"),
        "parameter `k` is defined by two included files",
    );
    assert!(
        rendered.contains(&format!(
            "it is also defined at {s}/one.toml:2:1; define it in `{s}/top.toml` to choose"
        )),
        "{rendered}"
    );
    // The including file settles it.
    let fix = "k = { value = 3, unit = \"N/m\", source = \"assumed\", note = \"top\" }\n";
    let path = d.write(
        "top.toml",
        &format!("{}{fix}{body}", top("\"one.toml\", \"two.toml\"")),
    );
    let spec = load(&path).unwrap_or_else(|r| panic!("{r}"));
    assert_eq!(spec.param_values()[spec.param_index("k").unwrap()], 3.0);
}

#[test]
fn data_spec_loads_from_a_relative_path() {
    let spec = load(Path::new("./tests/data/semitrailer.toml")).unwrap_or_else(|r| panic!("{r}"));
    assert_eq!(spec.sources.files[0].display, "tests/data/semitrailer.toml");
}

// ---- include rules: regular files, size, the spec's directory tree ------------------------

#[cfg(unix)]
#[test]
fn an_include_naming_a_fifo_is_refused_without_blocking() {
    let d = TempDir::new("fifo");
    let fifo = d.0.join("pipe.toml");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("run mkfifo");
    assert!(made.success());
    let path = d.write("top.toml", &top("\"pipe.toml\""));
    // On failure this would block forever in `open`; the check comes before it.
    let r = load(&path).unwrap_err();
    common::assert_report(
        &r,
        &format!("{}/top.toml:4:12", d.shown()),
        &format!(
            "cannot read included file `{}/pipe.toml`: it is not a regular file (a FIFO, socket or device); a spec file must be a regular file",
            d.shown()
        ),
    );
}

#[cfg(unix)]
#[test]
fn a_device_is_outside_the_spec_dir_and_not_a_regular_file() {
    let d = TempDir::new("devzero");
    let path = d.write("top.toml", &top("\"/dev/zero\""));
    let r = load(&path).unwrap_err();
    let msg = &r.diagnostics[0].message;
    assert!(
        msg.starts_with("cannot include `/dev/zero`: it is outside the spec's directory"),
        "{r}"
    );
    assert_eq!(
        r.first_location(),
        Some(format!("{}/top.toml:4:12", d.shown()))
    );
    // Allowed outside, it is still no regular file (and is not read to the end).
    let anywhere = vdyn_spec::LoadOptions {
        includes_outside_spec_dir: true,
        ..Default::default()
    };
    let r = vdyn_spec::load_with(&path, &anywhere).unwrap_err();
    assert_eq!(
        r.diagnostics[0].message,
        "cannot read included file `/dev/zero`: it is not a regular file (a FIFO, socket or device); a spec file must be a regular file",
        "{r}"
    );
}

#[test]
fn includes_stay_inside_the_spec_dir_unless_allowed() {
    let d = TempDir::new("outside");
    d.write(
        "shared.toml",
        "[[body]]\nname = \"car\"\nmass = \"m\"\ndofs = [\"z\"]\n",
    );
    let path = d.write("spec/top.toml", &top("\"../shared.toml\""));
    let r = load(&path).unwrap_err();
    let rendered = common::assert_report(
        &r,
        &format!("{}/spec/top.toml:4:12", d.shown()),
        &format!(
            "cannot include `{}/shared.toml`: it is outside the spec's directory `{}`",
            d.shown(),
            fs::canonicalize(d.0.join("spec")).unwrap().display()
        ),
    );
    assert!(
        rendered.contains("allow_includes_outside_spec_dir"),
        "{rendered}"
    );
    // A part in a subdirectory may include a sibling of its directory inside the tree.
    d.write(
        "spec/parts/a.toml",
        "[model]\ninclude = [\"../common/b.toml\"]\n",
    );
    d.write(
        "spec/common/b.toml",
        "[[body]]\nname = \"car\"\nmass = \"m\"\ndofs = [\"z\"]\n",
    );
    let inside = d.write("spec/inside.toml", &top("\"parts/a.toml\""));
    let spec = load(&inside).unwrap_or_else(|r| panic!("{r}"));
    assert_eq!(spec.bodies.len(), 1);
    // The option allows it.
    let anywhere = vdyn_spec::LoadOptions {
        includes_outside_spec_dir: true,
        ..Default::default()
    };
    let spec = vdyn_spec::load_with(&path, &anywhere).unwrap_or_else(|r| panic!("{r}"));
    assert_eq!(spec.bodies[0].name, "car");
}

#[cfg(unix)]
#[test]
fn a_symbolic_link_out_of_the_spec_dir_is_refused() {
    let d = TempDir::new("symlink");
    d.write("secret.toml", "[params]\n");
    d.write("spec/.keep", "");
    std::os::unix::fs::symlink(d.0.join("secret.toml"), d.0.join("spec/link.toml")).unwrap();
    let path = d.write("spec/top.toml", &top("\"link.toml\""));
    let r = load(&path).unwrap_err();
    assert!(
        r.diagnostics[0]
            .message
            .contains("is outside the spec's directory"),
        "{r}"
    );
}

#[test]
fn files_over_the_size_limit_are_refused_where_they_pass_it() {
    let d = TempDir::new("big");
    let limit = vdyn_spec::limits::MAX_FILE_BYTES as usize;
    let big = format!("{}\n{}", top(""), "# padding\n".repeat(limit / 10 + 1));
    let path = d.write("top.toml", &big);
    let r = load(&path).unwrap_err();
    let lines = limit / 10;
    let rendered = common::assert_report(
        &r,
        &format!("{}/top.toml:{}:{}", d.shown(), big[..limit].matches('\n').count() + 1, 1 + limit - big[..limit].rfind('\n').unwrap() - 1),
        &format!(
            "cannot read spec `{}/top.toml`: it is larger than 1024 KiB, the limit for one spec file",
            d.shown()
        ),
    );
    assert!(lines > 0 && rendered.contains("--> "), "{rendered}");
    d.write("part.toml", &"# padding\n".repeat(limit / 10 + 1));
    let inc = d.write("inc.toml", &top("\"part.toml\""));
    let r = load(&inc).unwrap_err();
    common::assert_report(
        &r,
        &format!("{}/inc.toml:4:12", d.shown()),
        &format!(
            "cannot read included file `{}/part.toml`: it is larger than 1024 KiB, the limit for one spec file",
            d.shown()
        ),
    );
}

#[test]
fn a_top_file_that_is_not_utf8_is_located_at_the_bad_byte() {
    let d = TempDir::new("utf8");
    let path = d.0.join("top.toml");
    let mut bytes = top("").into_bytes();
    bytes.extend_from_slice(b"x = \"\xff\"\n");
    fs::write(&path, bytes).unwrap();
    let r = load(&path).unwrap_err();
    common::assert_report(
        &r,
        &format!("{}/top.toml:8:6", d.shown()),
        &format!(
            "cannot read spec `{}/top.toml`: it is not UTF-8 text (invalid byte at line 8, column 6)",
            d.shown()
        ),
    );
}

#[test]
fn eighty_thousand_parameters_end_in_the_parameter_limit() {
    // 80 000 parameters in eight includes of 10 000 (each below the file limit): merged in
    // linear time, then refused at the first one past the limit.
    let d = TempDir::new("params");
    let mut includes = Vec::new();
    for f in 0..8 {
        let mut text = String::from("[params]\n");
        for i in 0..10_000 {
            text.push_str(&format!(
                "p{f}_{i} = {{ value = 1.0, unit = \"\", source = \"assumed\", note = \"n\" }}\n"
            ));
        }
        d.write(&format!("p{f}.toml"), &text);
        includes.push(format!("\"p{f}.toml\""));
    }
    let path = d.write("top.toml", &top(&includes.join(", ")));
    let r = load(&path).unwrap_err();
    assert_eq!(r.diagnostics.len(), 1, "{r}");
    common::assert_report(
        &r,
        &format!("{}/p1.toml:2:1", d.shown()),
        "more than 10000 parameters (the limit of vdyn-spec)",
    );
}

#[test]
fn more_than_the_file_limit_of_includes() {
    let d = TempDir::new("files");
    let n = vdyn_spec::limits::MAX_FILES;
    let includes: Vec<String> = (0..n).map(|i| format!("\"f{i}.toml\"")).collect();
    for i in 0..n {
        d.write(&format!("f{i}.toml"), "");
    }
    let path = d.write("top.toml", &top(&includes.join(", ")));
    let r = load(&path).unwrap_err();
    let msg = format!(
        "cannot include `{}/f{}.toml`: more than 64 files in one spec (the limit of vdyn-spec)",
        d.shown(),
        n - 1
    );
    assert!(r.diagnostics.iter().any(|x| x.message == msg), "{r}");
}
