//! Electrical constants of the machine and the constant-torque curve (eqs. 3–5), generic
//! over the float type so the offline solver (f64) and the per-tick path (f32) share them.
use num_traits::Float;

/// Electrical constants shared by every computation in the current plane.
///
/// `Machine<f64>` comes from [`crate::Motor::machine`]; `Machine<f32>` (for firmware) from
/// [`Machine::to_f32`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Machine<F> {
    /// Torque constant `3p/4` (p = number of poles), eq. 5.
    pub torque_const: F,
    /// Magnet flux linkage ψm (Wb).
    pub psi_m: F,
    /// d-axis inductance Ld (H).
    pub ld: F,
    /// q-axis inductance Lq (H).
    pub lq: F,
    /// Peak current limit Imax (A).
    pub i_max: F,
}

impl Machine<f64> {
    /// Round every constant to f32 for the per-tick path.
    pub fn to_f32(&self) -> Machine<f32> {
        Machine {
            torque_const: self.torque_const as f32,
            psi_m: self.psi_m as f32,
            ld: self.ld as f32,
            lq: self.lq as f32,
            i_max: self.i_max as f32,
        }
    }
}

impl<F: Float> Machine<F> {
    /// Saliency `Ld − Lq` (H), ≤ 0 for the supported machines.
    #[inline]
    pub fn saliency(&self) -> F {
        self.ld - self.lq
    }

    /// `u(id) = ψm + (Ld − Lq)·id` (Wb), so that `T = (3p/4)·u·iq`. The physical branch
    /// of the torque curve has `u > 0`.
    #[inline]
    pub fn torque_factor(&self, id: F) -> F {
        self.psi_m + self.saliency() * id
    }

    /// Electromagnetic torque (N·m), eq. 5: `T = (3p/4)(ψm·iq + (Ld − Lq)·id·iq)`.
    #[inline]
    pub fn torque(&self, id: F, iq: F) -> F {
        self.torque_const * iq * self.torque_factor(id)
    }

    /// The q current that makes `torque` at `id` (the constant-torque curve, paper A2 ii):
    /// `iq = T / ((3p/4)·(ψm + (Ld − Lq)·id))`. Only meaningful where `u(id) > 0`.
    #[inline]
    pub fn iq_for_torque(&self, torque: F, id: F) -> F {
        torque / (self.torque_const * self.torque_factor(id))
    }

    /// d-axis flux linkage `λd = Ld·id + ψm` (Wb).
    #[inline]
    pub fn flux_d(&self, id: F) -> F {
        self.ld * id + self.psi_m
    }

    /// q-axis flux linkage `λq = Lq·iq` (Wb).
    #[inline]
    pub fn flux_q(&self, iq: F) -> F {
        self.lq * iq
    }

    /// `λd² + λq²` (Wb²); the voltage limit without ohmic drop is `ω²(λd² + λq²) ≤ Vmax²`.
    #[inline]
    pub fn flux_sq(&self, id: F, iq: F) -> F {
        let (d, q) = (self.flux_d(id), self.flux_q(iq));
        d * d + q * q
    }

    /// `id² + iq²` (A²); the current limit is `id² + iq² ≤ Imax²` (eq. 14).
    #[inline]
    pub fn current_sq(id: F, iq: F) -> F {
        id * id + iq * iq
    }

    /// Upper end of the physical branch of the torque curve: the largest `id` with
    /// `u(id) > 0`, capped at `Imax` (`ψm/(Lq − Ld)` for an IPMSM).
    pub fn id_branch_limit(&self) -> F {
        let dl = -self.saliency();
        if dl > F::zero() {
            (self.psi_m / dl).min(self.i_max)
        } else {
            self.i_max
        }
    }
}
