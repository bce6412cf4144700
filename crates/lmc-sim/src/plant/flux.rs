//! The flux-map plant: the flux linkages are the state,
//!
//! ```text
//! dψd/dt = vd − rs·id(ψ) + ω·ψq
//! dψq/dt = vq − rs·iq(ψ) − ω·ψd
//! ```
//!
//! with the currents from the inverted map ([`super::inverse_map`]) as the starting value,
//! polished by Newton steps on the forward map (at most [`POLISH_STEPS`]), so the plant's
//! current is the exact inverse of the same interpolant the controller and the tables use —
//! the table alone is a few amperes off where the map saturates hard (measured in
//! `tests/flux_plant.rs`). From tick to tick the previous current moved by `∂i/∂ψ` is a
//! closer start (second-order close: one Newton step, one map evaluation); the table is
//! the start at rest and wherever that does not converge. One step of length `T`
//! is the exponential Rosenbrock–Euler method: with `f(ψ)` the right-hand side and its
//! Jacobian `A = −rs·∂i/∂ψ + ω·[[0, 1], [−1, 0]]` at the start of the step,
//! `ψ⁺ = ψ + Γ·f(ψ)`, `Γ = ∫₀ᵀ e^{Aτ}dτ` ([`crate::plant::zero_order_hold`]). It is exact
//! when the current is affine in the flux (a constant-parameter machine: the tests compare it
//! with [`crate::plant::LinearPlant`]) and second-order accurate otherwise; the rotation by
//! ωT (up to ~0.6 rad per step at top speed) is integrated exactly, not approximated.
use std::sync::Arc;

use lmc_io::NamedFluxMapMotor;
use nalgebra::{Matrix2, Vector2};

use super::inverse_map::InverseFluxMap;
use super::step::{PlantStep, zero_order_hold};
use crate::Error;

/// Largest number of Newton steps polishing the inverted map's current.
pub const POLISH_STEPS: usize = 4;
/// Flux residual (Wb) at which the polish stops.
const POLISH_TOL_WB: f64 = 1e-9;
/// Newton step (A) below which the polish stops.
const POLISH_STEP_A: f64 = 1e-4;

/// The electrical state of a flux-map motor.
#[derive(Debug)]
pub struct FluxPlant {
    motor: Arc<NamedFluxMapMotor>,
    inverse: InverseFluxMap,
    step_s: f64,
    psi: Vector2<f64>,
    /// Current at `psi` and `∂i/∂ψ` there (cached from the last inverse evaluation).
    current: Vector2<f64>,
    di_dpsi: Matrix2<f64>,
}

impl FluxPlant {
    /// A plant of `motor` at rest (zero current, the magnet's flux `ψ(0, 0)`) stepped every
    /// `step_s` seconds.
    pub fn new(motor: Arc<NamedFluxMapMotor>, step_s: f64) -> Result<Self, Error> {
        let m = motor.motor();
        let inverse = InverseFluxMap::new(m)?;
        let (d, q) = m.map().flux(0.0, 0.0);
        let mut p = FluxPlant {
            motor: motor.clone(),
            inverse,
            step_s,
            psi: Vector2::new(d.value, q.value),
            current: Vector2::zeros(),
            di_dpsi: Matrix2::zeros(),
        };
        p.evaluate(None);
        Ok(p)
    }

    /// A plant carrying `current` (A): its flux on this motor's map.
    pub fn with_current(
        motor: Arc<NamedFluxMapMotor>,
        step_s: f64,
        current: Vector2<f64>,
    ) -> Result<Self, Error> {
        let mut p = FluxPlant::new(motor, step_s)?;
        let (d, q) = p.motor.motor().map().flux(current.x, current.y);
        p.psi = Vector2::new(d.value, q.value);
        p.evaluate(Some(current));
        Ok(p)
    }

    /// The current at the state's flux and `∂i/∂ψ` there: Newton steps on the forward map
    /// from `guess` (or, if they do not converge from there, from the inverted map's value);
    /// `∂i/∂ψ` is the inverse of the forward map's incremental inductances at the result.
    fn evaluate(&mut self, guess: Option<Vector2<f64>>) {
        if let Some(g) = guess {
            if self.polish(g) {
                return;
            }
        }
        let (id, iq) = self.inverse.current(self.psi.x, self.psi.y);
        self.di_dpsi = Matrix2::new(id.d_id, id.d_iq, iq.d_id, iq.d_iq);
        self.polish(Vector2::new(id.value, iq.value));
    }

    /// Newton steps on `ψ(i) = ψ` from `i`, stopping when the flux residual is below
    /// [`POLISH_TOL_WB`] or a step is shorter than [`POLISH_STEP_A`] (the next residual is
    /// then of the order of its square). Sets the current and `∂i/∂ψ`; `false` if that did
    /// not converge within [`POLISH_STEPS`] (the last improving current is kept).
    fn polish(&mut self, mut i: Vector2<f64>) -> bool {
        let map = self.motor.motor().map();
        let (mut last, mut previous) = (f64::INFINITY, i);
        let mut converged = false;
        for _ in 0..POLISH_STEPS {
            let (d, q) = map.flux(i.x, i.y);
            let r = Vector2::new(d.value, q.value) - self.psi;
            let norm = r.norm();
            if norm.is_nan() || norm >= last {
                // Not converging (a flux beyond what the map reaches) or not finite: keep the
                // last current that improved.
                i = previous;
                break;
            }
            if let Some(l_inv) = Matrix2::new(d.d_id, d.d_iq, q.d_id, q.d_iq).try_inverse() {
                self.di_dpsi = l_inv;
            }
            if norm < POLISH_TOL_WB {
                converged = true;
                break;
            }
            (last, previous) = (norm, i);
            let step = self.di_dpsi * r;
            i -= step;
            if step.norm() < POLISH_STEP_A {
                converged = true;
                break;
            }
        }
        self.current = i;
        converged
    }

    /// Currents (id, iq) (A), from the inverted map.
    pub fn current(&self) -> Vector2<f64> {
        self.current
    }

    /// Flux linkages (ψd, ψq) (Wb), the state.
    pub fn flux(&self) -> Vector2<f64> {
        self.psi
    }

    /// Advance one step with voltage `v` (V, dq, held) at electrical speed `omega` (rad/s).
    pub fn step(&mut self, v: Vector2<f64>, omega: f64) -> PlantStep {
        let rotation = Matrix2::new(0.0, omega, -omega, 0.0);
        let rs = self.motor.motor().params().drive.rs;
        let a = rotation - self.di_dpsi * rs;
        let f = v - self.current * rs + rotation * self.psi;
        let (_, gamma) = zero_order_hold(&a, self.step_s);
        let (i0, psi0) = (self.current, self.psi);
        self.psi += gamma * f;
        // Start from the current moved by ∂i/∂ψ: second-order close, one Newton step.
        self.evaluate(Some(i0 + self.di_dpsi * (self.psi - psi0)));
        PlantStep::new([i0, self.current], [psi0, self.psi])
    }
}
