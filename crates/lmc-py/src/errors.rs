//! Errors at the Python edge, in one place: bad values are `ValueError` (naming the
//! parameter or the array element), unreadable or unwritable files `OSError`; wrong types
//! are pyo3's `TypeError`. Nothing here panics, so no `PanicException` reaches Python.
use pyo3::PyErr;
use pyo3::exceptions::{PyOSError, PyValueError};

/// `ValueError` with `e`'s message.
pub(crate) fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// `OSError` for reading and writing files, `ValueError` for bad content.
pub(crate) fn io_error(e: lmc_io::Error) -> PyErr {
    if e.is_os_error() {
        PyOSError::new_err(e.to_string())
    } else {
        value_error(e)
    }
}

/// `OSError` naming `path`.
pub(crate) fn os_error(path: &std::path::Path, e: impl std::fmt::Display) -> PyErr {
    PyOSError::new_err(format!("{}: {e}", path.display()))
}

/// `ValueError` naming element `k` of a vectorised call.
pub(crate) fn element_error(k: usize, e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("element {k}: {e}"))
}

/// `v`, or a `ValueError` naming `name` unless it is finite.
pub(crate) fn finite(name: &str, v: f64) -> Result<f64, PyErr> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(PyValueError::new_err(format!(
            "`{name}` must be finite (got {v})"
        )))
    }
}

/// Issue a `UserWarning` with `message` (an argument that changes nothing, say); raises only
/// if warnings are turned into errors.
pub(crate) fn user_warning(py: pyo3::Python<'_>, message: &str) -> pyo3::PyResult<()> {
    let c = std::ffi::CString::new(message.replace('\0', " ")).unwrap_or_default();
    PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyUserWarning>(), &c, 1)
}
