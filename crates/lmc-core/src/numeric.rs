//! The numeric kernels, one copy each, generic over the float type and the function:
//! safeguarded Newton in a bracket, golden-section minimisation and feasibility bisection.
//! Fixed iteration limits, so every use has bounded work.
use num_traits::Float;

/// One step of [`newton_in_bracket`], for its convergence test.
#[derive(Clone, Copy, Debug)]
pub struct NewtonStep<F> {
    /// The iterate before the step.
    pub from: F,
    /// The iterate after it (the Newton point, or the bracket's midpoint).
    pub to: F,
    /// The Newton step `f/f'` at `from`.
    pub newton: F,
    /// Whether the Newton point stayed in the bracket (else `to` is the midpoint).
    pub in_bracket: bool,
    /// The bracket after the step.
    pub lo: F,
    /// The bracket after the step.
    pub hi: F,
}

/// A root of `f` (returning `(f(x), f'(x))`) in `[lo, hi]` by safeguarded Newton from `x0`:
/// each step shrinks the bracket on the side `f`'s sign rules out (`positive_at_lo`: `f > 0`
/// lies towards `lo`), takes the Newton point if it stays in the bracket and bisects
/// otherwise, and stops on an exact zero, after `iterations` steps, or when `converged`
/// says so.
#[inline(always)]
pub fn newton_in_bracket<F: Float>(
    f: impl Fn(F) -> (F, F),
    positive_at_lo: bool,
    (mut lo, mut hi): (F, F),
    x0: F,
    iterations: usize,
    converged: impl Fn(&NewtonStep<F>) -> bool,
) -> F {
    let two = F::one() + F::one();
    let mut x = x0;
    for _ in 0..iterations {
        let (v, dv) = f(x);
        if v == F::zero() {
            break;
        }
        if (v > F::zero()) == positive_at_lo {
            lo = x;
        } else {
            hi = x;
        }
        let newton = v / dv;
        let mut next = x - newton;
        let in_bracket = next >= lo && next <= hi;
        if !in_bracket {
            next = (lo + hi) / two;
        }
        let step = NewtonStep {
            from: x,
            to: next,
            newton,
            in_bracket,
            lo,
            hi,
        };
        x = next;
        if converged(&step) {
            break;
        }
    }
    x
}

/// The least value of `f` on `[a, b]` found by `iterations` golden-section steps (the
/// interval shrinks by 0.618 per step; `f` unimodal for the answer to be the minimum):
/// `(x, f(x))` of the best point evaluated.
pub fn golden_section_min<F: Float>(
    f: impl Fn(F) -> F,
    (mut a, mut b): (F, F),
    iterations: usize,
) -> (F, F) {
    let two = F::one() + F::one();
    let five = two * two + F::one();
    let g = (five.sqrt() - F::one()) / two;
    let mut x1 = b - g * (b - a);
    let mut x2 = a + g * (b - a);
    let mut f1 = f(x1);
    let mut f2 = f(x2);
    let mut best = if f1 <= f2 { (x1, f1) } else { (x2, f2) };
    for _ in 0..iterations {
        if f1 <= f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = f(x1);
            if f1 < best.1 {
                best = (x1, f1);
            }
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = f(x2);
            if f2 < best.1 {
                best = (x2, f2);
            }
        }
    }
    best
}

/// Bisection between `good` (where `is_good` holds) and `bad` (where it does not), at most
/// `iterations` halvings (stopping when the midpoint no longer moves): the good end, as
/// near `bad` as resolved.
pub fn bisect_to_edge<F: Float>(
    is_good: impl Fn(F) -> bool,
    (mut good, mut bad): (F, F),
    iterations: usize,
) -> F {
    let two = F::one() + F::one();
    for _ in 0..iterations {
        let mid = (good + bad) / two;
        if mid == good || mid == bad {
            break;
        }
        if is_good(mid) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    good
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_finds_a_root_from_either_orientation() {
        let rising = |x: f64| (x * x * x - 2.0, 3.0 * x * x);
        let tol = |s: &NewtonStep<f64>| (s.to - s.from).abs() <= 1e-15;
        let r = newton_in_bracket(rising, false, (0.0, 2.0), 2.0, 60, tol);
        assert!((r - 2f64.cbrt()).abs() < 1e-12);
        let falling = |x: f64| (2.0 - x * x * x, -3.0 * x * x);
        let r = newton_in_bracket(falling, true, (0.0, 2.0), 0.0, 60, tol);
        assert!((r - 2f64.cbrt()).abs() < 1e-12);
    }

    #[test]
    fn golden_section_and_bisection_find_what_they_promise() {
        let (x, fx) = golden_section_min(|x: f64| (x - 0.3).powi(2) + 1.0, (-1.0, 2.0), 100);
        assert!((x - 0.3).abs() < 1e-7 && (fx - 1.0).abs() < 1e-14);
        let edge = bisect_to_edge(|x: f64| x * x <= 2.0, (0.0, 2.0), 200);
        assert!(edge * edge <= 2.0 && (edge - 2f64.sqrt()).abs() < 1e-15);
    }
}
