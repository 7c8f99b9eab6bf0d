//! Properties every force law must have, checked for each law of `vdyn_spec::Law::ALL` from
//! its schema alone (a new law is checked without writing a test):
//! - with every damping argument zero, the generalized force of each coordinate the law moves
//!   (its deflection, its internal coordinate) is the derivative of its potential;
//! - at zero rates the static form gives the dynamic forces wherever the static form is meant
//!   to hold (a contact pressed, within the travel of the stops);
//! - the force is continuous at the stops.

use std::collections::HashMap;

use vdyn_codegen::calculus::partial;
use vdyn_codegen::eval::eval;
use vdyn_codegen::ir::{Graph, Id, Leaf};
use vdyn_codegen::laws::{build, needs_ride, LawInput, LawOutput, Mode};
use vdyn_spec::laws::Bound;
use vdyn_spec::Law;

/// The leaves a law is built on: deflection (coordinate 0), internal coordinate (1), their
/// rates, the ride deflection, one parameter per argument.
struct Setup {
    g: Graph,
    args: Vec<Option<Id>>,
    delta: Id,
    rate: Id,
    internal: Option<(Id, Id)>,
    ride: Option<Id>,
}

fn setup(law: Law) -> Setup {
    let mut g = Graph::new();
    let schema = law.schema();
    let args: Vec<Option<Id>> = (0..schema.args.len())
        .map(|i| Some(g.leaf(Leaf::Param(i as u32))))
        .collect();
    let delta = g.leaf(Leaf::Coord(0));
    let rate = g.leaf(Leaf::Vel(0));
    let internal = schema
        .internal
        .then(|| (g.leaf(Leaf::Coord(1)), g.leaf(Leaf::Vel(1))));
    let ride = needs_ride(law, &args).then(|| g.leaf(Leaf::Ride(0)));
    Setup {
        g,
        args,
        delta,
        rate,
        internal,
        ride,
    }
}

impl Setup {
    fn build(&mut self, law: Law, mode: Mode, rate: Id) -> LawOutput {
        let input = LawInput {
            args: &self.args,
            delta: self.delta,
            rate,
            internal: self.internal,
            ride: self.ride,
        };
        build(&mut self.g, law, &input, mode)
    }

    /// The generalized forces `Σ f·∂gap/∂q` on the deflection and the internal coordinate.
    fn forces(&mut self, out: &LawOutput) -> Vec<Id> {
        let coords = 1 + usize::from(self.internal.is_some());
        (0..coords)
            .map(|k| {
                let mut sum = self.g.constant(0.0);
                for &(gap, f) in &out.work {
                    let d = partial(&mut self.g, gap, Leaf::Coord(k as u32)).unwrap();
                    let t = self.g.mul(f, d);
                    sum = self.g.add(sum, t);
                }
                sum
            })
            .collect()
    }
}

/// Argument values: damping zero when asked, else a value of the argument's order (its
/// index spreads them), travels a few centimetres, exponents above 1.
fn values(law: Law, damping: bool) -> Vec<f64> {
    law.schema()
        .args
        .iter()
        .enumerate()
        .map(|(i, a)| {
            if a.damping && !damping {
                return 0.0;
            }
            let stops = law.schema().stops;
            let is_travel =
                stops.is_some_and(|s| [s.compression.index, s.rebound.index].contains(&i));
            match (is_travel, a.bound) {
                (true, _) => 0.03 + 0.01 * i as f64,
                (false, Some(Bound::Exponent)) => 1.5,
                _ => 1000.0 * (1.0 + 0.37 * i as f64),
            }
        })
        .collect()
}

/// The leaf values at a state: deflection `d`, internal `w`, rates `r`, ride `ride`.
fn at(vals: &[f64], d: f64, w: f64, r: f64, ride: f64) -> impl Fn(Leaf) -> f64 + '_ {
    move |l| match l {
        Leaf::Param(i) => vals[i as usize],
        Leaf::Coord(0) => d,
        Leaf::Coord(_) => w,
        Leaf::Vel(0) => r,
        Leaf::Vel(_) => -0.5 * r,
        Leaf::Ride(_) => ride,
        _ => f64::NAN,
    }
}

/// Deflections around a ride position that cross every stop and the contact.
fn deflections(law: Law, vals: &[f64]) -> (f64, Vec<f64>) {
    let ride = 0.02;
    let mut ds: Vec<f64> = (-12..=12)
        .map(|k| ride + 0.011 * k as f64 + 0.0007)
        .collect();
    if let Some(s) = law.schema().stops {
        let (c, r) = (vals[s.compression.index], vals[s.rebound.index]);
        ds.extend([ride + c + 0.004, ride - r - 0.004]);
    }
    (ride, ds)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn without_damping_each_force_is_the_derivative_of_the_potential() {
    for &law in Law::ALL {
        let mut s = setup(law);
        let out = s.build(law, Mode::Dynamic, s.rate);
        let forces = s.forces(&out);
        let coords = forces.len();
        let grads: Vec<Id> = (0..coords)
            .map(|k| partial(&mut s.g, out.potential, Leaf::Coord(k as u32)).unwrap())
            .collect();
        let vals = values(law, false);
        let (ride, ds) = deflections(law, &vals);
        for &d in &ds {
            for (w, r) in [(0.0, 0.0), (0.004, 0.3), (-0.006, -0.7)] {
                let leaf = at(&vals, d, w, r, ride);
                for k in 0..coords {
                    let (f, dv) = (eval(&s.g, forces[k], &leaf), eval(&s.g, grads[k], &leaf));
                    assert!(
                        close(f, dv),
                        "{}: at δ = {d}, w = {w}, rate {r}: force {f} on coordinate {k}, dV/dq {dv}",
                        law.name()
                    );
                }
            }
        }
    }
}

#[test]
fn at_zero_rate_the_static_form_is_the_dynamic_one_where_it_holds() {
    for &law in Law::ALL {
        let mut s = setup(law);
        let zero = s.g.constant(0.0);
        let dynamic = s.build(law, Mode::Dynamic, zero);
        let fixed = s.build(law, Mode::Static, zero);
        let (fd, fs) = (s.forces(&dynamic), s.forces(&fixed));
        let vals = values(law, true);
        let (ride, ds) = deflections(law, &vals);
        let schema = law.schema();
        let holds = |d: f64| {
            let pressed = !schema.contact || d > 0.0;
            let within = schema.stops.is_none_or(|st| {
                let e = d - ride;
                e < vals[st.compression.index] && -e < vals[st.rebound.index]
            });
            pressed && within
        };
        let mut checked = 0;
        for &d in ds.iter().filter(|&&d| holds(d)) {
            for w in [0.0, 0.004] {
                // Zero rates: the deflection's is the constant 0, an internal one's leaf 0.
                let leaf = at(&vals, d, w, 0.0, ride);
                for (a, b) in fd.iter().zip(&fs) {
                    let (x, y) = (eval(&s.g, *a, &leaf), eval(&s.g, *b, &leaf));
                    assert!(
                        close(x, y),
                        "{}: at δ = {d}: dynamic {x}, static {y}",
                        law.name()
                    );
                }
                checked += 1;
            }
        }
        assert!(
            checked > 10,
            "{}: only {checked} states checked",
            law.name()
        );
    }
}

#[test]
fn the_force_is_continuous_at_the_stops() {
    for &law in Law::ALL {
        let Some(stops) = law.schema().stops else {
            continue;
        };
        let mut s = setup(law);
        let out = s.build(law, Mode::Dynamic, s.rate);
        let vals = values(law, true);
        let ride = 0.02;
        let (c, r) = (vals[stops.compression.index], vals[stops.rebound.index]);
        for edge in [ride + c, ride - r] {
            let jump = |eps: f64| {
                let f = |d: f64| eval(&s.g, out.force, &at(&vals, d, 0.0, 0.0, ride));
                (f(edge + eps) - f(edge - eps)).abs()
            };
            // A continuous force changes in proportion to the step across the edge; a jump
            // would stay as the step shrinks.
            let (wide, narrow) = (jump(1e-4), jump(1e-7));
            assert!(
                narrow <= wide * 2e-3,
                "{}: force changes by {narrow} across ±1e-7 at {edge} (by {wide} across ±1e-4)",
                law.name()
            );
        }
    }
}

#[test]
fn every_law_has_sample_values_in_its_bounds() {
    let mut seen = HashMap::new();
    for &law in Law::ALL {
        for (a, v) in law.schema().args.iter().zip(values(law, true)) {
            let ok = a.bound.is_none_or(|b| b.holds(v));
            assert!(ok, "{}.{} = {v}", law.name(), a.key);
        }
        seen.insert(law, ());
    }
    assert_eq!(seen.len(), Law::ALL.len());
}
