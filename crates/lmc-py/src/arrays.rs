//! numpy broadcasting at the edge of the vectorised calls: inputs of any shape broadcast
//! like numpy (`np.broadcast_arrays`), flattened for Rust, results reshaped back.
use numpy::{
    Element, IntoPyArray, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods,
};
use pyo3::prelude::*;

/// `N` inputs broadcast to one shape, each a C-contiguous numpy array read in place.
pub(crate) struct Broadcast<'py, T: Element, const N: usize> {
    /// The broadcast shape.
    pub shape: Vec<usize>,
    arrays: [PyReadonlyArrayDyn<'py, T>; N],
}

impl<T: Element, const N: usize> Broadcast<'_, T, N> {
    /// The inputs flattened (C order), borrowed from numpy's buffers: no copy (`broadcast`
    /// made them contiguous, so every column has `shape`'s element count).
    pub fn columns(&self) -> [&[T]; N] {
        self.arrays
            .each_ref()
            .map(|a| a.as_slice().unwrap_or_default())
    }
}

/// Broadcast `inputs` (anything `np.asarray` takes) as numpy does, as C-contiguous arrays of
/// `dtype` (`"float64"`, `"float32"`; a contiguous input of that dtype is not copied). A
/// shape mismatch is numpy's `ValueError`.
pub(crate) fn broadcast<'py, T: Element, const N: usize>(
    py: Python<'py>,
    dtype: &str,
    inputs: [&Bound<'py, PyAny>; N],
) -> PyResult<Broadcast<'py, T, N>> {
    let np = py.import("numpy")?;
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("dtype", dtype)?;
    let arrays = inputs
        .iter()
        .map(|x| np.call_method("asarray", (x,), Some(&kwargs)))
        .collect::<PyResult<Vec<_>>>()?;
    let b = np.call_method1("broadcast_arrays", pyo3::types::PyTuple::new(py, arrays)?)?;
    let mut read = Vec::with_capacity(N);
    for a in b.try_iter()? {
        let a = np.call_method1("ascontiguousarray", (a?,))?;
        let a: PyReadonlyArrayDyn<'py, T> = a.extract()?;
        if a.as_slice().is_err() {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "numpy.ascontiguousarray returned a non-contiguous array",
            ));
        }
        read.push(a);
    }
    let shape = read.first().map_or_else(Vec::new, |a| a.shape().to_vec());
    let arrays = <[_; N]>::try_from(read).map_err(|_| {
        pyo3::exceptions::PyValueError::new_err("numpy.broadcast_arrays changed the input count")
    })?;
    Ok(Broadcast { shape, arrays })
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
