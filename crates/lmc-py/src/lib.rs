//! Python bindings of lmc: the native module `lmc._lmc` behind the `lmc` package.
//!
//! | module | content |
//! |---|---|
//! | `errors` | the one place errors are made: `ValueError` naming the parameter or element, `OSError` for files |
//! | `arrays` | numpy broadcasting of the vectorised calls |
//! | `results` | what the calls return (`OperatingPoint(s)`, `LossBreakdown`, `Lookup(s)`), names with units |
//! | `motor` | `lmc.Motor`: either kind through the machine seam |
//! | `ratings` | the motor's `[thermal]` table from Python, `Motor.thermal_envelope` |
//! | `table` | `lmc.Table`: the per-tick table of either kind |
//! | `sim` | `lmc.simulate` |
//! | `estimator` | `lmc.TemperatureEstimator`: the magnet temperature from a drive's log |
//! | `log` | `lmc.read_mcap`'s native half: a log read into numpy columns |
//!
//! The per-tick lookup never raises: it saturates and flags, as on the firmware path.
use pyo3::prelude::*;

mod arrays;
mod errors;
mod estimator;
mod log;
mod motor;
mod ratings;
mod results;
mod sim;
mod table;

/// Flag bits of `Table.lookup(...).flags` (see `lmc_core::table::Flags`).
const FLAGS: [(&str, lmc_core::Flags); 10] = [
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
    (
        "FLAG_TEMPERATURE_CLAMPED",
        lmc_core::Flags::TEMPERATURE_CLAMPED,
    ),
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
    m.add_class::<results::PyOperatingPoint>()?;
    m.add_class::<results::PyOperatingPoints>()?;
    m.add_class::<results::PyLossBreakdown>()?;
    m.add_class::<table::PyTable>()?;
    m.add_class::<results::PyLookup>()?;
    m.add_class::<results::PyLookups>()?;
    m.add_class::<estimator::PyTemperatureEstimator>()?;
    m.add_function(wrap_pyfunction!(flag_names, m)?)?;
    m.add_function(wrap_pyfunction!(sim::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(log::read_log, m)?)?;
    m.add("SIMULATE_KEYS", sim::summary_keys())?;
    for (name, f) in FLAGS {
        m.add(name, f.bits())?;
    }
    let params: Vec<(&str, &str, &str)> = lmc_core::Param::ALL
        .iter()
        .map(|p| (p.name(), p.unit(), p.doc()))
        .collect();
    m.add("PARAMETERS", params)?;
    let flux_params: Vec<(&str, &str, &str, Option<f64>)> =
        lmc_core::fluxmap::params::FluxMapParam::ALL
            .iter()
            .map(|p| (p.name(), p.unit(), p.doc(), p.default()))
            .collect();
    m.add("FLUX_MAP_PARAMETERS", flux_params)?;
    let inverter_params: Vec<(&str, &str, &str)> = lmc_core::inverter::InverterParam::ALL
        .iter()
        .map(|p| (p.name(), p.unit(), p.doc()))
        .collect();
    m.add("INVERTER_PARAMETERS", inverter_params)?;
    m.add("REGIONS", lmc_core::ActiveConstraint::NAMES.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
