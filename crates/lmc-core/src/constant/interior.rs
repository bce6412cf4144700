//! The interior optimum on a torque curve for either objective (paper A1, and its extension
//! to the drive's loss).
//!
//! * **Motor objective** ([`crate::drive::Objective::Motor`]): the root of the quartic of
//!   eq. 17 ([`crate::constant::quartic`]).
//! * **Drive objective**: the motor's loss plus the inverter's `a·|i| + b·|i|²`
//!   ([`crate::inverter`]). The quadratic part joins eq. 9's `k1` and `k2`, so with `a = 0` (a
//!   MOSFET inverter without switching loss) the quartic still gives the optimum. With `a > 0`
//!   the objective along the curve is **strictly convex** in `id` on the physical branch
//!   (`u = ψm + (Ld − Lq)·id > 0`): eq. 9 is ([`crate::constant::boundary`]), and `|i| =
//!   ‖(|id|, c/u)‖` with `c = |T|/(3p/4)` is the Euclidean norm — convex and nondecreasing in
//!   each nonnegative argument — of two convex nonnegative functions of `id` (`1/u` is
//!   convex where the affine `u` is positive), hence convex. So the minimum is unique:
//!   golden-section search over the branch finds it ([`GOLDEN_ITERATIONS`]), and the
//!   constrained optimum is this interior optimum clamped to the curve's feasible interval,
//!   exactly as for the motor objective.
use crate::constant::boundary::CurveLimits;
use crate::constant::loss::LossCoefficients;
use crate::constant::motor::Motor;
use crate::constant::quartic::interior_optimum_id;
use crate::numeric::golden_section_min;
#[allow(unused_imports)] // no_std: the float methods come from num_traits
use num_traits::Float;

/// Golden-section iterations of the drive objective's interior optimum (the bracket, the
/// whole branch of at most 2·Imax, shrinks by 0.618ⁿ: below 1e-12 A for n = 80).
pub const GOLDEN_ITERATIONS: usize = 80;

/// The objective's eq. 9 coefficients at electrical speed `omega` and DC link `vdc`, with the
/// inverter's quadratic term joined, and its `a` (W/A) of `a·|i|`.
pub fn objective_coefficients(motor: &Motor, omega: f64, vdc: f64) -> (LossCoefficients<f64>, f64) {
    let mut k = motor.loss_coefficients(omega);
    let (a, b) = motor.params().drive.objective_inverter_terms(vdc);
    k.k1 += b;
    k.k2 += b;
    (k, a)
}

/// The interior optimum `id*` (A) of the motor's objective for `torque_nm` at electrical
/// speed `omega` and DC link `vdc` (module docs).
pub fn interior_id(motor: &Motor, omega: f64, vdc: f64, torque_nm: f64) -> f64 {
    let (k, a) = objective_coefficients(motor, omega, vdc);
    let m = motor.machine();
    if a <= 0.0 {
        return interior_optimum_id(&m, &k, torque_nm);
    }
    let cost = |id: f64| {
        let iq = m.iq_for_torque(torque_nm, id);
        k.total(id, iq) + a * id.hypot(iq)
    };
    let domain = CurveLimits::new(motor, torque_nm, omega, f64::INFINITY).domain();
    let (x, fx) = golden_section_min(cost, domain, GOLDEN_ITERATIONS);
    // At zero torque the minimum is often `id = 0` exactly (the kink of `a·|i|`), which the
    // search meets only to its tolerance.
    let zero_in = domain.0 <= 0.0 && 0.0 < domain.1;
    if zero_in && cost(0.0) <= fx { 0.0 } else { x }
}
