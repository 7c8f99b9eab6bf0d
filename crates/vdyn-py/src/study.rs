//! `vdyn.study` and `vdyn.sensitivity`: a study of models in the same resumable directory
//! `vdyn study` / `vdyn sensitivity` write — the same configuration (so the same
//! fingerprint: either program resumes the other's directory), the same engine, threads
//! and lanes, the same tables to the byte; the Python side reads them with pandas.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use vdyn_model::ModelAbi;
use vdyn_report::{write_sensitivity, write_tables};
use vdyn_sim::Override;
use vdyn_study::engine::{self, Outcome, Progress, RunOptions};
use vdyn_study::{
    budget, grid, sensitivity_plan, Catalog, Pair, ParamRequest, ScenarioKey, StudyConfig,
    StudyDir, Sweep,
};

use crate::errors::vdyn_err;
use crate::model::Model;

/// Everything a study call sets: the configuration's settings and how to run it.
pub struct StudyArgs {
    /// Models: `vdyn.Model`s or compiled-in names.
    pub models: Vec<Py<PyAny>>,
    /// ISO 8608 road classes.
    pub roads: Vec<String>,
    /// Speeds, km/h.
    pub speeds: Vec<f64>,
    /// The study directory.
    pub out: PathBuf,
    /// Number of road seeds, from `seed` on.
    pub seeds: u64,
    /// First road seed.
    pub seed: u64,
    /// Road length per scenario, m.
    pub length_m: f64,
    /// RK4 step, s.
    pub dt: f64,
    /// Discarded transient, s.
    pub transient_s: f64,
    /// Batches for the batch-means standard error.
    pub batches: usize,
    /// ΔDLC reference model.
    pub baseline: Option<String>,
    /// ΔDLC compared model.
    pub variant: Option<String>,
    /// Axles of the ΔDLC tables.
    pub axles: Option<Vec<String>>,
    /// Overrides for every model that has the parameter, name → value.
    pub set: Vec<(String, f64)>,
    /// Parameter sweeps, name → values (a grid, the first varying slowest).
    pub sweep: Vec<(String, Vec<f64>)>,
    /// Worker threads (None: one per CPU).
    pub threads: Option<usize>,
    /// Discard earlier results in `out`.
    pub fresh: bool,
    /// Compute at most this many new scenarios.
    pub limit: Option<usize>,
    /// Refuse a run estimated to take longer, hours.
    pub max_hours: f64,
    /// `Some`: a sensitivity study perturbing these parameters (`NAME` or `NAME=LO,HI`)
    /// besides every ranged one (only these when `only`).
    pub sensitivity: Option<(Vec<String>, bool)>,
    /// Called with `("start", total, done)` and `("done", key, error or None)`.
    pub progress: Option<Py<PyAny>>,
}

/// Study progress reported to a Python callable (from the worker threads, taking the GIL).
struct Callback(Option<Py<PyAny>>);

impl Callback {
    fn call(&self, args: impl for<'py> FnOnce(Python<'py>) -> PyResult<Bound<'py, PyAny>>) {
        if let Some(f) = &self.0 {
            Python::attach(|py| {
                if let Err(e) = args(py).and_then(|a| f.bind(py).call1((a,))) {
                    e.write_unraisable(py, Some(f.bind(py)));
                }
            });
        }
    }
}

impl Progress for Callback {
    fn start(&self, total: usize, done: usize) {
        self.call(|py| {
            ("start", total, done)
                .into_pyobject(py)
                .map(Bound::into_any)
        });
    }

    fn finished(&self, key: &ScenarioKey, error: Option<&str>) {
        self.call(|py| {
            ("done", key.to_string(), error)
                .into_pyobject(py)
                .map(Bound::into_any)
        });
    }
}

/// The catalog of a study of `models` (`vdyn.Model`s or compiled-in names): the
/// compiled-in models, each given `Model` replacing one of its name; their names in order.
fn catalog(py: Python<'_>, models: &[Py<PyAny>]) -> PyResult<(Catalog, Vec<String>)> {
    let mut catalog = Catalog::new(vdyn_kernels::MODELS).map_err(vdyn_err)?;
    let mut given: Vec<&'static ModelAbi> = Vec::new();
    let mut names = Vec::new();
    for m in models {
        let m = m.bind(py);
        if let Ok(name) = m.extract::<String>() {
            names.push(name);
            continue;
        }
        let model = m.cast::<Model>().map_err(|_| {
            vdyn_err(format!(
                "models: expected a vdyn.Model or a model name, got {}",
                m.get_type()
                    .name()
                    .map_or_else(|_| "?".to_string(), |n| n.to_string())
            ))
        })?;
        let model = model.get();
        if !model.overrides.is_empty() {
            return Err(vdyn_err(format!(
                "models: `{}` has parameter overrides (with_params); a study applies overrides to every model that has the parameter: pass them as set={{...}}, or compare values with sweep={{...}}",
                model.abi.name
            )));
        }
        if let Some(other) = given.iter().find(|o| o.name == model.abi.name) {
            if other.content_hash != model.abi.content_hash {
                return Err(vdyn_err(format!(
                    "models: two different models are called `{}` (content hashes {} and {}): give each model a name of its own in its spec",
                    model.abi.name, other.content_hash, model.abi.content_hash
                )));
            }
        }
        catalog.replace(model.abi);
        given.push(model.abi);
        names.push(model.abi.name.to_string());
    }
    Ok((catalog, names))
}

/// The configuration of `a`, checked against `catalog` (for a sensitivity, with its plan's
/// variants), as `vdyn study` and `vdyn sensitivity` build it from their flags.
fn config(
    a: &StudyArgs,
    catalog: &Catalog,
    models: Vec<String>,
) -> PyResult<(StudyConfig, Option<vdyn_study::Plan>)> {
    if a.seeds == 0 {
        return Err(vdyn_err("seeds must be at least 1"));
    }
    let last = a.seed.checked_add(a.seeds - 1).ok_or_else(|| {
        vdyn_err(format!(
            "seed {} with seeds {} passes the largest seed",
            a.seed, a.seeds
        ))
    })?;
    let overrides = a
        .set
        .iter()
        .map(|(n, v)| format!("{n}={v}").parse::<Override>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(vdyn_err)?;
    let sweeps = a
        .sweep
        .iter()
        .map(|(n, vs)| {
            let values: Vec<String> = vs.iter().map(f64::to_string).collect();
            format!("{n}={}", values.join(",")).parse::<Sweep>()
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(vdyn_err)?;
    let defaults = StudyConfig::default();
    let mut c = StudyConfig {
        pair: Pair::choose(a.baseline.clone(), a.variant.clone(), &models),
        models,
        roads: a.roads.clone(),
        speeds_kmh: a.speeds.clone(),
        seeds: vec![a.seed],
        batches: a.batches,
        compare_axles: a.axles.clone().unwrap_or(defaults.compare_axles),
        length_m: a.length_m,
        dt_s: a.dt,
        transient_s: a.transient_s,
        overrides,
        variants: grid(&sweeps).map_err(vdyn_err)?,
        ..StudyConfig::default()
    };
    let plan = match &a.sensitivity {
        None => None,
        Some((params, only)) => {
            if !sweeps.is_empty() {
                return Err(vdyn_err("sensitivity: leave out sweep: the perturbations are the study's parameter variants"));
            }
            if c.pair.is_none() {
                return Err(vdyn_err(format!(
                    "sensitivity ranks parameters by their effect on ΔDLC, which needs a pair: give baseline and variant among the models ({})",
                    c.models.join(", ")
                )));
            }
            let requests = params
                .iter()
                .map(|p| p.parse::<ParamRequest>())
                .collect::<Result<Vec<_>, _>>()
                .map_err(vdyn_err)?;
            let plan = sensitivity_plan(catalog, &c, &requests, *only).map_err(vdyn_err)?;
            if plan.params.is_empty() {
                return Err(vdyn_err("sensitivity: no parameter to perturb (the models' specs give no ranges, and params names none that can run)"));
            }
            c.variants = plan.variants();
            Some(plan)
        }
    };
    budget::check_scenario_count(catalog, &c, a.seeds).map_err(vdyn_err)?;
    c.seeds = (a.seed..=last).collect();
    c.validate(catalog).map_err(vdyn_err)?;
    Ok((c, plan))
}

/// Run (or resume) the study of `a` and write its tables; what was done, as a dict.
pub fn run<'py>(py: Python<'py>, a: StudyArgs) -> PyResult<Bound<'py, PyDict>> {
    if !(a.max_hours.is_finite() && a.max_hours > 0.0) {
        return Err(vdyn_err(format!(
            "max_hours must be a positive number of hours, got {}",
            a.max_hours
        )));
    }
    let (catalog, names) = catalog(py, &a.models)?;
    let (c, plan) = config(&a, &catalog, names)?;
    let mut warnings = Vec::new();
    if let Some(plan) = &plan {
        for (name, why) in &plan.skipped {
            warnings.push(format!("`{name}` is not perturbed: {why}"));
        }
    }
    let dir = StudyDir::open(&a.out).map_err(vdyn_err)?;
    if let Some(h) = dir.took_over() {
        warnings.push(format!(
            "{}: took over the lock of a run that ended without releasing it ({h}); its finished scenarios are kept",
            dir.path().display()
        ));
    }
    let opts = RunOptions {
        threads: a.threads,
        fresh: a.fresh,
        limit: a.limit,
        cancel: None,
        max_wall_s: Some(a.max_hours * 3600.0),
        isa: None,
    };
    let progress = Callback(a.progress);
    let written = py.detach(
        || -> Result<(Outcome, Vec<PathBuf>, Vec<String>), vdyn_study::StudyError> {
            let outcome = engine::run(&catalog, &dir, &c, &opts, &progress)?;
            let tables = match &plan {
                Some(plan) => write_sensitivity(&catalog, &dir, &outcome, plan)?.tables,
                None => write_tables(&catalog, &dir, &outcome)?,
            };
            Ok((outcome, tables.files, tables.warnings))
        },
    );
    let (outcome, files, table_warnings) = written.map_err(vdyn_err)?;
    warnings.extend(table_warnings);
    summary(py, &outcome, files, warnings)
}

/// What a run did: `dir`, `files`, counts, failures, missing scenarios and warnings.
fn summary<'py>(
    py: Python<'py>,
    o: &Outcome,
    files: Vec<PathBuf>,
    warnings: Vec<String>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("dir", &o.dir)?;
    d.set_item("files", files)?;
    d.set_item("computed", o.computed)?;
    d.set_item("reused", o.reused)?;
    let failures: Vec<(String, String, bool)> = o
        .failures
        .iter()
        .map(|f| (f.key.to_string(), f.error.clone(), f.out_of_range))
        .collect();
    d.set_item("failures", failures)?;
    let missing: Vec<String> = o.missing.iter().map(ScenarioKey::to_string).collect();
    d.set_item("missing", missing)?;
    d.set_item("ignored_lines", o.ignored_lines)?;
    d.set_item("foreign_lines", o.foreign_lines)?;
    d.set_item("other_format_lines", o.other_format_lines)?;
    let changed: Vec<&str> = o
        .changed_models
        .iter()
        .map(|(m, _, _)| m.as_str())
        .collect();
    d.set_item("changed_models", changed)?;
    d.set_item("warnings", warnings)?;
    Ok(d)
}
