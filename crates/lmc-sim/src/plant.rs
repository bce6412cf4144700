//! The motor's dq electrical dynamics in the rotor frame, for either kind of motor
//! ([`Plant`]).
//!
//! **Constant parameters** ([`LinearPlant`], paper eqs. 1–2 with linear flux):
//!
//! ```text
//! Ld·did/dt = vd − rs·id + ω·Lq·iq
//! Lq·diq/dt = vq − rs·iq − ω·(Ld·id + ψm)
//! ```
//!
//! At fixed electrical speed ω this is linear, `ẋ = A·x + B·v + c`, and is integrated
//! **exactly** over a step of length `T` with the voltage held (zero-order hold):
//! `x⁺ = Φ·x + Γ·(B·v + c)` with `Φ = e^{AT}`, `Γ = ∫₀ᵀ e^{Aτ}dτ = A⁻¹(Φ − I)`. `Φ` is the
//! closed-form exponential of a 2×2 matrix (Putzer/Cayley–Hamilton: with `s = tr A/2`,
//! `q² = s² − det A`, `e^{AT} = e^{sT}(cos qT·I + sin qT/q·(A − sI))` for `q² < 0`, and the
//! hyperbolic form otherwise), checked against nalgebra's general matrix exponential in
//! the tests. The only approximations are that ω is constant within a step (125 µs) and
//! that Φ and Γ are recomputed only when ω has moved by 1e-4 relative.
//!
//! **Flux maps** ([`crate::flux_plant::FluxPlant`]): the flux linkages are the state.
//!
//! Both report a step the same way ([`PlantStep`]): currents at both ends, the trapezoid mean
//! current and flux, and the energy put into the magnetic field, `1.5·ī·Δψ` — for the linear
//! machine exactly the change of `0.75·(Ld·id² + Lq·iq²)`.
use lmc_core::Motor;
use lmc_io::AnyMotor;

use crate::Error;
use crate::flux_plant::FluxPlant;
use nalgebra::{Matrix2, Matrix4, Vector2};

/// `e^{A·t}` of a 2×2 matrix in closed form.
pub fn expm2(a: &Matrix2<f64>, t: f64) -> Matrix2<f64> {
    let s = 0.5 * (a[(0, 0)] + a[(1, 1)]);
    let q2 = s * s - a.determinant();
    let shifted = a - Matrix2::identity() * s;
    let (c, k) = if q2 < 0.0 {
        let q = (-q2).sqrt();
        ((q * t).cos(), (q * t).sin() / q)
    } else if q2 > 0.0 {
        let q = q2.sqrt();
        ((q * t).cosh(), (q * t).sinh() / q)
    } else {
        (1.0, t)
    };
    (Matrix2::identity() * c + shifted * k) * (s * t).exp()
}

/// `e^{A·t}` by nalgebra's general (Padé) matrix exponential of `[[A, 0], [0, 0]]`, for
/// checking [`expm2`].
pub fn expm2_reference(a: &Matrix2<f64>, t: f64) -> Matrix2<f64> {
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<2, 2>(0, 0).copy_from(&(a * t));
    m.exp().fixed_view::<2, 2>(0, 0).into_owned()
}

/// `(Φ, Γ) = (e^{A·t}, ∫₀ᵗ e^{Aτ}dτ)`: `Γ = A⁻¹(Φ − I)`, or its series `t·I + t²/2·A +
/// t³/6·A²` where `A·t` is nearly singular (`|det(A·t)| < 1e-10`). The plants' `A` has
/// `det = rs²·det(∂i/∂ψ) + ω² > 0`.
pub fn zero_order_hold(a: &Matrix2<f64>, t: f64) -> (Matrix2<f64>, Matrix2<f64>) {
    let phi = expm2(a, t);
    let id = Matrix2::identity();
    let gamma = match a.try_inverse() {
        Some(inv) if (a.determinant() * t * t).abs() > 1e-10 => inv * (phi - id),
        _ => (id + a * (t / 2.0) + a * a * (t * t / 6.0)) * t,
    };
    (phi, gamma)
}

/// Whether `omega` differs from `cached` (NaN: never computed) by more than `rel` relative
/// (with a floor of 10 rad/s for the scale).
pub fn speed_moved(omega: f64, cached: f64, rel: f64) -> bool {
    let d = (omega - cached).abs();
    d.is_nan() || d > rel * omega.abs().max(10.0)
}

/// What one plant step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantStep {
    /// Currents at the start of the step (A).
    pub i0: Vector2<f64>,
    /// Currents at the end of the step (A).
    pub i1: Vector2<f64>,
    /// Mean current over the step, trapezoid of the end points (A).
    pub i_mean: Vector2<f64>,
    /// Mean flux linkage over the step, trapezoid (Wb).
    pub psi_mean: Vector2<f64>,
    /// Energy into the magnetic field, `1.5·ī·(ψ₁ − ψ₀)` (J; peak dq amplitudes).
    pub field_energy_j: f64,
}

impl PlantStep {
    pub(crate) fn new(i: [Vector2<f64>; 2], psi: [Vector2<f64>; 2]) -> Self {
        let i_mean = (i[0] + i[1]) * 0.5;
        PlantStep {
            i0: i[0],
            i1: i[1],
            i_mean,
            psi_mean: (psi[0] + psi[1]) * 0.5,
            field_energy_j: 1.5 * i_mean.dot(&(psi[1] - psi[0])),
        }
    }

    /// Electromagnetic torque (N·m) of the mean current and flux,
    /// `(3/2)(p/2)(ψd·iq − ψq·id)` (eq. 5 in its flux form).
    pub fn torque_nm(&self, poles: u32) -> f64 {
        lmc_core::conventions::torque_const(poles)
            * (self.psi_mean.x * self.i_mean.y - self.psi_mean.y * self.i_mean.x)
    }
}

/// The electrical state of a motor of either kind.
#[derive(Debug)]
pub enum Plant {
    /// Constant parameters, exact.
    Linear(LinearPlant),
    /// A flux map.
    FluxMap(Box<FluxPlant>),
}

impl Plant {
    /// A plant of `motor` at rest (zero current) stepped every `step_s` seconds.
    pub fn new(motor: &AnyMotor, step_s: f64) -> Result<Self, Error> {
        Ok(match motor {
            AnyMotor::Constant(m) => Plant::Linear(LinearPlant::new(*m, step_s)),
            AnyMotor::FluxMap(m) => Plant::FluxMap(Box::new(FluxPlant::new(m.clone(), step_s)?)),
        })
    }

    /// Currents (id, iq) (A).
    pub fn current(&self) -> Vector2<f64> {
        match self {
            Plant::Linear(p) => p.current,
            Plant::FluxMap(p) => p.current(),
        }
    }

    /// Flux linkages (ψd, ψq) (Wb).
    pub fn flux(&self) -> Vector2<f64> {
        match self {
            Plant::Linear(p) => p.flux(),
            Plant::FluxMap(p) => p.flux(),
        }
    }

    /// Advance one step with voltage `v` (V, dq, held) at electrical speed `omega` (rad/s).
    pub fn step(&mut self, v: Vector2<f64>, omega: f64) -> PlantStep {
        match self {
            Plant::Linear(p) => p.step(v, omega),
            Plant::FluxMap(p) => p.step(v, omega),
        }
    }
}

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
