//! `lmc.Motor`: motor parameters, the exact solver and the model, from Python.
use lmc_core::MachineModel;
use std::path::PathBuf;

use lmc_core::Param;
use lmc_core::quartic::{Quartic, loss_slope_on_curve};
use lmc_core::{ActiveConstraint, Motor, MotorParams, OperatingPoint, SolveError};
use std::sync::Arc;

use lmc_io::{MotorSpec, NamedMotor, load_motor_spec, parse_motor_spec, parse_motor_spec_texts};

use lmc_io::AnyMotor;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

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

/// A motor as plain text: its TOML and, for a flux-map motor, the map's CSV.
type MotorTexts = (String, Option<String>);

/// A validated motor (SI units; currents are peak dq amplitudes; `poles` is the number of
/// poles, not pole pairs). Construct with keywords, `Motor.paper()` or `Motor.from_toml(path)`.
#[pyclass(name = "Motor", module = "lmc._lmc", frozen)]
#[derive(Clone)]
pub struct PyMotor {
    pub(crate) name: String,
    pub(crate) kind: AnyMotor,
}

/// The loss-minimizing operating point of `Motor.optimal_current`.
#[pyclass(name = "OperatingPoint", module = "lmc._lmc", frozen, get_all)]
#[derive(Clone)]
pub struct PyOperatingPoint {
    /// d current (A, peak).
    pub id: f64,
    /// q current (A, peak).
    pub iq: f64,
    /// Torque achieved (N·m).
    pub torque_nm: f64,
    /// Torque requested (N·m).
    pub requested_torque_nm: f64,
    /// Total loss (W).
    pub loss_w: f64,
    /// Copper loss (W).
    pub copper_w: f64,
    /// Iron loss (W).
    pub iron_w: f64,
    /// Stray loss (W).
    pub stray_w: f64,
    /// Peak phase voltage (V).
    pub voltage_v: f64,
    /// Peak current (A).
    pub current_a: f64,
    /// False when the request was beyond the envelope and derated to it.
    pub feasible: bool,
    /// Active limits: "interior", "voltage", "current" or "voltage+current".
    pub region: &'static str,
}

#[pymethods]
impl PyOperatingPoint {
    fn __repr__(&self) -> String {
        format!(
            "OperatingPoint(id={:.3}, iq={:.3}, torque_nm={:.3}, loss_w={:.2}, feasible={}, region='{}')",
            self.id,
            self.iq,
            self.torque_nm,
            self.loss_w,
            if self.feasible { "True" } else { "False" },
            self.region
        )
    }
}

impl From<OperatingPoint> for PyOperatingPoint {
    fn from(op: OperatingPoint) -> Self {
        PyOperatingPoint {
            id: op.id_a,
            iq: op.iq_a,
            torque_nm: op.torque_nm,
            requested_torque_nm: op.requested_torque_nm,
            loss_w: op.loss.total_w,
            copper_w: op.loss.copper_w,
            iron_w: op.loss.iron_w,
            stray_w: op.loss.stray_w,
            voltage_v: op.voltage_v,
            current_a: op.current_a,
            feasible: !op.derated,
            region: op.constraint.name(),
        }
    }
}

/// Loss breakdown (W) of `Motor.loss`.
#[pyclass(name = "LossBreakdown", module = "lmc._lmc", frozen, get_all)]
#[derive(Clone)]
pub struct PyLossBreakdown {
    /// Copper loss (W), eq. 6.
    pub copper: f64,
    /// Iron loss (W), eq. 7.
    pub iron: f64,
    /// Stray loss (W), eq. 8.
    pub stray: f64,
    /// Total (W), eq. 9.
    pub total: f64,
}

#[pymethods]
impl PyLossBreakdown {
    fn __repr__(&self) -> String {
        format!(
            "LossBreakdown(copper={:.3}, iron={:.3}, stray={:.3}, total={:.3})",
            self.copper, self.iron, self.stray, self.total
        )
    }
}

/// The index of `c` in `ActiveConstraint::ALL` (= `lmc.REGIONS`).
fn constraint_code(c: ActiveConstraint) -> u8 {
    ActiveConstraint::ALL
        .iter()
        .position(|&a| a == c)
        .unwrap_or(0) as u8
}

/// `ValueError` unless all lengths are equal (the Python wrappers broadcast first).
pub(crate) fn same_len(lens: &[usize]) -> PyResult<()> {
    if lens.windows(2).all(|w| w[0] == w[1]) {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "arrays must have the same length (got {lens:?})"
        )))
    }
}

/// Set `param` from a Python value: an `int` for counts (`poles`), a real number otherwise.
fn set_param(p: &mut MotorParams, param: Param, value: &Bound<'_, PyAny>) -> PyResult<()> {
    let name = param.name();
    let v = if param.is_count() {
        let n: i64 = value.extract().map_err(|_| {
            value_error(format!(
                "motor parameter `{name}` must be an int (got {value})"
            ))
        })?;
        n as f64
    } else {
        value.extract::<f64>().map_err(|_| {
            value_error(format!(
                "motor parameter `{name}` must be a number (got {value})"
            ))
        })?
    };
    if p.set(param, v) {
        Ok(())
    } else {
        Err(value_error(format!(
            "motor parameter `{name}` must be an even number >= 2 (got {v})"
        )))
    }
}

fn finite(name: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(PyValueError::new_err(format!(
            "`{name}` must be finite (got {v})"
        )))
    }
}

impl PyMotor {
    fn vdc_or_default(&self, vdc: Option<f64>) -> f64 {
        vdc.unwrap_or(self.kind.drive().vdc)
    }

    fn constant_motor(name: String, motor: Motor) -> Self {
        PyMotor {
            name,
            kind: AnyMotor::Constant(motor),
        }
    }

    fn of_spec(spec: MotorSpec) -> Self {
        match spec {
            MotorSpec::Constant(m) => PyMotor::constant_motor(m.name, m.motor),
            MotorSpec::FluxMap(m) => PyMotor {
                name: m.name.clone(),
                kind: AnyMotor::FluxMap(Arc::new(m)),
            },
        }
    }

    /// The flux-map motor, if this is one.
    pub(crate) fn flux_map(&self) -> Option<&lmc_io::NamedFluxMapMotor> {
        match &self.kind {
            AnyMotor::FluxMap(m) => Some(m),
            AnyMotor::Constant(_) => None,
        }
    }

    /// The constant-parameter motor, or a `ValueError` naming what needs one.
    pub(crate) fn constant(&self, what: &str) -> PyResult<Motor> {
        match &self.kind {
            AnyMotor::Constant(m) => Ok(*m),
            AnyMotor::FluxMap(_) => Err(value_error(format!(
                "{what} is not available for flux-map motors yet (motor `{}`)",
                self.name
            ))),
        }
    }
}

#[pymethods]
impl PyMotor {
    /// Keywords: every name of `lmc.PARAMETERS` (required), `voltage_model`
    /// ("no-ohmic-drop" or "with-ohmic-drop") and `name` (optional).
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut p = MotorParams::PAPER;
        let mut given = Vec::new();
        let mut name = String::from("custom");
        for (key, value) in kwargs.into_iter().flatten() {
            let key: String = key.extract()?;
            match key.as_str() {
                "name" => name = value.extract()?,
                "voltage_model" => {
                    let text: String = value.extract()?;
                    p.drive.voltage_model = text
                        .parse()
                        .map_err(|e| value_error(format!("`voltage_model`: {e} (got {text:?})")))?;
                }
                _ => {
                    let param: Param = key.parse().map_err(|e| {
                        value_error(format!("`{key}` is not a keyword of Motor: {e}"))
                    })?;
                    set_param(&mut p, param, &value)?;
                    given.push(param);
                }
            }
        }
        if let Some(missing) = Param::ALL.iter().find(|q| !given.contains(q)) {
            return Err(value_error(format!(
                "missing motor parameter `{}` ({}, {})",
                missing.name(),
                missing.unit(),
                missing.doc()
            )));
        }
        let motor = Motor::new(p).map_err(value_error)?;
        Ok(PyMotor::constant_motor(name, motor))
    }

    /// The paper's motor (Tables 1 and 2, gamma = 1.5).
    #[staticmethod]
    fn paper() -> Self {
        PyMotor::constant_motor("paper-fcev".into(), Motor::paper())
    }

    /// The paper's motor with c_fe = 1.5, gamma = 1.6 (the iron loss the paper quotes from
    /// its reference [10]): the optimum moves visibly away from MTPA.
    #[staticmethod]
    fn strong_iron() -> PyResult<Self> {
        let m = Motor::new(MotorParams::STRONG_IRON_LOSS).map_err(value_error)?;
        Ok(PyMotor::constant_motor("strong-iron".into(), m))
    }

    /// Read a motor TOML file of either kind (the `tablegen` format; a flux-map file names
    /// its CSV with `flux_map`).
    #[staticmethod]
    fn from_toml(path: PathBuf) -> PyResult<Self> {
        Ok(PyMotor::of_spec(load_motor_spec(&path).map_err(io_error)?))
    }

    /// Parse motor TOML text; a flux-map file's CSV path is relative to `base_dir`
    /// (default: the current folder).
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = None))]
    fn from_toml_str(text: &str, base_dir: Option<PathBuf>) -> PyResult<Self> {
        let origin = base_dir
            .unwrap_or_else(|| PathBuf::from("."))
            .join("<string>");
        Ok(PyMotor::of_spec(
            parse_motor_spec(text, &origin).map_err(io_error)?,
        ))
    }

    /// Build a motor from its plain text: motor TOML and, for a flux-map motor, the map's CSV
    /// text (`None` for constant parameters). The inverse of `to_texts`; how a motor travels
    /// to another process or machine (pickle, a sweep's workers) without files.
    #[staticmethod]
    #[pyo3(signature = (toml, csv = None))]
    fn from_texts(toml: &str, csv: Option<&str>) -> PyResult<Self> {
        let origin = PathBuf::from("<string>");
        let spec = match csv {
            Some(csv) => parse_motor_spec_texts(toml, csv, &origin),
            None => parse_motor_spec(toml, &origin),
        };
        Ok(PyMotor::of_spec(spec.map_err(io_error)?))
    }

    /// `(toml, csv)`: the motor as plain text, `csv` the flux map's CSV text (`None` for a
    /// constant-parameter motor). `Motor.from_texts(*m.to_texts())` rebuilds an equal motor.
    fn to_texts(&self) -> MotorTexts {
        let csv = self.flux_map().map(|m| m.map().to_csv());
        (self.to_toml(), csv)
    }

    /// Pickling: the motor travels as its plain text (`to_texts`).
    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<(Py<PyAny>, MotorTexts)> {
        let ctor = slf.get_type().getattr("from_texts")?.unbind();
        Ok((ctor, slf.get().to_texts()))
    }

    /// Motors are equal when their plain text (`to_texts`) is.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyMotor>()
            .is_ok_and(|o| o.get().to_texts() == self.to_texts())
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.to_texts().hash(&mut h);
        h.finish()
    }

    /// The motor as TOML text (a flux-map motor's names its CSV by file name).
    fn to_toml(&self) -> String {
        match &self.kind {
            AnyMotor::Constant(m) => NamedMotor {
                name: self.name.clone(),
                motor: *m,
            }
            .to_toml(),
            AnyMotor::FluxMap(m) => {
                let csv = m
                    .csv_path
                    .file_name()
                    .map_or("flux_map.csv".into(), |f| f.to_string_lossy().into_owned());
                m.to_toml(&csv)
            }
        }
    }

    /// `"constant"` (Ld, Lq, psi_m) or `"flux-map"`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.kind.kind_name()
    }

    /// Flux linkages `(psi_d, psi_q)` (Wb) at `(id, iq)` (A).
    fn flux(&self, id: f64, iq: f64) -> PyResult<(f64, f64)> {
        Ok(self.kind.flux_wb(finite("id", id)?, finite("iq", iq)?))
    }

    /// Electromagnetic torque (N·m) at `(id, iq)` (A).
    fn torque(&self, id: f64, iq: f64) -> PyResult<f64> {
        Ok(self.kind.torque_nm(finite("id", id)?, finite("iq", iq)?))
    }

    #[getter]
    fn name(&self) -> &str {
        &self.name
    }
    /// The motor parameters of `lmc.PARAMETERS` as attributes (`poles` an int).
    fn __getattr__(&self, py: Python<'_>, attr: &str) -> PyResult<Py<PyAny>> {
        let missing = || {
            pyo3::exceptions::PyAttributeError::new_err(format!(
                "'Motor' ({}) object has no attribute '{attr}'",
                self.kind.kind_name()
            ))
        };
        let param: Param = attr.parse().map_err(|_| missing())?;
        let v = match &self.kind {
            AnyMotor::Constant(m) => m.params().get(param),
            AnyMotor::FluxMap(_) => self.kind.drive().get(param).ok_or_else(missing)?,
        };
        Ok(if param.is_count() {
            (v as u64).into_pyobject(py)?.into_any().unbind()
        } else {
            v.into_pyobject(py)?.into_any().unbind()
        })
    }

    #[getter]
    fn voltage_model(&self) -> &'static str {
        self.kind.drive().voltage_model.name()
    }

    /// Electrical speed (rad/s) at `speed_rpm`.
    fn omega(&self, speed_rpm: f64) -> f64 {
        self.kind.omega(speed_rpm)
    }

    /// Loss-minimizing currents for `torque_nm` at `speed_rpm` and `vdc` (default: the
    /// motor's). Raises ValueError for non-finite inputs, vdc <= 0 or |speed| > rpm_max.
    #[pyo3(signature = (torque_nm, speed_rpm, vdc = None))]
    fn optimal_current(
        &self,
        torque_nm: f64,
        speed_rpm: f64,
        vdc: Option<f64>,
    ) -> PyResult<PyOperatingPoint> {
        let op = self
            .kind
            .optimal_current(torque_nm, speed_rpm, self.vdc_or_default(vdc))
            .map_err(value_error)?;
        Ok(op.into())
    }

    /// Vectorised `optimal_current` over 1-D float64 arrays of equal length (the Python
    /// wrapper broadcasts). Releases the GIL and uses all cores.
    fn _optimal_currents<'py>(
        &self,
        py: Python<'py>,
        torque_nm: PyReadonlyArray1<'py, f64>,
        speed_rpm: PyReadonlyArray1<'py, f64>,
        vdc: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (t, s, v) = (
            torque_nm.as_slice()?,
            speed_rpm.as_slice()?,
            vdc.as_slice()?,
        );
        same_len(&[t.len(), s.len(), v.len()])?;
        let motor = self.kind.clone();
        let results: Result<Vec<OperatingPoint>, (usize, SolveError)> = py.detach(|| {
            (0..t.len())
                .into_par_iter()
                .map(|k| motor.optimal_current(t[k], s[k], v[k]).map_err(|e| (k, e)))
                .collect()
        });
        let ops = results.map_err(|(k, e)| PyValueError::new_err(format!("element {k}: {e}")))?;
        let d = PyDict::new(py);
        let col = |f: &dyn Fn(&OperatingPoint) -> f64| ops.iter().map(f).collect::<Vec<f64>>();
        d.set_item("id", col(&|o| o.id_a).into_pyarray(py))?;
        d.set_item("iq", col(&|o| o.iq_a).into_pyarray(py))?;
        d.set_item("torque_nm", col(&|o| o.torque_nm).into_pyarray(py))?;
        d.set_item("loss_w", col(&|o| o.loss.total_w).into_pyarray(py))?;
        d.set_item("copper_w", col(&|o| o.loss.copper_w).into_pyarray(py))?;
        d.set_item("iron_w", col(&|o| o.loss.iron_w).into_pyarray(py))?;
        d.set_item("stray_w", col(&|o| o.loss.stray_w).into_pyarray(py))?;
        d.set_item("voltage_v", col(&|o| o.voltage_v).into_pyarray(py))?;
        d.set_item("current_a", col(&|o| o.current_a).into_pyarray(py))?;
        d.set_item(
            "feasible",
            ops.iter()
                .map(|o| !o.derated)
                .collect::<Vec<bool>>()
                .into_pyarray(py),
        )?;
        d.set_item(
            "region_code",
            ops.iter()
                .map(|o| constraint_code(o.constraint))
                .collect::<Vec<u8>>()
                .into_pyarray(py),
        )?;
        Ok(d)
    }

    /// Maximum motoring torque (N·m) at `speed_rpm` and `vdc` (default: the motor's).
    #[pyo3(signature = (speed_rpm, vdc = None))]
    fn max_torque(&self, speed_rpm: f64, vdc: Option<f64>) -> PyResult<f64> {
        Ok(self
            .kind
            .max_torque(speed_rpm, self.vdc_or_default(vdc))
            .map_err(value_error)?
            .torque_nm)
    }

    /// The maximum-torque point `(id, iq, torque_nm, region)` at `speed_rpm` and `vdc`;
    /// region is "mtpa-circle", "circle-ellipse" or "mtpv" (paper Fig. 3).
    #[pyo3(signature = (speed_rpm, vdc = None))]
    fn max_torque_point(
        &self,
        speed_rpm: f64,
        vdc: Option<f64>,
    ) -> PyResult<(f64, f64, f64, &'static str)> {
        let e = self
            .kind
            .max_torque(speed_rpm, self.vdc_or_default(vdc))
            .map_err(value_error)?;
        Ok((e.id, e.iq, e.torque_nm, e.region.name()))
    }

    /// Vectorised `max_torque` over equal-length float64 arrays.
    fn _max_torques<'py>(
        &self,
        py: Python<'py>,
        speed_rpm: PyReadonlyArray1<'py, f64>,
        vdc: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (s, v) = (speed_rpm.as_slice()?, vdc.as_slice()?);
        same_len(&[s.len(), v.len()])?;
        let motor = self.kind.clone();
        let r: Result<Vec<f64>, (usize, SolveError)> = py.detach(|| {
            (0..s.len())
                .into_par_iter()
                .map(|k| {
                    motor
                        .max_torque(s[k], v[k])
                        .map(|e| e.torque_nm)
                        .map_err(|e| (k, e))
                })
                .collect()
        });
        Ok(
            r.map_err(|(k, e)| PyValueError::new_err(format!("element {k}: {e}")))?
                .into_pyarray(py),
        )
    }

    /// MTPA currents `(id, iq)` (A) for `torque_nm` (ignores the voltage limit).
    fn mtpa(&self, torque_nm: f64) -> PyResult<(f64, f64)> {
        let t = finite("torque_nm", torque_nm)?;
        self.kind
            .mtpa(t)
            .ok_or_else(|| value_error(format!("{t} N·m is beyond the current limit")))
    }

    /// MTPA with exact field weakening `(id, iq)` (A) for `torque_nm` at `speed_rpm` and `vdc`
    /// (default: the motor's): the least-current point within both limits — the baseline LMC
    /// is compared with. ValueError beyond the envelope.
    #[pyo3(signature = (torque_nm, speed_rpm, vdc = None))]
    fn mtpa_field_weakening(
        &self,
        torque_nm: f64,
        speed_rpm: f64,
        vdc: Option<f64>,
    ) -> PyResult<(f64, f64)> {
        let (t, s) = (
            finite("torque_nm", torque_nm)?,
            finite("speed_rpm", speed_rpm)?,
        );
        let v = finite("vdc", self.vdc_or_default(vdc))?;
        self.kind.mtpa_field_weakening(t, s, v).ok_or_else(|| {
            value_error(format!(
                "{t} N·m at {s} rpm and {v} V is beyond the envelope"
            ))
        })
    }

    /// Loss breakdown (W) at `(id, iq)` (A) and `speed_rpm` (eqs. 6–8).
    fn loss(&self, id: f64, iq: f64, speed_rpm: f64) -> PyResult<PyLossBreakdown> {
        let (id, iq, s) = (
            finite("id", id)?,
            finite("iq", iq)?,
            finite("speed_rpm", speed_rpm)?,
        );
        let b = self.kind.loss(id, iq, self.kind.omega(s));
        Ok(PyLossBreakdown {
            copper: b.copper_w,
            iron: b.iron_w,
            stray: b.stray_w,
            total: b.total_w,
        })
    }

    /// Vectorised total loss (W) over equal-length float64 arrays `(id, iq, speed_rpm)`.
    fn _losses<'py>(
        &self,
        py: Python<'py>,
        id: PyReadonlyArray1<'py, f64>,
        iq: PyReadonlyArray1<'py, f64>,
        speed_rpm: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (a, b, s) = (id.as_slice()?, iq.as_slice()?, speed_rpm.as_slice()?);
        same_len(&[a.len(), b.len(), s.len()])?;
        let m = self.kind.clone();
        let out: Vec<f64> = py.detach(|| {
            a.iter()
                .zip(b)
                .zip(s)
                .map(|((&i, &q), &w)| m.loss(i, q, m.omega(w)).total_w)
                .collect()
        });
        Ok(out.into_pyarray(py))
    }

    /// Coefficients `(A, B, C, D, E)` of the quartic f(id) of eq. 17 (as normalised in the
    /// paper) for `torque_nm` at `speed_rpm`.
    fn quartic_coefficients(
        &self,
        torque_nm: f64,
        speed_rpm: f64,
    ) -> PyResult<(f64, f64, f64, f64, f64)> {
        let (t, s) = (
            finite("torque_nm", torque_nm)?,
            finite("speed_rpm", speed_rpm)?,
        );
        let motor = self.constant("quartic_coefficients")?;
        let q = Quartic::new(
            &motor.machine(),
            &motor.loss_coefficients(motor.omega(s)),
            t,
        );
        Ok((q.a, q.b, q.c, q.d, q.e))
    }

    /// dP/did along the torque curve (W/A) at each `id` (the quantity whose zero is the
    /// interior optimum; f(id) of eq. 17 divided by (3p/4)³·u³).
    fn _loss_slope<'py>(
        &self,
        py: Python<'py>,
        torque_nm: f64,
        speed_rpm: f64,
        id: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let motor = self.constant("loss_slope")?;
        let m = motor.machine();
        let k = motor.loss_coefficients(motor.omega(speed_rpm));
        Ok(id
            .as_slice()?
            .iter()
            .map(|&x| loss_slope_on_curve(&m, &k, torque_nm, x).0)
            .collect::<Vec<f64>>()
            .into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        match &self.kind {
            AnyMotor::Constant(m) => {
                let p = m.params();
                let params: Vec<String> = Param::ALL
                    .iter()
                    .map(|&q| format!("{}={}", q.name(), p.get(q)))
                    .collect();
                format!("Motor(name={:?}, {})", self.name, params.join(", "))
            }
            AnyMotor::FluxMap(m) => {
                let p = m.params();
                format!(
                    "Motor(name={:?}, kind='flux-map', flux_map={:?}, poles={}, rs={}, i_max={}, vdc={}, rpm_max={})",
                    self.name,
                    m.csv_path.display().to_string(),
                    p.drive.poles,
                    p.drive.rs,
                    p.drive.i_max,
                    p.drive.vdc,
                    p.drive.rpm_max
                )
            }
        }
    }
}
