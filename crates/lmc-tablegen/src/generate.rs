//! The table and the grid of exact operating points behind it.
//!
//! For every speed node (`0 ..= rpm_max`) and normalised torque node `τ` (`0 ..= 1` of the
//! envelope at the motor's `vdc`): the table value (the interior optimum, see
//! [`lmc_core::table`]) and the full loss-minimizing operating point at the table's Vdc by
//! the core's exact method (A1 + exact boundary). Rows are solved in parallel (rayon).
use indicatif::{ParallelProgressIterator, ProgressBar};
use lmc_core::envelope::EnvelopePoint;
use lmc_core::image::{MotorRecord, encode, image_len};
use lmc_core::table::{check_servable, fill_speed_row};
use lmc_core::{OperatingPoint, Table, TableHeader, TableLayout, optimal_current};
use rayon::prelude::*;

use crate::{Error, NamedMotor};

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
    /// The stored table value: the interior optimum (A), as f32.
    pub table_id_a: f32,
}

/// A generated table with its grid.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The motor.
    pub motor: NamedMotor,
    /// The lookup constants.
    pub header: TableHeader,
    /// Maximum torque at each speed node (N·m).
    pub tmax_nm: Vec<f32>,
    /// Table values (A), row-major by speed.
    pub id_a: Vec<f32>,
    /// Envelope point at each speed node (at the table's Vdc).
    pub envelope: Vec<EnvelopePoint<f64>>,
    /// Grid points, row-major by speed.
    pub points: Vec<GridPoint>,
}

impl Generated {
    /// The table, borrowing this data.
    pub fn table(&self) -> Result<Table<'_>, Error> {
        Ok(Table::new(self.header, &self.tmax_nm, &self.id_a)?)
    }

    /// The binary image (`table.bin`).
    pub fn image(&self) -> Result<Vec<u8>, Error> {
        let mut bytes = vec![0u8; image_len(self.header.layout)];
        encode(
            &self.header,
            &MotorRecord::of(&self.motor.motor),
            &self.tmax_nm,
            &self.id_a,
            &mut bytes,
        )?;
        Ok(bytes)
    }
}

/// Generate the table of `motor` with `layout`, advancing `progress` by one per speed row.
pub fn generate(
    motor: &NamedMotor,
    layout: TableLayout,
    progress: &ProgressBar,
) -> Result<Generated, Error> {
    layout.validate()?;
    let m = &motor.motor;
    check_servable(m)?;
    let p = *m.params();
    progress.set_length(layout.n_speed as u64);
    let rows: Vec<_> = (0..layout.n_speed)
        .into_par_iter()
        .progress_with(progress.clone())
        .map(|i| -> Result<_, Error> {
            let speed = layout.speed_rpm(p.drive.rpm_max, i);
            let (env, ids) = fill_speed_row(m, layout, speed)?;
            let mut points = Vec::with_capacity(layout.n_torque);
            for (j, id) in ids.as_slice(layout.n_torque).iter().enumerate() {
                let tau = layout.tau(j);
                let torque = tau * env.torque_nm;
                let op = optimal_current(m, torque, speed, p.drive.vdc)?;
                points.push(GridPoint {
                    speed_rpm: speed,
                    tau,
                    torque_nm: torque,
                    op,
                    table_id_a: *id,
                });
            }
            Ok((env, points))
        })
        .collect::<Result<_, _>>()?;
    let mut out = Generated {
        motor: motor.clone(),
        header: TableHeader::for_motor(m, layout),
        tmax_nm: Vec::with_capacity(layout.n_speed),
        id_a: Vec::with_capacity(layout.id_len()),
        envelope: Vec::with_capacity(layout.n_speed),
        points: Vec::with_capacity(layout.id_len()),
    };
    for (env, points) in rows {
        out.tmax_nm.push(env.torque_nm as f32);
        out.envelope.push(env);
        out.id_a.extend(points.iter().map(|g| g.table_id_a));
        out.points.extend(points);
    }
    out.table()?;
    Ok(out)
}
