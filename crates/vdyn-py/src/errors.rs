//! Python exceptions: `vdyn.VdynError` for every refused setting or failed run (the message
//! is the command line's), and its subclass `vdyn.SpecError` for a spec with errors, which
//! carries the first error's location.

use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use vdyn_spec::Report;

pyo3::create_exception!(
    vdyn,
    VdynError,
    PyException,
    "A setting vdyn refused or a run that failed; the message says which and why."
);
pyo3::create_exception!(
    vdyn,
    SpecError,
    VdynError,
    "A spec file with errors: `file`, `line`, `column` and `message` of the first located error; `diagnostics` lists every error; str() is the full report with carets."
);

/// Any error with a message as a `VdynError`.
pub fn vdyn_err(e: impl std::fmt::Display) -> PyErr {
    VdynError::new_err(e.to_string())
}

/// A spec's report as a `SpecError` with the location of its first located error.
pub fn spec_err(py: Python<'_>, report: &Report) -> PyErr {
    let err = SpecError::new_err(report.to_string());
    if let Err(e) = fill(py, &err, report) {
        return e;
    }
    err
}

fn fill(py: Python<'_>, err: &PyErr, report: &Report) -> PyResult<()> {
    let value = err.value(py);
    let mut diagnostics = Vec::new();
    for d in &report.diagnostics {
        let item = PyDict::new(py);
        item.set_item("message", &d.message)?;
        item.set_item("help", d.help.as_deref())?;
        let located = d.span.filter(|s| report.sources.file(s.file).is_some());
        let (file, line, column) = match located {
            Some(span) => {
                let (line, column) = report.sources.line_col(span);
                let file = report.sources.file(span.file).map(|f| f.display.clone());
                (file, Some(line), Some(column))
            }
            None => (None, None, None),
        };
        item.set_item("file", file)?;
        item.set_item("line", line)?;
        item.set_item("column", column)?;
        diagnostics.push(item);
    }
    let first = diagnostics
        .iter()
        .find(|d| {
            d.get_item("line")
                .ok()
                .flatten()
                .is_some_and(|l| !l.is_none())
        })
        .or(diagnostics.first());
    for key in ["file", "line", "column", "message"] {
        let v = match first {
            Some(d) => d.get_item(key)?.map(Bound::unbind),
            None => None,
        };
        value.setattr(key, v)?;
    }
    value.setattr("diagnostics", diagnostics)?;
    Ok(())
}
