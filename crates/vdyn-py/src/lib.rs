//! `vdyn._native`, the extension module of the `vdyn` Python package (`python/`): the
//! compiled-in models and any spec compiled by the JIT as `Model`s, a run's record as a
//! numpy array the record was written into (no copy), and the study engine writing the
//! same resumable study directory as the `vdyn` command. The pure-Python layer
//! (`python/vdyn/__init__.py`) adds DataFrames and progress bars. Every run releases the
//! GIL.
#![warn(missing_docs)]

mod errors;
mod library;
mod model;
mod run;
mod study;

use std::path::PathBuf;

use pyo3::prelude::*;

pub use errors::{SpecError, VdynError};
pub use model::{Model, Param};
pub use run::Run;

/// Every compiled-in model, with its spec defaults.
#[pyfunction]
fn models() -> PyResult<Vec<Model>> {
    Model::compiled_in()
}

/// The model of spec file `path`, compiled while the program runs (includes and parts
/// beside it, then in the shipped library). Raises `SpecError` with the location of the
/// first error; warnings become Python `UserWarning`s.
#[pyfunction]
fn load(py: Python<'_>, path: PathBuf) -> PyResult<Model> {
    Model::load(py, &path)
}

/// The directory of the shipped specs and parts (`tractor_semitrailer_air.toml`,
/// `parts/air_springs.toml`, ...): what an `include` or `[[use]] part` of a spec falls back
/// to.
#[pyfunction]
fn specs_dir() -> PyResult<PathBuf> {
    library::dir()
        .map(std::path::Path::to_path_buf)
        .map_err(errors::vdyn_err)
}

/// Run or resume a study (a sensitivity study with `sensitivity=(params, only)`) in
/// directory `out`; a dict of what was done. `vdyn.study` and `vdyn.sensitivity` wrap it.
#[pyfunction]
#[pyo3(signature = (models, roads, speeds, out, *, seeds, seed, length_m, dt, transient_s, batches, baseline, variant, axles, set, sweep, threads, fresh, limit, max_hours, sensitivity, progress))]
#[allow(clippy::too_many_arguments)]
fn run_study<'py>(
    py: Python<'py>,
    models: Vec<Py<PyAny>>,
    roads: Vec<String>,
    speeds: Vec<f64>,
    out: PathBuf,
    seeds: u64,
    seed: u64,
    length_m: f64,
    dt: f64,
    transient_s: f64,
    batches: usize,
    baseline: Option<String>,
    variant: Option<String>,
    axles: Option<Vec<String>>,
    set: Vec<(String, f64)>,
    sweep: Vec<(String, Vec<f64>)>,
    threads: Option<usize>,
    fresh: bool,
    limit: Option<usize>,
    max_hours: f64,
    sensitivity: Option<(Vec<String>, bool)>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    study::run(
        py,
        study::StudyArgs {
            models,
            roads,
            speeds,
            out,
            seeds,
            seed,
            length_m,
            dt,
            transient_s,
            batches,
            baseline,
            variant,
            axles,
            set,
            sweep,
            threads,
            fresh,
            limit,
            max_hours,
            sensitivity,
            progress,
        },
    )
}

/// The module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("VdynError", py.get_type::<VdynError>())?;
    m.add("SpecError", py.get_type::<SpecError>())?;
    m.add_class::<Model>()?;
    m.add_class::<Param>()?;
    m.add_class::<Run>()?;
    m.add_function(wrap_pyfunction!(models, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(specs_dir, m)?)?;
    m.add_function(wrap_pyfunction!(run_study, m)?)?;
    m.add("DEFAULT_LENGTH_M", vdyn_study::DEFAULT_LENGTH_M)?;
    m.add("DEFAULT_DT_S", vdyn_study::DEFAULT_DT_S)?;
    m.add("DEFAULT_TRANSIENT_S", vdyn_study::DEFAULT_TRANSIENT_S)?;
    m.add(
        "DEFAULT_BATCHES",
        vdyn_study::StudyConfig::default().batches,
    )?;
    m.add("LEAF_MODEL", vdyn_study::LEAF_MODEL)?;
    m.add("AIR_MODEL", vdyn_study::AIR_MODEL)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
