//! The paper's reference march along a torque curve (algorithm A2 with a fixed step Δid),
//! kept to compare the exact intersection ([`crate::table::conic::TorqueConic::solve`]) with.
use num_traits::Float;

use crate::constant::machine::Machine;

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
/// Δid; [`crate::table::conic::TorqueConic::solve`] is the exact intersection used everywhere else.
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
