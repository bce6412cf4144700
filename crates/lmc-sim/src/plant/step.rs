//! What both plants share: the closed-form 2×2 matrix exponential and the zero-order hold
//! they integrate with, and how a step is reported ([`PlantStep`]).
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
