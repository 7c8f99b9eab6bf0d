//! `vdyn bench`: measured (never asserted) cost of the kernels: ns per `derivatives` call,
//! RK4 steps per second on the bare model, and steps per second of the study's loop (ISO
//! road C at 60 km/h with fade-in, outputs and DLC statistics every step).

use std::hint::black_box;
use std::time::Instant;

use vdyn_integrate::Rk4;
use vdyn_model::{Model, Vector};
use vdyn_study::{check_model, AxleMeter, ScenarioKey, StudyConfig};

use crate::cli::BenchArgs;
use crate::error::CliError;

struct Row {
    name: &'static str,
    ns_per_call: f64,
    rk4_steps_per_s: f64,
    study_steps_per_s: f64,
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

    let c = StudyConfig {
        models: vec![M::NAME.into()],
        roads: vec!["C".into()],
        speeds_kmh: vec![60.0],
        transient_s: 0.0,
        ramp_s: 0.0,
        length_m: (steps as f64 * 1e-3 * 60.0 / 3.6).max(200.0),
        ..StudyConfig::default()
    };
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
