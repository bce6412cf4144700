//! `lmc.Table`: the per-tick table from Python (generate, look up, save, load).
use std::path::PathBuf;

use lmc_core::TableLayout;
use lmc_core::fluxmap_table::FluxTableLayout;
use lmc_io::owned::{OwnedAnyTable, OwnedFluxTable, OwnedTable};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::motor::{PyMotor, io_error, same_len, value_error};

/// One per-tick output of `Table.lookup`.
#[pyclass(name = "Lookup", module = "lmc._lmc", frozen, get_all)]
#[derive(Clone)]
pub struct PyLookup {
    /// d current reference (A).
    pub id: f32,
    /// q current reference (A).
    pub iq: f32,
    /// Torque the references make (N·m).
    pub torque_nm: f32,
    /// Flag bits (see `lmc.flag_names`).
    pub flags: u16,
}

#[pymethods]
impl PyLookup {
    fn __repr__(&self) -> String {
        format!(
            "Lookup(id={:.4}, iq={:.4}, torque_nm={:.4}, flags={:#x})",
            self.id, self.iq, self.torque_nm, self.flags
        )
    }
}

/// The flash table of a motor and its per-tick lookup (f32, run-time Vdc correction): the
/// constant-parameter table, or a flux-map motor's ([`lmc_core::fluxmap_table`]).
#[pyclass(name = "Table", module = "lmc._lmc", frozen)]
pub struct PyTable {
    owned: Owned,
}

use OwnedAnyTable as Owned;

impl PyTable {
    fn lookup_one(&self, t: f32, s: f32, v: f32) -> lmc_core::Command {
        self.owned.lookup(t, s, v)
    }

    /// `(layout n_speed, n_torque, vdc, rpm_max, data bytes, tmax_nm, id_a)` of either kind.
    fn summary(&self) -> (usize, usize, f32, f32, usize, &[f32], &[f32]) {
        match &self.owned {
            Owned::Constant(o) => {
                let t = o.table();
                let h = t.header();
                (
                    h.layout.n_speed,
                    h.layout.n_torque,
                    h.vdc,
                    h.rpm_max,
                    h.layout.data_bytes(),
                    t.tmax_nm(),
                    t.id_a(),
                )
            }
            Owned::FluxMap(o) => {
                let d = o.data();
                let h = d.header;
                (
                    h.layout.n_speed,
                    h.layout.n_torque,
                    h.vdc,
                    h.rpm_max,
                    h.layout.data_bytes(),
                    &d.arrays[0],
                    &d.arrays[1],
                )
            }
        }
    }
}

#[pymethods]
impl PyTable {
    /// Make the table of `motor` at its vdc: `n_speed` speeds over 0..=rpm_max and
    /// `n_torque` torques normalised to the envelope (defaults: each kind's own layout,
    /// 64 × 32 for constant parameters; 48 × 24, with 48 equivalent speeds, for a flux map).
    /// For a flux map `n_speed` sets the interior and the flux-limit table's speeds alike;
    /// limits: constant 2..=128 × 2..=512, flux map 2..=256 each.
    #[staticmethod]
    #[pyo3(signature = (motor, *, n_speed = None, n_torque = None))]
    fn generate(
        py: Python<'_>,
        motor: PyRef<'_, PyMotor>,
        n_speed: Option<usize>,
        n_torque: Option<usize>,
    ) -> PyResult<Self> {
        if let Some(fm) = motor.flux_map() {
            let d = FluxTableLayout::DEFAULT;
            let layout = FluxTableLayout {
                n_speed: n_speed.unwrap_or(d.n_speed),
                n_torque: n_torque.unwrap_or(d.n_torque),
                n_eq: n_speed.unwrap_or(d.n_eq),
                ..d
            };
            let owned = py
                .detach(|| OwnedFluxTable::generate(fm.motor(), layout))
                .map_err(io_error)?;
            return Ok(PyTable {
                owned: Owned::FluxMap(owned),
            });
        }
        let d = TableLayout::DEFAULT;
        let layout = TableLayout {
            n_speed: n_speed.unwrap_or(d.n_speed),
            n_torque: n_torque.unwrap_or(d.n_torque),
        };
        let m = motor.constant("Table.generate")?;
        let owned = py
            .detach(|| OwnedTable::generate(&m, layout))
            .map_err(value_error)?;
        Ok(PyTable {
            owned: Owned::Constant(owned),
        })
    }

    /// Current references for `torque_nm` at `speed_rpm` and DC-link voltage `vdc` — the
    /// firmware's per-tick path. Never raises: invalid inputs are saturated and flagged.
    fn lookup(&self, torque_nm: f64, speed_rpm: f64, vdc: f64) -> PyLookup {
        let c = self.lookup_one(torque_nm as f32, speed_rpm as f32, vdc as f32);
        PyLookup {
            id: c.id_a,
            iq: c.iq_a,
            torque_nm: c.torque_nm,
            flags: c.flags.bits(),
        }
    }

    /// Vectorised lookup over equal-length float32 arrays; returns (id, iq, torque_nm,
    /// flags). Releases the GIL.
    #[allow(clippy::type_complexity)]
    fn _lookup_many<'py>(
        &self,
        py: Python<'py>,
        torque_nm: PyReadonlyArray1<'py, f32>,
        speed_rpm: PyReadonlyArray1<'py, f32>,
        vdc: PyReadonlyArray1<'py, f32>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f32>>,
        Bound<'py, PyArray1<f32>>,
        Bound<'py, PyArray1<f32>>,
        Bound<'py, PyArray1<u16>>,
    )> {
        let (t, s, v) = (
            torque_nm.as_slice()?,
            speed_rpm.as_slice()?,
            vdc.as_slice()?,
        );
        same_len(&[t.len(), s.len(), v.len()])?;
        let n = t.len();
        let (mut id, mut iq, mut torque, mut flags) =
            (vec![0f32; n], vec![0f32; n], vec![0f32; n], vec![0u16; n]);
        py.detach(|| {
            const CHUNK: usize = 4096;
            id.par_chunks_mut(CHUNK)
                .zip(iq.par_chunks_mut(CHUNK))
                .zip(torque.par_chunks_mut(CHUNK))
                .zip(flags.par_chunks_mut(CHUNK))
                .enumerate()
                .for_each(|(c, (((id, iq), torque), flags))| {
                    for k in 0..id.len() {
                        let g = c * CHUNK + k;
                        let r = self.lookup_one(t[g], s[g], v[g]);
                        id[k] = r.id_a;
                        iq[k] = r.iq_a;
                        torque[k] = r.torque_nm;
                        flags[k] = r.flags.bits();
                    }
                });
        });
        Ok((
            id.into_pyarray(py),
            iq.into_pyarray(py),
            torque.into_pyarray(py),
            flags.into_pyarray(py),
        ))
    }

    /// Write the binary firmware image (`table.bin`: format version 2 with the kind tag),
    /// atomically.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        lmc_io::atomic::write_atomic(&path, &self.owned.image()).map_err(io_error)
    }

    /// Read and validate a binary image of either kind (magic, version and kind, size,
    /// CRC-32, values); a version-1 constant-parameter image reads too.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let bytes = std::fs::read(&path)
            .map_err(|e| PyOSError::new_err(format!("{}: cannot read: {e}", path.display())))?;
        let owned = OwnedAnyTable::from_image(&bytes)
            .map_err(|e| PyValueError::new_err(format!("{}: {e}", path.display())))?;
        Ok(PyTable { owned })
    }

    /// `"constant"` or `"flux-map"`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.owned.kind_name()
    }

    /// Maximum torque (N·m) at each speed node.
    #[getter]
    fn tmax_nm<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        self.summary().5.to_vec().into_pyarray(py)
    }

    /// Table values (A), shape (n_speed, n_torque): the interior optimum id*.
    #[getter]
    fn id_a<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let (_, n_torque, .., id) = self.summary();
        let rows: Vec<Vec<f32>> = id.chunks(n_torque).map(<[f32]>::to_vec).collect();
        PyArray2::from_vec2(py, &rows).map_err(value_error)
    }

    /// Speed nodes (rpm).
    #[getter]
    fn speed_rpm<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let (n, _, _, rpm_max, ..) = self.summary();
        let layout = TableLayout {
            n_speed: n,
            n_torque: 2,
        };
        (0..n)
            .map(|i| layout.speed_rpm(f64::from(rpm_max), i))
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    #[getter]
    fn n_speed(&self) -> usize {
        self.summary().0
    }
    #[getter]
    fn n_torque(&self) -> usize {
        self.summary().1
    }
    #[getter]
    fn vdc(&self) -> f32 {
        self.summary().2
    }
    #[getter]
    fn rpm_max(&self) -> f32 {
        self.summary().3
    }
    /// Bytes of f32 data.
    #[getter]
    fn nbytes(&self) -> usize {
        self.summary().4
    }

    fn __repr__(&self) -> String {
        let (n_speed, n_torque, vdc, rpm_max, ..) = self.summary();
        format!(
            "Table(kind='{}', n_speed={n_speed}, n_torque={n_torque}, vdc={vdc}, rpm_max={rpm_max})",
            self.kind()
        )
    }
}
