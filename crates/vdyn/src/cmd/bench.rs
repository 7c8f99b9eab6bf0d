//! `vdyn bench`: measured (never asserted) cost of the kernels: ns per `derivatives` call,
//! RK4 steps per second on the bare model, and steps per second of the study's loop (ISO
//! road C at 60 km/h with fade-in, outputs and DLC statistics every step).

use std::hint::black_box;
use std::time::Instant;

use vdyn_integrate::Rk4;
use vdyn_model::{Model, Vector};
use vdyn_study::{budget, check_model, sig, AxleMeter, Num, ScenarioKey, StudyConfig};

use crate::cli::BenchArgs;
use crate::error::CliError;
use crate::settings::max_hours_s;

struct Row {
    name: &'static str,
    ns_per_call: f64,
    rk4_steps_per_s: f64,
    study_steps_per_s: f64,
}

/// The study-loop configuration of a bench of `steps` steps: road C at 60 km/h, long
/// enough for the steps.
fn loop_config<M: Model>(steps: u64) -> StudyConfig {
    StudyConfig {
        models: vec![M::NAME.into()],
        roads: vec!["C".into()],
        speeds_kmh: vec![60.0],
        transient_s: 0.0,
        ramp_s: 0.0,
        length_m: (steps as f64 * 1e-3 * 60.0 / 3.6).max(200.0),
        ..StudyConfig::default()
    }
}

/// Refuse a bench whose settings are invalid or that would run longer than `max_wall_s`:
/// `2·steps + calls/4` RK4 steps at the measured cost of one.
fn check_bench<M: Model>(calls: u64, steps: u64, max_wall_s: f64) -> Result<(), CliError> {
    let mut c = loop_config::<M>(steps);
    let longest = vdyn_road::MAX_SAMPLES as f64 * c.dx_m;
    if c.length_m > longest {
        return Err(CliError::Usage(format!(
            "--steps {steps} needs a study loop over {} m of road at 60 km/h, longer than the longest road ({} m): use --steps {} or fewer",
            Num(sig(c.length_m, 3)),
            Num(longest),
            (longest / (1e-3 * 60.0 / 3.6)).floor()
        )));
    }
    c.validate()?;
    let p = M::default_params();
    let one = budget::run_estimate::<M>(&p, &c.sim_settings(60.0)?, 0.0, 0.0);
    let work = 2.0 * steps as f64 + calls as f64 / 4.0;
    let wall_s = work * one.step_s;
    if wall_s > max_wall_s {
        return Err(CliError::Usage(format!(
            "--calls {calls} --steps {steps} for `{}` would take ≈ {} ({} µs per step), beyond --max-hours {}: use fewer",
            M::NAME,
            budget::duration(wall_s),
            Num(sig(one.step_s * 1e6, 2)),
            Num(max_wall_s / 3600.0)
        )));
    }
    Ok(())
}

fn bench<M: Model>(calls: u64, steps: u64) -> Result<Row, CliError> {
    let p = M::default_params();
    let x0 = M::equilibrium(&p);
    let u = M::Input::zeros();
    let mut dx = M::State::zeros();
    let mut x = x0;
    let t0 = Instant::now();
    for k in 0..calls {
        x.as_mut()[0] = x0.as_ref()[0] + (k & 7) as f64 * 1e-9;
        M::derivatives(0.0, black_box(&x), &u, &p, &mut dx);
        black_box(&dx);
    }
    let ns_per_call = t0.elapsed().as_secs_f64() * 1e9 / calls.max(1) as f64;

    let mut rk = Rk4::new();
    let mut x = x0;
    let t0 = Instant::now();
    for k in 0..steps {
        rk.step(
            |t, x, dx| M::derivatives(t, x, &u, &p, dx),
            k as f64 * 1e-3,
            &mut x,
            1e-3,
        );
    }
    black_box(&x);
    let rk4_steps_per_s = steps as f64 / t0.elapsed().as_secs_f64();

    let c = loop_config::<M>(steps);
    let key = ScenarioKey {
        model: M::NAME.into(),
        road: "C".into(),
        speed_kmh: 60.0,
        seed: 1,
    };
    let fail = |source| vdyn_study::ScenarioError::new(key.clone(), source);
    let mut meter = AxleMeter::new::<M>(&p, c.record_steps(60.0), 20).map_err(fail)?;
    let t0 = Instant::now();
    let st = vdyn_study::run_with::<M, _>(&c, &key, &p, &mut meter).map_err(fail)?;
    let study_steps_per_s = st.steps as f64 / t0.elapsed().as_secs_f64();
    Ok(Row {
        name: M::NAME,
        ns_per_call,
        rk4_steps_per_s,
        study_steps_per_s,
    })
}

/// Run `vdyn bench`.
pub fn run(a: &BenchArgs) -> Result<(), CliError> {
    let names: Vec<&str> = match &a.model {
        Some(m) => {
            check_model(m)?;
            vec![m.as_str()]
        }
        None => vdyn_kernels::MODEL_NAMES.to_vec(),
    };
    if a.calls == 0 || a.steps == 0 {
        return Err(CliError::Usage(
            "--calls and --steps must be at least 1".into(),
        ));
    }
    let max_wall_s = max_hours_s(a.max_hours)?;
    for &n in &names {
        vdyn_kernels::with_model!(n, |M| check_bench::<M>(a.calls, a.steps, max_wall_s))
            .unwrap_or(Ok(()))?;
    }
    println!(
        "{:<32} {:>14} {:>16} {:>18}",
        "model", "ns/derivatives", "RK4 steps/s", "study loop steps/s"
    );
    for n in names {
        let r = vdyn_kernels::with_model!(n, |M| bench::<M>(a.calls, a.steps))
            .ok_or_else(|| CliError::Usage(format!("unknown model `{n}`")))??;
        println!(
            "{:<32} {:>14.1} {:>16.0} {:>18.0}",
            r.name, r.ns_per_call, r.rk4_steps_per_s, r.study_steps_per_s
        );
    }
    println!(
        "(1 RK4 step = 4 derivatives calls; the study loop adds the road, outputs and statistics)"
    );
    Ok(())
}
