//! The assembler's stages on one feature each (`tests/fixtures/`: a tyre with lift-off, an
//! air column, a walking beam, an equalizer): every resolved pose and point height, every
//! element's deflection, rate, force and virtual-work terms, the generalized forces, the
//! mass matrix and the right-hand sides, as formulas a reviewer reads
//! (`tests/snapshots/stages__*.snap`; `cargo insta review` or `INSTA_UPDATE=always`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use vdyn_codegen::assemble::{assemble_stages, Stages};
use vdyn_codegen::ir::{Id, Leaf};
use vdyn_codegen::kernel::text::formula;
use vdyn_spec::Spec;

/// The fixtures, by file stem.
const FIXTURES: [&str; 4] = ["tyre", "air_column", "beam", "equalizer"];

/// The spec file of a fixture.
fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(format!("{name}.toml"))
}

/// The stages of a fixture as text.
fn stages(name: &str) -> String {
    let spec = vdyn_spec::load(&fixture(name)).unwrap_or_else(|r| panic!("{r}"));
    let st = assemble_stages(&spec).unwrap_or_else(|d| panic!("{d:?}"));
    report(&spec, &st)
}

fn report(spec: &Spec, st: &Stages) -> String {
    let sys = &st.system;
    let g = &sys.graph;
    let coord = |k: u32| sys.coords[k as usize].name.clone();
    let leaf = |l: Leaf| match l {
        Leaf::Time => "t".to_string(),
        Leaf::Param(i) => spec.params[i as usize].name.clone(),
        Leaf::Coord(k) => coord(k),
        Leaf::Vel(k) => format!("rate({})", coord(k)),
        Leaf::Acc(k) => format!("accel({})", coord(k)),
        Leaf::Road(r) => spec.roads[r as usize].name.clone(),
        Leaf::RoadRate(r) => format!("rate({})", spec.roads[r as usize].name),
        Leaf::Ride(j) => format!("ride({})", sys.ride[j as usize].0),
        Leaf::Level(k) => format!("level({k})"),
    };
    let f = |id: Id| formula(g, id, &leaf);
    let mut s = String::new();
    let _ = writeln!(s, "coordinates:");
    for c in &sys.coords {
        let _ = writeln!(s, "  {} [{}]", c.name, c.unit);
    }
    let _ = writeln!(s, "\nkinematics (zero poses left out):");
    for (name, id) in &st.kinematics {
        if g.as_const(*id) != Some(0.0) {
            let _ = writeln!(s, "  {name} = {}", f(*id));
        }
    }
    let _ = writeln!(s, "\nelements:");
    for e in &st.elements {
        let _ = writeln!(s, "  {}", e.name);
        let _ = writeln!(s, "    deflection = {}", f(e.deflection));
        let _ = writeln!(s, "    rate = {}", f(e.rate));
        let _ = writeln!(s, "    force = {}", f(e.force));
        for (gap, force) in &e.work {
            let _ = writeln!(s, "    work: {} on gap {}", f(*force), f(*gap));
        }
    }
    let n = sys.coords.len();
    let _ = writeln!(s, "\ngeneralized forces Q:");
    for (k, q) in st.forces.iter().enumerate() {
        let _ = writeln!(s, "  Q[{}] = {}", coord(k as u32), f(*q));
    }
    let _ = writeln!(s, "\nmass matrix (non-zero entries):");
    for k in 0..n {
        for l in 0..n {
            let m = sys.mass[k * n + l];
            if g.as_const(m) != Some(0.0) {
                let _ = writeln!(
                    s,
                    "  M[{}, {}] = {}",
                    coord(k as u32),
                    coord(l as u32),
                    f(m)
                );
            }
        }
    }
    let _ = writeln!(s, "\nright-hand sides Q - convective:");
    for (k, r) in sys.rhs.iter().enumerate() {
        let _ = writeln!(s, "  [{}] = {}", coord(k as u32), f(*r));
    }
    let _ = writeln!(s, "\nstatic residual:");
    for r in &sys.static_residual {
        let _ = writeln!(s, "  {}", f(*r));
    }
    s
}

#[test]
fn a_tyre_with_lift_off() {
    insta::assert_snapshot!(stages("tyre"));
}

#[test]
fn an_air_column() {
    insta::assert_snapshot!(stages("air_column"));
}

#[test]
fn a_walking_beam() {
    insta::assert_snapshot!(stages("beam"));
}

#[test]
fn an_equalizer() {
    insta::assert_snapshot!(stages("equalizer"));
}

/// The fixtures are whole vehicles: each passes the build-time checks (statics, inertia,
/// contact) and describes a kernel.
#[test]
fn every_fixture_generates() {
    for name in FIXTURES {
        vdyn_codegen::describe_file(&fixture(name)).unwrap_or_else(|r| panic!("{name}: {r}"));
    }
}
