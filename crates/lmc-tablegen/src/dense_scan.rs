//! The dense scan: a brute-force check of a table's exact points that needs nothing of the
//! machine but the seam ([`MachineModel`]) — torque, voltage, loss — so it checks any kind,
//! in particular flux maps, where the loss along a torque curve is not convex and the KKT
//! certificate ([`crate::certificate`]) does not hold.
//!
//! Independent of the solvers: its own root finder for iq (Illinois regula falsi on the
//! torque), [`MESH`] columns across `[−Imax, 0]`, then [`MESH`] columns over the two cells
//! around the best; a mesh point that meets both limits with less loss than the table's
//! point beyond the certificate's gap fails the table.
use indicatif::{ParallelProgressIterator, ProgressBar};
use lmc_core::MachineModel;
use rayon::prelude::*;

use crate::certificate::GAP_REL;
use crate::generate::Generated;
use crate::scan::{ScanRow, ScanVerdict};

/// Columns of each level of the brute-force scan.
pub const MESH: usize = 200;

/// iq ≥ 0 with torque `t` at `id` in `[0, hi]` by Illinois regula falsi (the scan's own
/// root finder), if the torque at `hi` reaches `t`.
fn iq_for_torque<M: MachineModel + ?Sized>(motor: &M, t: f64, id: f64, hi: f64) -> Option<f64> {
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
pub fn scan_point<M: MachineModel + ?Sized>(
    motor: &M,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
    (id_a, iq_a): (f64, f64),
) -> ScanRow {
    let p = *motor.drive();
    let omega = motor.omega(speed_rpm);
    let vmax2 = motor.vmax(vdc).powi(2);
    let t = torque_nm.abs();
    let eval = |id: f64| {
        let hi = (p.i_max * p.i_max - id * id).max(0.0).sqrt();
        let iq = iq_for_torque(motor, t, id, hi)?;
        (motor.voltage_sq(id, iq, omega) <= vmax2)
            .then(|| (id, iq, motor.objective_w(id, iq, omega, vdc)))
    };
    let level = |lo: f64, hi: f64| {
        (0..=MESH)
            .filter_map(|k| eval(lo + (hi - lo) * k as f64 / MESH as f64))
            .min_by(|a, b| a.2.total_cmp(&b.2))
    };
    let step = p.i_max / MESH as f64;
    let best = level(-p.i_max, 0.0)
        .and_then(|b| level((b.0 - step).max(-p.i_max), (b.0 + step).min(0.0)).or(Some(b)));
    let loss_w = motor.objective_w(id_a, iq_a, omega, vdc);
    let floor = GAP_REL * 1e-3 * 1.5 * p.rs * p.i_max * p.i_max;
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

/// Scan every grid point of `g` in parallel.
pub fn scan_grid(g: &Generated, progress: &ProgressBar) -> Vec<ScanRow> {
    let motor = &g.motor;
    let vdc = motor.drive().vdc;
    progress.set_length(g.points.len() as u64);
    g.points
        .par_iter()
        .progress_with(progress.clone())
        .map(|q| scan_point(motor, q.torque_nm, q.speed_rpm, vdc, (q.op.id_a, q.op.iq_a)))
        .collect()
}
