//! Filling the constant-parameter per-tick table ([`crate::table::Table`]): the envelope and the interior optimum at every node (paper A1), into
//! caller buffers (no allocator).
use crate::constant::envelope::EnvelopePoint;
use crate::constant::interior::interior_id;
use crate::constant::motor::Motor;
use crate::constant::solver::{max_torque, top_speed_rpm};
use crate::error::{SolveError, TableError};
use crate::numeric::golden_section_min;
use crate::table::{MAX_TORQUE_NODES, TableHeader, TableLayout};
#[allow(unused_imports)] // no_std: the float methods come from num_traits
use num_traits::Float;

/// Fill a table for `motor` at its `vdc` into caller buffers and return its header.
/// `tmax_out` needs `layout.n_speed` values, `id_out` `layout.id_len()`; see
/// [`fill_speed_row`] for what a row holds.
pub fn fill(
    motor: &Motor,
    layout: TableLayout,
    tmax_out: &mut [f32],
    id_out: &mut [f32],
) -> Result<TableHeader, TableError> {
    layout.validate()?;
    layout.check_lengths(tmax_out.len(), id_out.len())?;
    check_servable(motor)?;
    let p = motor.params();
    for i in 0..layout.n_speed {
        let speed = layout.speed_rpm(p.drive.rpm_max, i);
        let (env, ids) = fill_speed_row(motor, layout, speed)?;
        tmax_out[i] = env.torque_nm as f32;
        id_out[i * layout.n_torque..(i + 1) * layout.n_torque]
            .copy_from_slice(ids.as_slice(layout.n_torque));
    }
    Ok(TableHeader::for_motor(motor, layout))
}

/// Check that a table up to the motor's `rpm_max` at its `vdc` can be made: `rpm_max`
/// must lie below the finite top speed ([`top_speed_rpm`]), if any.
pub fn check_servable(motor: &Motor) -> Result<(), SolveError> {
    let p = motor.params();
    match top_speed_rpm(motor, p.drive.vdc) {
        Some(top) if p.drive.rpm_max >= top => Err(SolveError::BeyondTopSpeed {
            rpm_max: p.drive.rpm_max,
            top_speed_rpm: top,
            vdc: p.drive.vdc,
        }),
        _ => Ok(()),
    }
}

/// One speed row of a table: `(envelope, ids)`, the envelope point at the table's `vdc`
/// (its torque is the row's `tmax_nm`) and the interior optimum `id*` of the drive's objective
/// at the table's `vdc` ([`crate::constant::interior`], clamped to `[−Imax, 0]`) at each `τ`; exposed so std callers can fill rows in parallel.
pub fn fill_speed_row(
    motor: &Motor,
    layout: TableLayout,
    speed_rpm: f64,
) -> Result<(EnvelopePoint<f64>, RowBuf), TableError> {
    let p = motor.params();
    let env = max_torque(motor, speed_rpm, p.drive.vdc)?;
    let omega = motor.omega(speed_rpm);
    let mut row = RowBuf::new();
    layout.validate()?;
    for j in 0..layout.n_torque {
        let id = interior_id(motor, omega, p.drive.vdc, layout.tau(j) * env.torque_nm);
        row.push(id.clamp(-p.drive.i_max, 0.0) as f32);
    }
    if layout.n_torque > 1 {
        let t1 = layout.tau(1) * env.torque_nm;
        let id1 = f64::from(row.data[1]);
        if let Some(id0) = drive_first_node(motor, omega, t1, id1) {
            row.data[0] = id0.clamp(-p.drive.i_max, 0.0) as f32;
        }
    }
    Ok((env, row))
}

/// Samples of the first torque cell the drive objective's zero-torque node is fitted on
/// (`0, 1/n, …, (n−1)/n` of the cell).
pub const FIRST_CELL_SAMPLES: usize = 16;

/// Golden-section steps of the zero-torque node's fit.
pub const FIRST_NODE_ITERATIONS: usize = 48;

/// The zero-torque node of a row for the drive objective, `None` for the motor objective.
///
/// The lookup interpolates the first torque cell in `T²` (`id0 + (id1 − id0)·(T/T1)²`), right
/// for the motor objective, whose optimum is even and smooth in `T`. The inverter's `a·|i|`
/// has a kink at `i = 0`, so where it outweighs the iron loss's pull on `id` the drive
/// optimum leaves `id = 0` linearly in `|T|`, which that interpolation from the exact node
/// misses (up to 2 % of loss). The node is then the one that minimizes the largest relative
/// excess of the objective over the cell's [`FIRST_CELL_SAMPLES`] torques (golden section over
/// `[min(id1, id*(0)), 0]`), the far node `id1` (at `t1`) kept; the exact `id*(0)` where that
/// is no worse.
fn drive_first_node(motor: &Motor, omega: f64, t1: f64, id1: f64) -> Option<f64> {
    let vdc = motor.params().drive.vdc;
    let (k, a) = crate::constant::interior::objective_coefficients(motor, omega, vdc);
    if a <= 0.0 || t1 <= 0.0 {
        return None;
    }
    let m = motor.machine();
    let cost = |t: f64, id: f64| {
        let iq = m.iq_for_torque(t, id);
        k.total(id, iq) + a * id.hypot(iq)
    };
    // The excess is relative to the optimum, but to at least 1 % of the cell's far end: at
    // zero torque and speed the optimum is 0 W, and a command of zero torque is common.
    let floor = 0.01 * cost(t1, id1);
    let samples: [(f64, f64, f64); FIRST_CELL_SAMPLES + 1] = core::array::from_fn(|j| {
        let s = j as f64 / FIRST_CELL_SAMPLES as f64;
        let t = s * t1;
        (s, t, cost(t, interior_id(motor, omega, vdc, t)))
    });
    let worst = |id0: f64| {
        samples[..FIRST_CELL_SAMPLES]
            .iter()
            .map(|&(s, t, opt)| (cost(t, id0 + (id1 - id0) * s * s) - opt) / opt.max(floor))
            .fold(0.0, f64::max)
    };
    let exact = interior_id(motor, omega, vdc, 0.0);
    let (fit, fit_worst) = golden_section_min(worst, (id1.min(exact), 0.0), FIRST_NODE_ITERATIONS);
    Some(if fit_worst < worst(exact) { fit } else { exact })
}

/// A fixed-capacity row of d currents (no allocator).
#[derive(Clone, Copy, Debug)]
pub struct RowBuf {
    data: [f32; RowBuf::CAPACITY],
    len: usize,
}

impl RowBuf {
    /// Largest `n_torque` a row can hold ([`MAX_TORQUE_NODES`]; [`TableLayout::validate`]
    /// keeps every layout within it).
    pub const CAPACITY: usize = MAX_TORQUE_NODES;

    fn new() -> Self {
        RowBuf {
            data: [0.0; RowBuf::CAPACITY],
            len: 0,
        }
    }

    fn push(&mut self, v: f32) {
        if self.len < Self::CAPACITY {
            self.data[self.len] = v;
            self.len += 1;
        }
    }

    /// The first `n` values.
    pub fn as_slice(&self, n: usize) -> &[f32] {
        &self.data[..n.min(self.len)]
    }
}
