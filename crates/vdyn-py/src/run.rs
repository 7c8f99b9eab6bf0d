//! `Model.simulate`: one run recorded column by column into one buffer, which numpy then
//! owns (no copy of the record: the array's memory is the buffer the recorder wrote).

use numpy::ndarray::{Array2, ShapeBuilder};
use numpy::{PyArray1, PyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use vdyn_sim::{static_outputs, Override, Recorder};
use vdyn_study::{run_with, Catalog, ScenarioKey, StudyConfig};

use vdyn_model::{ModelAbi, ParamSet};

use crate::errors::vdyn_err;

/// The settings of one run.
pub struct Settings {
    /// ISO 8608 road class.
    pub road: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Recorded road length, m.
    pub length_m: f64,
    /// Road seed.
    pub seed: u64,
    /// RK4 step, s.
    pub dt: f64,
    /// Discarded transient, s.
    pub transient_s: f64,
}

/// Writes every recorded step into column-major `data`: column 0 the time, then each
/// output's deviation from its static value (as `vdyn simulate` writes them).
struct Columns {
    data: Vec<f64>,
    rows: usize,
    row: usize,
    statics: Vec<f64>,
}

impl Recorder for Columns {
    fn record(&mut self, t: f64, _x: &[f64], _u: &[f64], y: &[f64]) {
        let (rows, k) = (self.rows, self.row);
        if k >= rows {
            return;
        }
        self.data[k] = t;
        for (j, (v, v0)) in y.iter().zip(&self.statics).enumerate() {
            self.data[(j + 1) * rows + k] = v - v0;
        }
        self.row += 1;
    }
}

/// One run's record: `data` is (samples × (1 + outputs)) in Fortran order, so each column
/// (the time, each output) is contiguous.
#[pyclass(module = "vdyn._native", frozen)]
pub struct Run {
    data: Py<PyArray2<f64>>,
    names: Vec<&'static str>,
    statics: Vec<f64>,
    model: &'static str,
}

#[pymethods]
impl Run {
    /// The whole record, samples × (1 + outputs): column 0 is the time `t` (s), then every
    /// output as its deviation from the static value (N, m, m/s²: the spec's units).
    #[getter]
    fn data<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.data.bind(py).clone()
    }

    /// Output names, in column order after `t`.
    #[getter]
    fn names(&self) -> Vec<&'static str> {
        self.names.clone()
    }

    /// The model's name.
    #[getter]
    fn model(&self) -> &'static str {
        self.model
    }

    /// Each output's value at the static equilibrium (add it to a column for the total).
    #[getter]
    fn statics<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.statics)
    }

    /// The time of every sample, s (a view of column 0 of `data`).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.column(py, 0)
    }

    /// Every output's deviation from static, samples × outputs (a view of `data`).
    #[getter]
    fn outputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let all = pyo3::types::PySlice::full(py);
        let rest = pyo3::types::PySlice::new(py, 1, isize::MAX, 1);
        self.data.bind(py).get_item((all, rest))
    }

    /// `run["t"]` or `run[output]`: that column (a view of `data`).
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        if name == "t" {
            return self.column(py, 0);
        }
        match self.names.iter().position(|n| *n == name) {
            Some(j) => self.column(py, j + 1),
            None => Err(pyo3::exceptions::PyKeyError::new_err(format!(
                "`{name}` is not an output of `{}` (outputs: {})",
                self.model,
                self.names.join(", ")
            ))),
        }
    }

    /// The record as a pandas DataFrame over `data` itself (no copy): column `t`, then one
    /// per output.
    fn to_frame<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let mut columns = vec!["t"];
        columns.extend(&self.names);
        let kwargs = pyo3::types::PyDict::new(py);
        kwargs.set_item("columns", columns)?;
        kwargs.set_item("copy", false)?;
        py.import("pandas")?
            .getattr("DataFrame")?
            .call((self.data.bind(py),), Some(&kwargs))
    }

    fn __len__(&self, py: Python<'_>) -> usize {
        self.data.bind(py).shape()[0]
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Run({:?}, {} samples × {} outputs)",
            self.model,
            self.__len__(py),
            self.names.len()
        )
    }
}

impl Run {
    /// Column `j` of `data`, a view.
    fn column<'py>(&self, py: Python<'py>, j: usize) -> PyResult<Bound<'py, PyAny>> {
        self.data
            .bind(py)
            .get_item((pyo3::types::PySlice::full(py), j))
    }
}

/// Run model `abi` at parameters `params` (its `overrides` applied) with `s` (the
/// configuration and checks of `vdyn simulate`).
pub fn simulate(
    py: Python<'_>,
    abi: &'static ModelAbi,
    overrides: &[Override],
    params: &ParamSet,
    s: &Settings,
) -> PyResult<Run> {
    if !(s.speed_kmh.is_finite() && s.speed_kmh > 0.0) {
        return Err(vdyn_err(format!(
            "speed_kmh must be positive, got {} km/h",
            s.speed_kmh
        )));
    }
    let mut c = StudyConfig {
        models: vec![abi.name.to_string()],
        roads: vec![s.road.clone()],
        speeds_kmh: vec![s.speed_kmh],
        seeds: vec![s.seed],
        batches: 2,
        pair: None,
        length_m: s.length_m,
        dt_s: s.dt,
        transient_s: s.transient_s,
        overrides: overrides.to_vec(),
        ..StudyConfig::default()
    };
    let catalog = Catalog::new([abi]).map_err(vdyn_err)?;
    c.validate(&catalog).map_err(vdyn_err)?;
    let key = ScenarioKey {
        model: abi.name.to_string(),
        road: s.road.clone(),
        speed_kmh: s.speed_kmh,
        seed: s.seed,
        overrides: Vec::new(),
    };
    let p = params;
    let rows = usize::try_from(c.record_steps(s.speed_kmh)).map_err(vdyn_err)?;
    let cols = abi.n_output + 1;
    let len = rows.checked_mul(cols).ok_or_else(|| {
        vdyn_err(format!(
            "a record of {rows} samples × {cols} columns does not fit in memory"
        ))
    })?;
    let mut rec = Columns {
        data: vec![0.0; len],
        rows,
        row: 0,
        statics: static_outputs(p),
    };
    py.detach(|| run_with(&c, &key, p, &mut rec))
        .map_err(|e| vdyn_err(vdyn_study::ScenarioError::new(key.clone(), e)))?;
    if rec.row != rows {
        return Err(vdyn_err(format!(
            "{key}: recorded {} samples, expected {rows}",
            rec.row
        )));
    }
    let array = Array2::from_shape_vec((rows, cols).f(), rec.data).map_err(vdyn_err)?;
    Ok(Run {
        data: PyArray2::from_owned_array(py, array).unbind(),
        names: abi.outputs.to_vec(),
        statics: rec.statics,
        model: abi.name,
    })
}
