//! `vdyn simulate`: one scenario's time series of every named output, as deviations from
//! the static value, written as CSV.
//!
//! Columns: `t` (s, model time; the rows cover the record after the discarded transient),
//! then one column per output named `<output>_dev` = output − its value at the static
//! equilibrium, in the spec's unit (N for tire forces, m, m/s²).

use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use vdyn_model::ModelAbi;
use vdyn_sim::{build_params, static_outputs, Recorder};
use vdyn_study::{atomic, budget, run_with, ScenarioError, ScenarioKey, StudyConfig, StudyError};

use crate::cli::SimulateArgs;
use crate::error::CliError;
use crate::settings::{apply_road, apply_sim, max_wall_s};

/// Streams recorded steps into a CSV writer; keeps the first write error.
struct CsvRecorder<W: Write> {
    out: W,
    every: u64,
    skip: u64,
    statics: Vec<f64>,
    line: String,
    error: Option<std::io::Error>,
}

impl<W: Write> Recorder for CsvRecorder<W> {
    fn record(&mut self, t: f64, _x: &[f64], _u: &[f64], y: &[f64]) {
        if self.skip > 0 {
            self.skip -= 1;
            return;
        }
        self.skip = self.every - 1;
        if self.error.is_some() {
            return;
        }
        self.line.clear();
        let _ = write!(self.line, "{t:.6}");
        for (v, v0) in y.iter().zip(&self.statics) {
            let _ = write!(self.line, ",{}", v - v0);
        }
        self.line.push('\n');
        if let Err(e) = self.out.write_all(self.line.as_bytes()) {
            self.error = Some(e);
        }
    }
}

/// The CSV header of `model`.
pub fn header(model: &ModelAbi) -> String {
    let mut h = String::from("t");
    for n in model.outputs {
        let _ = write!(h, ",{n}_dev");
    }
    h
}

/// Bytes of one written number, for the size estimate of the file.
const NUMBER_BYTES: f64 = 20.0;

/// Write the CSV of scenario `key` of `model`; the rows written.
fn write_series(
    model: &'static ModelAbi,
    c: &StudyConfig,
    key: &ScenarioKey,
    a: &SimulateArgs,
) -> Result<u64, CliError> {
    let p = build_params(model, &c.overrides)?;
    let s = c.sim_settings(key.speed_kmh)?;
    // Every N-th sample, each a line of numbers.
    let line_bytes = (model.n_output + 1) as f64 * NUMBER_BYTES / a.every as f64;
    let estimate = budget::run_estimate(&p, &s, 0.0, line_bytes);
    let dir = a.out.parent().unwrap_or(Path::new("."));
    budget::check(&estimate, Some(dir), Some(max_wall_s(&a.sim)?))?;
    if estimate.wall_s > budget::ANNOUNCE_S {
        eprintln!("estimated: {estimate}");
    }
    let mut outcome: Result<u64, CliError> = Ok(0);
    let written = atomic::write_with(&a.out, |tmp| {
        let mut rec = CsvRecorder {
            out: BufWriter::new(File::create(tmp)?),
            every: a.every,
            skip: 0,
            statics: static_outputs(&p),
            line: String::new(),
            error: None,
        };
        writeln!(rec.out, "{}", header(model))?;
        match run_with(c, key, &p, &mut rec) {
            Ok(stats) => {
                if let Some(e) = rec.error {
                    return Err(e);
                }
                rec.out.flush()?;
                outcome = Ok(stats.samples.div_ceil(a.every));
                Ok(())
            }
            Err(source) => {
                outcome = Err(ScenarioError::new(key.clone(), source).into());
                Err(std::io::Error::other("the run failed"))
            }
        }
    });
    let rows = outcome?;
    written.map_err(|source| StudyError::Write {
        path: a.out.clone(),
        source,
    })?;
    Ok(rows)
}

/// `--out` names a file to write, not a directory (`example`: a file name to suggest).
pub fn check_out_file(out: &Path, example: &str) -> Result<(), CliError> {
    if out.is_dir() {
        return Err(CliError::Usage(format!(
            "--out {} is a directory: give the name of the CSV file to write, e.g. {}",
            out.display(),
            out.join(example).display()
        )));
    }
    Ok(())
}

/// Run `vdyn simulate`.
pub fn run(a: &SimulateArgs) -> Result<(), CliError> {
    if a.every == 0 {
        return Err(CliError::Usage("--every must be at least 1".into()));
    }
    check_out_file(&a.out, "run.csv")?;
    if !(a.speed.is_finite() && a.speed > 0.0) {
        return Err(CliError::Usage(format!(
            "--speed must be positive, got {} km/h",
            a.speed
        )));
    }
    let models = crate::catalog::with_specs(&a.spec)?;
    let model = models.pick(a.model.as_deref(), None)?;
    let mut c = StudyConfig {
        models: vec![model.name.to_string()],
        roads: vec![a.road.clone()],
        speeds_kmh: vec![a.speed],
        seeds: vec![a.seed],
        batches: 2,
        pair: None,
        ..StudyConfig::default()
    };
    apply_road(&mut c, &a.road_opts)?;
    apply_sim(&mut c, &a.sim)?;
    c.validate(&models.catalog)?;
    let key = ScenarioKey {
        model: c.models[0].clone(),
        road: c.roads[0].clone(),
        speed_kmh: a.speed,
        seed: a.seed,
        overrides: Vec::new(),
    };
    let rows = write_series(model, &c, &key, a)?;
    eprintln!(
        "wrote {} ({rows} rows: t, then every output as deviation from static; {key})",
        a.out.display()
    );
    Ok(())
}
