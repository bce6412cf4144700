//! The efficiency map (paper Fig. 12): loss-minimizing operation on a (speed, torque)
//! grid at the table's Vdc, motoring.
use lmc_core::{Motor, OperatingPoint, optimal_current};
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
}

impl MapPoint {
    /// Shaft power `T·ω_mech` (W).
    pub fn shaft_power_w(&self) -> f64 {
        self.torque_nm * self.speed_rpm * lmc_core::conventions::RPM_TO_RAD_S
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
    let t_peak = motor.max_torque(0.0, p.vdc)?.torque_nm;
    let (ns, nt) = (n_speed.max(2), n_torque.max(2));
    (0..ns * nt)
        .into_par_iter()
        .map(|k| {
            let speed_rpm = p.rpm_max * (k / nt) as f64 / (ns - 1) as f64;
            let torque_nm = t_peak * (k % nt) as f64 / (nt - 1) as f64;
            let tmax = motor.max_torque(speed_rpm, p.vdc)?.torque_nm;
            let op = if torque_nm <= tmax {
                Some(optimal_current(motor, torque_nm, speed_rpm, p.vdc)?)
            } else {
                None
            };
            Ok(MapPoint {
                speed_rpm,
                torque_nm,
                op,
            })
        })
        .collect()
}
