//! `lmc.TemperatureEstimator`: the magnet-temperature estimator of `lmc_io::estimator` on a
//! drive's logged samples.
use numpy::{IntoPyArray, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::value_error;
use crate::motor::PyMotor;
use lmc_core::estimator::EstimatorMode;
use lmc_io::estimator::{Estimator, LogColumns};

/// The magnet and winding temperature of a motor without a sensor, from what a drive logs
/// (module `lmc_core::estimator`): a flux observer of the q-axis voltage equation fused by a
/// Kalman filter with the lumped thermal network (`mode="fused"`), the network alone
/// (`"thermal"`, heated by the motor's loss model), or the observer alone (`"flux"`).
///
/// `thermal`: the controller's belief of the network, a dict of the motor file's
/// `[thermal]` keys over the traction default (None: the default network; `lmc.Motor` does
/// not carry a file's `[thermal]` table yet). `coolant_c`: the coolant temperature (°C);
/// `initial_c`: every node's starting temperature (None: the coolant's). The estimator takes
/// the motor's ψm (or maps) at `temp_ref_c` as right: a 1 % error of ψm reads as about 9 K
/// for NdFeB.
#[pyclass(name = "TemperatureEstimator", module = "lmc")]
pub struct PyTemperatureEstimator {
    inner: Estimator,
    coolant_c: f64,
}

fn finite_temp(name: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(value_error(format!(
            "`{name}` must be a finite temperature (°C), got {v}"
        )))
    }
}

/// A float64 column of `name`, any 1-D sequence numpy takes.
fn column<'py>(py: Python<'py>, name: &str, x: &Bound<'py, PyAny>) -> PyResult<Vec<f64>> {
    let np = py.import("numpy")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    let a = np.call_method("asarray", (x,), Some(&kwargs))?;
    let a = np.call_method1("atleast_1d", (a,))?;
    let a: PyReadonlyArray1<'_, f64> = a
        .extract()
        .map_err(|_| value_error(format!("`{name}` must be a 1-D array of numbers")))?;
    debug_assert_eq!(a.ndim(), 1);
    Ok(a.as_array().to_vec())
}

#[pymethods]
impl PyTemperatureEstimator {
    #[new]
    #[pyo3(signature = (motor, *, mode = "fused", thermal = None, coolant_c = 65.0, initial_c = None))]
    fn new(
        motor: &PyMotor,
        mode: &str,
        thermal: Option<&Bound<'_, PyAny>>,
        coolant_c: f64,
        initial_c: Option<f64>,
    ) -> PyResult<Self> {
        let mode: EstimatorMode = mode
            .parse()
            .map_err(|e| value_error(format!("`mode`: {e} (got {mode:?})")))?;
        // The motor's own `[thermal]` network (or the traction default), `thermal` over it.
        let own = motor.kind.thermal().copied().unwrap_or_default();
        let spec = match thermal {
            None => own,
            Some(t) => crate::ratings::spec_over(own, t)?,
        };
        let coolant_c = finite_temp("coolant_c", coolant_c)?;
        let initial = finite_temp("initial_c", initial_c.unwrap_or(coolant_c))?;
        let inner = Estimator::new(&motor.kind, mode, &spec.params, initial)
            .map_err(crate::errors::io_error)?;
        Ok(PyTemperatureEstimator { inner, coolant_c })
    }

    /// Run over samples `dt_s` apart: measured currents `id_a`, `iq_a` (A), the dq voltages
    /// `ud_v`, `uq_v` (V, peak, d on the magnet) the drive believes reach the motor — its
    /// command less its own dead-time compensation — and `speed_rpm`; `coolant_c` None (the
    /// constructor's), a number or one per sample. Returns numpy arrays, one value per
    /// sample: `magnet_c`, `winding_c`, `magnet_sigma_k` (the estimate's σ) and `observed`
    /// (whether the last slow step, every 0.1 s, took an observation). A NaN or ∞ sample is
    /// skipped: the observer leaves it out of its sums and the loss that heats the network
    /// (time still passes); a NaN coolant holds the last finite one. A second run continues
    /// from the state the first left. Releases the GIL.
    #[pyo3(signature = (dt_s, id_a, iq_a, ud_v, uq_v, speed_rpm, coolant_c = None))]
    #[allow(clippy::too_many_arguments)]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        dt_s: f64,
        id_a: &Bound<'py, PyAny>,
        iq_a: &Bound<'py, PyAny>,
        ud_v: &Bound<'py, PyAny>,
        uq_v: &Bound<'py, PyAny>,
        speed_rpm: &Bound<'py, PyAny>,
        coolant_c: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let cols = [
            column(py, "id_a", id_a)?,
            column(py, "iq_a", iq_a)?,
            column(py, "ud_v", ud_v)?,
            column(py, "uq_v", uq_v)?,
            column(py, "speed_rpm", speed_rpm)?,
        ];
        let coolant = match coolant_c {
            None => vec![self.coolant_c],
            Some(c) => column(py, "coolant_c", c)?,
        };
        let log = LogColumns {
            id_a: &cols[0],
            iq_a: &cols[1],
            ud_v: &cols[2],
            uq_v: &cols[3],
            speed_rpm: &cols[4],
            coolant_c: &coolant,
        };
        log.check(dt_s).map_err(value_error)?;
        let inner = &mut self.inner;
        let out = py
            .detach(|| inner.run(dt_s, &log))
            .map_err(crate::errors::io_error)?;
        let d = PyDict::new(py);
        d.set_item("magnet_c", out.magnet_c.into_pyarray(py))?;
        d.set_item("winding_c", out.winding_c.into_pyarray(py))?;
        d.set_item("magnet_sigma_k", out.magnet_sigma_k.into_pyarray(py))?;
        d.set_item("observed", out.observed.into_pyarray(py))?;
        Ok(d)
    }

    /// The magnet estimate now (°C).
    #[getter]
    fn magnet_c(&self) -> f64 {
        self.inner.magnet_c()
    }

    /// The winding estimate now (°C).
    #[getter]
    fn winding_c(&self) -> f64 {
        self.inner.winding_c()
    }

    /// The mode: "fused", "thermal" or "flux".
    #[getter]
    fn mode(&self) -> &'static str {
        self.inner.mode().name()
    }

    fn __repr__(&self) -> String {
        format!(
            "TemperatureEstimator(mode={:?}, magnet_c={:.2}, winding_c={:.2})",
            self.inner.mode().name(),
            self.inner.magnet_c(),
            self.inner.winding_c()
        )
    }
}
