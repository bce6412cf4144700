//! The motor's dq electrical dynamics in the rotor frame (paper eqs. 1–2 with linear flux):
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
use lmc_core::Motor;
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

/// Whether `omega` differs from `cached` (NaN: never computed) by more than `rel` relative
/// (with a floor of 10 rad/s for the scale).
pub fn speed_moved(omega: f64, cached: f64, rel: f64) -> bool {
    let d = (omega - cached).abs();
    d.is_nan() || d > rel * omega.abs().max(10.0)
}

/// The electrical state of the motor.
#[derive(Clone, Debug)]
pub struct Plant {
    motor: Motor,
    /// Currents (id, iq) (A).
    pub current: Vector2<f64>,
    step_s: f64,
    cached_omega: f64,
    phi: Matrix2<f64>,
    gamma: Matrix2<f64>,
}

impl Plant {
    /// A plant at rest (zero current) stepped every `step_s` seconds.
    pub fn new(motor: Motor, step_s: f64) -> Self {
        let mut p = Plant {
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
            -p.rs / p.ld,
            omega * p.lq / p.ld,
            -omega * p.ld / p.lq,
            -p.rs / p.lq,
        );
        self.phi = expm2(&a, self.step_s);
        // A is invertible (det = rs²/(Ld·Lq) + ω² > 0).
        let a_inv = a.try_inverse().unwrap_or_else(Matrix2::zeros);
        self.gamma = a_inv * (self.phi - Matrix2::identity());
        self.cached_omega = omega;
    }

    /// Advance one step with voltage `v` (V, dq, held) at electrical speed `omega` (rad/s);
    /// returns the mean current over the step (trapezoid of the end points).
    pub fn step(&mut self, v: Vector2<f64>, omega: f64) -> Vector2<f64> {
        // Recompute the discretisation when ω has moved by 1e-4 relative (a vehicle
        // accelerates ω by ~1e-5 per tick; the error of a stale ω is below 1e-4·ωT ≈ 4e-5 rad).
        if speed_moved(omega, self.cached_omega, 1e-4) {
            self.discretise(omega);
        }
        let p = self.motor.params();
        let forcing = Vector2::new(v.x / p.ld, (v.y - omega * p.psi_m) / p.lq);
        let before = self.current;
        self.current = self.phi * before + self.gamma * forcing;
        (before + self.current) * 0.5
    }

    /// Electromagnetic torque (N·m) of the present currents, eq. 5.
    pub fn torque_nm(&self) -> f64 {
        self.motor.machine().torque(self.current.x, self.current.y)
    }

    /// Magnetic energy stored in the inductances, `0.75·(Ld·id² + Lq·iq²)` (J; peak dq
    /// amplitudes, three phases).
    pub fn magnetic_energy_j(&self) -> f64 {
        let p = self.motor.params();
        0.75 * (p.ld * self.current.x.powi(2) + p.lq * self.current.y.powi(2))
    }
}
