//! Tables of flux-map motors: the exact loss-minimizing point at every grid node (speed ×
//! τ of the envelope, as for the paper motor), checked by a dense brute-force scan of the
//! interpolated map along each torque curve (clarabel's convex program does not hold on a
//! non-convex map), and the efficiency map beside MTPA with exact field weakening.
//!
//! The scan is independent of the solver: its own root finder for iq (Illinois regula falsi
//! on the interpolated torque), [`MESH`] columns across `[−Imax, 0]`, then [`MESH`] columns
//! over the two cells around the best; a mesh point that meets both limits with less loss
//! than the table's point beyond the certificate's gap fails the table.
//!
//! The per-tick table of a flux-map motor (with run-time Vdc correction on the map) is a
//! later step; `table.bin`, `table.rs` and `table.h` are not written for these motors.
use indicatif::{ParallelProgressIterator, ProgressBar};
use lmc_core::MachineModel;
use lmc_core::envelope::EnvelopePoint;
use lmc_core::fluxmap_motor::FluxMapMotor;
use lmc_core::fluxmap_solver::{max_torque, mtpa_field_weakening, optimal_current};
use lmc_core::{OperatingPoint, TableLayout};
use rayon::prelude::*;

use crate::Error;
use crate::certificate::GAP_REL;
use crate::efficiency::MapPoint;
use crate::generate::GridPoint;
use crate::scan::{ScanRow, ScanVerdict};
use lmc_io::owned::OwnedFluxTable;

/// Columns of each level of the brute-force scan.
pub const MESH: usize = 200;

/// A flux-map motor's grid of exact operating points.
pub struct FluxMapGrid {
    /// The layout.
    pub layout: TableLayout,
    /// Envelope at each speed node.
    pub envelope: Vec<EnvelopePoint<f64>>,
    /// Grid points, row-major by speed (`table_id_a` is the exact optimum's id as f32).
    pub points: Vec<GridPoint>,
}

/// The grid of `motor` at its Vdc, rows in parallel.
pub fn generate(
    motor: &FluxMapMotor<'_>,
    layout: TableLayout,
    progress: &ProgressBar,
) -> Result<FluxMapGrid, Error> {
    layout.validate()?;
    let p = *motor.params();
    progress.set_length(layout.n_speed as u64);
    let rows: Vec<(EnvelopePoint<f64>, Vec<GridPoint>)> = (0..layout.n_speed)
        .into_par_iter()
        .progress_with(progress.clone())
        .map(|i| -> Result<_, Error> {
            let speed = layout.speed_rpm(p.drive.rpm_max, i);
            let env = max_torque(motor, speed, p.drive.vdc)?;
            let points = (0..layout.n_torque)
                .map(|j| {
                    let tau = layout.tau(j);
                    let torque = tau * env.torque_nm;
                    let op = optimal_current(motor, torque, speed, p.drive.vdc)?;
                    Ok(GridPoint {
                        speed_rpm: speed,
                        tau,
                        torque_nm: torque,
                        op,
                        table_id_a: op.id_a as f32,
                    })
                })
                .collect::<Result<Vec<_>, Error>>()?;
            Ok((env, points))
        })
        .collect::<Result<_, _>>()?;
    let (envelope, points): (Vec<_>, Vec<_>) = rows.into_iter().unzip();
    Ok(FluxMapGrid {
        layout,
        envelope,
        points: points.into_iter().flatten().collect(),
    })
}

/// iq ≥ 0 with torque `t` at `id` in `[0, hi]` by Illinois regula falsi (the scan's own
/// root finder), if the torque at `hi` reaches `t`.
fn iq_for_torque(motor: &FluxMapMotor<'_>, t: f64, id: f64, hi: f64) -> Option<f64> {
    let f = |iq: f64| motor.torque_nm(id, iq) - t;
    let (mut a, mut b) = (0.0, hi);
    let (mut fa, mut fb) = (f(a), f(b));
    if fb < 0.0 {
        return None;
    }
    if fa >= 0.0 {
        return Some(a);
    }
    let mut side = 0;
    for _ in 0..100 {
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = f(c);
        if fc.abs() <= 1e-12 * t.abs().max(1e-9) || (b - a) <= 1e-12 * hi {
            return Some(c);
        }
        if (fc < 0.0) == (fa < 0.0) {
            (a, fa) = (c, fc);
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            (b, fb) = (c, fc);
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    Some(0.5 * (a + b))
}

/// Scan the torque curve of `torque_nm` (≥ 0) at `speed_rpm` and `vdc` on the map and judge
/// the point `(id_a, iq_a)`.
pub fn scan_point(
    motor: &FluxMapMotor<'_>,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
    (id_a, iq_a): (f64, f64),
) -> ScanRow {
    let p = *motor.params();
    let omega = motor.omega(speed_rpm);
    let vmax2 = motor.vmax(vdc).powi(2);
    let t = torque_nm.abs();
    let eval = |id: f64| {
        let hi = (p.drive.i_max * p.drive.i_max - id * id).max(0.0).sqrt();
        let iq = iq_for_torque(motor, t, id, hi)?;
        (motor.voltage_sq(id, iq, omega) <= vmax2)
            .then(|| (id, iq, motor.loss(id, iq, omega).total_w))
    };
    let level = |lo: f64, hi: f64| {
        (0..=MESH)
            .filter_map(|k| eval(lo + (hi - lo) * k as f64 / MESH as f64))
            .min_by(|a, b| a.2.total_cmp(&b.2))
    };
    let step = p.drive.i_max / MESH as f64;
    let best = level(-p.drive.i_max, 0.0)
        .and_then(|b| level((b.0 - step).max(-p.drive.i_max), (b.0 + step).min(0.0)).or(Some(b)));
    let loss_w = motor.loss(id_a, iq_a, omega).total_w;
    let floor = GAP_REL * 1e-3 * 1.5 * p.drive.rs * p.drive.i_max * p.drive.i_max;
    let (id_s, iq_s, loss_s, verdict) = match best {
        None => (f64::NAN, f64::NAN, f64::INFINITY, ScanVerdict::Unscanned),
        Some((i, q, l)) if l < loss_w - GAP_REL * loss_w - floor => (i, q, l, ScanVerdict::Beaten),
        Some((i, q, l)) => (i, q, l, ScanVerdict::Pass),
    };
    ScanRow {
        speed_rpm,
        torque_nm,
        id_a,
        loss_w,
        id_scan_a: id_s,
        iq_scan_a: iq_s,
        loss_scan_w: loss_s,
        step_a: 2.0 * step / MESH as f64,
        verdict,
    }
}

/// Scan every grid point in parallel.
pub fn scan_grid(
    motor: &FluxMapMotor<'_>,
    g: &FluxMapGrid,
    progress: &ProgressBar,
) -> Vec<ScanRow> {
    let vdc = motor.params().drive.vdc;
    progress.set_length(g.points.len() as u64);
    g.points
        .par_iter()
        .progress_with(progress.clone())
        .map(|q| scan_point(motor, q.torque_nm, q.speed_rpm, vdc, (q.op.id_a, q.op.iq_a)))
        .collect()
}

/// The efficiency map of a flux-map motor on `n_speed × n_torque` points (0 ..= rpm_max,
/// 0 ..= the peak torque), with the loss of MTPA with exact field weakening.
pub fn efficiency_map(
    motor: &FluxMapMotor<'_>,
    n_speed: usize,
    n_torque: usize,
) -> Result<Vec<MapPoint>, Error> {
    let p = *motor.params();
    let t_peak = max_torque(motor, 0.0, p.drive.vdc)?.torque_nm;
    let (ns, nt) = (n_speed.max(2), n_torque.max(2));
    let speed = |i: usize| (p.drive.rpm_max * i as f64 / (ns - 1) as f64).min(p.drive.rpm_max);
    let tmax: Vec<f64> = (0..ns)
        .into_par_iter()
        .map(|i| Ok(max_torque(motor, speed(i), p.drive.vdc)?.torque_nm))
        .collect::<Result<_, Error>>()?;
    (0..ns * nt)
        .into_par_iter()
        .map(|k| {
            let speed_rpm = speed(k / nt);
            let torque_nm = t_peak * (k % nt) as f64 / (nt - 1) as f64;
            let tmax = tmax[k / nt];
            if torque_nm > tmax {
                return Ok(MapPoint::beyond_envelope(speed_rpm, torque_nm));
            }
            let op: OperatingPoint = optimal_current(motor, torque_nm, speed_rpm, p.drive.vdc)?;
            let omega = motor.omega(speed_rpm);
            let mtpa = mtpa_field_weakening(motor, torque_nm, speed_rpm, p.drive.vdc)
                .map(|(id, iq)| motor.loss(id, iq, omega).total_w);
            Ok(MapPoint {
                speed_rpm,
                torque_nm,
                op: Some(op),
                mtpa_loss_w: mtpa,
            })
        })
        .collect()
}

/// The per-tick table of a flux-map motor ([`lmc_core::fluxmap_table`]) with its exports; the
/// data is an [`OwnedFluxTable`] (the std layer's, shared with Python).
pub struct PerTickTable {
    owned: OwnedFluxTable,
}

/// Names of the arrays in the Rust and C exports (`FLUX_…`, `lmc_flux_…`).
pub fn export_names() -> [String; lmc_core::fluxmap_table::N_ARRAYS] {
    lmc_core::fluxmap_table::ARRAY_NAMES.map(str::to_uppercase)
}

impl PerTickTable {
    /// Fill the default layout for `motor` at its Vdc ([`OwnedFluxTable::generate`]).
    pub fn fill(motor: &FluxMapMotor<'_>) -> Result<Self, Error> {
        Ok(PerTickTable {
            owned: OwnedFluxTable::generate(
                motor,
                lmc_core::fluxmap_table::FluxTableLayout::DEFAULT,
            )?,
        })
    }

    /// The lookup constants.
    pub fn header(&self) -> &lmc_core::fluxmap_table::FluxTableHeader {
        &self.owned.data().header
    }

    /// The arrays of [`lmc_core::fluxmap_table::ARRAY_NAMES`], in order.
    pub fn arrays(&self) -> &[Vec<f32>; lmc_core::fluxmap_table::N_ARRAYS] {
        &self.owned.data().arrays
    }

    /// The validated table.
    pub fn table(&self) -> &lmc_core::fluxmap_table::FluxTable<'_> {
        self.owned.table()
    }

    /// `table.bin` (format version 2, kind flux map).
    pub fn image(&self) -> Vec<u8> {
        self.owned.image()
    }

    /// `table.rs`: `FLUX_TABLE_HEADER`, the `FLUX_*` arrays and `FLUX_ARRAYS` for
    /// `lmc_core::fluxmap_table::FluxTable::new`; floats as the shortest decimal that reads back
    /// to the same f32.
    pub fn rust_source(&self, name: &str) -> String {
        let h = self.header();
        let l = h.layout;
        let mut s = format!(
            "// Generated by lmc-tablegen {} — do not edit. Flux-map table of `{name}`, {} bytes of f32.\n// Use: let t = lmc_core::fluxmap_table::FluxTable::new(FLUX_TABLE_HEADER, FLUX_ARRAYS)?;\n\n",
            env!("CARGO_PKG_VERSION"),
            l.data_bytes()
        );
        s += &format!(
            "pub const FLUX_TABLE_HEADER: lmc_core::fluxmap_table::FluxTableHeader = lmc_core::fluxmap_table::FluxTableHeader {{\n    torque_const: {:?},\n    i_max: {:?},\n    vdc: {:?},\n    rpm_max: {:?},\n    eq_speed_max: {:?},\n    rad_s_per_rpm: {:?},\n    layout: lmc_core::fluxmap_table::FluxTableLayout {{ n_speed: {}, n_torque: {}, n_eq: {}, n_fd: {}, n_fq: {} }},\n}};\n",
            h.torque_const,
            h.i_max,
            h.vdc,
            h.rpm_max,
            h.eq_speed_max,
            h.rad_s_per_rpm,
            l.n_speed,
            l.n_torque,
            l.n_eq,
            l.n_fd,
            l.n_fq
        );
        let names = export_names();
        s += &format!(
            "\n/// The arrays in the order `FluxTable::new` takes them.\npub static FLUX_ARRAYS: [&[f32]; {}] = [{}];\n",
            names.len(),
            names
                .iter()
                .map(|n| format!("&FLUX_{n}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        for (name, a) in names.iter().zip(self.arrays()) {
            s += &format!("\npub static FLUX_{name}: [f32; {}] = [", a.len());
            for (k, v) in a.iter().enumerate() {
                if k % 8 == 0 {
                    s += "\n   ";
                }
                s += &format!(" {v:?},");
            }
            s += "\n];\n";
        }
        s
    }

    /// `table.h`: the same for C (`#define`s and `static const float` arrays).
    pub fn c_header(&self, name: &str) -> String {
        let h = self.header();
        let l = h.layout;
        let mut s = format!(
            "/* Generated by lmc-tablegen {} — do not edit. Flux-map table of `{name}`. */\n#ifndef LMC_FLUX_TABLE_H\n#define LMC_FLUX_TABLE_H\n",
            env!("CARGO_PKG_VERSION")
        );
        for (k, v) in [
            ("N_SPEED", l.n_speed),
            ("N_TORQUE", l.n_torque),
            ("N_EQ", l.n_eq),
            ("N_FD", l.n_fd),
            ("N_FQ", l.n_fq),
        ] {
            s += &format!("#define LMC_FLUX_{k} {v}\n");
        }
        for (k, v) in [
            ("TORQUE_CONST", h.torque_const),
            ("I_MAX_A", h.i_max),
            ("VDC_V", h.vdc),
            ("RPM_MAX", h.rpm_max),
            ("EQ_SPEED_MAX_RPM", h.eq_speed_max),
            ("RAD_S_PER_RPM", h.rad_s_per_rpm),
        ] {
            s += &format!("#define LMC_FLUX_{k} {v:e}f\n");
        }
        for (name, a) in lmc_core::fluxmap_table::ARRAY_NAMES
            .iter()
            .zip(self.arrays())
        {
            s += &format!("static const float lmc_flux_{}[{}] = {{", name, a.len());
            for (k, v) in a.iter().enumerate() {
                if k % 8 == 0 {
                    s += "\n   ";
                }
                s += &format!(" {v:e}f,");
            }
            s += "\n};\n";
        }
        s + "#endif\n"
    }
}
