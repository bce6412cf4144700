//! The table and the grid of exact operating points behind it, for a motor of either kind
//! through the machine seam ([`lmc_core::MachineModel`]).
//!
//! For every speed node (`0 ..= rpm_max`) and normalised torque node `τ` (`0 ..= 1` of the
//! envelope at the motor's `vdc`): the full loss-minimizing operating point at the table's
//! Vdc by the kind's exact solver. Rows are solved in parallel (rayon). Beside the grid, the
//! per-tick table `table.bin`, `table.rs` and `table.h` hold ([`OwnedAnyTable`]: the
//! constant-parameter table on the grid's layout, or the flux-map table on its own).
use indicatif::{ParallelProgressIterator, ProgressBar};
use lmc_core::constant::envelope::EnvelopePoint;
use lmc_core::{MachineModel, OperatingPoint, TableLayout};
use lmc_io::AnyMotor;
use lmc_io::owned::{OwnedAnyTable, OwnedTables};
use rayon::prelude::*;

use crate::Error;

/// One grid point.
#[derive(Clone, Copy, Debug)]
pub struct GridPoint {
    /// Speed node (rpm).
    pub speed_rpm: f64,
    /// Normalised torque node τ.
    pub tau: f64,
    /// Torque `τ · T_max(speed)` (N·m).
    pub torque_nm: f64,
    /// The exact loss-minimizing operating point at the table's Vdc.
    pub op: OperatingPoint,
    /// The per-tick table's stored interior-optimum d current at this node (A, f32) where
    /// the table has the grid's layout; else the exact point's `id`.
    pub table_id_a: f32,
}

/// A generated table with its grid.
#[derive(Debug)]
pub struct Generated {
    /// The motor.
    pub motor: AnyMotor,
    /// The grid's layout.
    pub layout: TableLayout,
    /// Envelope point at each speed node (at the table's Vdc).
    pub envelope: Vec<EnvelopePoint<f64>>,
    /// Grid points, row-major by speed.
    pub points: Vec<GridPoint>,
    /// The per-tick table at the motor's reference temperatures, a set of one
    /// (`table.bin`, `table.rs`, `table.h`, `table.c`).
    pub tables: OwnedTables,
}

impl Generated {
    /// The constant-parameter table, if the motor is of that kind.
    pub fn table(&self) -> Option<&lmc_core::Table<'_>> {
        match self.per_tick() {
            OwnedAnyTable::Constant(t) => Some(t.table()),
            OwnedAnyTable::FluxMap(_) => None,
        }
    }

    /// The per-tick table of either kind.
    pub fn per_tick(&self) -> &OwnedAnyTable {
        self.tables.table()
    }
}

/// The envelope and the exact points of one speed row.
fn speed_row<M: MachineModel + ?Sized>(
    motor: &M,
    layout: TableLayout,
    speed: f64,
) -> Result<(EnvelopePoint<f64>, Vec<GridPoint>), Error> {
    let vdc = motor.drive().vdc;
    let env = motor.max_torque(speed, vdc)?;
    let points = (0..layout.n_torque)
        .map(|j| {
            let tau = layout.tau(j);
            let torque = tau * env.torque_nm;
            let op = motor.optimal_current(torque, speed, vdc)?;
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
}

/// Generate the grid of `motor` with `layout` and its per-tick table (`per_tick`: the
/// table's `n_speed`, `n_torque`, `None` for the kind's default), advancing `progress` by
/// one per speed row.
pub fn generate(
    motor: &AnyMotor,
    layout: TableLayout,
    per_tick: (Option<usize>, Option<usize>),
    progress: &ProgressBar,
) -> Result<Generated, Error> {
    layout.validate()?;
    let table = OwnedAnyTable::generate(motor, per_tick.0, per_tick.1)?;
    let rpm_max = motor.drive().rpm_max;
    progress.set_length(layout.n_speed as u64);
    let rows: Vec<_> = (0..layout.n_speed)
        .into_par_iter()
        .progress_with(progress.clone())
        .map(|i| speed_row(motor, layout, layout.speed_rpm(rpm_max, i)))
        .collect::<Result<_, _>>()?;
    let (envelope, points): (Vec<_>, Vec<Vec<_>>) = rows.into_iter().unzip();
    let mut points: Vec<GridPoint> = points.into_iter().flatten().collect();
    if let Some(ids) = table.interior_id_a(layout.n_speed, layout.n_torque) {
        for (p, id) in points.iter_mut().zip(ids) {
            p.table_id_a = *id;
        }
    }
    Ok(Generated {
        motor: motor.clone(),
        layout,
        envelope,
        points,
        tables: OwnedTables::single(table, motor.reference_magnet_temp_c() as f32),
    })
}
