//! The machine seam: everything the tools ask of a machine, whatever describes it.
//!
//! Two kinds implement [`MachineModel`]: [`crate::Motor`] (constant `Ld`, `Lq`, `ψm`, the
//! paper's eqs. 3–9; its solver in [`crate::constant::solver`]) and
//! [`crate::fluxmap::motor::FluxMapMotor`] (a saturated machine given by flux maps; its solver
//! in [`crate::fluxmap::solver`]). The table generator, its checks, the simulator and the
//! Python classes ask only this trait; a third kind implements it and a file reader.
//!
//! The constant-parameter kind's own pieces — the quartic of eq. 17, the closed-form envelope
//! ([`crate::constant::envelope`]), the per-tick ellipse ([`crate::table::conic`], [`crate::table::ellipse_start`]) —
//! stay with it and take [`crate::Machine`] directly.
use crate::drive::DriveParams;
use crate::error::SolveError;
use crate::operating_point::LossBreakdown;
use crate::operating_point::{ACTIVE_TOLERANCE, ActiveConstraint, EnvelopePoint, OperatingPoint};
use crate::temperature::{TemperatureError, Temperatures};
#[allow(unused_imports)] // no_std: the float methods come from num_traits
use num_traits::Float;

/// `(ψd, ψq)` (Wb) and the incremental inductances `∂ψ/∂i` (H), row-major
/// `[[∂ψd/∂id, ∂ψd/∂iq], [∂ψq/∂id, ∂ψq/∂iq]]`.
pub type FluxAndInductance = ([f64; 2], [[f64; 2]; 2]);

/// A machine in the dq frame (SI units, peak amplitudes, d axis on the magnet; see
/// [`crate::conventions`]): its drive constants, its physics and its solvers.
pub trait MachineModel {
    /// The drive's constants (poles, rs, i_max, vdc, rpm_max, c_str, voltage model).
    fn drive(&self) -> &DriveParams;

    /// Flux linkages `(ψd, ψq)` (Wb) at currents `(id, iq)` (A).
    fn flux_wb(&self, id_a: f64, iq_a: f64) -> (f64, f64);

    /// Flux linkages and incremental inductances `∂ψ/∂i` at `(id, iq)`.
    fn flux_and_inductance(&self, id_a: f64, iq_a: f64) -> FluxAndInductance;

    /// Electromagnetic torque (N·m), `(3/2)(p/2)(ψd·iq − ψq·id)` (eq. 5 in flux form).
    fn torque_nm(&self, id_a: f64, iq_a: f64) -> f64;

    /// Loss breakdown (W) at electrical speed `omega` (rad/s): copper, iron, stray (eqs. 6–9).
    fn loss(&self, id_a: f64, iq_a: f64, omega: f64) -> LossBreakdown;

    /// What the solvers minimize (W) at `(id, iq)`, electrical speed `omega` and DC link `vdc`:
    /// the motor's loss, plus the inverter's for [`crate::drive::Objective::Drive`].
    fn objective_w(&self, id_a: f64, iq_a: f64, omega: f64, vdc: f64) -> f64 {
        let motor_w = self.loss(id_a, iq_a, omega).total_w;
        self.drive().objective_w(motor_w, id_a, iq_a, vdc)
    }

    /// The loss-minimizing operating point for `torque_nm` (either sign) at `speed_rpm`
    /// (either sign) and DC-link voltage `vdc` (V), within the current limit and the voltage
    /// limit; beyond the envelope the torque is reduced to its limit and the point flagged
    /// `derated`. Errors for non-finite inputs, `vdc ≤ 0`, `|speed| > rpm_max`.
    fn optimal_current(
        &self,
        torque_nm: f64,
        speed_rpm: f64,
        vdc: f64,
    ) -> Result<OperatingPoint, SolveError>;

    /// Maximum motoring torque at `speed_rpm` and `vdc`, with its current and region
    /// (paper Fig. 3). Errors as [`MachineModel::optimal_current`].
    fn max_torque(&self, speed_rpm: f64, vdc: f64) -> Result<EnvelopePoint<f64>, SolveError>;

    /// MTPA: the least current `(id, iq)` (A) that makes `torque_nm` (either sign), ignoring
    /// the voltage limit; `None` beyond the current circle.
    fn mtpa(&self, torque_nm: f64) -> Option<(f64, f64)>;

    /// MTPA with exact field weakening: the least-current point of the torque curve within
    /// both limits at `speed_rpm` and `vdc` (the baseline LMC is compared with); `None`
    /// beyond the envelope.
    fn mtpa_field_weakening(&self, torque_nm: f64, speed_rpm: f64, vdc: f64) -> Option<(f64, f64)>;

    /// Steady-state dq voltages (V) at electrical speed `omega` (rad/s), eqs. 3–4 in flux
    /// form with the drive's voltage model ([`DriveParams::voltage_v`]).
    fn voltage_v(&self, id_a: f64, iq_a: f64, omega: f64) -> (f64, f64) {
        self.drive()
            .voltage_v(self.flux_wb(id_a, iq_a), id_a, iq_a, omega)
    }

    /// `vd² + vq²` (V²), the left side of eq. 10.
    fn voltage_sq(&self, id_a: f64, iq_a: f64, omega: f64) -> f64 {
        let (vd, vq) = self.voltage_v(id_a, iq_a, omega);
        vd * vd + vq * vq
    }

    /// Electrical speed ω (rad/s) at `speed_rpm`.
    fn omega(&self, speed_rpm: f64) -> f64 {
        self.drive().omega(speed_rpm)
    }

    /// Largest peak phase voltage (V) at DC-link voltage `vdc`.
    fn vmax(&self, vdc: f64) -> f64 {
        self.drive().vmax(vdc)
    }

    /// Peak current limit (A).
    fn i_max_a(&self) -> f64 {
        self.drive().i_max
    }
}

/// Whether `(id, iq)` is on the voltage limit `vmax` at `omega` and on the current limit,
/// within [`ACTIVE_TOLERANCE`]: `(voltage, current, |v|², |i|²)`.
pub fn active_limits<M: MachineModel + ?Sized>(
    m: &M,
    id: f64,
    iq: f64,
    omega: f64,
    vmax: f64,
) -> (bool, bool, f64, f64) {
    let v2 = m.voltage_sq(id, iq, omega);
    let i2 = id * id + iq * iq;
    let i_max = m.drive().i_max;
    (
        v2 >= vmax * vmax * (1.0 - ACTIVE_TOLERANCE),
        i2 >= i_max * i_max * (1.0 - ACTIVE_TOLERANCE),
        v2,
        i2,
    )
}

/// The operating point of `m` at `(id, iq)` making `torque_nm` for the request `requested`,
/// at electrical speed `omega`, voltage limit `vmax` and DC link `vdc`: voltage, current,
/// the motor's and the inverter's loss, active limits.
#[allow(clippy::too_many_arguments)]
pub fn finish<M: MachineModel + ?Sized>(
    m: &M,
    id: f64,
    iq: f64,
    torque_nm: f64,
    requested: f64,
    (omega, vmax, vdc): (f64, f64, f64),
    derated: bool,
) -> OperatingPoint {
    let (v_on, i_on, v2, i2) = active_limits(m, id, iq, omega, vmax);
    OperatingPoint {
        id_a: id,
        iq_a: iq,
        torque_nm,
        requested_torque_nm: requested,
        voltage_v: v2.sqrt(),
        current_a: i2.sqrt(),
        loss: m.loss(id, iq, omega),
        inverter_w: m.drive().inverter_w(id, iq, vdc),
        constraint: ActiveConstraint::from_limits(v_on, i_on),
        derated,
    }
}

/// A machine whose model depends on temperature: at given magnet and winding temperatures
/// it is another [`MachineModel`] (of the same kind) — the seam beside [`MachineModel`] that
/// makes every solver, envelope and table work at any temperature ([`crate::temperature`]).
///
/// Implemented by the constant-parameter [`crate::Motor`] here and by `lmc_io::AnyMotor` (either
/// kind; a flux map's interpolated maps need the heap) in the std layer.
pub trait AtTemperature {
    /// The machine at fixed temperatures.
    type Model: MachineModel;
    /// Why a temperature was refused (at least a [`TemperatureError`]).
    type Error: From<TemperatureError>;

    /// The magnet temperatures (°C) the model covers: its maps' range, or where a linear
    /// coefficient stays physical ([`crate::temperature::linear_range_c`]).
    fn magnet_range_c(&self) -> (f64, f64);

    /// The machine at `t`; an error for a temperature it does not cover.
    fn at_temperature(&self, t: Temperatures) -> Result<Self::Model, Self::Error>;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Motor;

    #[test]
    fn the_motor_model_agrees_with_the_paper_equations() {
        let m = Motor::paper();
        let (id, iq, w) = (-120.0, 200.0, 1500.0);
        let (ld, lq) = m.flux_wb(id, iq);
        assert_eq!((ld, lq), (375e-6 * id + 0.074, 835e-6 * iq));
        // Torque from the fluxes, eq. 5 in its flux form.
        let t = 0.75 * 6.0 * (ld * iq - lq * id);
        assert!((m.torque_nm(id, iq) - t).abs() < 1e-9 * t.abs());
        let (vd, vq) = m.voltage_v(id, iq, w);
        assert_eq!((vd, vq), (-w * lq, w * ld));
        assert_eq!(m.i_max_a(), 400.0);
        assert_eq!(MachineModel::loss(&m, id, iq, w), m.loss(id, iq, w));
        let (flux, l) = m.flux_and_inductance(id, iq);
        assert_eq!(flux, [ld, lq]);
        assert_eq!(l, [[375e-6, 0.0], [0.0, 835e-6]]);
    }

    /// `finish` reports the limits a point sits on, within the tolerance.
    #[test]
    fn finish_reports_the_active_limits() {
        let m = Motor::paper();
        let omega = m.omega(3000.0);
        let vmax = m.vmax(240.0);
        let on_circle = finish(&m, -240.0, 320.0, 0.0, 0.0, (0.0, 1e9, 240.0), false);
        assert_eq!(on_circle.constraint, ActiveConstraint::Current);
        let v = m.voltage_sq(-100.0, 100.0, omega).sqrt();
        let on_ellipse = finish(&m, -100.0, 100.0, 0.0, 0.0, (omega, v, 240.0), false);
        assert_eq!(on_ellipse.constraint, ActiveConstraint::Voltage);
        let inside = finish(&m, -10.0, 10.0, 0.0, 0.0, (omega, vmax, 240.0), true);
        assert_eq!(inside.constraint, ActiveConstraint::None);
        assert!(inside.derated && (inside.current_a - 200f64.sqrt()).abs() < 1e-12);
    }
}
