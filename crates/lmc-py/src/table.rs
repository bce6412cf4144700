//! `lmc.Table`: the per-tick table from Python (generate, look up, save, load).
use std::path::PathBuf;

use lmc_core::TableLayout;
use lmc_io::PerTickTable as _;
use lmc_io::owned::{OwnedAnyTable, OwnedTables};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::arrays::broadcast;
use crate::errors::{io_error, os_error, value_error};
use crate::motor::PyMotor;
use crate::results::{LookupColumns, PyLookup, PyLookups};

/// The flash table of a motor and its per-tick lookup (f32, run-time Vdc correction): the
/// constant-parameter table, or a flux-map motor's ([`lmc_core::table::fluxmap`]).
#[pyclass(name = "Table", module = "lmc._lmc", frozen)]
pub struct PyTable {
    /// One table, or a set over magnet temperature (a single table is a set of one).
    tables: OwnedTables,
}

/// Elements per parallel task of `lookup_many`, and per block of [`PerTickTable::lookup_block`]
/// within it (the block's commands stay on the stack, then go to the output columns).
const TASK: usize = 4096;
const BLOCK: usize = 64;

/// The lookups of `(torque, speed, vdc)` columns as output columns `(id, iq, torque, flags)`,
/// every flag word also carrying `carried`: in parallel tasks of [`TASK`], each in blocks of
/// [`BLOCK`] through the trait's block lookup, written once into the columns numpy takes over.
fn lookup_columns(
    table: &OwnedAnyTable,
    (t, s, v): (&[f32], &[f32], &[f32]),
    carried: lmc_core::Flags,
) -> LookupColumns {
    let n = t.len().min(s.len()).min(v.len());
    let mut out = LookupColumns {
        id_a: vec![0.0; n],
        iq_a: vec![0.0; n],
        torque_nm: vec![0.0; n],
        flags: vec![0; n],
    };
    let tasks = out
        .id_a
        .par_chunks_mut(TASK)
        .zip(out.iq_a.par_chunks_mut(TASK))
        .zip(out.torque_nm.par_chunks_mut(TASK))
        .zip(out.flags.par_chunks_mut(TASK));
    tasks
        .enumerate()
        .for_each(|(k, (((id, iq), torque), flags))| {
            let mut commands = [lmc_core::Command::default(); BLOCK];
            for b in (0..id.len()).step_by(BLOCK) {
                let (at, len) = (k * TASK + b, BLOCK.min(id.len() - b));
                let (r, c) = (at..at + len, &mut commands[..len]);
                table.lookup_block(&t[r.clone()], &s[r.clone()], &v[r], c);
                for (j, c) in c.iter().enumerate() {
                    id[b + j] = c.id_a;
                    iq[b + j] = c.iq_a;
                    torque[b + j] = c.torque_nm;
                    flags[b + j] = (c.flags | carried).bits();
                }
            }
        });
    out
}

/// A temperature keyword: `None`, or a finite number (°C) — NaN and ±∞ are a `ValueError`.
fn temperature(name: &str, value: Option<f64>) -> PyResult<Option<f64>> {
    match value {
        Some(v) if !v.is_finite() => Err(value_error(format!(
            "`{name}` must be a finite temperature (°C), got {v}"
        ))),
        v => Ok(v),
    }
}

impl PyTable {
    /// `f(table, clamped)` with the table at `magnet_temp_c` and `winding_temp_c` (a set's
    /// working table, blended over its winding axis where it has one; a single table is
    /// itself at any temperature).
    fn at<R>(
        &self,
        magnet_temp_c: Option<f64>,
        winding_temp_c: Option<f64>,
        f: impl FnOnce(&OwnedAnyTable, bool) -> R,
    ) -> PyResult<R> {
        let reference = f64::from(self.tables.reference_temp_c());
        if let (Some(t), false) = (magnet_temp_c, self.tables.is_set()) {
            if t != reference {
                // A single table is the same at every temperature: say so rather than ignore it.
                Python::attach(|py| {
                    crate::errors::user_warning(
                        py,
                        &format!(
                            "magnet_temp_c={t} changes nothing: this is a single table, made at {reference} °C and the same at every magnet temperature (flagged TEMPERATURE_CLAMPED; make a set with Table.generate(..., magnet_temps_c=[...]))"
                        ),
                    )
                })?;
            }
        }
        let f32_of = |t: Option<f64>| t.map(|t| t as f32);
        self.tables
            .with_table_at_temperatures(f32_of(magnet_temp_c), f32_of(winding_temp_c), f)
            .map_err(value_error)
    }

    /// The table at the reference temperature.
    fn table(&self) -> &OwnedAnyTable {
        self.tables.table()
    }

    /// The interior table's d currents (A, row-major by speed) of either kind.
    fn interior_id_a(&self) -> &[f32] {
        match self.table() {
            OwnedAnyTable::Constant(o) => o.table().id_a(),
            OwnedAnyTable::FluxMap(o) => &o.data().arrays[1],
        }
    }

    /// Torque nodes of the interior table.
    fn torque_nodes(&self) -> usize {
        self.interior_id_a().len() / self.table().tmax_nm().len().max(1)
    }
}

#[pymethods]
impl PyTable {
    /// Make the table of `motor` at its vdc: `n_speed` speeds over 0..=rpm_max and
    /// `n_torque` torques normalised to the envelope (defaults: each kind's own layout,
    /// 64 × 32 for constant parameters; 48 × 24, with 48 equivalent speeds, for a flux map).
    /// For a flux map `n_speed` sets the interior and the flux-limit table's speeds alike;
    /// limits: constant 2..=128 × 2..=512, flux map 2..=256 each.
    ///
    /// `magnet_temps_c` (°C, strictly increasing, 2..=16 values within the motor's range)
    /// makes a table set over magnet temperature: one table per temperature (winding at the
    /// motor's `temp_ref_c`), blended at the measured magnet temperature as firmware does.
    /// `winding_temps_c` (°C, strictly increasing, within the motor's `rs_temp_coeff` range)
    /// adds a winding axis: one table per magnet and winding temperature (at most 16 in
    /// all), blended at `lookup(..., winding_temp_c=)` too; without `magnet_temps_c` the
    /// magnet axis is the reference temperature alone.
    /// `objective`: "drive" or "motor" (`None`: the motor's own, `m.objective`).
    #[staticmethod]
    #[pyo3(signature = (motor, *, n_speed = None, n_torque = None, magnet_temps_c = None, objective = None, winding_temps_c = None))]
    fn generate(
        py: Python<'_>,
        motor: PyRef<'_, PyMotor>,
        n_speed: Option<usize>,
        n_torque: Option<usize>,
        magnet_temps_c: Option<Vec<f64>>,
        objective: Option<&str>,
        winding_temps_c: Option<Vec<f64>>,
    ) -> PyResult<Self> {
        let m = &*motor.for_objective(objective)?;
        if let (Some(temps), false) = (&magnet_temps_c, m.depends_on_magnet_temperature()) {
            crate::errors::user_warning(
                py,
                &format!(
                    "magnet_temps_c={temps:?}: motor `{}` does not depend on the magnet temperature (a constant motor without psi_m_temp_coeff, or one flux map): every slice of the set is the same table",
                    m.name()
                ),
            )?;
        }
        let winding = winding_temps_c.unwrap_or_default();
        let tables = py
            .detach(|| {
                OwnedTables::generate_over(
                    m,
                    n_speed,
                    n_torque,
                    magnet_temps_c.as_deref(),
                    &winding,
                )
            })
            .map_err(io_error)?;
        Ok(PyTable { tables })
    }

    /// Current references for `torque_nm` at `speed_rpm` and DC-link voltage `vdc` — the
    /// firmware's per-tick path. Never raises for bad torque, speed or Vdc: they are
    /// saturated and flagged. A table set looks up its blend at `magnet_temp_c` (°C; `None`:
    /// the reference temperature; outside the set's range clamped and flagged
    /// `TEMPERATURE_CLAMPED`); a single table is the same at every temperature (a temperature
    /// other than its reference is warned about and flagged `TEMPERATURE_CLAMPED`). A set with
    /// a winding axis (`generate(..., winding_temps_c=)`) blends at `winding_temp_c` too
    /// (`None`: the reference; outside the axis clamped and flagged); a table without one
    /// was made at the reference winding temperature and does not use it (docs/results.md
    /// measures what that costs). NaN temperatures: ValueError.
    #[pyo3(signature = (torque_nm, speed_rpm, vdc, magnet_temp_c = None, winding_temp_c = None))]
    fn lookup(
        &self,
        torque_nm: f64,
        speed_rpm: f64,
        vdc: f64,
        magnet_temp_c: Option<f64>,
        winding_temp_c: Option<f64>,
    ) -> PyResult<PyLookup> {
        let winding = temperature("winding_temp_c", winding_temp_c)?;
        let magnet = temperature("magnet_temp_c", magnet_temp_c)?;
        self.at(magnet, winding, |t, clamped| {
            let mut c = t.lookup(torque_nm as f32, speed_rpm as f32, vdc as f32);
            if clamped {
                c.flags |= lmc_core::Flags::TEMPERATURE_CLAMPED;
            }
            c.into()
        })
    }

    /// Vectorised `lookup` (float32, broadcasting like numpy, parallel without the GIL).
    /// Never raises for bad torque, speed or Vdc: they are saturated and flagged as on the
    /// firmware path. `magnet_temp_c`: one temperature (°C) for every element.
    #[pyo3(signature = (torque_nm, speed_rpm, vdc, magnet_temp_c = None, winding_temp_c = None))]
    fn lookup_many(
        &self,
        py: Python<'_>,
        torque_nm: &Bound<'_, PyAny>,
        speed_rpm: &Bound<'_, PyAny>,
        vdc: &Bound<'_, PyAny>,
        magnet_temp_c: Option<f64>,
        winding_temp_c: Option<f64>,
    ) -> PyResult<PyLookups> {
        let winding = temperature("winding_temp_c", winding_temp_c)?;
        let magnet = temperature("magnet_temp_c", magnet_temp_c)?;
        let b = broadcast::<f32, 3>(py, "float32", [torque_nm, speed_rpm, vdc])?;
        let [t, s, v] = b.columns();
        let columns = self.at(magnet, winding, |table, clamped| {
            let carried = if clamped {
                lmc_core::Flags::TEMPERATURE_CLAMPED
            } else {
                lmc_core::Flags::empty()
            };
            py.detach(|| lookup_columns(table, (t, s, v), carried))
        })?;
        PyLookups::from_columns(py, columns, &b.shape)
    }

    /// The set's magnet temperatures (°C), or `None` for a single table.
    #[getter]
    fn magnet_temps_c(&self) -> Option<Vec<f32>> {
        self.tables.magnet_temps_c().map(<[f32]>::to_vec)
    }

    /// The set's winding temperatures (°C), or `None` without a winding axis.
    #[getter]
    fn winding_temps_c(&self) -> Option<Vec<f32>> {
        self.tables.winding_temps_c().map(<[f32]>::to_vec)
    }

    /// Write the binary firmware image (`table.bin`: format version 2 with the kind tag; a
    /// set: kind 2 with its slices), atomically.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        lmc_io::atomic::write_atomic(&path, &self.tables.image()).map_err(io_error)
    }

    /// Read and validate a binary image of either kind (magic, version and kind, size,
    /// CRC-32, values); a version-1 constant-parameter image reads too.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let bytes =
            std::fs::read(&path).map_err(|e| os_error(&path, format!("cannot read: {e}")))?;
        let bad = |e: lmc_core::image::ImageError| value_error(format!("{}: {e}", path.display()));
        Ok(PyTable {
            tables: OwnedTables::from_image(&bytes).map_err(bad)?,
        })
    }

    /// `"constant"` or `"flux-map"`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.table().kind_name()
    }

    /// Maximum torque (N·m) at each speed node.
    #[getter]
    fn tmax_nm<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        self.table().tmax_nm().to_vec().into_pyarray(py)
    }

    /// Table values (A), shape (n_speed, n_torque): the interior optimum id*.
    #[getter]
    fn id_a<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let rows: Vec<Vec<f32>> = self
            .interior_id_a()
            .chunks(self.torque_nodes())
            .map(<[f32]>::to_vec)
            .collect();
        PyArray2::from_vec2(py, &rows).map_err(value_error)
    }

    /// Speed nodes (rpm).
    #[getter]
    fn speed_rpm<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let n = self.n_speed();
        let layout = TableLayout {
            n_speed: n,
            n_torque: 2,
        };
        (0..n)
            .map(|i| layout.speed_rpm(f64::from(self.rpm_max()), i))
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    #[getter]
    fn n_speed(&self) -> usize {
        self.table().tmax_nm().len()
    }
    #[getter]
    fn n_torque(&self) -> usize {
        self.torque_nodes()
    }
    #[getter]
    fn vdc(&self) -> f32 {
        self.table().limits().vdc
    }
    #[getter]
    fn rpm_max(&self) -> f32 {
        self.table().limits().rpm_max
    }
    /// Bytes of f32 data.
    #[getter]
    fn nbytes(&self) -> usize {
        self.table().data_bytes()
    }

    fn __repr__(&self) -> String {
        let (n_speed, n_torque, vdc, rpm_max) =
            (self.n_speed(), self.n_torque(), self.vdc(), self.rpm_max());
        let temps = match self.tables.magnet_temps_c() {
            Some(t) => format!(", magnet_temps_c={t:?}"),
            None => String::new(),
        };
        format!(
            "Table(kind='{}', n_speed={n_speed}, n_torque={n_torque}, vdc={vdc}, rpm_max={rpm_max}{temps})",
            self.kind()
        )
    }
}
