//! Holding one torque: the S1 steady state (a fixed point) or a transient from the
//! zero-torque steady state (backward Euler), and what the temperatures break.
#[allow(unused_imports)] // no_std: the float methods come from num_traits
use num_traits::Float;

use crate::model::AtTemperature;
use crate::thermal::{NodeTemps, ThermalNetwork, ThermalParams};

use super::heat::{EXACT_SEGMENTS, Load};
use super::{RatingLimit, RatingSetup, ThermalLimits};

/// What the temperatures `t` break, if anything.
fn broken(t: &NodeTemps<f64>, limits: &ThermalLimits) -> Option<RatingLimit> {
    if t.winding_c > limits.winding_max_c {
        Some(RatingLimit::Winding)
    } else if t.magnet_c > limits.magnet_max_c {
        Some(RatingLimit::Magnet)
    } else {
        None
    }
}

/// Fixed-point iterations of the steady state (at most; it stops at [`STEADY_TOLERANCE_K`]).
pub const STEADY_ITERATIONS: usize = 60;
/// Change (K) at which the steady-state fixed point stops.
pub const STEADY_TOLERANCE_K: f64 = 1e-4;
/// Backward-Euler steps per fastest time constant of the network in a transient hold.
pub const STEPS_PER_TIME_CONSTANT: f64 = 200.0;
/// At most this many transient steps per hold (a longer hold takes longer steps).
pub const MAX_TRANSIENT_STEPS: usize = 50_000;

/// The outcome of holding one torque.
pub(super) enum Outcome {
    /// Held; the temperatures at the end.
    Holds(NodeTemps<f64>),
    /// A limit broken (or, S1, no steady state within the box: a runaway).
    Breaks(RatingLimit),
}

/// The S1 steady state of `load`: the fixed point `θ = steady_state(q(θ))` from the coolant.
pub(super) fn steady<A: AtTemperature>(load: &Load<'_, '_, A>, setup: &RatingSetup) -> Outcome {
    let net = ThermalNetwork::new(setup.network, setup.coolant_c);
    let mut t = net.temps;
    for _ in 0..STEADY_ITERATIONS {
        let Some(q) = load.heat(&t) else {
            return Outcome::Breaks(RatingLimit::Electrical);
        };
        let next = net.steady_state(q, setup.coolant_c);
        let moved = (next.winding_c - t.winding_c)
            .abs()
            .max((next.magnet_c - t.magnet_c).abs());
        t = next;
        if moved < STEADY_TOLERANCE_K {
            return match broken(&t, &setup.limits) {
                Some(l) => Outcome::Breaks(l),
                None => Outcome::Holds(t),
            };
        }
    }
    // No fixed point: the heat grows faster with temperature than the network sheds it.
    Outcome::Breaks(broken(&t, &setup.limits).unwrap_or(RatingLimit::Winding))
}

/// `load` held for `duration_s` from `start`, stepped by backward Euler.
pub(super) fn transient<A: AtTemperature>(
    load: &Load<'_, '_, A>,
    setup: &RatingSetup,
    start: NodeTemps<f64>,
    duration_s: f64,
) -> Outcome {
    let mut net = ThermalNetwork::new(setup.network, setup.coolant_c);
    net.temps = start;
    let tau = fastest_time_constant_s(&setup.network);
    let wanted = (duration_s * STEPS_PER_TIME_CONSTANT / tau).ceil();
    let steps = (wanted as usize).clamp(EXACT_SEGMENTS, MAX_TRANSIENT_STEPS);
    let dt = duration_s / steps as f64;
    let stride = load.stride(steps);
    let mut q = None;
    for k in 0..steps {
        if k % stride == 0 {
            q = load.heat(&net.temps);
        }
        let Some(q) = q else {
            return Outcome::Breaks(RatingLimit::Electrical);
        };
        let t = net.step(q, setup.coolant_c, dt);
        if let Some(l) = broken(&t, &setup.limits) {
            return Outcome::Breaks(l);
        }
    }
    Outcome::Holds(net.temps)
}

/// The fastest time constant (s) of a node on its own: `C / Σ G` of each node.
pub fn fastest_time_constant_s(p: &ThermalParams<f64>) -> f64 {
    let (gw, gm, gc) = (
        1.0 / p.r_winding_housing_k_per_w,
        1.0 / p.r_magnet_housing_k_per_w,
        1.0 / p.r_housing_coolant_k_per_w,
    );
    (p.c_winding_j_per_k / gw)
        .min(p.c_magnet_j_per_k / gm)
        .min(p.c_housing_j_per_k / (gw + gm + gc))
}
