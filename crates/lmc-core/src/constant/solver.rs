//! The exact solver (f64): loss-minimizing currents for a torque, speed and DC-link
//! voltage with all limits (paper §3: A1 for the interior, the boundary made exact).
use crate::constant::boundary::{CurveLimits, max_torque_by_bisection};
use crate::constant::envelope::max_torque_point;
use crate::constant::interior::interior_id;
use crate::constant::motor::Motor;
use crate::conventions::flux_limit_wb;
use crate::drive::DriveParams;
use crate::drive::VoltageModel;
use crate::error::SolveError;
use crate::model::finish;
use crate::model::{FluxAndInductance, MachineModel};
use crate::operating_point::LossBreakdown;
use crate::operating_point::check_operating_inputs;
pub use crate::operating_point::{
    ACTIVE_TOLERANCE, ActiveConstraint, EnvelopePoint, EnvelopeRegion, OperatingPoint,
};

fn check_inputs(motor: &Motor, torque_nm: f64, speed_rpm: f64, vdc: f64) -> Result<(), SolveError> {
    check_operating_inputs(&motor.params().drive, torque_nm, speed_rpm, vdc)
}

/// The torque limit (signed like `direction`) at electrical speed `omega` and voltage limit
/// `vmax`, with its current. Closed form without ohmic drop, bisection with it.
fn torque_limit(motor: &Motor, omega: f64, vmax: f64, direction: f64) -> Option<(f64, f64, f64)> {
    let m = motor.machine();
    let sign = if direction < 0.0 { -1.0 } else { 1.0 };
    match motor.params().drive.voltage_model {
        VoltageModel::NoOhmicDrop => {
            let e = max_torque_point(&m, flux_limit_wb(vmax, omega));
            if e.region == EnvelopeRegion::Unreachable {
                None
            } else {
                Some((sign * e.torque_nm, e.id, sign * e.iq))
            }
        }
        VoltageModel::WithOhmicDrop => {
            let (t, id) = max_torque_by_bisection(motor, omega, vmax, sign)?;
            Some((t, id, m.iq_for_torque(t, id)))
        }
    }
}

/// The finite top speed (rpm) of `motor` at `vdc`, if it has one: the speed at which the
/// back-EMF exceeds the voltage limit even with all the current in field weakening
/// (`id = −Imax`, `iq = 0`), `ω_top = √(Vmax² − (rs'·Imax)²)/(ψm − Ld·Imax)` with `rs' = 0`
/// for the paper's voltage model. `None` when `ψm ≤ Ld·Imax` (the characteristic current
/// `ψm/Ld` lies inside the current circle, so the motor can run at any speed). Beyond the
/// top speed [`max_torque`] has no motoring point; a table's `rpm_max` must stay below it.
pub fn top_speed_rpm(motor: &Motor, vdc: f64) -> Option<f64> {
    let p = motor.params();
    let residual_flux = p.psi_m - p.ld * p.drive.i_max;
    if residual_flux <= 0.0 {
        return None;
    }
    let ohmic = match p.drive.voltage_model {
        VoltageModel::NoOhmicDrop => 0.0,
        VoltageModel::WithOhmicDrop => p.drive.rs * p.drive.i_max,
    };
    let vmax = motor.vmax(vdc);
    let emf = num_traits::Float::sqrt((vmax * vmax - ohmic * ohmic).max(0.0));
    Some(emf / residual_flux / crate::conventions::electrical_rad_s_per_rpm(p.drive.poles))
}

/// Maximum motoring torque (N·m) at `speed_rpm` and `vdc`, with its current and region
/// (paper Fig. 3). Errors as [`optimal_current`].
pub fn max_torque(
    motor: &Motor,
    speed_rpm: f64,
    vdc: f64,
) -> Result<EnvelopePoint<f64>, SolveError> {
    check_inputs(motor, 0.0, speed_rpm, vdc)?;
    let omega = motor.omega(speed_rpm);
    let vmax = motor.vmax(vdc);
    let (t, id, iq) = torque_limit(motor, omega, vmax, 1.0)
        .ok_or(SolveError::NoFeasiblePoint { speed_rpm, vdc })?;
    let (v_on, i_on, ..) = crate::model::active_limits(motor, id, iq, omega, vmax);
    let region = EnvelopeRegion::from_limits(v_on, i_on);
    Ok(EnvelopePoint {
        id,
        iq,
        torque_nm: t,
        region,
    })
}

/// The loss-minimizing `(id, iq)` for `torque_nm` (N·m, either sign: negative is
/// regenerative braking) at `speed_rpm` (mechanical rpm, either sign) and DC-link voltage
/// `vdc` (V), within the current limit and the voltage limit of the motor's
/// [`VoltageModel`].
///
/// 1. A1: the interior optimum of the drive's objective on the physical branch — the root of
///    the quartic (eq. 17) for the motor's loss, the strictly convex minimum with the
///    inverter's ([`crate::constant::interior`]).
/// 2. If it violates a limit, the optimum moves along the torque curve to the nearest
///    feasible point (exact, see [`crate::constant::boundary`]).
/// 3. If no point of the torque curve is feasible, the torque is reduced to the envelope's
///    limit with the same sign and the result is flagged `derated`.
///
/// Regeneration and reverse speed follow from the model's symmetry (the loss is even in
/// `iq` and in ω; without ohmic drop so is the voltage).
pub fn optimal_current(
    motor: &Motor,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
) -> Result<OperatingPoint, SolveError> {
    check_inputs(motor, torque_nm, speed_rpm, vdc)?;
    let m = motor.machine();
    let omega = motor.omega(speed_rpm);
    let vmax = motor.vmax(vdc);
    let id_star = interior_id(motor, omega, vdc, torque_nm);
    let curve = CurveLimits::new(motor, torque_nm, omega, vmax);
    if let Some(id) = curve.nearest_feasible(id_star) {
        return Ok(finish(
            motor,
            id,
            curve.iq(id),
            torque_nm,
            torque_nm,
            (omega, vmax, vdc),
            false,
        ));
    }
    let (t, id, iq) = torque_limit(motor, omega, vmax, torque_nm)
        .ok_or(SolveError::NoFeasiblePoint { speed_rpm, vdc })?;
    // At the limit torque the feasible set of the curve is (nearly) one point; prefer the
    // loss-optimal end of what the bisection can still resolve.
    let limited = CurveLimits::new(motor, t, omega, vmax);
    let id = limited
        .nearest_feasible(interior_id(motor, omega, vdc, t))
        .unwrap_or(id);
    let iq = if limited.violation(id) <= 0.0 {
        limited.iq(id)
    } else {
        iq
    };
    Ok(finish(
        motor,
        id,
        iq,
        m.torque(id, iq),
        torque_nm,
        (omega, vmax, vdc),
        true,
    ))
}

/// The constant-parameter kind of the machine seam: eqs. 3–9 and this module's solver.
impl MachineModel for Motor {
    fn drive(&self) -> &DriveParams {
        &self.params().drive
    }

    fn flux_wb(&self, id_a: f64, iq_a: f64) -> (f64, f64) {
        let m = self.machine();
        (m.flux_d(id_a), m.flux_q(iq_a))
    }

    /// Constant `Ld`, `Lq`, no cross-saturation.
    fn flux_and_inductance(&self, id_a: f64, iq_a: f64) -> FluxAndInductance {
        let (d, q) = self.flux_wb(id_a, iq_a);
        let p = self.params();
        ([d, q], [[p.ld, 0.0], [0.0, p.lq]])
    }

    fn torque_nm(&self, id_a: f64, iq_a: f64) -> f64 {
        self.machine().torque(id_a, iq_a)
    }

    fn loss(&self, id_a: f64, iq_a: f64, omega: f64) -> LossBreakdown {
        Motor::loss(self, id_a, iq_a, omega)
    }

    fn optimal_current(
        &self,
        torque_nm: f64,
        speed_rpm: f64,
        vdc: f64,
    ) -> Result<OperatingPoint, SolveError> {
        optimal_current(self, torque_nm, speed_rpm, vdc)
    }

    fn max_torque(&self, speed_rpm: f64, vdc: f64) -> Result<EnvelopePoint<f64>, SolveError> {
        max_torque(self, speed_rpm, vdc)
    }

    /// The MTPA root of the quartic's copper-only form ([`crate::constant::quartic::mtpa_id`]); the
    /// current limit is not checked (the closed form holds at any current).
    fn mtpa(&self, torque_nm: f64) -> Option<(f64, f64)> {
        let m = self.machine();
        let id = crate::constant::quartic::mtpa_id(&m, torque_nm);
        Some((id, m.iq_for_torque(torque_nm, id)))
    }

    /// The loss-minimizing point of the same motor without iron and stray loss.
    fn mtpa_field_weakening(&self, torque_nm: f64, speed_rpm: f64, vdc: f64) -> Option<(f64, f64)> {
        let p = self.params();
        let copper_only = Motor::new(crate::MotorParams {
            c_fe: 0.0,
            drive: DriveParams {
                c_str: 0.0,
                ..p.drive
            },
            ..*p
        })
        .ok()?;
        let op = optimal_current(&copper_only, torque_nm, speed_rpm, vdc).ok()?;
        (!op.derated).then_some((op.id_a, op.iq_a))
    }
}
