//! The optimum on the limits (paper §3, algorithm A2, Fig. 2).
//!
//! Along a constant-torque curve, parametrised by `id` on the physical branch, the loss
//! `P(id)` is strictly convex (see [`crate::quartic`]), and without ohmic drop so are the
//! squared voltage `ω²((Ld·id + ψm)² + (Lq·iq(id))²)` and the squared current
//! `id² + iq(id)²` (each a sum of a convex quadratic and a multiple of `1/u²`). The
//! feasible part of the curve is therefore one interval, and the constrained optimum is
//! the interior optimum clamped to it: the feasible point of the curve nearest the
//! interior optimum. This module finds it three ways:
//!
//! * [`CurveLimits`] — exact, f64, any [`VoltageModel`](crate::VoltageModel): golden-section search for the
//!   least-violating point and bisection for the interval end, fixed iteration counts.
//! * [`TorqueConic::solve`] — the per-tick f32 intersection of a torque curve with the
//!   voltage ellipse or the current circle: a safeguarded Newton iteration on a quartic,
//!   whose iterates lie on the limit curve itself, so the result is feasible by construction.
//! * [`a2_march`] — the paper's reference march with a fixed step Δid.
use num_traits::Float;

use crate::machine::Machine;
use crate::motor::Motor;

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
        let i = (id * id + iq * iq) / (p.i_max * p.i_max) - 1.0;
        if v > i { v } else { i }
    }

    /// The least-violating point of the curve `(id, violation)` by golden-section search
    /// over [`Self::domain`]. The curve has a feasible point iff the violation is ≤ 0.
    pub fn least_violation(&self) -> (f64, f64) {
        let (mut a, mut b) = self.domain();
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let mut x1 = b - g * (b - a);
        let mut x2 = a + g * (b - a);
        let mut f1 = self.violation(x1);
        let mut f2 = self.violation(x2);
        let mut best = if f1 <= f2 { (x1, f1) } else { (x2, f2) };
        for _ in 0..GOLDEN_ITERATIONS {
            if f1 <= f2 {
                b = x2;
                x2 = x1;
                f2 = f1;
                x1 = b - g * (b - a);
                f1 = self.violation(x1);
                if f1 < best.1 {
                    best = (x1, f1);
                }
            } else {
                a = x1;
                x1 = x2;
                f1 = f2;
                x2 = a + g * (b - a);
                f2 = self.violation(x2);
                if f2 < best.1 {
                    best = (x2, f2);
                }
            }
        }
        best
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
        // Bisection between the feasible id_ok and the infeasible target, keeping the
        // feasible end.
        let (mut ok, mut bad) = (id_ok, target);
        for _ in 0..BISECTION_ITERATIONS {
            let mid = 0.5 * (ok + bad);
            if mid == ok || mid == bad {
                break;
            }
            if self.violation(mid) <= 0.0 {
                ok = mid;
            } else {
                bad = mid;
            }
        }
        Some(ok)
    }
}

/// Largest torque (N·m, with the sign of `direction`) reachable at electrical speed
/// `omega` and voltage limit `vmax`, by bisection on the torque over the feasibility of
/// its curve ([`CurveLimits::least_violation`]). Works for every [`VoltageModel`](crate::VoltageModel); the
/// closed form [`crate::envelope::max_torque_point`] is the fast path without ohmic drop.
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
    let (id_c, iq_c) = crate::envelope::mtpa_on_circle(&m, m.i_max);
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

/// A limit curve of the current plane written so that a torque curve meets it where
/// `(r² − x²)·(a + b·x)² = t²`:
///
/// * voltage ellipse: `x = λd`, `r = ρ`, `a = ψm·Lq`, `b = ΔL`, `t = T·Ld·Lq/K`
///   (`T = K·λq·(ψm·Lq + ΔL·λd)/(Ld·Lq)` with `λq = √(ρ² − λd²)`);
/// * current circle: `x = id`, `r = Imax`, `a = ψm`, `b = ΔL`, `t = T/K`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueConic<F> {
    /// `r²`: the squared radius (Wb² or A²).
    pub r2: F,
    /// `a` of the torque factor `a + b·x`.
    pub a: F,
    /// `b` of the torque factor `a + b·x`.
    pub b: F,
}

impl<F: Float> TorqueConic<F> {
    /// `g(x) = (r² − x²)(a + b·x)² − t²` and `g'(x)`: `g ≥ 0` where the limit curve's
    /// torque at `x` reaches `t`.
    #[inline]
    pub fn residual(&self, x: F, t2: F) -> (F, F) {
        let two = F::one() + F::one();
        let w = self.a + self.b * x;
        let s = self.r2 - x * x;
        (s * w * w - t2, two * w * (self.b * s - x * w))
    }

    /// `g″(x) = 2(b²s − 4b·x·w − w²)` and `g‴(x) = −12b(b·x + w)` (`s = r² − x²`,
    /// `w = a + b·x`), for Halley steps and their error bound
    /// ([`crate::ellipse_start::NormalisedIntersection::solve`]).
    #[inline]
    pub fn higher_derivatives(&self, x: F) -> (F, F) {
        let two = F::one() + F::one();
        let four = two * two;
        let twelve = four * (two + F::one());
        let w = self.a + self.b * x;
        let s = self.r2 - x * x;
        (
            two * (self.b * self.b * s - four * self.b * x * w - w * w),
            -twelve * self.b * (self.b * x + w),
        )
    }

    /// Per-tick intersection with the torque curve `t²` on `[lo, hi]`, where `g` falls
    /// from `≥ 0` at `lo` to `≤ 0` at `hi`. Safeguarded Newton iteration from `x0`, at most
    /// `iterations` steps (bisection when a step leaves the bracket), stopping early once
    /// a step is at most `tol` (the convergence is quadratic, so the error is then far
    /// below `tol`). The point `(x, √(r² − x²))` lies on the limit curve itself whatever
    /// the iteration count; only its torque depends on convergence.
    #[inline(never)]
    pub fn solve(&self, t2: F, lo: F, hi: F, x0: F, iterations: usize, tol: F) -> F {
        let two = F::one() + F::one();
        let (mut lo, mut hi) = (lo, hi);
        let mut x = if x0 > lo && x0 < hi {
            x0
        } else {
            (lo + hi) / two
        };
        for _ in 0..iterations {
            let (gx, dg) = self.residual(x, t2);
            if gx == F::zero() {
                break;
            }
            if gx > F::zero() {
                lo = x;
            } else {
                hi = x;
            }
            let step = gx / dg;
            let mut next = x - step;
            let in_bracket = next >= lo && next <= hi;
            if !in_bracket {
                next = (lo + hi) / two;
            }
            let done = next == x || (in_bracket && step.abs() <= tol);
            x = next;
            if done {
                break;
            }
        }
        x
    }
}

/// Result of the paper's march [`a2_march`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct A2Result<F> {
    /// d current (A) where the march stopped.
    pub id: F,
    /// q current (A) on the torque curve at `id`.
    pub iq: F,
    /// Steps of size Δid taken.
    pub steps: usize,
    /// Whether the point is inside the flux limit (false: `max_steps` ran out).
    pub converged: bool,
}

/// The paper's algorithm A2: starting at `id_start` on the torque curve of `torque_nm`,
/// step `id ← id − Δid` (recomputing `iq` from the torque equation) until the point is
/// inside the flux limit `ρ` (Wb), at most `max_steps` steps. Its error is up to one step
/// Δid; [`TorqueConic::solve`] is the exact intersection used everywhere else.
pub fn a2_march<F: Float>(
    m: &Machine<F>,
    torque_nm: F,
    id_start: F,
    rho: F,
    delta_id: F,
    max_steps: usize,
) -> A2Result<F> {
    let rho2 = rho * rho;
    let mut id = id_start;
    let mut iq = m.iq_for_torque(torque_nm, id);
    let mut steps = 0;
    while m.flux_sq(id, iq) > rho2 {
        if steps == max_steps {
            return A2Result {
                id,
                iq,
                steps,
                converged: false,
            };
        }
        id = id - delta_id;
        iq = m.iq_for_torque(torque_nm, id);
        steps += 1;
    }
    A2Result {
        id,
        iq,
        steps,
        converged: true,
    }
}
