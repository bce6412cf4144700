//! Judging a result against the truth: quantiles of error samples and the limits an
//! operating point must meet (paper eqs. 13–14, with the voltage factors of
//! [`lmc_core::conventions`]).
use lmc_core::MachineModel;

/// The nearest-rank value at quantile `q ∈ [0, 1]` of `sorted` (ascending, not empty).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// How far past a limit a point may sit and still count as within it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slack {
    /// Relative to the limit (of the voltage and of the current).
    pub rel: f64,
    /// Absolute, on the voltage (V).
    pub abs_v: f64,
}

/// Whether `(id, iq)` (A) meets `m`'s current limit and its voltage limit at `speed_rpm` and
/// `vdc` (V): `|u| ≤ Vmax(vdc)·(1 + rel) + abs_v`, `|i| ≤ Imax·(1 + rel)`, the voltage from the
/// machine's flux (its voltage model).
pub fn within_limits(
    m: &impl MachineModel,
    (id, iq): (f64, f64),
    speed_rpm: f64,
    vdc: f64,
    slack: Slack,
) -> bool {
    let d = m.drive();
    let (vd, vq) = d.voltage_v(m.flux_wb(id, iq), id, iq, d.omega(speed_rpm));
    let vmax = d.vmax(vdc.max(0.0)) * (1.0 + slack.rel) + slack.abs_v;
    vd.hypot(vq) <= vmax && id.hypot(iq) <= d.i_max * (1.0 + slack.rel)
}
