//! A JIT kernel gives the compiled kernel's numbers, bit for bit: for every shipped spec, the
//! parameter programs (defaults, and random changes of three parameters), the scalar entry
//! points (derivatives, outputs, both, mass matrix, energy, road offsets) and the lane entry
//! points of every instruction set both tables have, on random states, inputs and parameter
//! sets. Both sides run the same operations in the same order, with the same elementary
//! functions (libm for the scalar kernel, vdyn's own for lanes) and the same fusing.

use std::path::{Path, PathBuf};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vdyn_lanes::eval::{evaluate, Point};
use vdyn_model::{Isa, ModelAbi, ParamSet};

fn spec(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../model-spec/specs")
        .join(format!("{name}.toml"))
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// `n` parameter sets of `m`, each with three settable parameters scaled by up to ±5 %, drawn
/// the same way for both models.
fn param_sets(m: &'static ModelAbi, n: usize, seed: u64) -> Vec<ParamSet> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let settable: Vec<_> = m.params.iter().filter(|p| !p.derived).collect();
    let mut out = Vec::new();
    while out.len() < n {
        let Ok(mut p) = ParamSet::new(m) else {
            panic!("{}: defaults refused", m.name);
        };
        let ok = (0..3).all(|_| {
            let info = settable[rng.gen_range(0..settable.len())];
            let v = p.get(info.name).unwrap_or(0.0);
            p.set(info.name, v * rng.gen_range(0.95..1.05)).is_ok()
        });
        if ok {
            out.push(p);
        }
    }
    out
}

/// Random states near each set's equilibrium and random road inputs.
fn points(m: &ModelAbi, sets: &[ParamSet], seed: u64) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    sets.iter()
        .map(|p| {
            let mut x = p.equilibrium().to_vec();
            for (k, c) in x.iter_mut().enumerate() {
                *c += if k < m.n_coord { 0.01 } else { 0.2 } * rng.gen_range(-1.0..1.0);
            }
            let u = (0..m.n_input())
                .map(|k| if k < m.n_road { 0.02 } else { 0.3 } * rng.gen_range(-1.0..1.0))
                .collect();
            (x, u)
        })
        .collect()
}

fn same_model(name: &str, compiled: &'static ModelAbi) {
    let jit = vdyn_jit::compile_file(&spec(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(jit.name, compiled.name);
    assert_eq!(jit.content_hash, compiled.content_hash, "{name}");
    assert_eq!(
        (
            jit.n_coord,
            jit.n_state,
            jit.n_road,
            jit.n_output,
            jit.n_values,
            jit.ops
        ),
        (
            compiled.n_coord,
            compiled.n_state,
            compiled.n_road,
            compiled.n_output,
            compiled.n_values,
            compiled.ops
        ),
        "{name}: sizes"
    );
    assert_eq!(jit.coordinates, compiled.coordinates);
    assert_eq!(jit.outputs, compiled.outputs);
    assert_eq!(jit.axles, compiled.axles);
    assert_eq!(jit.stops, compiled.stops);
    assert_eq!(jit.params.len(), compiled.params.len());
    // Parameter programs: the same random changes give the same values and equilibria.
    let (a, b) = (param_sets(jit, 16, 3), param_sets(compiled, 16, 3));
    for (p, q) in a.iter().zip(&b) {
        assert_eq!(bits(p.values()), bits(q.values()), "{name}: values");
        assert_eq!(
            bits(p.equilibrium()),
            bits(q.equilibrium()),
            "{name}: statics"
        );
        assert_eq!(p.statics_iterations(), q.statics_iterations());
    }
    // A refused value is refused by both, with the same reason.
    let first = jit.params.iter().find(|p| !p.derived).map(|p| p.name);
    if let Some(n) = first {
        let (mut p, mut q) = (a[0].clone(), b[0].clone());
        assert_eq!(p.set(n, -1e300), q.set(n, -1e300), "{name}: refusing {n}");
    }
    // Scalar entry points.
    let pts = points(jit, &a, 11);
    for ((x, u), p) in pts.iter().zip(&a) {
        let v = p.values();
        let run = |m: &ModelAbi| {
            let (mut dx, mut y) = (vec![0.0; m.n_state], vec![0.0; m.n_output]);
            let (mut dx2, mut y2) = (vec![0.0; m.n_state], vec![0.0; m.n_output]);
            m.derivatives(0.25, x, u, v, &mut dx).unwrap();
            m.outputs(0.25, x, u, v, &mut y).unwrap();
            m.derivatives_outputs(0.25, x, u, v, &mut dx2, &mut y2)
                .unwrap();
            let mut mass = vec![0.0; m.n_coord * m.n_coord];
            m.mass_matrix(x, v, &mut mass).unwrap();
            let mut off = vec![0.0; m.n_road];
            m.road_offsets(v, &mut off).unwrap();
            let e = m.energy(x, u, v).unwrap();
            let mut gaps = vec![0.0; 2 * m.stops.len()];
            m.stop_gaps(x, v, &mut gaps).unwrap();
            [dx, y, dx2, y2, mass, off, vec![e], gaps]
        };
        let (j, c) = (run(jit), run(compiled));
        for (k, (a, b)) in j.iter().zip(&c).enumerate() {
            assert_eq!(bits(a), bits(b), "{name}: scalar entry point {k}");
        }
    }
    // Lane entry points of every instruction set both have.
    let lane_points: Vec<Point<'_>> = pts
        .iter()
        .zip(&a)
        .map(|((x, u), p)| Point {
            values: p.values(),
            x,
            u,
        })
        .collect();
    for isa in Isa::ALL.into_iter().filter(|i| i.available()) {
        if jit.lanes(isa).is_none() || compiled.lanes(isa).is_none() {
            continue;
        }
        let j = evaluate(jit, isa, 0.5, &lane_points).unwrap_or_else(|e| panic!("{e}"));
        let c = evaluate(compiled, isa, 0.5, &lane_points).unwrap_or_else(|e| panic!("{e}"));
        for (i, (a, b)) in j.iter().zip(&c).enumerate() {
            assert_eq!(bits(a), bits(b), "{name} on {}: point {i}", isa.name());
        }
    }
}

#[test]
fn every_shipped_spec_gives_the_compiled_kernels_bits() {
    for m in vdyn_kernels::MODELS {
        same_model(m.name, m);
    }
}
