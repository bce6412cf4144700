//! The interior loss optimum along a constant-torque curve: the quartic of eq. 17
//! (algorithm A1), derived here because the printed coefficients are garbled by OCR.
//!
//! # Derivation
//!
//! Write `K = 3p/4`, `ΔL = Ld − Lq ≤ 0`, `u(id) = ψm + ΔL·id`, and take the loss in the
//! form of eq. 9, `P = k1·id² + k2·iq² + k3·id + k4`. On the torque curve `T0 = K·u·iq`
//! (eq. 12) we have `iq = T0/(K·u)`, so along the curve
//!
//! ```text
//! P(id) = k1·id² + k3·id + k4 + c/u²,          c = k2·T0²/K².
//! ```
//!
//! Setting `dP/did = 0` (`du/did = ΔL`):
//!
//! ```text
//! h(id) := dP/did = 2k1·id + k3 − 2·ΔL·c/u³ = 0.
//! ```
//!
//! (Eliminating μ from the Lagrange conditions 15–16 gives the same equation.)
//! Multiplying by `K³·u³` gives the paper's polynomial `f(id) = K³·u³·h(id)`:
//!
//! ```text
//! f(id) = K³·(2k1·id + k3)·(ψm + ΔL·id)³ − 2·K·k2·ΔL·T0²
//!       = A·id⁴ + B·id³ + C·id² + D·id + E
//! A = K³·2k1·ΔL³
//! B = K³·(3·2k1·ψm·ΔL² + k3·ΔL³)
//! C = K³·(3·2k1·ψm²·ΔL + 3·k3·ψm·ΔL²)
//! D = K³·(2k1·ψm³ + 3·k3·ψm²·ΔL)
//! E = K³·k3·ψm³ − 2·K·k2·ΔL·T0²
//! ```
//!
//! With `2k1 = 3rs + 2c_str·ω² + 2c_fe·ω^γ·Ld²`, `k3 = 2c_fe·ω^γ·Ld·ψm` and
//! `K³ = 27p³/64` this reproduces the printed `A` exactly and the printed `E`'s torque
//! terms `−(9p/4)ΔL·rs·T0² − (3p/2)ΔL·c_str·ω²·T0² − (3p/2)ΔL·c_fe·ω^γ·Lq²·T0²`; the
//! printed `B`, `C`, `D` and the first term of `E` lost factors and indices in the OCR
//! (e.g. `E`'s first term is `2·K³·ψm⁴·c_fe·ω^γ·Ld`, and `B`'s last term carries `Ld`, not
//! `Ld²`). The tests check `f` against `K³u³h` and its root against a brute-force scan.
//!
//! # Which root
//!
//! On the physical branch `u > 0`, `P(id)` is strictly convex:
//! `P'' = 2k1 + 6c·ΔL²/u⁴ > 0`. So `h` is increasing, and since `ΔL ≤ 0` it is also
//! convex (`h'' = −24c·ΔL³/u⁵ ≥ 0`). There is exactly one root, and it lies in
//! `[lo, 0]` with `lo = −(k3 + 2c·|ΔL|/ψm³)/(2k1)`: `h(0) = k3 + 2c|ΔL|/ψm³ ≥ 0`, and for
//! `id ≤ 0` (where `u ≥ ψm`) `h(id) ≤ 2k1·id + k3 + 2c|ΔL|/ψm³`, which is ≤ 0 at `lo`.
//! Newton's method started at `id = 0` on a convex increasing function approaches the
//! root monotonically from the right, so a safeguarded Newton iteration (bisection
//! fallback inside the bracket) with a fixed iteration cap finds it. For a surface PM
//! machine (`ΔL = 0`) the quartic degenerates to the line `h = 2k1·id + k3`, solved by
//! the first Newton step: `id = −k3/(2k1)`.
use num_traits::Float;

use crate::constant::loss::LossCoefficients;
use crate::constant::machine::Machine;
use crate::numeric::{NewtonStep, newton_in_bracket};

/// Upper bound on Newton iterations of [`interior_optimum_id`]; typically 4–7 are used.
pub const MAX_NEWTON_ITERATIONS: usize = 60;

/// Coefficients of the quartic `f(id) = A·id⁴ + B·id³ + C·id² + D·id + E` (eq. 17),
/// normalised as printed in the paper (`f = K³·u³·dP/did`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quartic<F> {
    /// Coefficient of `id⁴`.
    pub a: F,
    /// Coefficient of `id³`.
    pub b: F,
    /// Coefficient of `id²`.
    pub c: F,
    /// Coefficient of `id`.
    pub d: F,
    /// Constant term (contains the torque).
    pub e: F,
}

impl<F: Float> Quartic<F> {
    /// The coefficients of eq. 17 for torque `torque_nm` (derivation in the module docs).
    pub fn new(m: &Machine<F>, k: &LossCoefficients<F>, torque_nm: F) -> Self {
        let two = F::one() + F::one();
        let three = two + F::one();
        let kk = m.torque_const;
        let s = kk * kk * kk;
        let dl = m.saliency();
        let psi = m.psi_m;
        let a2 = two * k.k1;
        let b = k.k3;
        Quartic {
            a: s * a2 * dl * dl * dl,
            b: s * (three * a2 * psi * dl * dl + b * dl * dl * dl),
            c: s * (three * a2 * psi * psi * dl + three * b * psi * dl * dl),
            d: s * (a2 * psi * psi * psi + three * b * psi * psi * dl),
            e: s * b * psi * psi * psi - two * kk * k.k2 * dl * torque_nm * torque_nm,
        }
    }

    /// `f(id)` by Horner's rule.
    pub fn eval(&self, id: F) -> F {
        (((self.a * id + self.b) * id + self.c) * id + self.d) * id + self.e
    }
}

/// `h(id) = dP/did` along the torque curve of `torque_nm` (W/A), and its derivative.
#[inline]
pub fn loss_slope_on_curve<F: Float>(
    m: &Machine<F>,
    k: &LossCoefficients<F>,
    torque_nm: F,
    id: F,
) -> (F, F) {
    let two = F::one() + F::one();
    let dl = m.saliency();
    let tq = torque_nm / m.torque_const;
    let c = k.k2 * tq * tq;
    let u = m.torque_factor(id);
    let u3 = u * u * u;
    let h = two * k.k1 * id + k.k3 - two * dl * c / u3;
    let dh = two * k.k1 + (two + two + two) * c * dl * dl / (u3 * u);
    (h, dh)
}

/// The d current (A) that minimises the loss `k` along the torque curve of `torque_nm`
/// (either sign), ignoring the voltage and current limits: the root of eq. 17 on the
/// physical branch. Safeguarded Newton, at most [`MAX_NEWTON_ITERATIONS`] steps.
///
/// Requires `k1 > 0` (true for any motor with `rs > 0`).
pub fn interior_optimum_id<F: Float>(m: &Machine<F>, k: &LossCoefficients<F>, torque_nm: F) -> F {
    let two = F::one() + F::one();
    let tq = torque_nm / m.torque_const;
    let c = k.k2 * tq * tq;
    let lo = -(k.k3 + two * c * (-m.saliency()) / (m.psi_m * m.psi_m * m.psi_m)) / (two * k.k1);
    let tol = F::epsilon() * (two + two);
    let converged = |s: &NewtonStep<F>| {
        let scale = tol * (F::one() + s.to.abs());
        (s.to - s.from).abs() <= scale || s.hi - s.lo <= scale
    };
    let slope = |id| loss_slope_on_curve(m, k, torque_nm, id);
    newton_in_bracket(
        slope,
        false,
        (lo, F::zero()),
        F::zero(),
        MAX_NEWTON_ITERATIONS,
        converged,
    )
}

/// MTPA: the d current (A) of least current magnitude that makes `torque_nm` — the
/// interior optimum of the copper-only loss.
pub fn mtpa_id<F: Float>(m: &Machine<F>, torque_nm: F) -> F {
    interior_optimum_id(m, &LossCoefficients::copper_only(), torque_nm)
}
