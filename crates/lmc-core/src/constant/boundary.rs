//! The optimum on the limits (paper §3, algorithm A2, Fig. 2).
//!
//! Along a constant-torque curve, parametrised by `id` on the physical branch, the loss
//! `P(id)` is strictly convex (see [`crate::constant::quartic`]), and without ohmic drop so are the
//! squared voltage `ω²((Ld·id + ψm)² + (Lq·iq(id))²)` and the squared current
//! `id² + iq(id)²` (each a sum of a convex quadratic and a multiple of `1/u²`). The
//! feasible part of the curve is therefore one interval, and the constrained optimum is
//! the interior optimum clamped to it: the feasible point of the curve nearest the
//! interior optimum. [`CurveLimits`] finds it exactly, in f64, for any
//! [`VoltageModel`](crate::VoltageModel): golden-section search for the least-violating
//! point and bisection for the interval end, fixed iteration counts
//! ([`crate::numeric`]). The per-tick f32 intersection is [`crate::table::conic`]; the paper's
//! fixed-step march is [`crate::constant::march`].

use crate::constant::motor::Motor;
use crate::numeric::{bisect_to_edge, golden_section_min};

/// Golden-section iterations of [`CurveLimits::least_violation`] (interval shrinks 0.618ⁿ).
pub const GOLDEN_ITERATIONS: usize = 120;
/// Bisection iterations of [`CurveLimits::nearest_feasible`].
pub const BISECTION_ITERATIONS: usize = 100;

/// A constant-torque curve at one speed with its voltage and current limits (f64).
#[derive(Clone, Copy, Debug)]
pub struct CurveLimits<'a> {
    motor: &'a Motor,
    torque_nm: f64,
    omega: f64,
    vmax: f64,
}

impl<'a> CurveLimits<'a> {
    /// The curve of `torque_nm` (signed) at electrical speed `omega` (rad/s, signed) with
    /// the peak phase voltage limit `vmax` (V).
    pub fn new(motor: &'a Motor, torque_nm: f64, omega: f64, vmax: f64) -> Self {
        CurveLimits {
            motor,
            torque_nm,
            omega,
            vmax,
        }
    }

    /// `iq(id)` on the curve (A).
    pub fn iq(&self, id: f64) -> f64 {
        self.motor.machine().iq_for_torque(self.torque_nm, id)
    }

    /// `[−Imax, min(Imax, branch end))`: the `id` range of the physical branch (A).
    pub fn domain(&self) -> (f64, f64) {
        let m = self.motor.machine();
        let branch = m.id_branch_limit();
        let hi = if branch < m.i_max {
            branch * (1.0 - 1e-6)
        } else {
            branch
        };
        (-m.i_max, hi)
    }

    /// `max(V²/Vmax² − 1, I²/Imax² − 1)` at `id`: ≤ 0 exactly where the point is feasible.
    pub fn violation(&self, id: f64) -> f64 {
        let iq = self.iq(id);
        let p = self.motor.params();
        let v = self.motor.voltage_sq(id, iq, self.omega) / (self.vmax * self.vmax) - 1.0;
        let i = (id * id + iq * iq) / (p.drive.i_max * p.drive.i_max) - 1.0;
        if v > i { v } else { i }
    }

    /// The least-violating point of the curve `(id, violation)` by golden-section search
    /// over [`Self::domain`]. The curve has a feasible point iff the violation is ≤ 0.
    pub fn least_violation(&self) -> (f64, f64) {
        golden_section_min(|id| self.violation(id), self.domain(), GOLDEN_ITERATIONS)
    }

    /// The feasible point of the curve nearest `id_target` (A), i.e. `id_target` clamped
    /// to the feasible interval; `None` if the curve has no feasible point (the torque is
    /// beyond the envelope).
    pub fn nearest_feasible(&self, id_target: f64) -> Option<f64> {
        let (lo, hi) = self.domain();
        let target = id_target.clamp(lo, hi);
        if self.violation(target) <= 0.0 {
            return Some(target);
        }
        let (id_ok, v) = self.least_violation();
        if v > 0.0 {
            return None;
        }
        // The feasible end of [id_ok, target].
        let ok = |id| self.violation(id) <= 0.0;
        Some(bisect_to_edge(ok, (id_ok, target), BISECTION_ITERATIONS))
    }
}

/// Largest torque (N·m, with the sign of `direction`) reachable at electrical speed
/// `omega` and voltage limit `vmax`, by bisection on the torque over the feasibility of
/// its curve ([`CurveLimits::least_violation`]). Works for every [`VoltageModel`](crate::VoltageModel); the
/// closed form [`crate::constant::envelope::max_torque_point`] is the fast path without ohmic drop.
/// Returns `None` if not even zero torque is feasible.
pub fn max_torque_by_bisection(
    motor: &Motor,
    omega: f64,
    vmax: f64,
    direction: f64,
) -> Option<(f64, f64)> {
    let m = motor.machine();
    let sign = if direction < 0.0 { -1.0 } else { 1.0 };
    let feasible = |t: f64| CurveLimits::new(motor, sign * t, omega, vmax).least_violation();
    let (id0, v0) = feasible(0.0);
    if v0 > 0.0 {
        return None;
    }
    let (id_c, iq_c) = crate::constant::envelope::mtpa_on_circle(&m, m.i_max);
    let (mut lo, mut hi) = (0.0, m.torque(id_c, iq_c) * (1.0 + 1e-9));
    let mut id_lo = id0;
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        let (id, v) = feasible(mid);
        if v <= 0.0 {
            lo = mid;
            id_lo = id;
        } else {
            hi = mid;
        }
    }
    Some((sign * lo, id_lo))
}
