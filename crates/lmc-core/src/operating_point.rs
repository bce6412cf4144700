//! What every machine kind's solver returns and how it checks its inputs: the operating
//! point ([`OperatingPoint`]) with its active limits, the envelope point ([`EnvelopePoint`])
//! with its region (paper Fig. 3), the API-edge input check and the one `finish` that turns
//! a current into an operating point — shared by [`crate::constant::solver`] and
//! [`crate::fluxmap::solver`].
use crate::drive::DriveParams;
use crate::error::SolveError;

/// Loss breakdown (W) at one operating point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LossBreakdown {
    /// Copper loss (W), eq. 6.
    pub copper_w: f64,
    /// Iron loss (W), eq. 7.
    pub iron_w: f64,
    /// Stray loss (W), eq. 8.
    pub stray_w: f64,
    /// Total `copper + iron + stray` (W), eq. 9.
    pub total_w: f64,
}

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

/// The loss-minimizing operating point of [`crate::MachineModel::optimal_current`].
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
    /// The motor's loss breakdown (W).
    pub loss: LossBreakdown,
    /// The inverter's loss (W) at the point's current and DC link ([`crate::inverter`]).
    pub inverter_w: f64,
    /// Which limits are active.
    pub constraint: ActiveConstraint,
    /// The request was beyond the envelope and the torque was reduced to its limit.
    pub derated: bool,
}

/// The operating inputs every solver checks: finite torque, speed and Vdc, `vdc > 0`,
/// `|speed| ≤ rpm_max`.
pub fn check_operating_inputs(
    drive: &DriveParams,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
) -> Result<(), SolveError> {
    let rpm_max = drive.rpm_max;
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

crate::vocabulary! {
    /// Which limits bound the maximum torque (paper Fig. 3).
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum EnvelopeRegion("envelope region") {
        /// Constant-torque region: MTPA on the current circle, inside the voltage ellipse.
        MtpaCircle = "mtpa-circle",
        /// Both limits active: the intersection of circle and ellipse.
        CircleEllipse = "circle-ellipse",
        /// Maximum torque per volt: tangency of a torque curve with the ellipse, inside the
        /// circle.
        Mtpv = "mtpv",
        /// No current inside the circle meets the voltage limit (possible only if
        /// `ψm/Ld > Imax`); the point returned is the least-flux current in the circle.
        Unreachable = "unreachable",
    }
}

/// A point of the envelope, motoring side (`iq ≥ 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvelopePoint<F> {
    /// d current (A).
    pub id: F,
    /// q current (A), ≥ 0.
    pub iq: F,
    /// Torque (N·m), ≥ 0.
    pub torque_nm: F,
    /// Which limits are active.
    pub region: EnvelopeRegion,
}

impl EnvelopeRegion {
    /// The region of a maximum-torque point with the voltage limit active iff `voltage` and
    /// the current limit iff `current`.
    pub const fn from_limits(voltage: bool, current: bool) -> EnvelopeRegion {
        match (voltage, current) {
            (true, true) => EnvelopeRegion::CircleEllipse,
            (true, false) => EnvelopeRegion::Mtpv,
            _ => EnvelopeRegion::MtpaCircle,
        }
    }
}
