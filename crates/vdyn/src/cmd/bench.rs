//! `vdyn bench`: measured (never asserted) cost of the kernels, each figure the median of
//! `--repeats` runs with their spread (smallest and largest):
//! - ns per scalar `derivatives` call, and per lane of a call in the widest SIMD lanes;
//! - RK4 steps per second of the bare scalar model (zero input);
//! - steps per second of the study's inner loop (ISO road C at 60 km/h, fade-in off,
//!   outputs and DLC statistics every step), scalar and batched in lanes (one scenario per
//!   lane, different road seeds), and the simulated seconds per wall second per core.

use std::hint::black_box;
use std::time::Instant;

use vdyn_integrate::Rk4;
use vdyn_lanes::timing::lane_call;
use vdyn_lanes::Isa;
use vdyn_model::{ModelAbi, ParamSet};
use vdyn_sim::{build_params, sig, AxleMeter, Num, Record};
use vdyn_study::{budget, Catalog, ScenarioKey, StudyConfig};

use crate::cli::BenchArgs;
use crate::error::CliError;
use crate::settings::max_hours_s;

/// A median with its spread.
#[derive(Clone, Copy, Debug)]
struct Spread {
    median: f64,
    min: f64,
    max: f64,
}

impl Spread {
    fn of(mut v: Vec<f64>) -> Spread {
        v.sort_by(f64::total_cmp);
        Spread {
            median: v[v.len() / 2],
            min: v[0],
            max: v[v.len() - 1],
        }
    }

    fn json(&self) -> serde_json::Value {
        serde_json::json!({"median": self.median, "min": self.min, "max": self.max})
    }
}

struct Row {
    name: &'static str,
    /// `compiled` or `jit`.
    kernel: &'static str,
    /// Reading, generating and compiling the spec, ms (JIT models).
    compile_ms: Option<f64>,
    states: usize,
    ops: usize,
    lanes: usize,
    isa: &'static str,
    ns_per_call: Spread,
    ns_per_lane_call: Spread,
    rk4_steps_per_s: Spread,
    study_steps_per_s: Spread,
    study_steps_per_s_batched: Spread,
    dt: f64,
}

/// The study-loop configuration of a bench of `steps` steps per scenario: road C at
/// 60 km/h, long enough for the steps.
fn loop_config(model: &ModelAbi, steps: u64) -> StudyConfig {
    StudyConfig {
        models: vec![model.name.into()],
        pair: None,
        roads: vec!["C".into()],
        speeds_kmh: vec![60.0],
        transient_s: 0.0,
        ramp_s: 0.0,
        length_m: (steps as f64 * 1e-3 * 60.0 / 3.6).max(200.0),
        ..StudyConfig::default()
    }
}

/// Refuse a bench whose settings are invalid or that would run longer than `max_wall_s`.
fn check_bench(
    catalog: &Catalog,
    model: &'static ModelAbi,
    calls: u64,
    steps: u64,
    repeats: usize,
    max_wall_s: f64,
) -> Result<(), CliError> {
    let mut c = loop_config(model, steps);
    let longest = vdyn_road::MAX_SAMPLES as f64 * c.dx_m;
    if c.length_m > longest {
        return Err(CliError::Usage(format!(
            "--steps {steps} needs a study loop over {} m of road at 60 km/h, longer than the longest road ({} m): use --steps {} or fewer",
            Num(sig(c.length_m, 3)),
            Num(longest),
            (longest / (1e-3 * 60.0 / 3.6)).floor()
        )));
    }
    c.validate(catalog)?;
    let p = build_params(model, &[])?;
    let one = budget::run_estimate(&p, &c.sim_settings(60.0)?, 0.0, 0.0);
    // Per repeat: the calls (a quarter step each, scalar and in lanes), the bare RK4 run,
    // the scalar loop and the batched loop (at most 8 lanes, taken as 2 scalar steps each).
    let work =
        repeats as f64 * (2.0 * calls as f64 / 4.0 + 2.0 * steps as f64 + 16.0 * steps as f64);
    let wall_s = work * one.step_s;
    if wall_s > max_wall_s {
        return Err(CliError::Usage(format!(
            "--calls {calls} --steps {steps} --repeats {repeats} for `{}` would take ≈ {} ({} µs per step), beyond --max-hours {}: use fewer",
            model.name,
            budget::duration(wall_s),
            Num(sig(one.step_s * 1e6, 2)),
            Num(max_wall_s / 3600.0)
        )));
    }
    Ok(())
}

/// ns per scalar `derivatives` call through the kernel ABI.
fn scalar_calls(p: &ParamSet, calls: u64) -> f64 {
    let m = p.model();
    let x0 = p.equilibrium();
    let u = vec![0.0; m.n_input()];
    let mut dx = vec![0.0; m.n_state];
    let mut x = x0.to_vec();
    let t0 = Instant::now();
    for k in 0..calls {
        x[0] = x0[0] + (k & 7) as f64 * 1e-9;
        let r = m.derivatives(0.0, black_box(&x), &u, p.values(), &mut dx);
        black_box((&dx, r.is_ok()));
    }
    t0.elapsed().as_secs_f64() * 1e9 / calls.max(1) as f64
}

/// RK4 steps per second of the bare scalar model (zero input).
fn rk4_steps(p: &ParamSet, steps: u64) -> f64 {
    let m = p.model();
    let u = vec![0.0; m.n_input()];
    let mut rk = Rk4::new();
    let mut x = p.equilibrium().to_vec();
    let t0 = Instant::now();
    for k in 0..steps {
        rk.step(
            |t, x, dx| {
                if m.derivatives(t, x, &u, p.values(), dx).is_err() {
                    dx.fill(f64::NAN);
                }
            },
            k as f64 * 1e-3,
            &mut x,
            1e-3,
        );
    }
    black_box(&x);
    steps as f64 / t0.elapsed().as_secs_f64()
}

fn key(model: &ModelAbi, seed: u64) -> ScenarioKey {
    ScenarioKey {
        model: model.name.into(),
        road: "C".into(),
        speed_kmh: 60.0,
        seed,
        overrides: Vec::new(),
    }
}

/// Steps per second of the scalar study loop.
fn study_loop(c: &StudyConfig, p: &ParamSet) -> Result<f64, CliError> {
    let k = key(p.model(), 1);
    let fail = |source| vdyn_study::ScenarioError::new(k.clone(), source);
    let speed = k.speed_kmh / 3.6;
    let mut meter = AxleMeter::new(
        Record::new(p, c.record_steps(k.speed_kmh), 20, speed, c.dt_s).map_err(fail)?,
    );
    let t0 = Instant::now();
    let st = vdyn_study::run_with(c, &k, p, &mut meter).map_err(fail)?;
    Ok(st.steps as f64 / t0.elapsed().as_secs_f64())
}

/// Steps per second of the study loop in lanes: one scenario per lane (road seeds 1..=L).
fn batched_loop(model: &'static ModelAbi, c: &StudyConfig, isa: Isa) -> Result<f64, CliError> {
    let keys: Vec<ScenarioKey> = (1..=isa.lanes() as u64).map(|s| key(model, s)).collect();
    let mut first_error = None;
    let t0 = Instant::now();
    vdyn_study::run_in_lanes(
        model,
        c,
        &mut keys.iter(),
        isa,
        &mut |k, r| {
            if let Err(e) = r {
                first_error.get_or_insert(vdyn_study::ScenarioError::new(k.clone(), e));
            }
        },
        &|| false,
    );
    let wall = t0.elapsed().as_secs_f64();
    if let Some(e) = first_error {
        return Err(e.into());
    }
    let steps = c.record_steps(60.0) as f64 * keys.len() as f64;
    Ok(steps / wall)
}

fn bench(
    model: &'static ModelAbi,
    compile_ms: Option<f64>,
    calls: u64,
    steps: u64,
    repeats: usize,
    lanes: Isa,
) -> Result<Row, CliError> {
    let p = build_params(model, &[])?;
    let c = loop_config(model, steps);
    let isa = vdyn_lanes::runner::lane_fns(model, lanes).0;
    let mut rows: [Vec<f64>; 5] = Default::default();
    for _ in 0..repeats {
        rows[0].push(scalar_calls(&p, calls));
        let lane_calls = (calls / isa.lanes() as u64).max(1);
        rows[1].push(lane_call(model, isa, p.values(), p.equilibrium(), lane_calls) * 1e9);
        rows[2].push(rk4_steps(&p, steps));
        rows[3].push(study_loop(&c, &p)?);
        rows[4].push(batched_loop(model, &c, isa)?);
    }
    let [a, b, r, s, l] = rows;
    Ok(Row {
        name: model.name,
        kernel: if compile_ms.is_some() {
            "jit"
        } else {
            "compiled"
        },
        compile_ms,
        states: model.n_state,
        ops: model.ops,
        lanes: isa.lanes(),
        isa: isa.name(),
        ns_per_call: Spread::of(a),
        ns_per_lane_call: Spread::of(b),
        rk4_steps_per_s: Spread::of(r),
        study_steps_per_s: Spread::of(s),
        study_steps_per_s_batched: Spread::of(l),
        dt: c.dt_s,
    })
}

/// Run `vdyn bench`.
pub fn run(a: &BenchArgs) -> Result<(), CliError> {
    let built = crate::catalog::with_specs(&a.spec)?;
    let catalog = &built.catalog;
    // With --spec: each spec's model, after the compiled-in model of its name when there
    // is one (the JIT's cost as a ratio in one run).
    let compiled = crate::catalog::shipped()?;
    let mut models: Vec<(&'static ModelAbi, Option<f64>)> = Vec::new();
    for (m, ms) in built.from_specs.iter().zip(&built.compile_ms) {
        if a.model.as_deref().is_some_and(|n| n != m.name) {
            continue;
        }
        if let Ok(c) = compiled.get(m.name) {
            models.push((c.0, None));
        }
        models.push((m, Some(*ms)));
    }
    if built.from_specs.is_empty() || (models.is_empty() && a.model.is_some()) {
        models = match &a.model {
            Some(m) => vec![(catalog.get(m)?.0, None)],
            None => catalog.models().iter().map(|m| (*m, None)).collect(),
        };
    }
    if a.calls == 0 || a.steps == 0 || a.repeats == 0 {
        return Err(CliError::Usage(
            "--calls, --steps and --repeats must be at least 1".into(),
        ));
    }
    let max_wall_s = max_hours_s(a.max_hours)?;
    for &(m, _) in &models {
        check_bench(
            &Catalog::new([m])?,
            m,
            a.calls,
            a.steps,
            a.repeats,
            max_wall_s,
        )?;
    }
    let mut rows = Vec::new();
    for (m, ms) in models {
        let lanes = a.lanes.map_or(Isa::best(), crate::cli::LanesArg::isa);
        let r = bench(m, ms, a.calls, a.steps, a.repeats, lanes)?;
        if !a.json {
            print_row(&r, rows.is_empty(), a.repeats);
        }
        rows.push(r);
    }
    if a.json {
        let rows: Vec<serde_json::Value> = rows.iter().map(json).collect();
        let text = serde_json::to_string_pretty(&rows)
            .map_err(|e| CliError::Usage(format!("cannot write the results as JSON: {e}")))?;
        println!("{text}");
    } else {
        println!(
            "(median of {} runs, [smallest–largest]; 1 RK4 step = 4 calls; the study loop adds the road, outputs and statistics; per lane: the time of one call in {} lanes of {}, divided by the lanes)",
            a.repeats,
            rows.first().map_or(0, |r| r.lanes),
            rows.first().map_or("", |r| r.isa)
        );
    }
    Ok(())
}

fn print_row(r: &Row, header: bool, _repeats: usize) {
    if header {
        println!(
            "{:<30} {:>8} {:>6} {:>5} {:>18} {:>18} {:>22} {:>22} {:>22}",
            "model",
            "kernel",
            "states",
            "ops",
            "ns/call",
            "ns/lane call",
            "RK4 steps/s",
            "study steps/s",
            "study steps/s lanes"
        );
    }
    let s = |x: &Spread, d: usize| format!("{:.d$} [{:.d$}–{:.d$}]", x.median, x.min, x.max, d = d);
    let m = |x: &Spread| {
        format!(
            "{:.2}M [{:.2}–{:.2}]",
            x.median / 1e6,
            x.min / 1e6,
            x.max / 1e6
        )
    };
    println!(
        "{:<30} {:>8} {:>6} {:>5} {:>18} {:>18} {:>22} {:>22} {:>22}",
        r.name,
        r.kernel,
        r.states,
        r.ops,
        s(&r.ns_per_call, 1),
        s(&r.ns_per_lane_call, 1),
        m(&r.rk4_steps_per_s),
        m(&r.study_steps_per_s),
        m(&r.study_steps_per_s_batched)
    );
}

fn json(r: &Row) -> serde_json::Value {
    serde_json::json!({
        "model": r.name,
        "kernel": r.kernel,
        "compile_ms": r.compile_ms,
        "states": r.states,
        "ops": r.ops,
        "isa": r.isa,
        "lanes": r.lanes,
        "ns_per_call": r.ns_per_call.median,
        "ns_per_lane_call": r.ns_per_lane_call.median,
        "rk4_steps_per_s": r.rk4_steps_per_s.median,
        "study_steps_per_s": r.study_steps_per_s.median,
        "study_steps_per_s_batched": r.study_steps_per_s_batched.median,
        "sim_s_per_wall_s_per_core": r.study_steps_per_s_batched.median * r.dt,
        "spread": {
            "ns_per_call": r.ns_per_call.json(),
            "ns_per_lane_call": r.ns_per_lane_call.json(),
            "rk4_steps_per_s": r.rk4_steps_per_s.json(),
            "study_steps_per_s": r.study_steps_per_s.json(),
            "study_steps_per_s_batched": r.study_steps_per_s_batched.json(),
        },
    })
}
