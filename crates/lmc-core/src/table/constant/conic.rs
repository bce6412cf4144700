//! The per-tick intersection of a torque curve with a limit curve (the voltage ellipse or
//! the current circle), generic over the float type (f32 per tick): a safeguarded Newton
//! iteration on a quartic whose iterates lie on the limit curve itself, so the result is
//! feasible by construction (paper A2, made exact).
use num_traits::Float;

use crate::numeric::{NewtonStep, newton_in_bracket};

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
    /// ([`crate::table::ellipse_start::NormalisedIntersection::solve`]).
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
        let x = if x0 > lo && x0 < hi {
            x0
        } else {
            (lo + hi) / two
        };
        let converged =
            |s: &NewtonStep<F>| s.to == s.from || (s.in_bracket && s.newton.abs() <= tol);
        newton_in_bracket(
            |x| self.residual(x, t2),
            true,
            (lo, hi),
            x,
            iterations,
            converged,
        )
    }
}
