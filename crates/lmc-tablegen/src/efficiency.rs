//! The efficiency map (paper Fig. 12): loss-minimizing operation on a (speed, torque)
//! grid at the table's Vdc, motoring, beside MTPA with exact field weakening — for either
//! kind of motor, through the machine seam.
use lmc_core::{MachineModel, OperatingPoint};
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

/// The map of a motor of either kind on `n_speed × n_torque` points spanning
/// `0 ..= rpm_max` and `0 ..= T_peak`, with the loss of MTPA with exact field weakening.
pub fn efficiency_map<M: MachineModel + Sync + ?Sized>(
    motor: &M,
    n_speed: usize,
    n_torque: usize,
) -> Result<Vec<MapPoint>, Error> {
    let d = *motor.drive();
    let t_peak = motor.max_torque(0.0, d.vdc)?.torque_nm;
    let (ns, nt) = (n_speed.max(2), n_torque.max(2));
    let speed = |i: usize| (d.rpm_max * i as f64 / (ns - 1) as f64).min(d.rpm_max);
    let tmax: Vec<f64> = (0..ns)
        .into_par_iter()
        .map(|i| Ok(motor.max_torque(speed(i), d.vdc)?.torque_nm))
        .collect::<Result<_, Error>>()?;
    (0..ns * nt)
        .into_par_iter()
        .map(|k| {
            let speed_rpm = speed(k / nt);
            let torque_nm = t_peak * (k % nt) as f64 / (nt - 1) as f64;
            if torque_nm > tmax[k / nt] {
                return Ok(MapPoint::beyond_envelope(speed_rpm, torque_nm));
            }
            let op = motor.optimal_current(torque_nm, speed_rpm, d.vdc)?;
            let omega = motor.omega(speed_rpm);
            let mtpa = motor
                .mtpa_field_weakening(torque_nm, speed_rpm, d.vdc)
                .map(|(id, iq)| motor.loss(id, iq, omega).total_w);
            Ok(MapPoint {
                speed_rpm,
                torque_nm,
                op: Some(op),
                mtpa_loss_w: mtpa,
            })
        })
        .collect()
}
