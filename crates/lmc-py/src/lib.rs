//! Python bindings of lmc: the native module `lmc._lmc` behind the `lmc` package.
//!
//! Errors at this edge: invalid motor parameters and non-finite inputs of the exact solver
//! raise `ValueError` naming the parameter; unreadable files raise `OSError`; a corrupted
//! table file raises `ValueError`. The per-tick lookup never raises: it saturates and
//! flags, as on the firmware path.
use pyo3::prelude::*;

mod motor;
mod sim;
mod table;

/// Flag bits of `Table.lookup(...).flags` (see `lmc_core::table::Flags`).
const FLAGS: [(&str, lmc_core::Flags); 9] = [
    ("FLAG_TORQUE_INVALID", lmc_core::Flags::TORQUE_INVALID),
    ("FLAG_SPEED_INVALID", lmc_core::Flags::SPEED_INVALID),
    ("FLAG_VDC_INVALID", lmc_core::Flags::VDC_INVALID),
    (
        "FLAG_SPEED_BEYOND_TABLE",
        lmc_core::Flags::SPEED_BEYOND_TABLE,
    ),
    ("FLAG_VOLTAGE_LIMITED", lmc_core::Flags::VOLTAGE_LIMITED),
    ("FLAG_CURRENT_LIMITED", lmc_core::Flags::CURRENT_LIMITED),
    ("FLAG_DERATED", lmc_core::Flags::DERATED),
    ("FLAG_UNREACHABLE", lmc_core::Flags::UNREACHABLE),
    ("FLAG_FALLBACK", lmc_core::Flags::FALLBACK),
];

/// The names of the flag bits set in `flags`.
#[pyfunction]
fn flag_names(flags: u32) -> Vec<&'static str> {
    FLAGS
        .iter()
        .filter(|(_, f)| u32::from(f.bits()) & flags != 0)
        .map(|(n, _)| &n[5..])
        .collect()
}

/// The native module.
#[pymodule]
fn _lmc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<motor::PyMotor>()?;
    m.add_class::<motor::PyOperatingPoint>()?;
    m.add_class::<motor::PyLossBreakdown>()?;
    m.add_class::<table::PyTable>()?;
    m.add_class::<table::PyLookup>()?;
    m.add_function(wrap_pyfunction!(flag_names, m)?)?;
    m.add_function(wrap_pyfunction!(sim::simulate, m)?)?;
    m.add("SIMULATE_KEYS", sim::summary_keys())?;
    for (name, f) in FLAGS {
        m.add(name, f.bits())?;
    }
    let params: Vec<(&str, &str, &str)> = lmc_core::Param::ALL
        .iter()
        .map(|p| (p.name(), p.unit(), p.doc()))
        .collect();
    m.add("PARAMETERS", params)?;
    m.add("REGIONS", lmc_core::ActiveConstraint::NAMES.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
