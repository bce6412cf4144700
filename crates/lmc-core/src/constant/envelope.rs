//! The operating envelope (paper Fig. 3): MTPA on the current circle, MTPV on the voltage
//! ellipse, their intersection, and the maximum torque at a speed and DC-link voltage.
//!
//! All functions are closed forms (a few square roots, no iteration), generic over the
//! float type, and take the voltage limit as the flux limit `ρ = Vmax/|ω|` (Wb) of the
//! paper's model without ohmic drop (see [`crate::conventions::flux_limit_wb`]).
use crate::sqrt::Sqrt;

use crate::constant::machine::Machine;
pub use crate::operating_point::{EnvelopePoint, EnvelopeRegion};

/// MTPA point on a current circle of radius `i` (A):
/// `id = (−ψm + √(ψm² + 8ΔL²i²))/(4ΔL)`, written as `2ΔL·i²/(ψm + √(ψm² + 8ΔL²i²))`
/// so that it stays exact for `ΔL → 0` (surface PM: `id = 0`).
pub fn mtpa_on_circle<F: Sqrt>(m: &Machine<F>, i: F) -> (F, F) {
    let two = F::one() + F::one();
    let eight = two * two * two;
    let dl = m.saliency();
    let root = (m.psi_m * m.psi_m + eight * dl * dl * i * i).square_root();
    let id = two * dl * i * i / (m.psi_m + root);
    let iq = (i * i - id * id).max(F::zero()).square_root();
    (id, iq)
}

/// MTPV point for flux limit `rho` (Wb): the current on the ellipse with the largest
/// torque. With `a = ψm·Lq`, the d flux there is
/// `λd = (−a + √(a² + 8ΔL²ρ²))/(4ΔL) = 2ΔL·ρ²/(a + √(a² + 8ΔL²ρ²))` and `λq = √(ρ² − λd²)`.
pub fn mtpv_point<F: Sqrt>(m: &Machine<F>, rho: F) -> (F, F) {
    let lambda_d = mtpv_flux_d(m, rho);
    let lambda_q = (rho * rho - lambda_d * lambda_d)
        .max(F::zero())
        .square_root();
    ((lambda_d - m.psi_m) / m.ld, lambda_q / m.lq)
}

/// The d flux linkage λd (Wb) of the MTPV point of [`mtpv_point`] alone (one square root).
pub fn mtpv_flux_d<F: Sqrt>(m: &Machine<F>, rho: F) -> F {
    let two = F::one() + F::one();
    let eight = two * two * two;
    let dl = m.saliency();
    let a = m.psi_m * m.lq;
    two * dl * rho * rho / (a + (a * a + eight * dl * dl * rho * rho).square_root())
}

/// The intersection of the current circle `id² + iq² = Imax²` with the ellipse
/// `(Ld·id + ψm)² + (Lq·iq)² = ρ²` that has the larger torque (`iq ≥ 0`), if any.
///
/// Subtracting `Lq²·(circle)` from the ellipse leaves the quadratic
/// `(Ld² − Lq²)·id² + 2Ld·ψm·id + ψm² − ρ² + Lq²·Imax² = 0`.
pub fn circle_ellipse_intersection<F: Sqrt>(m: &Machine<F>, rho: F) -> Option<(F, F)> {
    let two = F::one() + F::one();
    let i = m.i_max;
    let qa = m.ld * m.ld - m.lq * m.lq;
    let qb = two * m.ld * m.psi_m;
    let qc = m.psi_m * m.psi_m - rho * rho + m.lq * m.lq * i * i;
    let mut best: Option<(F, F)> = None;
    let mut consider = |id: F| {
        if id.is_finite() && id >= -i && id <= i {
            let iq = (i * i - id * id).max(F::zero()).square_root();
            let better = match best {
                None => true,
                Some((bid, biq)) => m.torque(id, iq) > m.torque(bid, biq),
            };
            if better && m.torque_factor(id) > F::zero() {
                best = Some((id, iq));
            }
        }
    };
    if qa == F::zero() {
        consider(-qc / qb);
    } else {
        let disc = qb * qb - (two + two) * qa * qc;
        if disc < F::zero() {
            return None;
        }
        // Numerically stable roots of the quadratic.
        let q = -(qb + qb.signum() * disc.square_root()) / two;
        consider(q / qa);
        if q != F::zero() {
            consider(qc / q);
        }
    }
    best
}

/// Maximum motoring torque within the current circle and the flux limit `rho` (Wb), and
/// the current that makes it (paper Fig. 3). `rho = +∞` (standstill) gives MTPA on the
/// circle. Closed form, bounded work.
pub fn max_torque_point<F: Sqrt>(m: &Machine<F>, rho: F) -> EnvelopePoint<F> {
    max_torque_point_from(m, rho, mtpa_on_circle(m, m.i_max)).0
}

/// [`max_torque_point`] with the MTPA-on-circle point `mtpa` (from [`mtpa_on_circle`])
/// precomputed, as the per-tick path keeps it; also returns the MTPV point of `rho` when it
/// was computed on the way.
pub fn max_torque_point_from<F: Sqrt>(
    m: &Machine<F>,
    rho: F,
    mtpa: (F, F),
) -> (EnvelopePoint<F>, Option<(F, F)>) {
    let (id, iq) = mtpa;
    if m.flux_sq(id, iq) <= rho * rho {
        return (point(m, id, iq, EnvelopeRegion::MtpaCircle), None);
    }
    let mtpv = mtpv_point(m, rho);
    let (id, iq) = mtpv;
    if Machine::current_sq(id, iq) <= m.i_max * m.i_max {
        return (point(m, id, iq, EnvelopeRegion::Mtpv), Some(mtpv));
    }
    if let Some((id, iq)) = circle_ellipse_intersection(m, rho) {
        return (point(m, id, iq, EnvelopeRegion::CircleEllipse), Some(mtpv));
    }
    let id = (-m.psi_m / m.ld).max(-m.i_max);
    (
        point(m, id, F::zero(), EnvelopeRegion::Unreachable),
        Some(mtpv),
    )
}

fn point<F: Sqrt>(m: &Machine<F>, id: F, iq: F, region: EnvelopeRegion) -> EnvelopePoint<F> {
    EnvelopePoint {
        id,
        iq,
        torque_nm: m.torque(id, iq),
        region,
    }
}
