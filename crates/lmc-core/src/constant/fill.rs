//! Filling the constant-parameter per-tick table ([`crate::table::Table`]): the envelope and the interior optimum at every node (paper A1), into
//! caller buffers (no allocator).
use crate::constant::envelope::EnvelopePoint;
use crate::constant::motor::Motor;
use crate::constant::quartic::interior_optimum_id;
use crate::constant::solver::{max_torque, top_speed_rpm};
use crate::error::{SolveError, TableError};
use crate::table::{MAX_TORQUE_NODES, TableHeader, TableLayout};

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
/// (its torque is the row's `tmax_nm`) and the interior optimum `id*` (quartic root,
/// clamped to `[−Imax, 0]`) at each `τ`; exposed so std callers can fill rows in parallel.
pub fn fill_speed_row(
    motor: &Motor,
    layout: TableLayout,
    speed_rpm: f64,
) -> Result<(EnvelopePoint<f64>, RowBuf), TableError> {
    let p = motor.params();
    let env = max_torque(motor, speed_rpm, p.drive.vdc)?;
    let m = motor.machine();
    let k = motor.loss_coefficients(motor.omega(speed_rpm));
    let mut row = RowBuf::new();
    layout.validate()?;
    for j in 0..layout.n_torque {
        let id = interior_optimum_id(&m, &k, layout.tau(j) * env.torque_nm);
        row.push(id.clamp(-p.drive.i_max, 0.0) as f32);
    }
    Ok((env, row))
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
