//! The paper's loss model, eqs. 6–9.
//!
//! * copper `P_cu = 1.5·rs·(id² + iq²)` (eq. 6, peak currents),
//! * iron `P_fe = c_fe·|ω|^γ·(λd² + λq²)` (eq. 7),
//! * stray `P_str = c_str·ω²·(id² + iq²)` (eq. 8),
//!
//! with ω the electrical speed in rad/s. Their sum is the quadratic of eq. 9,
//! `P_t = k1·id² + k2·iq² + k3·id + k4`.
use crate::operating_point::LossBreakdown;
use num_traits::Float;

use crate::params::MotorParams;

/// The constant-parameter model's loss breakdown.
impl LossBreakdown {
    /// Evaluate eqs. 6–8 for currents `(id, iq)` (A) at electrical speed `omega` (rad/s).
    pub fn new(p: &MotorParams, id: f64, iq: f64, omega: f64) -> LossBreakdown {
        let i2 = id * id + iq * iq;
        let (ld_flux, lq_flux) = (p.ld * id + p.psi_m, p.lq * iq);
        let copper_w = 1.5 * p.drive.rs * i2;
        let iron_w = p.c_fe * omega.abs().powf(p.gamma) * (ld_flux * ld_flux + lq_flux * lq_flux);
        let stray_w = p.drive.c_str * omega * omega * i2;
        LossBreakdown {
            copper_w,
            iron_w,
            stray_w,
            total_w: copper_w + iron_w + stray_w,
        }
    }
}

/// The coefficients of eq. 9 at one speed: `P_t = k1·id² + k2·iq² + k3·id + k4`, with
///
/// * `k1 = 1.5·rs + c_fe·|ω|^γ·Ld² + c_str·ω²`
/// * `k2 = 1.5·rs + c_fe·|ω|^γ·Lq² + c_str·ω²`
/// * `k3 = 2·c_fe·|ω|^γ·Ld·ψm`
/// * `k4 = c_fe·|ω|^γ·ψm²`
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LossCoefficients<F> {
    /// Coefficient of `id²` (W/A²).
    pub k1: F,
    /// Coefficient of `iq²` (W/A²).
    pub k2: F,
    /// Coefficient of `id` (W/A).
    pub k3: F,
    /// Constant term (W): the no-load iron loss.
    pub k4: F,
}

impl LossCoefficients<f64> {
    /// Coefficients of eq. 9 for motor `p` at electrical speed `omega` (rad/s).
    pub fn new(p: &MotorParams, omega: f64) -> Self {
        let fe = p.c_fe * omega.abs().powf(p.gamma);
        let base = 1.5 * p.drive.rs + p.drive.c_str * omega * omega;
        LossCoefficients {
            k1: base + fe * p.ld * p.ld,
            k2: base + fe * p.lq * p.lq,
            k3: 2.0 * fe * p.ld * p.psi_m,
            k4: fe * p.psi_m * p.psi_m,
        }
    }
}

impl<F: Float> LossCoefficients<F> {
    /// `k1 = k2 = 1`, `k3 = k4 = 0`: a loss proportional to `|i|²`, whose optimum along a
    /// torque curve is the MTPA point.
    pub fn copper_only() -> Self {
        LossCoefficients {
            k1: F::one(),
            k2: F::one(),
            k3: F::zero(),
            k4: F::zero(),
        }
    }

    /// `P_t(id, iq)` (W) by eq. 9.
    #[inline]
    pub fn total(&self, id: F, iq: F) -> F {
        self.k1 * id * id + self.k2 * iq * iq + self.k3 * id + self.k4
    }
}
