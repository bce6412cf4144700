//! The paper's "experimental scanning method" (§5), as a check of the table: the loss
//! evaluated on a mesh of the current plane, its least value on each torque curve among
//! feasible points compared with the table's operating point.
//!
//! The mesh has [`MESH_COLUMNS`] columns across `−Imax ..= Imax` in `id` (0.05 A for the
//! paper's 400 A motor); on each column the point of the torque curve is taken (`iq` from
//! eq. 5), kept if it meets both limits exactly. Every kept mesh point is a feasible point
//! of the same torque, so none may have less loss than the optimum: a mesh point with less
//! loss than the table point beyond the certificate's gap
//! ([`crate::certificate::GAP_REL`] of the loss plus its floor) fails the table. Where the
//! best mesh point lies relative to the table's `id` is reported but not judged: the mesh
//! resolves the optimum's position only to a step, and in a flat valley not even to that.
use lmc_core::{MachineModel, Motor};

use crate::certificate::{GAP_REL, gap_floor_w};

/// Mesh columns across `−Imax ..= Imax`.
pub const MESH_COLUMNS: usize = 16_000;

/// The scan's judgement of one point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScanVerdict {
    /// No feasible mesh point has less loss than the table point (beyond the gap).
    Pass,
    /// A feasible mesh point has less loss than the table point beyond the gap.
    Beaten,
    /// No mesh point of the torque curve is feasible (on the envelope, where the feasible
    /// set is one point); nothing to compare.
    Unscanned,
}

impl ScanVerdict {
    /// The name written to `crosscheck.csv`.
    pub const fn name(self) -> &'static str {
        match self {
            ScanVerdict::Pass => "pass",
            ScanVerdict::Beaten => "beaten",
            ScanVerdict::Unscanned => "unscanned",
        }
    }
}

/// One scanned point.
#[derive(Clone, Copy, Debug)]
pub struct ScanRow {
    /// Speed (rpm).
    pub speed_rpm: f64,
    /// Torque (N·m).
    pub torque_nm: f64,
    /// The table point's d current (A).
    pub id_a: f64,
    /// The table point's loss under the scanned motor's model (W).
    pub loss_w: f64,
    /// d current of the least-loss mesh point (A), NaN if no mesh point is feasible.
    pub id_scan_a: f64,
    /// Its q current (A).
    pub iq_scan_a: f64,
    /// Its loss (W), +∞ if none.
    pub loss_scan_w: f64,
    /// The mesh step (A).
    pub step_a: f64,
    /// The verdict.
    pub verdict: ScanVerdict,
}

impl ScanRow {
    /// `(loss_table − loss_scan)/loss_scan`: > 0 where the mesh beat the table (relative to at
    /// least 1 µW, so a point of vanishing loss — zero torque at standstill — reads as 0).
    pub fn gain_rel(&self) -> f64 {
        (self.loss_w - self.loss_scan_w) / self.loss_scan_w.max(1e-6)
    }
}

/// Scan the torque curve of `torque_nm` at `speed_rpm` and `vdc` and judge the table point
/// `(id_a, iq_a)` against it.
pub fn scan_point(
    motor: &Motor,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
    (id_a, iq_a): (f64, f64),
) -> ScanRow {
    let p = motor.params();
    let m = motor.machine();
    let omega = motor.omega(speed_rpm);
    let vmax = motor.vmax(vdc);
    let hi = m.id_branch_limit();
    let step = 2.0 * p.drive.i_max / MESH_COLUMNS as f64;
    let mut best = (f64::NAN, f64::NAN, f64::INFINITY);
    for k in 0..=MESH_COLUMNS {
        let id = -p.drive.i_max + k as f64 * step;
        if id >= hi {
            break;
        }
        let iq = m.iq_for_torque(torque_nm, id);
        if id * id + iq * iq > p.drive.i_max * p.drive.i_max
            || motor.voltage_sq(id, iq, omega) > vmax * vmax
        {
            continue;
        }
        let loss = motor.objective_w(id, iq, omega, vdc);
        if loss < best.2 {
            best = (id, iq, loss);
        }
    }
    let loss_w = motor.objective_w(id_a, iq_a, omega, vdc);
    let verdict = if best.0.is_nan() {
        ScanVerdict::Unscanned
    } else if best.2 < loss_w - GAP_REL * loss_w - gap_floor_w(motor) {
        ScanVerdict::Beaten
    } else {
        ScanVerdict::Pass
    };
    ScanRow {
        speed_rpm,
        torque_nm,
        id_a,
        loss_w,
        id_scan_a: best.0,
        iq_scan_a: best.1,
        loss_scan_w: best.2,
        step_a: step,
        verdict,
    }
}
