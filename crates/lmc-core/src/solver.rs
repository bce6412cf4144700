//! The exact solver (f64): loss-minimizing currents for a torque, speed and DC-link
//! voltage with all limits (paper §3: A1 for the interior, the boundary made exact).
use crate::boundary::{CurveLimits, max_torque_by_bisection};
use crate::conventions::flux_limit_wb;
use crate::envelope::{EnvelopePoint, EnvelopeRegion, max_torque_point};
use crate::error::SolveError;
use crate::loss::LossBreakdown;
use crate::motor::Motor;
use crate::params::VoltageModel;
use crate::quartic::interior_optimum_id;

/// Relative tolerance for reporting a limit as active.
pub const ACTIVE_TOLERANCE: f64 = 1e-6;

crate::vocabulary! {
    /// Which inequality constraints are active at an operating point.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum ActiveConstraint("active constraint") {
        /// Interior optimum (A1): neither limit is active.
        None = "interior",
        /// On the voltage limit (eq. 13).
        Voltage = "voltage",
        /// On the current limit (eq. 14).
        Current = "current",
        /// On both limits.
        VoltageAndCurrent = "voltage+current",
    }
}

impl ActiveConstraint {
    /// The constraint set with the voltage limit active iff `voltage` and the current limit
    /// iff `current`.
    pub const fn from_limits(voltage: bool, current: bool) -> ActiveConstraint {
        match (voltage, current) {
            (false, false) => ActiveConstraint::None,
            (true, false) => ActiveConstraint::Voltage,
            (false, true) => ActiveConstraint::Current,
            (true, true) => ActiveConstraint::VoltageAndCurrent,
        }
    }
}

/// The loss-minimizing operating point of [`optimal_current`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OperatingPoint {
    /// d current (A, peak).
    pub id_a: f64,
    /// q current (A, peak).
    pub iq_a: f64,
    /// Torque achieved (N·m): the request, or the envelope's limit when derated.
    pub torque_nm: f64,
    /// Torque requested (N·m).
    pub requested_torque_nm: f64,
    /// Peak phase voltage magnitude `√(vd² + vq²)` (V) in steady state.
    pub voltage_v: f64,
    /// Peak current magnitude `√(id² + iq²)` (A).
    pub current_a: f64,
    /// Loss breakdown (W).
    pub loss: LossBreakdown,
    /// Which limits are active.
    pub constraint: ActiveConstraint,
    /// The request was beyond the envelope and the torque was reduced to its limit.
    pub derated: bool,
}

/// The operating inputs every solver checks: finite torque, speed and Vdc, `vdc > 0`,
/// `|speed| ≤ rpm_max`.
pub(crate) fn check_operating_inputs(
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
    rpm_max: f64,
) -> Result<(), SolveError> {
    for (input, v) in [
        ("torque_nm", torque_nm),
        ("speed_rpm", speed_rpm),
        ("vdc", vdc),
    ] {
        if !v.is_finite() {
            return Err(SolveError::NonFinite { input });
        }
    }
    if vdc <= 0.0 {
        return Err(SolveError::VdcNotPositive { vdc });
    }
    if speed_rpm.abs() > rpm_max {
        return Err(SolveError::SpeedBeyondMax { speed_rpm, rpm_max });
    }
    Ok(())
}

fn check_inputs(motor: &Motor, torque_nm: f64, speed_rpm: f64, vdc: f64) -> Result<(), SolveError> {
    check_operating_inputs(torque_nm, speed_rpm, vdc, motor.params().rpm_max)
}

/// The torque limit (signed like `direction`) at electrical speed `omega` and voltage limit
/// `vmax`, with its current. Closed form without ohmic drop, bisection with it.
fn torque_limit(motor: &Motor, omega: f64, vmax: f64, direction: f64) -> Option<(f64, f64, f64)> {
    let m = motor.machine();
    let sign = if direction < 0.0 { -1.0 } else { 1.0 };
    match motor.params().voltage_model {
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
    let residual_flux = p.psi_m - p.ld * p.i_max;
    if residual_flux <= 0.0 {
        return None;
    }
    let ohmic = match p.voltage_model {
        VoltageModel::NoOhmicDrop => 0.0,
        VoltageModel::WithOhmicDrop => p.rs * p.i_max,
    };
    let vmax = motor.vmax(vdc);
    let emf = num_traits::Float::sqrt((vmax * vmax - ohmic * ohmic).max(0.0));
    Some(emf / residual_flux / crate::conventions::electrical_rad_s_per_rpm(p.poles))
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
    let op = finish(motor, id, iq, t, t, omega, vmax, false);
    let region = match op.constraint {
        ActiveConstraint::Voltage => EnvelopeRegion::Mtpv,
        ActiveConstraint::VoltageAndCurrent => EnvelopeRegion::CircleEllipse,
        _ => EnvelopeRegion::MtpaCircle,
    };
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
/// 1. A1: the interior optimum, the root of the quartic (eq. 17) on the physical branch.
/// 2. If it violates a limit, the optimum moves along the torque curve to the nearest
///    feasible point (exact, see [`crate::boundary`]).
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
    let k = motor.loss_coefficients(omega);
    let id_star = interior_optimum_id(&m, &k, torque_nm);
    let curve = CurveLimits::new(motor, torque_nm, omega, vmax);
    if let Some(id) = curve.nearest_feasible(id_star) {
        return Ok(finish(
            motor,
            id,
            curve.iq(id),
            torque_nm,
            torque_nm,
            omega,
            vmax,
            false,
        ));
    }
    let (t, id, iq) = torque_limit(motor, omega, vmax, torque_nm)
        .ok_or(SolveError::NoFeasiblePoint { speed_rpm, vdc })?;
    // At the limit torque the feasible set of the curve is (nearly) one point; prefer the
    // loss-optimal end of what the bisection can still resolve.
    let limited = CurveLimits::new(motor, t, omega, vmax);
    let id = limited
        .nearest_feasible(interior_optimum_id(&m, &k, t))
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
        omega,
        vmax,
        true,
    ))
}

#[allow(clippy::too_many_arguments)]
fn finish(
    motor: &Motor,
    id: f64,
    iq: f64,
    torque_nm: f64,
    requested: f64,
    omega: f64,
    vmax: f64,
    derated: bool,
) -> OperatingPoint {
    let v2 = motor.voltage_sq(id, iq, omega);
    let i2 = id * id + iq * iq;
    let i_max = motor.params().i_max;
    let v_on = v2 >= vmax * vmax * (1.0 - ACTIVE_TOLERANCE);
    let i_on = i2 >= i_max * i_max * (1.0 - ACTIVE_TOLERANCE);
    let constraint = ActiveConstraint::from_limits(v_on, i_on);
    OperatingPoint {
        id_a: id,
        iq_a: iq,
        torque_nm,
        requested_torque_nm: requested,
        voltage_v: num_traits::Float::sqrt(v2),
        current_a: num_traits::Float::sqrt(i2),
        loss: motor.loss(id, iq, omega),
        constraint,
        derated,
    }
}

impl Motor {
    /// Method form of [`optimal_current`].
    pub fn optimal_current(
        &self,
        torque_nm: f64,
        speed_rpm: f64,
        vdc: f64,
    ) -> Result<OperatingPoint, SolveError> {
        optimal_current(self, torque_nm, speed_rpm, vdc)
    }

    /// Method form of [`max_torque`].
    pub fn max_torque(&self, speed_rpm: f64, vdc: f64) -> Result<EnvelopePoint<f64>, SolveError> {
        max_torque(self, speed_rpm, vdc)
    }
}
