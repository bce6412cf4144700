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
    /// The MTPA point's currents `(id, iq)` (A); `None` beyond the envelope.
    pub mtpa_current_a: Option<(f64, f64)>,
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
            mtpa_current_a: None,
        }
    }

    /// `loss(LMC) − loss(MTPA)` (W, ≤ 0 up to rounding); `None` beyond the envelope.
    pub fn lmc_minus_mtpa_w(&self) -> Option<f64> {
        Some(self.op?.loss.total_w - self.mtpa_loss_w?)
    }

    /// Drive efficiency `P_shaft/(P_shaft + motor loss + inverter loss)`; 0 at standstill,
    /// `None` beyond the envelope.
    pub fn drive_efficiency(&self) -> Option<f64> {
        let op = self.op?;
        let p = self.shaft_power_w();
        Some(if p > 0.0 {
            p / (p + op.loss.total_w + op.inverter_w)
        } else {
            0.0
        })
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
            let mtpa_current_a = motor.mtpa_field_weakening(torque_nm, speed_rpm, d.vdc);
            let mtpa = mtpa_current_a.map(|(id, iq)| motor.loss(id, iq, omega).total_w);
            Ok(MapPoint {
                speed_rpm,
                torque_nm,
                op: Some(op),
                mtpa_loss_w: mtpa,
                mtpa_current_a,
            })
        })
        .collect()
}

/// What one objective saves against MTPA with exact field weakening over the map's points
/// within the envelope (mean W per point; > 0: less loss than MTPA).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectiveSaving {
    /// The objective.
    pub objective: lmc_core::drive::Objective,
    /// Points averaged.
    pub points: usize,
    /// Motor loss saved (W).
    pub motor_w: f64,
    /// Inverter loss saved (W).
    pub inverter_w: f64,
}

/// The saving of each objective against MTPA on the points of `map` (made for `motor`), at
/// the motor's DC link, split into the motor's and the inverter's loss.
pub fn objective_savings(
    motor: &lmc_io::AnyMotor,
    map: &[MapPoint],
) -> Result<Vec<ObjectiveSaving>, Error> {
    use lmc_core::drive::Objective;
    let vdc = motor.drive().vdc;
    let inside: Vec<&MapPoint> = map.iter().filter(|p| p.mtpa_current_a.is_some()).collect();
    [Objective::Motor, Objective::Drive]
        .into_iter()
        .map(|objective| {
            let m = motor.with_objective(objective)?;
            let saved: Vec<(f64, f64)> = inside
                .par_iter()
                .map(|p| {
                    let (id, iq) = p.mtpa_current_a.unwrap_or_default();
                    let op = m.optimal_current(p.torque_nm, p.speed_rpm, vdc)?;
                    let motor_w = p.mtpa_loss_w.unwrap_or(0.0) - op.loss.total_w;
                    let inverter_w = m.drive().inverter_w(id, iq, vdc) - op.inverter_w;
                    Ok((motor_w, inverter_w))
                })
                .collect::<Result<_, Error>>()?;
            let n = saved.len().max(1) as f64;
            Ok(ObjectiveSaving {
                objective,
                points: saved.len(),
                motor_w: saved.iter().map(|s| s.0).sum::<f64>() / n,
                inverter_w: saved.iter().map(|s| s.1).sum::<f64>() / n,
            })
        })
        .collect()
}
