//! The efficiency map (paper Fig. 12): loss-minimizing operation on a (speed, torque)
//! grid at the table's Vdc, motoring, beside MTPA with exact field weakening.
use lmc_core::DriveParams;
use lmc_core::{Motor, MotorParams, OperatingPoint, optimal_current};
use rayon::prelude::*;

use crate::Error;

/// One map point.
#[derive(Clone, Copy, Debug)]
pub struct MapPoint {
    /// Speed (rpm).
    pub speed_rpm: f64,
    /// Torque (N·m).
    pub torque_nm: f64,
    /// The operating point; `None` beyond the envelope.
    pub op: Option<OperatingPoint>,
    /// The loss (W, under the motor's full loss model) of MTPA with exact field weakening:
    /// the optimum of a copper-only loss within the same limits; `None` beyond the envelope.
    pub mtpa_loss_w: Option<f64>,
}

impl MapPoint {
    /// Shaft power `T·ω_mech` (W).
    pub fn shaft_power_w(&self) -> f64 {
        self.torque_nm * self.speed_rpm * lmc_core::conventions::RPM_TO_RAD_S
    }

    /// A point beyond the envelope (no operating point).
    pub fn beyond_envelope(speed_rpm: f64, torque_nm: f64) -> MapPoint {
        MapPoint {
            speed_rpm,
            torque_nm,
            op: None,
            mtpa_loss_w: None,
        }
    }

    /// `loss(LMC) − loss(MTPA)` (W, ≤ 0 up to rounding); `None` beyond the envelope.
    pub fn lmc_minus_mtpa_w(&self) -> Option<f64> {
        Some(self.op?.loss.total_w - self.mtpa_loss_w?)
    }

    /// Motor efficiency `P_shaft/(P_shaft + loss)`; 0 at standstill, `None` beyond the
    /// envelope.
    pub fn efficiency(&self) -> Option<f64> {
        let op = self.op?;
        let p = self.shaft_power_w();
        Some(if p > 0.0 {
            p / (p + op.loss.total_w)
        } else {
            0.0
        })
    }
}

/// The map on `n_speed × n_torque` points spanning `0 ..= rpm_max` and `0 ..= T_peak`.
pub fn efficiency_map(
    motor: &Motor,
    n_speed: usize,
    n_torque: usize,
) -> Result<Vec<MapPoint>, Error> {
    let p = *motor.params();
    let t_peak = motor.max_torque(0.0, p.drive.vdc)?.torque_nm;
    let copper_only = Motor::new(MotorParams {
        c_fe: 0.0,
        drive: DriveParams {
            c_str: 0.0,
            ..p.drive
        },
        ..p
    })
    .expect("zero iron and stray loss keep a valid motor valid");
    let (ns, nt) = (n_speed.max(2), n_torque.max(2));
    (0..ns * nt)
        .into_par_iter()
        .map(|k| {
            let speed_rpm =
                (p.drive.rpm_max * (k / nt) as f64 / (ns - 1) as f64).min(p.drive.rpm_max);
            let torque_nm = t_peak * (k % nt) as f64 / (nt - 1) as f64;
            let tmax = motor.max_torque(speed_rpm, p.drive.vdc)?.torque_nm;
            if torque_nm > tmax {
                return Ok(MapPoint::beyond_envelope(speed_rpm, torque_nm));
            }
            let op = optimal_current(motor, torque_nm, speed_rpm, p.drive.vdc)?;
            let mtpa = optimal_current(&copper_only, torque_nm, speed_rpm, p.drive.vdc)?;
            let omega = motor.omega(speed_rpm);
            Ok(MapPoint {
                speed_rpm,
                torque_nm,
                op: Some(op),
                mtpa_loss_w: Some(motor.loss(mtpa.id_a, mtpa.iq_a, omega).total_w),
            })
        })
        .collect()
}
