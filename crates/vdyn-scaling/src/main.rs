//! The scaling benchmark: `cargo run --release -p vdyn-scaling [-- --axles 1,3,6,12]`.
//!
//! For each axle count it writes a spec of the air tractor semi-trailer with that many
//! semi-trailer axles (the shipped parts, the `trailer_axle` set extended, axles 1.31 m
//! apart, the levelling pressure recomputed for the spring count), then measures:
//! - the generated operations per `derivatives` call;
//! - the generation time (spec → Rust module, best of 3);
//! - the release compile time of the kernel crate (the module and a timing `main`, its
//!   dependencies built beforehand);
//! - ns per call, scalar and per lane of the widest SIMD lanes (median of 5 runs of the
//!   compiled timing `main`).
//!
//! It prints a Markdown table. Everything is built under `target/scaling/`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

fn main() -> ExitCode {
    let mut axles = vec![1usize, 3, 6, 12];
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--axles" => {
                let parsed: Option<Vec<usize>> = it
                    .next()
                    .map(|v| v.split(',').map(|s| s.trim().parse().ok()).collect())
                    .unwrap_or(None);
                match parsed {
                    Some(v) if !v.is_empty() && v.iter().all(|&n| (1..=40).contains(&n)) => {
                        axles = v
                    }
                    _ => {
                        eprintln!("error: --axles takes a list of counts from 1 to 40, e.g. --axles 1,3,6,12");
                        return ExitCode::from(2);
                    }
                }
            }
            "-h" | "--help" => {
                println!("usage: vdyn-scaling [--axles 1,3,6,12]\n\nGenerates, compiles and times semi-trailers of each axle count; prints a Markdown table.");
                return ExitCode::SUCCESS;
            }
            other => {
                eprintln!("error: unknown argument `{other}` (try --help)");
                return ExitCode::from(2);
            }
        }
    }
    match run(&axles) {
        Ok(table) => {
            print!("{table}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The workspace root (this crate lives in `crates/vdyn-scaling`).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn run(axles: &[usize]) -> Result<String, String> {
    let work = root().join("target/scaling");
    let specs = work.join("specs");
    std::fs::create_dir_all(specs.join("parts"))
        .map_err(|e| format!("{}: {e}", specs.display()))?;
    let parts = root().join("model-spec/specs/parts");
    for entry in std::fs::read_dir(&parts).map_err(|e| format!("{}: {e}", parts.display()))? {
        let p = entry.map_err(|e| e.to_string())?.path();
        if p.extension().is_some_and(|x| x == "toml") {
            let to = specs.join("parts").join(p.file_name().unwrap_or_default());
            std::fs::copy(&p, &to).map_err(|e| format!("{}: {e}", to.display()))?;
        }
    }
    let mut table = String::from(
        "| semi-trailer axles | coordinates | ops per call | generation (ms) | kernel compile (s) | ns per call | ns per lane call |\n| ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
    let project = work.join("kernel");
    let target = work.join("target");
    let mut warmed = false;
    for &n in axles {
        let spec = specs.join(format!("semi_{n}.toml"));
        std::fs::write(&spec, spec_text(n)).map_err(|e| format!("{}: {e}", spec.display()))?;
        let mut best = f64::INFINITY;
        let mut generated = None;
        for _ in 0..3 {
            let t = Instant::now();
            let g = vdyn_codegen::generate_file(&spec).map_err(|r| r.to_string())?;
            best = best.min(t.elapsed().as_secs_f64());
            generated = Some(g);
        }
        let Some(g) = generated else {
            return Err("no generation".into());
        };
        write_project(&project, &g.items_source())?;
        if !warmed {
            // The dependencies once, so that the timed builds compile the kernel crate only.
            cargo_build(&project, &target)?;
            warmed = true;
            std::fs::write(project.join("src/kernel.rs"), g.items_source())
                .map_err(|e| e.to_string())?;
        }
        touch(&project.join("src/main.rs"))?;
        let t = Instant::now();
        cargo_build(&project, &target)?;
        let compile = t.elapsed().as_secs_f64();
        let bin = target.join("release/vdyn-scaling-kernel");
        let mut scalar = Vec::new();
        let mut lane = Vec::new();
        for _ in 0..5 {
            let out = Command::new(&bin)
                .output()
                .map_err(|e| format!("{}: {e}", bin.display()))?;
            let text = String::from_utf8_lossy(&out.stdout);
            let nums: Vec<f64> = text
                .split_whitespace()
                .filter_map(|w| w.parse().ok())
                .collect();
            if nums.len() != 2 {
                return Err(format!("unexpected timing output: {text}"));
            }
            scalar.push(nums[0]);
            lane.push(nums[1]);
        }
        let _ = writeln!(
            table,
            "| {n} | {} | {} | {:.0} | {:.1} | {:.0} | {:.0} |",
            g.stats.coordinates,
            g.stats.derivatives_kernel_ops,
            best * 1e3,
            compile,
            median(&mut scalar),
            median(&mut lane)
        );
    }
    Ok(table)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn touch(p: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
    std::fs::write(p, text).map_err(|e| format!("{}: {e}", p.display()))
}

fn cargo_build(project: &Path, target: &Path) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .args(["build", "--release", "--quiet", "--manifest-path"])
        .arg(project.join("Cargo.toml"))
        .env("CARGO_TARGET_DIR", target)
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("building {} failed", project.display()))
    }
}

/// A crate holding the kernel module and a `main` that prints ns per call, scalar and per
/// lane.
fn write_project(dir: &Path, kernel: &str) -> Result<(), String> {
    let src = dir.join("src");
    std::fs::create_dir_all(&src).map_err(|e| format!("{}: {e}", src.display()))?;
    let root = root();
    let manifest = format!(
        "[package]\nname = \"vdyn-scaling-kernel\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n[dependencies]\nvdyn-model = {{ path = \"{}\" }}\nvdyn-lanes = {{ path = \"{}\" }}\n\n[profile.release]\ndebug = 0\n\n[workspace]\n",
        root.join("crates/vdyn-model").display(),
        root.join("crates/vdyn-lanes").display()
    );
    let write = |p: PathBuf, text: &str| {
        std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))
    };
    write(dir.join("Cargo.toml"), &manifest)?;
    write(src.join("kernel.rs"), kernel)?;
    write(src.join("main.rs"), MAIN)
}

/// The timing program: best of 5 batches of calls, scalar and in lanes.
const MAIN: &str = r#"#[allow(non_snake_case, unused_variables, unused_parens, clippy::all)]
mod kernel { include!("kernel.rs"); }
use std::time::Instant;
use vdyn_lanes::timing::lane_call;
use vdyn_model::abi::value_words;
use vdyn_model::{Isa, LaneModel, Model};
type M = kernel::Kernel;
fn main() {
    let p = kernel::Params::new();
    let x = p.equilibrium();
    let u = [1e-3; kernel::N_INPUT];
    let mut dx = x;
    let n = 200_000u64;
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t = Instant::now();
        for _ in 0..n {
            M::derivatives(0.0, std::hint::black_box(&x), &u, &p, &mut dx);
            std::hint::black_box(&mut dx);
        }
        best = best.min(t.elapsed().as_secs_f64() / n as f64);
    }
    let lane = (0..5)
        .map(|_| lane_call(M::abi(), Isa::best(), value_words::<M>(&p), &x, n / 4))
        .fold(f64::INFINITY, f64::min);
    println!("{} {}", best * 1e9, lane * 1e9);
}
"#;

/// The spec of an air tractor semi-trailer with `n` semi-trailer axles (numbered from 4),
/// 1.31 m apart from the 4th on.
fn spec_text(n: usize) -> String {
    let rows: Vec<String> = (4..4 + n)
        .map(|i| format!("{{ i = \"{i}\", x = \"l{i}\", offset = \"l1 + lk1 + lk2 + l{i}\" }}"))
        .collect();
    let mut params = String::new();
    for i in 7..4 + n {
        let _ = writeln!(
            params,
            "l{i} = {{ expr = \"l4 + {}*(l5 - l4)\", unit = \"m\", note = \"axle {i}, at the 4th to 5th axle spacing\" }}",
            i - 4
        );
    }
    let mean: Vec<String> = (4..4 + n).map(|i| format!("l{i}")).collect();
    let _ = writeln!(
        params,
        "p0 = {{ expr = \"pa + m2*g*lk2/(lk2 + ({})/{n})/({}*Ae)\", unit = \"Pa\", note = \"levelling: {} equal springs carry the static load on the axle group\" }}",
        mean.join(" + "),
        2 * n,
        2 * n
    );
    let _ = writeln!(
        params,
        "m_attached = {{ value = 0.0, unit = \"kg\", source = \"assumed\", note = \"no suspension part is a body\" }}"
    );
    format!(
        "[model]\nname = \"semi_{n}\"\ndoc = \"Scaling benchmark: the air tractor semi-trailer with {n} semi-trailer axles.\"\ngravity = \"g\"\ninclude = [\"parts/tractor.toml\", \"parts/trailer.toml\"]\n\n[sets]\ntrailer_axle = [{}]\n\n[[use]]\npart = \"parts/air_springs.toml\"\nsets = {{ axle = \"trailer_axle\" }}\n\n[params]\n{params}",
        rows.join(", ")
    )
}
