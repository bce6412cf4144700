//! What the calls return: one operating point, one loss breakdown, one lookup, and their
//! vectorised forms (numpy arrays of the broadcast shape). Names carry units (`id_a`,
//! `loss_w`), as in Rust.
use lmc_core::{ActiveConstraint, Command, OperatingPoint};
use numpy::PyArrayDyn;
use pyo3::prelude::*;

use crate::arrays::shaped;

/// The loss-minimizing operating point of `Motor.optimal_current`.
#[pyclass(name = "OperatingPoint", module = "lmc._lmc", frozen, get_all)]
#[derive(Clone)]
pub struct PyOperatingPoint {
    /// d current (A, peak).
    pub id_a: f64,
    /// q current (A, peak).
    pub iq_a: f64,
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
    /// The inverter's loss (W) at the point's current and DC link.
    pub inverter_w: f64,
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
    /// Unpacks as `(id_a, iq_a)`, what `mtpa_field_weakening` returned before it returned an
    /// `OperatingPoint` (deprecated: read `.id_a`, `.iq_a`).
    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyIterator>> {
        PyErr::warn(
            py,
            &py.get_type::<pyo3::exceptions::PyDeprecationWarning>(),
            c"unpacking an OperatingPoint as (id_a, iq_a) is deprecated: read .id_a and .iq_a",
            1,
        )?;
        pyo3::types::PyTuple::new(py, [self.id_a, self.iq_a])?.try_iter()
    }

    fn __repr__(&self) -> String {
        format!(
            "OperatingPoint(id_a={:.3}, iq_a={:.3}, torque_nm={:.3}, loss_w={:.2}, feasible={}, region='{}')",
            self.id_a,
            self.iq_a,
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
            id_a: op.id_a,
            iq_a: op.iq_a,
            torque_nm: op.torque_nm,
            requested_torque_nm: op.requested_torque_nm,
            loss_w: op.loss.total_w,
            copper_w: op.loss.copper_w,
            iron_w: op.loss.iron_w,
            stray_w: op.loss.stray_w,
            inverter_w: op.inverter_w,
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
    pub copper_w: f64,
    /// Iron loss (W), eq. 7.
    pub iron_w: f64,
    /// Stray loss (W), eq. 8.
    pub stray_w: f64,
    /// Total (W), eq. 9: the motor's.
    pub total_w: f64,
    /// The inverter's loss (W) at the current and DC link ([`lmc_core::inverter`]).
    pub inverter_w: f64,
    /// Motor + inverter (W): what the DC link pays beyond the shaft power.
    pub drive_w: f64,
}

#[pymethods]
impl PyLossBreakdown {
    fn __repr__(&self) -> String {
        format!(
            "LossBreakdown(copper_w={:.3}, iron_w={:.3}, stray_w={:.3}, total_w={:.3}, inverter_w={:.3}, drive_w={:.3})",
            self.copper_w, self.iron_w, self.stray_w, self.total_w, self.inverter_w, self.drive_w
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

/// Vectorised result of `Motor.optimal_currents` (arrays of the broadcast shape).
#[pyclass(name = "OperatingPoints", module = "lmc._lmc", frozen, get_all)]
pub struct PyOperatingPoints {
    /// d current (A).
    pub id_a: Py<PyArrayDyn<f64>>,
    /// q current (A).
    pub iq_a: Py<PyArrayDyn<f64>>,
    /// Torque achieved (N·m).
    pub torque_nm: Py<PyArrayDyn<f64>>,
    /// Total loss (W).
    pub loss_w: Py<PyArrayDyn<f64>>,
    /// Copper loss (W).
    pub copper_w: Py<PyArrayDyn<f64>>,
    /// Iron loss (W).
    pub iron_w: Py<PyArrayDyn<f64>>,
    /// Stray loss (W).
    pub stray_w: Py<PyArrayDyn<f64>>,
    /// The inverter's loss (W).
    pub inverter_w: Py<PyArrayDyn<f64>>,
    /// Peak phase voltage (V).
    pub voltage_v: Py<PyArrayDyn<f64>>,
    /// Peak current (A).
    pub current_a: Py<PyArrayDyn<f64>>,
    /// False where the request was beyond the envelope and derated.
    pub feasible: Py<PyArrayDyn<bool>>,
    /// Active limits as an index into `lmc.REGIONS`.
    pub region_code: Py<PyArrayDyn<u8>>,
}

impl PyOperatingPoints {
    /// The points `ops` as arrays of `shape`.
    pub(crate) fn new(py: Python<'_>, ops: &[OperatingPoint], shape: &[usize]) -> PyResult<Self> {
        let col = |f: fn(&OperatingPoint) -> f64| -> PyResult<Py<PyArrayDyn<f64>>> {
            Ok(shaped(py, ops.iter().map(f).collect(), shape)?.unbind())
        };
        Ok(PyOperatingPoints {
            id_a: col(|o| o.id_a)?,
            iq_a: col(|o| o.iq_a)?,
            torque_nm: col(|o| o.torque_nm)?,
            loss_w: col(|o| o.loss.total_w)?,
            copper_w: col(|o| o.loss.copper_w)?,
            iron_w: col(|o| o.loss.iron_w)?,
            stray_w: col(|o| o.loss.stray_w)?,
            inverter_w: col(|o| o.inverter_w)?,
            voltage_v: col(|o| o.voltage_v)?,
            current_a: col(|o| o.current_a)?,
            feasible: shaped(py, ops.iter().map(|o| !o.derated).collect(), shape)?.unbind(),
            region_code: shaped(
                py,
                ops.iter().map(|o| constraint_code(o.constraint)).collect(),
                shape,
            )?
            .unbind(),
        })
    }
}

/// One per-tick output of `Table.lookup`.
#[pyclass(name = "Lookup", module = "lmc._lmc", frozen, get_all)]
#[derive(Clone)]
pub struct PyLookup {
    /// d current reference (A).
    pub id_a: f32,
    /// q current reference (A).
    pub iq_a: f32,
    /// Torque the references make (N·m).
    pub torque_nm: f32,
    /// Flag bits (see `lmc.flag_names`).
    pub flags: u16,
}

#[pymethods]
impl PyLookup {
    fn __repr__(&self) -> String {
        format!(
            "Lookup(id_a={:.4}, iq_a={:.4}, torque_nm={:.4}, flags={:#x})",
            self.id_a, self.iq_a, self.torque_nm, self.flags
        )
    }
}

impl From<Command> for PyLookup {
    fn from(c: Command) -> Self {
        PyLookup {
            id_a: c.id_a,
            iq_a: c.iq_a,
            torque_nm: c.torque_nm,
            flags: c.flags.bits(),
        }
    }
}

/// Vectorised result of `Table.lookup_many` (float32 arrays of the broadcast shape, flags
/// uint16).
#[pyclass(name = "Lookups", module = "lmc._lmc", frozen, get_all)]
pub struct PyLookups {
    /// d current references (A).
    pub id_a: Py<PyArrayDyn<f32>>,
    /// q current references (A).
    pub iq_a: Py<PyArrayDyn<f32>>,
    /// Torques the references make (N·m).
    pub torque_nm: Py<PyArrayDyn<f32>>,
    /// Flag bits.
    pub flags: Py<PyArrayDyn<u16>>,
}

/// `lookup_many`'s output columns, flattened (C order).
pub(crate) struct LookupColumns {
    pub id_a: Vec<f32>,
    pub iq_a: Vec<f32>,
    pub torque_nm: Vec<f32>,
    pub flags: Vec<u16>,
}

impl PyLookups {
    /// Output columns as arrays of `shape` (numpy takes the vectors over, no copy).
    pub(crate) fn from_columns(
        py: Python<'_>,
        c: LookupColumns,
        shape: &[usize],
    ) -> PyResult<Self> {
        Ok(PyLookups {
            id_a: shaped(py, c.id_a, shape)?.unbind(),
            iq_a: shaped(py, c.iq_a, shape)?.unbind(),
            torque_nm: shaped(py, c.torque_nm, shape)?.unbind(),
            flags: shaped(py, c.flags, shape)?.unbind(),
        })
    }
}
