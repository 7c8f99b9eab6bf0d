//! `vdyn.Model`: one model (compiled in, or a spec compiled by the JIT) with its parameter
//! overrides, and what can be asked of it: parameters, statics, modes, a simulation, exports.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use vdyn_codegen::export::{self, fmu, ExportError};
use vdyn_codegen::kernel::identity::content_hash;
use vdyn_codegen::kernel::KernelDesc;
use vdyn_model::{ModelAbi, ParamSet};
use vdyn_sim::{build_params, Override};
use vdyn_study::{check_overrides, Catalog};

use crate::errors::{spec_err, vdyn_err};
use crate::library;

/// Where a model comes from.
#[derive(Clone)]
enum Origin {
    /// `vdyn_kernels::MODELS`.
    CompiledIn,
    /// A spec file, compiled while the program runs; its description kept for exports.
    Spec {
        path: PathBuf,
        desc: Arc<KernelDesc>,
    },
}

/// A vehicle model: its kernel, its parameter overrides and the parameter set they give.
#[pyclass(module = "vdyn._native", frozen)]
pub struct Model {
    pub(crate) abi: &'static ModelAbi,
    pub(crate) overrides: Vec<Override>,
    pub(crate) params: ParamSet,
    origin: Origin,
}

/// One parameter of a model, as its spec gives it.
#[pyclass(module = "vdyn._native", frozen, get_all)]
pub struct Param {
    /// Parameter name, as in the spec.
    pub name: String,
    /// Value in this model (its override, or the spec default; derived values computed).
    pub value: f64,
    /// Unit, as written in the spec (SI).
    pub unit: String,
    /// Where the value comes from: `paper`, `derived`, `typical` or `assumed`.
    pub source: String,
    /// The spec's one-line source or justification.
    pub note: String,
    /// The spec's plausible range `(lo, hi)` in `unit`, or None.
    pub range: Option<(f64, f64)>,
    /// True when computed from other parameters (it cannot be set).
    pub derived: bool,
}

#[pymethods]
impl Param {
    fn __repr__(&self) -> String {
        let range = self
            .range
            .map_or(String::new(), |(lo, hi)| format!(", range=({lo}, {hi})"));
        format!(
            "Param({}={} {}, source={}{range})",
            self.name, self.value, self.unit, self.source
        )
    }
}

impl Model {
    /// A model with no overrides.
    fn new(abi: &'static ModelAbi, origin: Origin) -> PyResult<Self> {
        let params = build_params(abi, &[]).map_err(vdyn_err)?;
        Ok(Model {
            abi,
            overrides: Vec::new(),
            params,
            origin,
        })
    }

    /// Every compiled-in model.
    pub fn compiled_in() -> PyResult<Vec<Model>> {
        vdyn_kernels::MODELS
            .iter()
            .map(|m| Model::new(m, Origin::CompiledIn))
            .collect()
    }

    /// Read, check, generate and compile the spec at `path` (includes and parts beside it,
    /// then in the shipped library); the spec's warnings are Python warnings.
    pub fn load(py: Python<'_>, path: &Path) -> PyResult<Model> {
        let options = library::load_options().map_err(vdyn_err)?;
        let described = py
            .detach(|| {
                vdyn_spec::load_with(path, &options).and_then(|spec| vdyn_codegen::describe(&spec))
            })
            .map_err(|report| spec_err(py, &report))?;
        if !described.warnings.diagnostics.is_empty() {
            let text = std::ffi::CString::new(described.warnings.to_string().replace('\0', ""))
                .unwrap_or_default();
            let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
            PyErr::warn(py, &category, &text, 1)?;
        }
        let desc = Arc::new(described.desc);
        let abi = py
            .detach(|| vdyn_jit::compile(&desc))
            .map_err(|e| vdyn_err(format!("{}: {e}", path.display())))?;
        Model::new(
            abi,
            Origin::Spec {
                path: path.to_path_buf(),
                desc,
            },
        )
    }

    /// The kernel description to export: a spec's own, or for a compiled-in model its
    /// shipped spec, refused unless it still describes the compiled-in model (equal content
    /// hashes, as `vdyn export` checks).
    fn description(&self) -> PyResult<Arc<KernelDesc>> {
        if !self.overrides.is_empty() {
            return Err(vdyn_err(format!(
                "`{}` has parameter overrides ({}), which an export does not hold: export the model without with_params() and set the parameters in the exported code or FMU",
                self.abi.name,
                self.overrides.iter().map(|o| o.name.as_str()).collect::<Vec<_>>().join(", ")
            )));
        }
        match &self.origin {
            Origin::Spec { desc, .. } => Ok(desc.clone()),
            Origin::CompiledIn => {
                let spec = library::dir()
                    .map_err(vdyn_err)?
                    .join(format!("{}.toml", self.abi.name));
                let d = export::describe(&spec).map_err(export_err)?;
                let on_disk = content_hash(&d);
                if on_disk != self.abi.content_hash {
                    return Err(vdyn_err(format!(
                        "{} no longer describes the compiled-in model `{}` (content hash {on_disk} on disk, {} compiled in)",
                        spec.display(),
                        self.abi.name,
                        self.abi.content_hash
                    )));
                }
                Ok(Arc::new(d))
            }
        }
    }
}

/// An export error as a `VdynError` (a spec's report included in the message).
fn export_err(e: ExportError) -> PyErr {
    match e {
        ExportError::Spec(report) => vdyn_err(format!("the spec does not generate:\n{report}")),
        e => vdyn_err(e),
    }
}

#[pymethods]
impl Model {
    /// Model name (the spec's `[model] name`).
    #[getter]
    fn name(&self) -> &'static str {
        self.abi.name
    }

    /// The model's one-line description from its spec.
    #[getter]
    fn doc(&self) -> &'static str {
        self.abi.doc
    }

    /// The model's identity by content (what a study keys its results on).
    #[getter]
    fn content_hash(&self) -> &'static str {
        self.abi.content_hash
    }

    /// `"compiled in"`, or the spec file the model was compiled from.
    #[getter]
    fn source(&self) -> String {
        match &self.origin {
            Origin::CompiledIn => "compiled in".into(),
            Origin::Spec { path, .. } => path.display().to_string(),
        }
    }

    /// Generalized coordinates, in state order (the state is `[q, q̇]`).
    #[getter]
    fn coordinates(&self) -> Vec<&'static str> {
        self.abi.coordinates.to_vec()
    }

    /// Unit of each coordinate (`m` or `rad`).
    #[getter]
    fn coordinate_units(&self) -> Vec<&'static str> {
        self.abi.coordinate_units.to_vec()
    }

    /// Named outputs, in the order of `simulate`'s columns.
    #[getter]
    fn outputs(&self) -> Vec<&'static str> {
        self.abi.outputs.to_vec()
    }

    /// Axle names, front to rear.
    #[getter]
    fn axles(&self) -> Vec<&'static str> {
        self.abi.axles.to_vec()
    }

    /// Operations per derivatives call.
    #[getter]
    fn ops(&self) -> usize {
        self.abi.ops
    }

    /// The parameter overrides of this model (`with_params`), name → value.
    #[getter]
    fn overrides<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for o in &self.overrides {
            d.set_item(&o.name, o.value)?;
        }
        Ok(d)
    }

    /// Every parameter, name → `Param` (value in this model, unit, source, note, range).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for info in self.abi.params {
            let p = Param {
                name: info.name.into(),
                value: self.params.get(info.name).unwrap_or(f64::NAN),
                unit: info.unit.into(),
                source: info.provenance.as_str().into(),
                note: info.note.into(),
                range: info.range.map(|[lo, hi]| (lo, hi)),
                derived: info.derived,
            };
            d.set_item(info.name, Py::new(py, p)?)?;
        }
        Ok(d)
    }

    /// This model with parameters set (in the spec's units): `with_params(c_tyre=4000.0)`.
    /// The checks of `vdyn --set`: the model must have each parameter, derived ones cannot
    /// be set, and the statics must solve with the values; later values replace earlier.
    #[pyo3(signature = (**overrides))]
    fn with_params(&self, overrides: Option<&Bound<'_, PyDict>>) -> PyResult<Model> {
        let mut all = self.overrides.clone();
        for (k, v) in overrides.into_iter().flatten() {
            let name: String = k.extract()?;
            let value: f64 = v.extract()?;
            // Parsed as `--set name=value` is (a value that is not finite is refused).
            let o: Override = format!("{name}={value}").parse().map_err(vdyn_err)?;
            all.retain(|e| e.name != o.name);
            all.push(o);
        }
        let catalog = Catalog::new([self.abi]).map_err(vdyn_err)?;
        check_overrides(&catalog, &[self.abi.name.to_string()], &all).map_err(vdyn_err)?;
        let params = build_params(self.abi, &all).map_err(vdyn_err)?;
        Ok(Model {
            abi: self.abi,
            overrides: all,
            params,
            origin: self.origin.clone(),
        })
    }

    /// Static equilibrium: each coordinate's value (m or rad, in `coordinates` order) with
    /// the road at zero and gravity acting.
    fn equilibrium<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let x = self.params.equilibrium();
        PyArray1::from_slice(py, &x[..self.abi.n_coord.min(x.len())])
    }

    /// Static load of each axle at the equilibrium, N (in `axles` order).
    fn axle_loads<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, vdyn_analysis::static_axle_loads(&self.params))
    }

    /// The modes of the model linearised at its equilibrium, slowest first, as a dict of
    /// arrays: `natural_hz`, `damped_hz` (Hz), `damping_ratio` (1), `kind` (heave, pitch,
    /// roll, rotation, internal), `dominant` (coordinates with ≥ 10 % of the kinetic
    /// energy) and `participation` (modes × coordinates, energy shares summing to 1).
    fn modes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let modes = py
            .detach(|| vdyn_analysis::modes(&self.params))
            .map_err(|e| vdyn_err(format!("the modes of `{}`: {e:?}", self.abi.name)))?;
        let coords = self.abi.coordinates;
        let mut share = vec![0.0; modes.len() * coords.len()];
        for (i, m) in modes.iter().enumerate() {
            for (name, s) in &m.participation {
                if let Some(j) = coords.iter().position(|c| c == name) {
                    share[i * coords.len() + j] = *s;
                }
            }
        }
        let d = PyDict::new(py);
        let col = |f: fn(&vdyn_analysis::Mode) -> f64| modes.iter().map(f).collect::<Vec<_>>();
        d.set_item("natural_hz", PyArray1::from_vec(py, col(|m| m.natural_hz)))?;
        d.set_item("damped_hz", PyArray1::from_vec(py, col(|m| m.damped_hz)))?;
        d.set_item(
            "damping_ratio",
            PyArray1::from_vec(py, col(|m| m.damping_ratio)),
        )?;
        d.set_item(
            "kind",
            PyList::new(py, modes.iter().map(vdyn_analysis::Mode::kind))?,
        )?;
        d.set_item(
            "dominant",
            PyList::new(py, modes.iter().map(|m| m.dominant(0.1)))?,
        )?;
        let participation = PyArray1::from_vec(py, share).reshape([modes.len(), coords.len()])?;
        d.set_item("participation", participation)?;
        Ok(d)
    }

    /// One run (see `vdyn.Run`): the model from its equilibrium on ISO 8608 road `road`
    /// at `speed_kmh`, the record `length_m` long after a `transient_s` transient, RK4 at
    /// `dt` s — the run `vdyn simulate` makes with the same settings, to the bit.
    #[allow(clippy::too_many_arguments)] // Python's keyword arguments
    #[pyo3(signature = (road, speed_kmh, length_m=vdyn_study::DEFAULT_LENGTH_M, seed=1, dt=vdyn_study::DEFAULT_DT_S, transient_s=vdyn_study::DEFAULT_TRANSIENT_S))]
    fn simulate(
        &self,
        py: Python<'_>,
        road: String,
        speed_kmh: f64,
        length_m: f64,
        seed: u64,
        dt: f64,
        transient_s: f64,
    ) -> PyResult<crate::run::Run> {
        let settings = crate::run::Settings {
            road,
            speed_kmh,
            length_m,
            seed,
            dt,
            transient_s,
        };
        crate::run::simulate(py, self.abi, &self.overrides, &self.params, &settings)
    }

    /// Write the model as C99 (`NAME.h`, `NAME.c`) into directory `dir`; the files written.
    fn export_c(&self, py: Python<'_>, dir: PathBuf) -> PyResult<Vec<PathBuf>> {
        let d = self.description()?;
        py.detach(|| export::write_c(&d, &dir)).map_err(export_err)
    }

    /// Write the model as an FMI 2.0 FMU (Model Exchange and Co-Simulation) to `path`,
    /// with a linux64 binary (`$CC`, default cc) and a win64 one when MinGW-w64 is
    /// installed; returns the platforms it has binaries for.
    fn export_fmu(&self, py: Python<'_>, path: PathBuf) -> PyResult<Vec<String>> {
        let d = self.description()?;
        let built = py
            .detach(|| fmu::write(&d, &path, &fmu::Options::from_env()))
            .map_err(export_err)?;
        Ok(built.platforms)
    }

    fn __repr__(&self) -> String {
        let overrides: Vec<String> = self
            .overrides
            .iter()
            .map(|o| format!("{}={}", o.name, o.value))
            .collect();
        format!(
            "Model({:?}, {} coordinates, {} outputs, {}{})",
            self.abi.name,
            self.abi.n_coord,
            self.abi.n_output,
            self.source(),
            if overrides.is_empty() {
                String::new()
            } else {
                format!(", {}", overrides.join(", "))
            }
        )
    }
}
