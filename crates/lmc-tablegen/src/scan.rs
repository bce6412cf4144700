//! The paper's "experimental scanning method" (§5), as a check of the table: the loss
//! evaluated on a mesh of the current plane, its least value on each torque curve among
//! feasible points compared with the table's operating point.
//!
//! The mesh has columns every [`MESH_STEP_A`] in `id`; on each column the point of the
//! torque curve is taken (`iq` from eq. 5), kept if it meets both limits. Because the loss
//! along a torque curve is convex, the best mesh point lies within one mesh step of the
//! true optimum, and no mesh point may have less loss than the exact optimum.
use lmc_core::Motor;

use crate::generate::GridPoint;

/// Mesh step in `id` (A).
pub const MESH_STEP_A: f64 = 0.05;

/// One scanned point.
#[derive(Clone, Copy, Debug)]
pub struct ScanRow {
    /// The table's grid point.
    pub point: GridPoint,
    /// d current of the least-loss mesh point (A), NaN if no mesh point is feasible.
    pub id_scan_a: f64,
    /// Its q current (A).
    pub iq_scan_a: f64,
    /// Its loss (W).
    pub loss_scan_w: f64,
}

impl ScanRow {
    /// Whether the scan confirms the point: no mesh point with less loss (beyond 1e-9
    /// relative) and the best mesh point within one step; points with no feasible mesh
    /// point (the envelope, where the feasible set is a single point) pass.
    pub fn agrees(&self) -> bool {
        if self.id_scan_a.is_nan() {
            return true;
        }
        let op = self.point.op;
        self.loss_scan_w >= op.loss.total_w * (1.0 - 1e-9)
            && (self.id_scan_a - op.id_a).abs() <= MESH_STEP_A + 1e-9
    }
}

/// Scan one grid point at the table's Vdc.
pub fn scan_point(motor: &Motor, g: &GridPoint) -> ScanRow {
    let p = motor.params();
    let m = motor.machine();
    let omega = motor.omega(g.speed_rpm);
    let vmax = motor.vmax(p.vdc);
    let hi = m.id_branch_limit();
    let n = (2.0 * p.i_max / MESH_STEP_A) as usize;
    let mut best = (f64::NAN, f64::NAN, f64::INFINITY);
    for k in 0..=n {
        let id = -p.i_max + k as f64 * MESH_STEP_A;
        if id >= hi {
            break;
        }
        let iq = m.iq_for_torque(g.torque_nm, id);
        if id * id + iq * iq > p.i_max * p.i_max || motor.voltage_sq(id, iq, omega) > vmax * vmax {
            continue;
        }
        let loss = motor.loss(id, iq, omega).total_w;
        if loss < best.2 {
            best = (id, iq, loss);
        }
    }
    ScanRow {
        point: *g,
        id_scan_a: best.0,
        iq_scan_a: best.1,
        loss_scan_w: best.2,
    }
}
