//! The motor's `[thermal]` table from Python and its electro-thermal ratings
//! (`Motor.thermal`, `Motor.with_thermal`, `Motor.thermal_envelope`).
use lmc_core::rating::{HeatCorners, Hold, rated_torque};
use lmc_io::AnyMotor;
use lmc_io::ratings::{RatingOverrides, rating_setup};
use lmc_io::thermal_file::{ThermalSpec, spec_with};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::arrays::{broadcast, shaped};
use crate::errors::{element_error, io_error, value_error};

/// A `thermal={...}` dict over `base`: the network's keys, `coolant_temp_c`,
/// `winding_max_c`, `magnet_max_c`; a `ValueError` names an unknown key or a bad value.
pub(crate) fn spec_over(base: ThermalSpec, t: &Bound<'_, PyAny>) -> PyResult<ThermalSpec> {
    let d = t
        .cast::<PyDict>()
        .map_err(|_| value_error(format!("`thermal` must be a dict of numbers (got {t})")))?;
    let mut pairs = Vec::new();
    for (k, v) in d.iter() {
        let k: String = k.extract()?;
        let v: f64 = v
            .extract()
            .map_err(|_| value_error(format!("`thermal` key `{k}` must be a number (got {v})")))?;
        pairs.push((k, v));
    }
    spec_with(base, pairs.iter().map(|(k, v)| (k.as_str(), *v))).map_err(value_error)
}

/// The spec as a dict (the keys of a motor file's `[thermal]`).
pub(crate) fn spec_dict<'py>(py: Python<'py>, s: &ThermalSpec) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in s.keyed() {
        d.set_item(k, v)?;
    }
    Ok(d)
}

/// The keywords of `Motor.thermal_envelope` but `speed_rpm`.
pub(crate) struct EnvelopeArgs<'a, 'py> {
    pub duration_s: Option<f64>,
    pub coolant_c: Option<f64>,
    pub winding_max_c: Option<f64>,
    pub magnet_max_c: Option<f64>,
    pub thermal: Option<&'a Bound<'py, PyAny>>,
    pub vdc: Option<f64>,
}

/// `Motor.thermal_envelope`: the rated torque (N·m) at each speed, in parallel without the
/// GIL, shaped like `speed_rpm` (a float for a number).
pub(crate) fn thermal_envelope<'py>(
    py: Python<'py>,
    motor: &AnyMotor,
    speed_rpm: &Bound<'py, PyAny>,
    a: EnvelopeArgs<'_, 'py>,
) -> PyResult<Bound<'py, PyAny>> {
    let base = motor.thermal().copied().unwrap_or_default();
    let network = a.thermal.map(|t| spec_over(base, t)).transpose()?;
    let overrides = RatingOverrides {
        network: network.map(|s| s.params),
        coolant_c: a.coolant_c.or(network.map(|s| s.coolant_temp_c)),
        winding_max_c: a.winding_max_c.or(network.map(|s| s.limits.winding_max_c)),
        magnet_max_c: a.magnet_max_c.or(network.map(|s| s.limits.magnet_max_c)),
        vdc: a.vdc,
    };
    let setup = rating_setup(motor, &overrides).map_err(io_error)?;
    let hold = Hold::of(a.duration_s).map_err(value_error)?;
    let b = broadcast::<f64, 1>(py, "float64", [speed_rpm])?;
    let [speeds] = b.columns();
    let corners = HeatCorners::new(motor, &setup).map_err(io_error)?;
    let r: Result<Vec<f64>, _> = py.detach(|| {
        speeds
            .par_iter()
            .enumerate()
            .map(|(k, &n)| {
                rated_torque(&corners, &setup, hold, n.abs())
                    .map(|r| r.torque_nm)
                    .map_err(|e| (k, e))
            })
            .collect()
    });
    let torques = r.map_err(|(k, e)| element_error(k, e))?;
    match (speed_rpm.extract::<f64>(), torques.as_slice()) {
        (Ok(_), [one]) => Ok(one.into_pyobject(py)?.into_any()),
        _ => Ok(shaped(py, torques, &b.shape)?.into_any()),
    }
}
