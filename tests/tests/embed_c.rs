//! The C backend against the Rust kernel, for every shipped spec: the generated C, compiled
//! with `cc -O2 -ffp-contract=off`, gives the Rust scalar kernel's derivatives, outputs
//! (separate and fused), energy, mass matrix and static equilibrium bit for bit, on random
//! states and inputs (tires in and out of contact) and after parameter changes; its error
//! codes carry the Rust messages.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vdyn_model::{Model, ParamError, Vector};
use vdyn_tests::embed::{build_program, hex, unhex, workspace};

/// Random states and inputs per model.
const SAMPLES: usize = 1500;

/// A running harness over one model's C kernel.
struct Harness {
    child: Child,
    input: ChildStdin,
    output: BufReader<ChildStdout>,
}

impl Harness {
    fn build(spec: &Path, dir: &Path) -> (Harness, String) {
        let d = vdyn_codegen::export::describe(spec).unwrap_or_else(|e| panic!("{e}"));
        let files = vdyn_codegen::export::write_c(&d, dir).unwrap_or_else(|e| panic!("{e}"));
        let name = vdyn_codegen::backend::c::Names::new(&d.layout);
        let exe = dir.join(format!("{}_harness", name.lower));
        let harness = workspace().join("tests/c/kernel_harness.c");
        build_program(
            &exe,
            &[harness, files[1].clone()],
            &[
                format!("-I{}", dir.display()),
                format!("-DMODEL={}", name.lower),
                format!("-DPREFIX={}", name.upper),
                format!("-DHEADER=\"{}.h\"", name.lower),
            ],
        );
        let mut child = Command::new(&exe)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot run {}: {e}", exe.display()));
        let input = child.stdin.take().expect("piped");
        let output = BufReader::new(child.stdout.take().expect("piped"));
        let mut h = Harness {
            child,
            input,
            output,
        };
        let first = h.line();
        (h, first)
    }

    fn line(&mut self) -> String {
        let mut s = String::new();
        self.output.read_line(&mut s).expect("harness output");
        s.trim_end().to_string()
    }

    fn ask(&mut self, q: &str) -> String {
        writeln!(self.input, "{q}").expect("harness input");
        self.input.flush().expect("harness input");
        self.line()
    }
}

impl Drop for Harness {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// `code bits…` from the harness as the code and the values.
fn parse(line: &str) -> (i64, Vec<f64>) {
    let mut it = line.split_whitespace();
    let code = it.next().and_then(|c| c.parse().ok()).unwrap_or(-1);
    (code, it.map(unhex).collect())
}

fn bits_equal(what: &str, rust: &[f64], c: &[f64]) {
    assert_eq!(rust.len(), c.len(), "{what}: lengths");
    for (k, (a, b)) in rust.iter().zip(c).enumerate() {
        assert!(
            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
            "{what}[{k}]: Rust {a:e} ({}), C {b:e} ({})",
            hex(*a),
            hex(*b)
        );
    }
}

/// The Rust kernel's answer to an `S` line.
fn rust_sample<M: Model>(t: f64, x: &M::State, u: &M::Input, p: &M::Params) -> Vec<f64> {
    let mut out = Vec::new();
    let (mut dx, mut y) = (M::State::zeros(), M::Output::zeros());
    M::derivatives(t, x, u, p, &mut dx);
    out.extend_from_slice(dx.as_ref());
    M::outputs(t, x, u, p, &mut y);
    out.extend_from_slice(y.as_ref());
    M::derivatives_outputs(t, x, u, p, &mut dx, &mut y);
    out.extend_from_slice(dx.as_ref());
    out.extend_from_slice(y.as_ref());
    out.push(M::energy(x, u, p));
    let mut mass = vec![0.0; M::N_COORD * M::N_COORD];
    M::mass_matrix(x, p, &mut mass);
    out.extend(mass);
    out
}

/// Compare `n` random states and inputs around the equilibrium of `p`.
fn compare_samples<M: Model>(h: &mut Harness, p: &M::Params, rng: &mut ChaCha8Rng, n: usize) {
    let eq = M::equilibrium(p);
    let units = M::coordinate_units();
    for i in 0..n {
        // Half small motions, half large ones (tires lifting off, stops hit).
        let scale = if i % 2 == 0 { 0.01 } else { 0.15 };
        let mut x = eq;
        for (k, v) in x.as_mut().iter_mut().enumerate() {
            let angle = units.get(k % M::N_COORD) == Some(&"rad");
            let s =
                if angle { scale / 5.0 } else { scale } * if k < M::N_COORD { 1.0 } else { 10.0 };
            *v += rng.gen_range(-s..s);
        }
        let mut u = M::Input::zeros();
        for (k, v) in u.as_mut().iter_mut().enumerate() {
            let s = if k < M::N_ROAD { scale } else { 10.0 * scale };
            *v = rng.gen_range(-s..s);
        }
        let t = rng.gen_range(0.0..100.0);
        let mut q = format!("S {}", hex(t));
        for v in x.as_ref().iter().chain(u.as_ref()) {
            q.push(' ');
            q.push_str(&hex(*v));
        }
        let c: Vec<f64> = h.ask(&q).split_whitespace().map(unhex).collect();
        bits_equal(
            &format!("{} sample {i}", M::NAME),
            &rust_sample::<M>(t, &x, &u, p),
            &c,
        );
    }
}

fn check_model<M: Model>(spec: &Path, dir: &Path) -> usize {
    let (mut h, first) = Harness::build(spec, dir);
    let mut p = M::default_params();
    let (code, eq) = parse(&first);
    assert_eq!(code, 0, "{}: params_init", M::NAME);
    bits_equal(
        &format!("{} equilibrium", M::NAME),
        M::equilibrium(&p).as_ref(),
        &eq,
    );
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    compare_samples::<M>(&mut h, &p, &mut rng, SAMPLES);

    // Every settable parameter 5 % up: the same equilibrium, or both refuse.
    let mut changed = 0;
    for (i, info) in M::param_info().iter().enumerate() {
        if info.derived {
            continue;
        }
        let Some(v) = M::get_param(&p, info.name) else {
            panic!("{}: no value for {}", M::NAME, info.name)
        };
        let new = if v == 0.0 { 0.01 } else { v * 1.05 };
        let rust = M::set_param(&mut p, info.name, new);
        let (code, eq) = parse(&h.ask(&format!("P {i} {}", hex(new))));
        assert_eq!(
            rust.is_ok(),
            code == 0,
            "{} {}: Rust {rust:?}, C code {code}",
            M::NAME,
            info.name
        );
        bits_equal(
            &format!("{} after {} = {new}", M::NAME, info.name),
            M::equilibrium(&p).as_ref(),
            &eq,
        );
        changed += usize::from(rust.is_ok());
    }
    compare_samples::<M>(&mut h, &p, &mut rng, 100);

    // A broken bound: the same message, the old values kept on both sides.
    let (i, mass) = M::param_info()
        .iter()
        .enumerate()
        .find(|(_, p)| p.unit == "kg" && !p.derived)
        .unwrap_or_else(|| panic!("{} has no settable mass", M::NAME));
    let before = M::equilibrium(&p);
    let Err(ParamError::Invalid(why)) = M::set_param(&mut p, mass.name, -1.0) else {
        panic!("{}: a negative {} was accepted", M::NAME, mass.name)
    };
    let (code, eq) = parse(&h.ask(&format!("P {i} {}", hex(-1.0))));
    assert!(code >= 16, "{}: code {code}", M::NAME);
    bits_equal(&format!("{} kept", M::NAME), before.as_ref(), &eq);
    assert_eq!(h.ask(&format!("M {code}")), why);
    // A positive mass far below any vehicle part (1e-300 kg: its divisions poison every
    // number) is refused the same way by both, as below a gram.
    let Err(ParamError::Invalid(tiny)) = M::set_param(&mut p, mass.name, 1e-300) else {
        panic!("{}: {} = 1e-300 kg was accepted", M::NAME, mass.name)
    };
    assert!(tiny.ends_with("must be at least 1 g (0.001 kg)"), "{tiny}");
    let (code, eq) = parse(&h.ask(&format!("P {i} {}", hex(1e-300))));
    assert!(code >= 16, "{}: 1e-300 kg: C code {code}", M::NAME);
    bits_equal(&format!("{} kept", M::NAME), before.as_ref(), &eq);
    assert_eq!(h.ask(&format!("M {code}")), tiny);
    // A levelling valve pushed beyond the springs' stroke (`p0` of 2 bar for the full
    // load: `air_level` outside its range): the same refusal and message.
    if let Some(i) = M::param_info().iter().position(|p| p.name == "p0") {
        if let Err(ParamError::Invalid(why)) = M::set_param(&mut p, "p0", 2.0e5) {
            let (code, eq) = parse(&h.ask(&format!("P {i} {}", hex(2.0e5))));
            assert!(code >= 16, "{}: p0 = 2e5: C code {code}", M::NAME);
            bits_equal(&format!("{} kept", M::NAME), before.as_ref(), &eq);
            assert_eq!(h.ask(&format!("M {code}")), why);
        } else if M::NAME == "tractor_semitrailer_air" {
            panic!("{}: p0 = 2e5 Pa was accepted", M::NAME);
        }
    }
    assert_eq!(h.ask("M 1"), ParamError::Unknown.to_string());
    let (code, _) = parse(&h.ask(&format!("P 99999 {}", hex(1.0))));
    assert_eq!(code, 1, "unknown index");
    // Null pointers and a NaN road input: error codes (E_BAD_ARGUMENT = 7,
    // E_INPUT_NOT_FINITE = 8), never a dereference or a wheel read as lifted off.
    assert_eq!(h.ask("G"), "7 7 7 7 7 8 8 8 1 0", "{}", M::NAME);
    assert_eq!(
        h.ask("M 8"),
        "a road input is not finite (a broken signal, not a wheel in the air)"
    );
    changed
}

#[test]
fn c_kernels_agree_with_rust_bit_for_bit() {
    let specs = workspace().join("model-spec/specs");
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("embed_c");
    let mut models = 0;
    for name in vdyn_kernels::MODEL_NAMES {
        let spec = specs.join(format!("{name}.toml"));
        let dir = root.join(name);
        let changed = vdyn_kernels::with_model!(name, |M| check_model::<M>(&spec, &dir))
            .unwrap_or_else(|| panic!("{name} is not compiled in"));
        eprintln!("{name}: {SAMPLES} + 100 samples and {changed} parameter changes bit-identical");
        models += 1;
    }
    assert_eq!(
        models,
        std::fs::read_dir(&specs)
            .unwrap()
            .filter(|e| e
                .as_ref()
                .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "toml")))
            .count()
    );
}
