//! The constant-parameter plant: paper eqs. 1–2 with linear flux, integrated exactly per
//! step (see [`crate::plant`]).
use lmc_core::Motor;
use nalgebra::{Matrix2, Vector2};

use super::step::{PlantStep, speed_moved, zero_order_hold};

/// The electrical state of a constant-parameter motor.
#[derive(Clone, Debug)]
pub struct LinearPlant {
    motor: Motor,
    /// Currents (id, iq) (A).
    pub current: Vector2<f64>,
    step_s: f64,
    cached_omega: f64,
    phi: Matrix2<f64>,
    gamma: Matrix2<f64>,
}

impl LinearPlant {
    /// A plant at rest (zero current) stepped every `step_s` seconds.
    pub fn new(motor: Motor, step_s: f64) -> Self {
        let mut p = LinearPlant {
            motor,
            current: Vector2::zeros(),
            step_s,
            cached_omega: f64::NAN,
            phi: Matrix2::identity(),
            gamma: Matrix2::zeros(),
        };
        p.discretise(0.0);
        p
    }

    /// A plant carrying `current` (A).
    pub fn with_current(motor: Motor, step_s: f64, current: Vector2<f64>) -> Self {
        let mut p = LinearPlant::new(motor, step_s);
        p.current = current;
        p
    }

    fn discretise(&mut self, omega: f64) {
        let p = self.motor.params();
        let a = Matrix2::new(
            -p.drive.rs / p.ld,
            omega * p.lq / p.ld,
            -omega * p.ld / p.lq,
            -p.drive.rs / p.lq,
        );
        (self.phi, self.gamma) = zero_order_hold(&a, self.step_s);
        self.cached_omega = omega;
    }

    /// Flux linkages `(Ld·id + ψm, Lq·iq)` (Wb).
    pub fn flux(&self) -> Vector2<f64> {
        let m = self.motor.machine();
        Vector2::new(m.flux_d(self.current.x), m.flux_q(self.current.y))
    }

    /// Advance one step with voltage `v` (V, dq, held) at electrical speed `omega` (rad/s).
    pub fn step(&mut self, v: Vector2<f64>, omega: f64) -> PlantStep {
        // Recompute the discretisation when ω has moved by 1e-4 relative (a vehicle
        // accelerates ω by ~1e-5 per tick; the error of a stale ω is below 1e-4·ωT ≈ 4e-5 rad).
        if speed_moved(omega, self.cached_omega, 1e-4) {
            self.discretise(omega);
        }
        let p = self.motor.params();
        let forcing = Vector2::new(v.x / p.ld, (v.y - omega * p.psi_m) / p.lq);
        let (i0, psi0) = (self.current, self.flux());
        self.current = self.phi * i0 + self.gamma * forcing;
        PlantStep::new([i0, self.current], [psi0, self.flux()])
    }
}
