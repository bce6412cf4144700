//! `lmc.Motor`: a motor of either kind — its parameters, the model and the exact solver —
//! through the machine seam (`lmc_core::MachineModel`); only the constant kind's own pieces
//! (the quartic of eq. 17) ask for that kind.
use std::borrow::Cow;
use std::path::PathBuf;
use std::sync::Arc;

use lmc_core::constant::quartic::{Quartic, loss_slope_on_curve};
use lmc_core::fluxmap::params::FluxMapParam;
use lmc_core::{MachineModel, Motor, MotorParams, OperatingPoint, Param, SolveError};
use lmc_io::{
    AnyMotor, NamedMotor, OwnedFluxMap, load_motor_spec, parse_motor_spec, parse_motor_spec_texts,
};
use numpy::PyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::arrays::{broadcast, shaped};
use crate::errors::{element_error, finite, io_error, value_error};
use crate::results::{PyLossBreakdown, PyOperatingPoint, PyOperatingPoints};

/// A motor as plain text: its TOML and, for a flux-map motor, the map's CSV.
type MotorTexts = (String, Option<CsvTexts>);

/// A flux-map motor's CSV texts: one map's, or `{file name: text}` of maps at several
/// magnet temperatures.
#[derive(Clone, PartialEq, Hash, IntoPyObject)]
enum CsvTexts {
    One(String),
    Several(std::collections::BTreeMap<String, String>),
}

/// A validated motor (SI units; currents are peak dq amplitudes; `poles` is the number of
/// poles, not pole pairs). Construct with keywords, `Motor.paper()`, `Motor.from_toml(path)`
/// or `Motor.from_flux_map(fm, ...)`.
#[pyclass(name = "Motor", module = "lmc._lmc", frozen)]
#[derive(Clone)]
pub struct PyMotor {
    /// The motor of either kind, with its name.
    pub(crate) kind: AnyMotor,
}

/// A number from a Python value: an `int` for counts (`poles`), a real number otherwise.
fn number(name: &str, is_count: bool, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    if is_count {
        let n: i64 = value.extract().map_err(|_| {
            value_error(format!(
                "motor parameter `{name}` must be an int (got {value})"
            ))
        })?;
        Ok(n as f64)
    } else {
        value.extract::<f64>().map_err(|_| {
            value_error(format!(
                "motor parameter `{name}` must be a number (got {value})"
            ))
        })
    }
}

/// Set `param` from a Python value.
fn set_param(p: &mut MotorParams, param: Param, value: &Bound<'_, PyAny>) -> PyResult<()> {
    let v = number(param.name(), param.is_count(), value)?;
    if p.set(param, v) {
        Ok(())
    } else {
        Err(value_error(format!(
            "motor parameter `{}` must be an even number >= 2 (got {v})",
            param.name()
        )))
    }
}

/// A Python number for `v` (an `int` for counts).
fn py_number(py: Python<'_>, v: f64, is_count: bool) -> PyResult<Py<PyAny>> {
    Ok(if is_count {
        (v as u64).into_pyobject(py)?.into_any().unbind()
    } else {
        v.into_pyobject(py)?.into_any().unbind()
    })
}

/// The flux-map parameters given as keywords, by [`FluxMapParam`] (an unknown keyword is a
/// `ValueError` naming it).
fn flux_map_values(
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<Vec<(FluxMapParam, Option<f64>)>> {
    let mut values: Vec<(FluxMapParam, Option<f64>)> =
        FluxMapParam::ALL.iter().map(|&p| (p, None)).collect();
    for (key, value) in kwargs.into_iter().flatten() {
        let key: String = key.extract()?;
        let param: FluxMapParam = key.parse().map_err(|e| {
            let hint = lmc_core::vocabulary::did_you_mean(&key, FluxMapParam::NAMES)
                .map(|n| format!("did you mean `{n}`? "))
                .unwrap_or_default();
            value_error(format!(
                "`{key}` is not a keyword of Motor.from_flux_map: {hint}{e}"
            ))
        })?;
        if !value.is_none() {
            let v = number(param.name(), param.is_count(), &value)?;
            if let Some(slot) = values.iter_mut().find(|s| s.0 == param) {
                slot.1 = Some(v);
            }
        }
    }
    Ok(values)
}

/// The inverter of `inverter={...}` for a drive of `i_max_a`, `vdc_v`: its keys
/// (`lmc.INVERTER_PARAMETERS` and `model`) over the defaults, a `ValueError` naming an unknown
/// key or a bad value.
fn inverter_of(
    d: &Bound<'_, PyDict>,
    i_max_a: f64,
    vdc_v: f64,
) -> PyResult<lmc_core::inverter::InverterParams> {
    use lmc_core::inverter::{InverterParam, InverterParams};
    let mut inv = InverterParams::for_rating(i_max_a, vdc_v);
    for (key, value) in d {
        let key: String = key.extract()?;
        if key == lmc_io::inverter_file::MODEL_KEY {
            let text: String = value.extract()?;
            inv.model = text
                .parse()
                .map_err(|e| value_error(format!("`inverter` model: {e} (got {text:?})")))?;
            continue;
        }
        let param: InverterParam = key
            .parse()
            .map_err(|e| value_error(format!("`{key}` is not a key of `inverter`: {e}")))?;
        let v: f64 = value.extract().map_err(|_| {
            value_error(format!(
                "`inverter` key `{key}` must be a number (got {value})"
            ))
        })?;
        inv.set(param, v);
    }
    lmc_io::inverter_file::check(&inv).map_err(value_error)?;
    Ok(inv)
}

/// The objective of `objective=` (`None`: the motor's own).
fn objective_of(objective: Option<&str>) -> PyResult<Option<lmc_core::drive::Objective>> {
    objective
        .map(|o| {
            o.parse()
                .map_err(|e| value_error(format!("`objective`: {e} (got {o:?})")))
        })
        .transpose()
}

impl PyMotor {
    /// The motor with `objective` (`None`: as it is).
    pub(crate) fn for_objective(&self, objective: Option<&str>) -> PyResult<Cow<'_, AnyMotor>> {
        // The motor's own objective needs no copy (a flux-map motor's copy rebuilds its map).
        let own = self.kind.drive().objective;
        Ok(match objective_of(objective)? {
            None => Cow::Borrowed(&self.kind),
            Some(o) if o == own => Cow::Borrowed(&self.kind),
            Some(o) => Cow::Owned(self.kind.with_objective(o).map_err(io_error)?),
        })
    }

    fn vdc_or_default(&self, vdc: Option<f64>) -> f64 {
        vdc.unwrap_or(self.kind.drive().vdc)
    }

    /// The motor at magnet and winding temperatures (°C; `None`: the reference
    /// temperature), or a `ValueError` naming a NaN or out-of-range one.
    fn at(
        &self,
        magnet_temp_c: Option<f64>,
        winding_temp_c: Option<f64>,
    ) -> PyResult<Cow<'_, AnyMotor>> {
        self.kind
            .at_temperatures(magnet_temp_c, winding_temp_c)
            .map_err(value_error)
    }

    fn constant_motor(name: String, motor: Motor) -> Self {
        PyMotor::of_spec(AnyMotor::from(NamedMotor {
            name,
            motor,
            thermal: None,
        }))
    }

    fn of_spec(kind: AnyMotor) -> Self {
        PyMotor { kind }
    }

    /// The motor, with a `UserWarning` for each non-fatal finding of reading it (a flux map
    /// made monotone, an FEA torque that disagrees with the fluxes).
    fn warned(py: Python<'_>, kind: AnyMotor) -> PyResult<Self> {
        for w in kind.warnings() {
            crate::errors::user_warning(py, w)?;
        }
        Ok(PyMotor::of_spec(kind))
    }

    /// The constant-parameter motor, or a `ValueError` naming what needs one.
    pub(crate) fn constant(&self, what: &str) -> PyResult<Motor> {
        match &self.kind {
            AnyMotor::Constant(m) => Ok(m.motor),
            AnyMotor::FluxMap(_) => Err(value_error(format!(
                "{what} is the constant-parameter model's own (the quartic of eq. 17); motor `{}` is a flux-map motor",
                self.kind.name()
            ))),
        }
    }
}

#[pymethods]
impl PyMotor {
    /// Keywords: every name of `lmc.PARAMETERS` (required but those with a default:
    /// `c_str` 0, `modulation_limit` 1, `voltage_reserve` 0, the temperature keys),
    /// `voltage_model` ("no-ohmic-drop" or "with-ohmic-drop"), `name`, `inverter` (a dict)
    /// and `thermal` (a dict of `[thermal]` keys over the traction default network), optional.
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut p = MotorParams::PAPER;
        let mut given = Vec::new();
        let mut name = String::from("custom");
        let mut inverter: Option<Bound<'_, PyDict>> = None;
        let mut thermal = None;
        for (key, value) in kwargs.into_iter().flatten() {
            let key: String = key.extract()?;
            match key.as_str() {
                "name" => name = value.extract()?,
                "inverter" => inverter = Some(value.cast::<PyDict>()?.clone()),
                "thermal" => thermal = Some(crate::ratings::spec_over(Default::default(), &value)?),
                "voltage_model" => {
                    let text: String = value.extract()?;
                    p.drive.voltage_model = text
                        .parse()
                        .map_err(|e| value_error(format!("`voltage_model`: {e} (got {text:?})")))?;
                }
                _ => {
                    let param: Param = key.parse().map_err(|e| {
                        let hint = lmc_core::vocabulary::did_you_mean(&key, Param::NAMES)
                            .map(|n| format!("did you mean `{n}`? "))
                            .unwrap_or_default();
                        value_error(format!("`{key}` is not a keyword of Motor: {hint}{e}"))
                    })?;
                    set_param(&mut p, param, &value)?;
                    given.push(param);
                }
            }
        }
        if let Some(missing) = Param::ALL
            .iter()
            .find(|q| q.default().is_none() && !given.contains(q))
        {
            return Err(value_error(format!(
                "missing motor parameter `{}` ({}, {})",
                missing.name(),
                missing.unit(),
                missing.doc()
            )));
        }
        p.drive.inverter = match &inverter {
            Some(d) => inverter_of(d, p.drive.i_max, p.drive.vdc)?,
            None => lmc_core::inverter::InverterParams::for_rating(p.drive.i_max, p.drive.vdc),
        };
        let motor = Motor::new(p).map_err(value_error)?;
        let kind = AnyMotor::from(NamedMotor {
            name,
            motor,
            thermal,
        });
        Ok(PyMotor::of_spec(kind))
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
    fn from_toml(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        PyMotor::warned(py, load_motor_spec(&path).map_err(io_error)?)
    }

    /// Parse motor TOML text; a flux-map file's CSV path is relative to `base_dir`
    /// (default: the current folder).
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = None))]
    fn from_toml_str(py: Python<'_>, text: &str, base_dir: Option<PathBuf>) -> PyResult<Self> {
        let origin = base_dir
            .unwrap_or_else(|| PathBuf::from("."))
            .join("<string>");
        PyMotor::warned(py, parse_motor_spec(text, &origin).map_err(io_error)?)
    }

    /// Build a motor from its plain text: motor TOML and, for a flux-map motor, the map's CSV
    /// text (`None` for constant parameters), or a dict `{file name: CSV text}` for maps at
    /// several magnet temperatures. The inverse of `to_texts`; how a motor travels to another
    /// process or machine (pickle, a sweep's workers) without files.
    #[staticmethod]
    #[pyo3(signature = (toml, csv = None))]
    fn from_texts(toml: &str, csv: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let origin = PathBuf::from("<string>");
        let spec = match csv {
            None => parse_motor_spec(toml, &origin),
            Some(c) => {
                let csvs: Vec<(String, String)> = match c.extract::<String>() {
                    Ok(text) => vec![(String::new(), text)],
                    Err(_) => c
                        .extract::<std::collections::BTreeMap<String, String>>()?
                        .into_iter()
                        .collect(),
                };
                parse_motor_spec_texts(toml, &csvs, &origin)
            }
        };
        Ok(PyMotor::of_spec(spec.map_err(io_error)?))
    }

    /// A flux-map motor of `fm` (an `lmc.FluxMap`) and the constants a map does not hold,
    /// as keywords of `lmc.FLUX_MAP_PARAMETERS` (`poles`, `rs`, `i_max`, `vdc`, `rpm_max`
    /// required; `loss_ref_rpm` defaults to the map's own), validated exactly as a motor
    /// file: every error is a `ValueError` naming the keyword.
    #[staticmethod]
    #[pyo3(signature = (fm, *, name = "fluxmap", voltage_model = None, inverter = None, **kwargs))]
    fn from_flux_map(
        py: Python<'_>,
        fm: &Bound<'_, PyAny>,
        name: &str,
        voltage_model: Option<&str>,
        inverter: Option<&Bound<'_, PyDict>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let csv: String = fm.call_method0("to_csv")?.extract()?;
        let path = PathBuf::from(format!("<FluxMap of {name}>"));
        let map = OwnedFluxMap::parse(&csv, &path).map_err(io_error)?;
        let mut values = flux_map_values(kwargs)?;
        let map_ref = fm.getattr("loss_ref_rpm")?.extract::<Option<f64>>()?;
        for slot in &mut values {
            if slot.0 == FluxMapParam::LossRefRpm && slot.1.is_none() && map.has_losses() {
                slot.1 = map_ref;
            }
        }
        let vm = match voltage_model {
            None => Default::default(),
            Some(t) => t
                .parse()
                .map_err(|e| value_error(format!("`voltage_model`: {e} (got {t:?})")))?,
        };
        let value = |p: FluxMapParam| values.iter().find(|s| s.0 == p).and_then(|s| s.1);
        let mut params =
            lmc_core::fluxmap::params::FluxMapParams::from_values(value, vm, map.has_losses())
                .map_err(value_error)?;
        if let Some(d) = inverter {
            params.drive.inverter = inverter_of(d, params.drive.i_max, params.drive.vdc)?;
        }
        let motor = lmc_io::NamedFluxMapMotor::new(name.to_string(), path, map, params)
            .map_err(io_error)?;
        PyMotor::warned(py, AnyMotor::FluxMap(Arc::new(motor)))
    }

    /// `(toml, csv)`: the motor as plain text, `csv` the flux map's CSV text (`None` for a
    /// constant-parameter motor). `Motor.from_texts(*m.to_texts())` rebuilds an equal motor.
    fn to_texts(&self) -> MotorTexts {
        let mut files = self.kind.files("motor.toml").into_iter();
        let toml = files.next().map(|f| f.1).unwrap_or_default();
        let maps: Vec<(String, String)> = files.collect();
        let csv = match maps.len() {
            0 => None,
            1 => maps.into_iter().next().map(|m| CsvTexts::One(m.1)),
            _ => Some(CsvTexts::Several(maps.into_iter().collect())),
        };
        (toml, csv)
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

    /// The motor as TOML text (a flux-map motor's names its map `flux_map.csv`, as
    /// `to_texts` and `tablegen` write it).
    fn to_toml(&self) -> String {
        self.to_texts().0
    }

    /// The motor's `[thermal]` table as a dict (the network's keys, `coolant_temp_c`,
    /// `winding_max_c`, `magnet_max_c`), or `None` if it has none (the ratings and the
    /// simulator then use the documented traction default network).
    #[getter]
    fn thermal<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.kind
            .thermal()
            .map(|s| crate::ratings::spec_dict(py, s))
            .transpose()
    }

    /// The same motor with the `[thermal]` table `thermal`: a dict of its keys over the
    /// motor's own table (or the traction default), or `None` to drop it.
    #[pyo3(signature = (thermal))]
    fn with_thermal(&self, thermal: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let base = self.kind.thermal().copied().unwrap_or_default();
        let spec = thermal
            .map(|t| crate::ratings::spec_over(base, t))
            .transpose()?;
        Ok(PyMotor::of_spec(
            self.kind.with_thermal(spec).map_err(io_error)?,
        ))
    }

    /// The largest torque (N·m) the motor holds at `speed_rpm` (any shape, either sign)
    /// for `duration_s` seconds from its zero-torque steady state (`None`: continuously,
    /// S1), at the loss-minimizing currents, within the electrical envelope at `vdc` and
    /// with neither the winding above `winding_max_c` nor the magnet above `magnet_max_c`.
    /// `None` for `coolant_c` and the limits takes the motor's `[thermal]` table (else 65,
    /// 180, 150 °C); `thermal` is a dict over it; a motor without one uses the documented
    /// traction default network. Parallel, without the GIL.
    #[pyo3(signature = (speed_rpm, *, duration_s = None, coolant_c = None, winding_max_c = None, magnet_max_c = None, thermal = None, vdc = None))]
    #[allow(clippy::too_many_arguments)]
    fn thermal_envelope<'py>(
        &self,
        py: Python<'py>,
        speed_rpm: &Bound<'py, PyAny>,
        duration_s: Option<f64>,
        coolant_c: Option<f64>,
        winding_max_c: Option<f64>,
        magnet_max_c: Option<f64>,
        thermal: Option<&Bound<'py, PyAny>>,
        vdc: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let args = crate::ratings::EnvelopeArgs {
            duration_s,
            coolant_c,
            winding_max_c,
            magnet_max_c,
            thermal,
            vdc,
        };
        crate::ratings::thermal_envelope(py, &self.kind, speed_rpm, args)
    }

    /// The base speed (rpm) at `vdc` (default: the motor's): the highest speed at which the
    /// envelope still holds the standstill peak torque (within 0.1 %).
    #[pyo3(signature = (vdc = None))]
    fn base_speed_rpm(&self, vdc: Option<f64>) -> PyResult<f64> {
        let v = finite("vdc", self.vdc_or_default(vdc))?;
        lmc_core::rating::base_speed_rpm(&self.kind, v).map_err(value_error)
    }

    /// `"constant"` (Ld, Lq, psi_m) or `"flux-map"`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.kind.kind_name()
    }

    #[getter]
    fn name(&self) -> &str {
        self.kind.name()
    }

    /// The parameters of `lmc.PARAMETERS` (constant kind) or `lmc.FLUX_MAP_PARAMETERS`
    /// (flux-map kind) as attributes (`poles` an int).
    fn __getattr__(&self, py: Python<'_>, attr: &str) -> PyResult<Py<PyAny>> {
        let (v, is_count) = self.kind.parameter(attr).ok_or_else(|| {
            pyo3::exceptions::PyAttributeError::new_err(format!(
                "'Motor' ({}) object has no attribute '{attr}'",
                self.kind.kind_name()
            ))
        })?;
        py_number(py, v, is_count)
    }

    /// "no-ohmic-drop" or "with-ohmic-drop".
    #[getter]
    fn voltage_model(&self) -> &'static str {
        self.kind.drive().voltage_model.name()
    }

    /// The inverter as a dict: `vce0_v`, `r_on_ohm`, `e_sw_j`, `e_sw_ref_a`, `e_sw_ref_v`,
    /// `f_sw_hz` (SI) and `model` ("averaged" or "paper").
    #[getter]
    fn inverter<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let inv = self.kind.drive().inverter;
        let d = PyDict::new(py);
        for &p in lmc_core::inverter::InverterParam::ALL {
            d.set_item(p.name(), inv.get(p))?;
        }
        d.set_item(lmc_io::inverter_file::MODEL_KEY, inv.model.name())?;
        Ok(d)
    }

    /// What the solvers minimize unless told otherwise: "drive" (motor + inverter loss, the
    /// default) or "motor" (the motor's loss alone, the paper's objective).
    #[getter]
    fn objective(&self) -> &'static str {
        self.kind.drive().objective.name()
    }

    /// The same motor minimizing `objective` ("drive" or "motor") by default — in its solver
    /// calls, its tables and the simulator. Not written to its TOML (the files hold the motor,
    /// not the objective).
    fn with_objective(&self, objective: &str) -> PyResult<Self> {
        Ok(PyMotor::of_spec(
            self.for_objective(Some(objective))?.into_owned(),
        ))
    }

    /// Electrical speed (rad/s) at `speed_rpm`.
    fn omega(&self, speed_rpm: f64) -> f64 {
        self.kind.omega(speed_rpm)
    }

    /// Flux linkages `(psi_d, psi_q)` (Wb) at `(id_a, iq_a)` (A).
    fn flux(&self, id_a: f64, iq_a: f64) -> PyResult<(f64, f64)> {
        Ok(self
            .kind
            .flux_wb(finite("id_a", id_a)?, finite("iq_a", iq_a)?))
    }

    /// Electromagnetic torque (N·m) at `(id_a, iq_a)` (A), at the magnet temperature (°C;
    /// `None`: the reference temperature).
    #[pyo3(signature = (id_a, iq_a, *, magnet_temp_c = None, winding_temp_c = None))]
    fn torque(
        &self,
        id_a: f64,
        iq_a: f64,
        magnet_temp_c: Option<f64>,
        winding_temp_c: Option<f64>,
    ) -> PyResult<f64> {
        Ok(self
            .at(magnet_temp_c, winding_temp_c)?
            .torque_nm(finite("id_a", id_a)?, finite("iq_a", iq_a)?))
    }

    /// Loss-minimizing currents for `torque_nm` at `speed_rpm` and `vdc` (default: the
    /// motor's). `objective`: "drive" (motor + inverter loss) or "motor" (the motor's alone;
    /// `None`: the motor's own, `m.objective`). Raises ValueError for non-finite inputs,
    /// vdc <= 0 or |speed| > rpm_max.
    #[pyo3(signature = (torque_nm, speed_rpm, vdc = None, *, magnet_temp_c = None, winding_temp_c = None, objective = None))]
    fn optimal_current(
        &self,
        torque_nm: f64,
        speed_rpm: f64,
        vdc: Option<f64>,
        magnet_temp_c: Option<f64>,
        winding_temp_c: Option<f64>,
        objective: Option<&str>,
    ) -> PyResult<PyOperatingPoint> {
        let op = PyMotor::of_spec(self.for_objective(objective)?.into_owned())
            .at(magnet_temp_c, winding_temp_c)?
            .optimal_current(torque_nm, speed_rpm, self.vdc_or_default(vdc))
            .map_err(value_error)?;
        Ok(op.into())
    }

    /// Vectorised `optimal_current`: arrays (or scalars) broadcast like numpy. Runs in
    /// parallel without the GIL. Raises ValueError naming the first bad element.
    #[pyo3(signature = (torque_nm, speed_rpm, vdc = None, *, magnet_temp_c = None, winding_temp_c = None, objective = None))]
    #[allow(clippy::too_many_arguments)]
    fn optimal_currents(
        &self,
        py: Python<'_>,
        torque_nm: &Bound<'_, PyAny>,
        speed_rpm: &Bound<'_, PyAny>,
        vdc: Option<&Bound<'_, PyAny>>,
        magnet_temp_c: Option<f64>,
        winding_temp_c: Option<f64>,
        objective: Option<&str>,
    ) -> PyResult<PyOperatingPoints> {
        let own = self.kind.drive().vdc.into_pyobject(py)?.into_any();
        let b = broadcast::<f64, 3>(py, "float64", [torque_nm, speed_rpm, vdc.unwrap_or(&own)])?;
        let [t, s, v] = b.columns();
        let with = PyMotor::of_spec(self.for_objective(objective)?.into_owned());
        let motor = &*with.at(magnet_temp_c, winding_temp_c)?;
        let results: Result<Vec<OperatingPoint>, (usize, SolveError)> = py.detach(|| {
            (0..t.len())
                .into_par_iter()
                .map(|k| motor.optimal_current(t[k], s[k], v[k]).map_err(|e| (k, e)))
                .collect()
        });
        let ops = results.map_err(|(k, e)| element_error(k, e))?;
        PyOperatingPoints::new(py, &ops, &b.shape)
    }

    /// Maximum motoring torque (N·m) at `speed_rpm` and `vdc` (default: the motor's).
    #[pyo3(signature = (speed_rpm, vdc = None, *, magnet_temp_c = None, winding_temp_c = None))]
    fn max_torque(
        &self,
        speed_rpm: f64,
        vdc: Option<f64>,
        magnet_temp_c: Option<f64>,
        winding_temp_c: Option<f64>,
    ) -> PyResult<f64> {
        Ok(self
            .at(magnet_temp_c, winding_temp_c)?
            .max_torque(speed_rpm, self.vdc_or_default(vdc))
            .map_err(value_error)?
            .torque_nm)
    }

    /// The maximum-torque point `(id_a, iq_a, torque_nm, region)` at `speed_rpm` and `vdc`;
    /// region is "mtpa-circle", "circle-ellipse" or "mtpv" (paper Fig. 3).
    #[pyo3(signature = (speed_rpm, vdc = None, *, magnet_temp_c = None, winding_temp_c = None))]
    fn max_torque_point(
        &self,
        speed_rpm: f64,
        vdc: Option<f64>,
        magnet_temp_c: Option<f64>,
        winding_temp_c: Option<f64>,
    ) -> PyResult<(f64, f64, f64, &'static str)> {
        let e = self
            .at(magnet_temp_c, winding_temp_c)?
            .max_torque(speed_rpm, self.vdc_or_default(vdc))
            .map_err(value_error)?;
        Ok((e.id, e.iq, e.torque_nm, e.region.name()))
    }

    /// Vectorised `max_torque` (N·m), broadcasting like numpy; parallel, without the GIL.
    #[pyo3(signature = (speed_rpm, vdc = None, *, magnet_temp_c = None, winding_temp_c = None))]
    fn max_torques<'py>(
        &self,
        py: Python<'py>,
        speed_rpm: &Bound<'py, PyAny>,
        vdc: Option<&Bound<'py, PyAny>>,
        magnet_temp_c: Option<f64>,
        winding_temp_c: Option<f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let own = self.kind.drive().vdc.into_pyobject(py)?.into_any();
        let b = broadcast::<f64, 2>(py, "float64", [speed_rpm, vdc.unwrap_or(&own)])?;
        let [s, v] = b.columns();
        let motor = &*self.at(magnet_temp_c, winding_temp_c)?;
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
        shaped(py, r.map_err(|(k, e)| element_error(k, e))?, &b.shape)
    }

    /// MTPA currents `(id_a, iq_a)` (A) for `torque_nm` (ignores the voltage limit), at the
    /// magnet and winding temperatures (°C; `None`: the reference temperature).
    #[pyo3(signature = (torque_nm, *, magnet_temp_c = None, winding_temp_c = None))]
    fn mtpa(
        &self,
        torque_nm: f64,
        magnet_temp_c: Option<f64>,
        winding_temp_c: Option<f64>,
    ) -> PyResult<(f64, f64)> {
        let t = finite("torque_nm", torque_nm)?;
        self.at(magnet_temp_c, winding_temp_c)?
            .mtpa(t)
            .ok_or_else(|| value_error(format!("{t} N·m is beyond the current limit")))
    }

    /// MTPA with exact field weakening for `torque_nm` at `speed_rpm` and `vdc` (default: the
    /// motor's): the least-current point within both limits — the baseline LMC is compared
    /// with — as an `OperatingPoint` like `optimal_current`'s (its loss, voltage, inverter
    /// loss and active limits; it unpacks as `(id_a, iq_a)`, the tuple it returned before,
    /// with a DeprecationWarning). ValueError beyond the envelope.
    #[pyo3(signature = (torque_nm, speed_rpm, vdc = None, *, magnet_temp_c = None, winding_temp_c = None))]
    fn mtpa_field_weakening(
        &self,
        torque_nm: f64,
        speed_rpm: f64,
        vdc: Option<f64>,
        magnet_temp_c: Option<f64>,
        winding_temp_c: Option<f64>,
    ) -> PyResult<PyOperatingPoint> {
        let (t, s) = (
            finite("torque_nm", torque_nm)?,
            finite("speed_rpm", speed_rpm)?,
        );
        let v = finite("vdc", self.vdc_or_default(vdc))?;
        let m = self.at(magnet_temp_c, winding_temp_c)?;
        let (id, iq) = m.mtpa_field_weakening(t, s, v).ok_or_else(|| {
            value_error(format!(
                "{t} N·m at {s} rpm and {v} V is beyond the envelope"
            ))
        })?;
        let limits = (m.omega(s), m.vmax(v), v);
        let op = lmc_core::model::finish(&*m, id, iq, m.torque_nm(id, iq), t, limits, false);
        Ok(op.into())
    }

    /// Loss breakdown (W) at `(id_a, iq_a)` (A) and `speed_rpm` (eqs. 6–8), with the
    /// inverter's loss at DC link `vdc` (default: the motor's) and the sum `drive_w`.
    #[pyo3(signature = (id_a, iq_a, speed_rpm, vdc = None))]
    fn loss(
        &self,
        id_a: f64,
        iq_a: f64,
        speed_rpm: f64,
        vdc: Option<f64>,
    ) -> PyResult<PyLossBreakdown> {
        let (id, iq, s) = (
            finite("id_a", id_a)?,
            finite("iq_a", iq_a)?,
            finite("speed_rpm", speed_rpm)?,
        );
        let v = finite("vdc", self.vdc_or_default(vdc))?;
        let b = self.kind.loss(id, iq, self.kind.omega(s));
        let inverter_w = self.kind.drive().inverter_w(id, iq, v);
        Ok(PyLossBreakdown {
            copper_w: b.copper_w,
            iron_w: b.iron_w,
            stray_w: b.stray_w,
            total_w: b.total_w,
            inverter_w,
            drive_w: b.total_w + inverter_w,
        })
    }

    /// Vectorised total loss (W) at currents `(id_a, iq_a)` (A) and `speed_rpm`,
    /// broadcasting like numpy; without the GIL.
    fn losses<'py>(
        &self,
        py: Python<'py>,
        id_a: &Bound<'py, PyAny>,
        iq_a: &Bound<'py, PyAny>,
        speed_rpm: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let b = broadcast::<f64, 3>(py, "float64", [id_a, iq_a, speed_rpm])?;
        let [a, q, s] = b.columns();
        let m = &self.kind;
        let out: Vec<f64> = py.detach(|| {
            (0..a.len())
                .map(|k| m.loss(a[k], q[k], m.omega(s[k])).total_w)
                .collect()
        });
        shaped(py, out, &b.shape)
    }

    /// Coefficients `(A, B, C, D, E)` of the quartic f(id) of eq. 17 (as normalised in the
    /// paper) for `torque_nm` at `speed_rpm` (constant-parameter motors).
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

    /// dP/did along the torque curve (W/A) at d currents `id_a` (A, any shape): the quantity
    /// whose zero is the interior optimum (f(id) of eq. 17 divided by (3p/4)³·u³;
    /// constant-parameter motors).
    fn loss_slope<'py>(
        &self,
        py: Python<'py>,
        torque_nm: f64,
        speed_rpm: f64,
        id_a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let motor = self.constant("loss_slope")?;
        let (m, k) = (
            motor.machine(),
            motor.loss_coefficients(motor.omega(speed_rpm)),
        );
        let b = broadcast::<f64, 1>(py, "float64", [id_a])?;
        let [x] = b.columns();
        let out = x
            .iter()
            .map(|&x| loss_slope_on_curve(&m, &k, torque_nm, x).0)
            .collect();
        shaped(py, out, &b.shape)
    }

    fn __repr__(&self) -> String {
        let params: Vec<String> = match &self.kind {
            AnyMotor::Constant(m) => Param::ALL
                .iter()
                .map(|&q| format!("{}={}", q.name(), m.motor.params().get(q)))
                .collect(),
            AnyMotor::FluxMap(m) => FluxMapParam::ALL
                .iter()
                .filter_map(|&q| Some(format!("{}={}", q.name(), m.params().get(q)?)))
                .collect(),
        };
        format!(
            "Motor(name={:?}, kind='{}', {})",
            self.kind.name(),
            self.kind.kind_name(),
            params.join(", ")
        )
    }
}
