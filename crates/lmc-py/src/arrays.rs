//! numpy broadcasting at the edge of the vectorised calls: inputs of any shape broadcast
//! like numpy (`np.broadcast_arrays`), flattened for Rust, results reshaped back.
use numpy::{
    Element, IntoPyArray, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods,
};
use pyo3::prelude::*;

/// Inputs broadcast to one shape, each flattened (C order) into a `Vec`.
pub(crate) struct Broadcast<T> {
    /// The broadcast shape.
    pub shape: Vec<usize>,
    /// One flattened column per input, in order.
    pub columns: Vec<Vec<T>>,
}

/// Broadcast `inputs` (anything `np.asarray` takes) as numpy does, as arrays of `dtype`
/// (`"float64"`, `"float32"`). A shape mismatch is numpy's `ValueError`.
pub(crate) fn broadcast<T: Element + Copy>(
    py: Python<'_>,
    dtype: &str,
    inputs: &[&Bound<'_, PyAny>],
) -> PyResult<Broadcast<T>> {
    let np = py.import("numpy")?;
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("dtype", dtype)?;
    let arrays = inputs
        .iter()
        .map(|x| np.call_method("asarray", (x,), Some(&kwargs)))
        .collect::<PyResult<Vec<_>>>()?;
    let b = np.call_method1("broadcast_arrays", pyo3::types::PyTuple::new(py, arrays)?)?;
    let mut shape = Vec::new();
    let mut columns = Vec::new();
    for a in b.try_iter()? {
        let a = np.call_method1("ascontiguousarray", (a?,))?;
        let a: PyReadonlyArrayDyn<'_, T> = a.extract()?;
        shape = a.shape().to_vec();
        columns.push(a.as_array().iter().copied().collect());
    }
    Ok(Broadcast { shape, columns })
}

/// `values` as a numpy array of `shape`.
pub(crate) fn shaped<'py, T: Element>(
    py: Python<'py>,
    values: Vec<T>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
    let a = values.into_pyarray(py);
    a.reshape(shape.to_vec())
}
