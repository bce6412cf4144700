//! `lmc.read_mcap`'s native half: an lmc-sim log read into numpy columns.
use std::path::PathBuf;

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::value_error;

/// Read the MCAP log at `path` into `{topic: {"t_s": array, field: array, ...}}` (float64
/// arrays); `progress(done, total)` (messages), when given, is called every 65 536 messages
/// and at the end. A file that is not an lmc-sim log is a `ValueError` naming it.
#[pyfunction]
#[pyo3(signature = (path, progress = None))]
pub fn read_log<'py>(
    py: Python<'py>,
    path: PathBuf,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut failed = None;
    let log = lmc_sim::log::read(&path, |done, total| {
        if let (Some(f), None) = (&progress, &failed) {
            failed = f.call1((done, total)).err();
        }
    });
    if let Some(e) = failed {
        return Err(e);
    }
    let log = log.map_err(|e| value_error(e.to_string()))?;
    let out = PyDict::new(py);
    for (topic, columns) in log {
        let d = PyDict::new(py);
        d.set_item("t_s", columns.t_s.into_pyarray(py))?;
        for (field, values) in columns.fields {
            d.set_item(field, values.into_pyarray(py))?;
        }
        out.set_item(topic, d)?;
    }
    Ok(out)
}
