//! The machine model as the rest of lmc asks for it: flux linkage, torque, steady-state
//! voltage and loss at a current. [`crate::Motor`] (constant `Ld`, `Lq`, `ψm`, eqs. 3–9) is
//! the one model today; a saturated machine described by flux maps plugs in here.
//!
//! Who asks: the simulator's power accounting (`lmc-sim`), the cross-check certificate's
//! feasibility test (`lmc-tablegen`). The quartic (eq. 17), the closed-form envelope and
//! the per-tick ellipse are specific to the constant-parameter model and take
//! [`crate::Machine`] directly.
use crate::loss::LossBreakdown;
use crate::motor::Motor;

/// A machine model in the dq frame (SI units, peak amplitudes; see [`crate::conventions`]).
pub trait MachineModel {
    /// Flux linkages `(λd, λq)` (Wb) at currents `(id, iq)` (A).
    fn flux_wb(&self, id_a: f64, iq_a: f64) -> (f64, f64);
    /// Electromagnetic torque (N·m), `(3p/4)(λd·iq − λq·id)`.
    fn torque_nm(&self, id_a: f64, iq_a: f64) -> f64;
    /// Steady-state dq voltages (V) at electrical speed `omega` (rad/s).
    fn voltage_v(&self, id_a: f64, iq_a: f64, omega: f64) -> (f64, f64);
    /// Loss breakdown (W) at electrical speed `omega` (rad/s).
    fn loss(&self, id_a: f64, iq_a: f64, omega: f64) -> LossBreakdown;
    /// Peak current limit (A).
    fn i_max_a(&self) -> f64;
}

impl MachineModel for Motor {
    fn flux_wb(&self, id_a: f64, iq_a: f64) -> (f64, f64) {
        let m = self.machine();
        (m.flux_d(id_a), m.flux_q(iq_a))
    }

    fn torque_nm(&self, id_a: f64, iq_a: f64) -> f64 {
        self.machine().torque(id_a, iq_a)
    }

    fn voltage_v(&self, id_a: f64, iq_a: f64, omega: f64) -> (f64, f64) {
        self.steady_state_voltage(id_a, iq_a, omega)
    }

    fn loss(&self, id_a: f64, iq_a: f64, omega: f64) -> LossBreakdown {
        Motor::loss(self, id_a, iq_a, omega)
    }

    fn i_max_a(&self) -> f64 {
        self.params().i_max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    }
}
