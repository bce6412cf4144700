//! Filling the constant-parameter per-tick table ([`crate::table::Table`]): the envelope and the interior optimum at every node (paper A1), into
//! caller buffers (no allocator).
use crate::constant::envelope::EnvelopePoint;
use crate::constant::interior::interior_id;
use crate::constant::motor::Motor;
use crate::constant::solver::{max_torque, top_speed_rpm};
use crate::error::{SolveError, TableError};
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
    let (k, a) = crate::constant::interior::objective_coefficients(motor, omega, p.drive.vdc);
    if a > 0.0 && layout.n_torque > 1 {
        let m = motor.machine();
        let t1 = layout.tau(1) * env.torque_nm;
        let cost = |t: f64, id: f64| {
            let iq = m.iq_for_torque(t, id);
            k.total(id, iq) + a * id.hypot(iq)
        };
        let best = |t: f64| interior_id(motor, omega, p.drive.vdc, t);
        let (id0, id1) = (f64::from(row.data[0]), f64::from(row.data[1]));
        let fit = first_cell_node(best, t1, id1).clamp(-p.drive.i_max, 0.0);
        if first_cell_excess(&cost, &best, t1, fit, id1)
            < first_cell_excess(&cost, &best, t1, id0, id1)
        {
            row.data[0] = fit as f32;
        }
    }
    Ok((env, row))
}

/// The largest relative excess of the objective `cost(T, id)` over the first torque cell when
/// the lookup interpolates from node `id0` (at 0) to `id1` (at `t1`) in `T²`, against the
/// optimum `best(T)`, at [`FIRST_CELL_SAMPLES`] torques.
fn first_cell_excess(
    cost: &impl Fn(f64, f64) -> f64,
    best: &impl Fn(f64) -> f64,
    t1: f64,
    id0: f64,
    id1: f64,
) -> f64 {
    (0..FIRST_CELL_SAMPLES)
        .map(|k| {
            let s = k as f64 / FIRST_CELL_SAMPLES as f64;
            let t = s * t1;
            let opt = cost(t, best(t)).max(1e-12);
            (cost(t, id0 + (id1 - id0) * s * s) - opt) / opt
        })
        .fold(0.0, f64::max)
}

/// Samples of the first torque cell that the drive objective's zero-torque node is fitted to.
pub const FIRST_CELL_SAMPLES: usize = 16;

/// The zero-torque node of a row for the drive objective: the lookup interpolates the first
/// cell in `T²` (`id0 + (id1 − id0)·(T/T1)²`, right for the motor objective, whose optimum
/// is even and smooth in `T`), but the inverter's `a·|i|` has a kink at `i = 0`, so near zero
/// torque the drive optimum moves linearly in `|T|`. The node is then the least-squares fit
/// of that interpolation to the optimum `id_at(T)` at [`FIRST_CELL_SAMPLES`] torques of
/// `[0, t1)`, the far node `id1` (at `t1`) kept: `id0 = Σ(1 − s²)(id*(s) − id1·s²) / Σ(1 − s²)²`
/// — taken where its largest excess over the cell ([`first_cell_excess`]) is below the
/// zero-torque optimum's.
fn first_cell_node(id_at: impl Fn(f64) -> f64, t1: f64, id1: f64) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for k in 0..FIRST_CELL_SAMPLES {
        let s = k as f64 / FIRST_CELL_SAMPLES as f64;
        let w = 1.0 - s * s;
        num += w * (id_at(s * t1) - id1 * s * s);
        den += w * w;
    }
    num / den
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
