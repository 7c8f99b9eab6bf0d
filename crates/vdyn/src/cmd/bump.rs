//! `vdyn bump`: the paper's validation scenario (Section 4). A cosine bump of height H
//! (50 mm) and length ℓ (not given in the paper; 0.5 m assumed, `--bump-length`) lies
//! across the road under both wheel paths; the vehicle crosses it at constant speed. The
//! channels of Table 1 at the 4th axle — ξ4 (`xi4`), ξ4 − z4 (`xi4_minus_z4`) and z̈4
//! (`z4_acc`) — are written as deviations from their static values, with `t = 0` when the
//! 4th axle reaches the bump. The front axle reaches the bump 1 s after the start, from
//! the static equilibrium on a flat road (no fade-in, no discarded transient).
//!
//! With `--measured FILE` (format in [`crate::measured`]) the measurements are resampled
//! onto the simulation times by linear interpolation and compared per speed and channel:
//! Pearson r (Eq. 25) and the error of the highest value (Eq. 26), as in Tables 2–3.

use std::fmt::Write as _;

use vdyn_model::ModelAbi;
use vdyn_sim::{
    build_params, check_rk4_step, model_offsets, simulate, static_outputs, CosineBump, Integrator,
    Recorder, SimSettings,
};
use vdyn_study::{atomic, budget, ScenarioError, ScenarioKey, StudyError};

use crate::cli::BumpArgs;
use crate::cmd::simulate::check_out_file;
use crate::error::CliError;
use crate::measured::{self, Metric, Series, CHANNELS};
use crate::settings::{integrator, max_wall_s, overrides};

/// Time from the start until the front axle reaches the bump, s.
pub const LEAD_S: f64 = 1.0;

struct Collect {
    idx: [usize; 3],
    statics: [f64; 3],
    t_axle4: f64,
    before: f64,
    series: Series,
}

impl Recorder for Collect {
    fn record(&mut self, t: f64, _x: &[f64], _u: &[f64], y: &[f64]) {
        let tr = t - self.t_axle4;
        if tr < -self.before {
            return;
        }
        self.series.t.push(tr);
        for k in 0..3 {
            self.series.ch[k].push(y[self.idx[k]] - self.statics[k]);
        }
    }
}

/// The bump crossing of `model` at `speed_kmh`.
fn cross(model: &'static ModelAbi, a: &BumpArgs, speed_kmh: f64) -> Result<Series, CliError> {
    let overrides = overrides(&a.sim)?;
    let p = build_params(model, &overrides)?;
    if integrator(&a.sim) == Integrator::Rk4 {
        check_rk4_step(&p, &overrides, a.sim.dt)?;
    }
    let missing = |what: String| {
        CliError::Usage(format!(
            "model `{}` cannot run the bump scenario: it has no {what}",
            model.name
        ))
    };
    let mut idx = [0; 3];
    for (k, name) in CHANNELS.iter().enumerate() {
        idx[k] = model
            .outputs
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| missing(format!("output `{name}`")))?;
    }
    let wheel = model
        .wheels
        .iter()
        .find(|w| w.axle == "4")
        .ok_or_else(|| missing("axle `4`".into()))?;
    let offsets = model_offsets(&p);
    let v = speed_kmh / 3.6;
    let t_axle4 = LEAD_S + offsets[wheel.road] / v;
    let bump = CosineBump::new(a.height, a.bump_length, v * LEAD_S, v, offsets)?;
    let y0 = static_outputs(&p);
    let s = SimSettings {
        dt: a.sim.dt,
        integrator: integrator(&a.sim),
        ramp_s: 0.0,
        transient_s: 0.0,
        record_s: t_axle4 + a.after,
        runaway_limit: vdyn_sim::RunawayLimit {
            length_m: a.sim.runaway,
            angle_rad: a.sim.runaway_angle,
        },
    };
    s.validate()?;
    // Kept in memory: time and three channels per sample.
    budget::check(
        &budget::run_estimate(&p, &s, 32.0, 0.0),
        None,
        Some(max_wall_s(&a.sim)?),
    )?;
    let mut rec = Collect {
        idx,
        statics: idx.map(|i| y0[i]),
        t_axle4,
        before: a.before,
        series: Series {
            speed_kmh,
            ..Series::default()
        },
    };
    simulate(&p, &bump, &s, &mut rec).map_err(|source| {
        let key = ScenarioKey {
            model: model.name.to_string(),
            road: format!("bump {} m × {} m", a.height, a.bump_length),
            speed_kmh,
            seed: 0,
            overrides: Vec::new(),
        };
        ScenarioError::new(key, source)
    })?;
    Ok(rec.series)
}

fn check_args(a: &BumpArgs) -> Result<(), CliError> {
    check_out_file(&a.out, "bump.csv")?;
    if a.speeds.is_empty() {
        return Err(CliError::Usage("--speeds is empty".into()));
    }
    for &v in &a.speeds {
        if !(v.is_finite() && v > 0.0) {
            return Err(CliError::Usage(format!(
                "speed must be positive, got {v} km/h"
            )));
        }
    }
    for (what, v) in [("--height", a.height), ("--bump-length", a.bump_length)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(CliError::Usage(format!(
                "{what} must be positive, got {v} m"
            )));
        }
    }
    for (what, v) in [("--before", a.before), ("--after", a.after)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(CliError::Usage(format!(
                "{what} must be zero or positive, got {v} s"
            )));
        }
    }
    Ok(())
}

fn csv(series: &[Series]) -> String {
    let mut s = format!(
        "speed_kmh,t,{},{},{}\n",
        CHANNELS[1], CHANNELS[0], CHANNELS[2]
    );
    for ser in series {
        for (i, t) in ser.t.iter().enumerate() {
            let _ = writeln!(
                s,
                "{},{t:.6},{},{},{}",
                ser.speed_kmh, ser.ch[1][i], ser.ch[0][i], ser.ch[2][i]
            );
        }
    }
    s
}

fn peak(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        })
}

/// Run `vdyn bump`.
pub fn run(a: &BumpArgs) -> Result<(), CliError> {
    let models = crate::catalog::with_specs(&a.spec)?;
    let model = models.pick(a.model.as_deref(), Some(vdyn_study::AIR_MODEL))?;
    check_args(a)?;
    let measured = match &a.measured {
        Some(p) => Some(measured::read(p)?),
        None => None,
    };
    let mut series = Vec::new();
    for &v in &a.speeds {
        series.push(cross(model, a, v)?);
    }
    atomic::write(&a.out, csv(&series).as_bytes()).map_err(|source| StudyError::Write {
        path: a.out.clone(),
        source,
    })?;
    println!(
        "bump {} m high, {} m long, model {}; deviations from static, t = 0 when axle 4 reaches the bump",
        a.height, a.bump_length, model.name
    );
    println!("\n| speed (km/h) | ξ4 min / max (mm) | ξ4−z4 min / max (mm) | z̈4 min / max (m/s²) |");
    println!("| ---: | ---: | ---: | ---: |");
    for s in &series {
        let (a1, b1) = peak(&s.ch[1]);
        let (a0, b0) = peak(&s.ch[0]);
        let (a2, b2) = peak(&s.ch[2]);
        println!(
            "| {} | {:.2} / {:.2} | {:.2} / {:.2} | {:.3} / {:.3} |",
            s.speed_kmh,
            a1 * 1e3,
            b1 * 1e3,
            a0 * 1e3,
            b0 * 1e3,
            a2,
            b2
        );
    }
    if let Some(m) = measured {
        report_comparison(&m, &series);
    }
    eprintln!("wrote {}", a.out.display());
    Ok(())
}

fn report_comparison(measured: &[Series], series: &[Series]) {
    let mut rows = Vec::new();
    for m in measured {
        match series.iter().find(|s| s.speed_kmh == m.speed_kmh) {
            Some(s) => rows.push((m.speed_kmh, measured::compare(m, s))),
            None => eprintln!(
                "warning: measured speed {} km/h was not simulated (add it to --speeds)",
                m.speed_kmh
            ),
        }
    }
    // An undefined metric is printed as "–" with a numbered note saying why.
    let mut notes: Vec<String> = Vec::new();
    let mut cell = |m: &Metric, p: usize, what: String| match m {
        Ok(v) => format!("{v:.p$}"),
        Err(why) => {
            let note = format!("{what}: {why}");
            let i = notes.iter().position(|n| *n == note).unwrap_or_else(|| {
                notes.push(note);
                notes.len() - 1
            });
            format!("– ({})", i + 1)
        }
    };
    let names = ["ξ4−z4", "ξ4", "z̈4"];
    let mut r_lines = Vec::new();
    let mut e_lines = Vec::new();
    for (v, m) in &rows {
        let r: Vec<String> = (0..3)
            .map(|k| cell(&m[k].0, 4, format!("r({}) at {v} km/h", names[k])))
            .collect();
        r_lines.push(format!("| {v} | {} | {} |", r.join(" | "), m[1].2));
        let e: Vec<String> = (0..3)
            .map(|k| cell(&m[k].1, 2, format!("max({}) at {v} km/h", names[k])))
            .collect();
        e_lines.push(format!("| {v} | {} |", e.join(" | ")));
    }
    println!("\nPearson correlation coefficient, simulation vs measurement (Eq. 25; Table 2)\n");
    println!("| speed (km/h) | r(ξ4−z4) | r(ξ4) | r(z̈4) | points |");
    println!("| ---: | ---: | ---: | ---: | ---: |");
    for l in &r_lines {
        println!("{l}");
    }
    println!("\nError of the highest value, % (Eq. 26; Table 3)\n");
    println!("| speed (km/h) | max(ξ4−z4) | max(ξ4) | max(z̈4) |");
    println!("| ---: | ---: | ---: | ---: |");
    for l in &e_lines {
        println!("{l}");
    }
    if !notes.is_empty() {
        println!();
        for (i, n) in notes.iter().enumerate() {
            println!("({}) {n}", i + 1);
        }
    }
}
