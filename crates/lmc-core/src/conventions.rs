//! Units and sign conventions — the one place they are stated.
//!
//! * **SI units throughout**: A, V, Wb, H, Ω, N·m, W, rad/s. Speeds at the API edge are
//!   mechanical **rpm** (`speed_rpm`); internally the model works with the **electrical**
//!   angular speed ω in rad/s: `ω = speed_rpm · 2π/60 · poles/2` ([`electrical_speed_rad_s`]).
//! * **Currents are peak dq amplitudes** (amplitude-invariant Park transform), so the
//!   copper loss is `1.5 · rs · (id² + iq²)` and a phase current of peak value
//!   `sqrt(id² + iq²)`. The current limit `Imax` is a peak value too.
//! * **d axis on the magnet**: `λd = Ld·id + ψm`, `λq = Lq·iq`; `id < 0` weakens the field.
//!   Motoring torque at positive speed has `iq > 0`.
//! * **Poles, not pole pairs**: `p` in the paper's torque `T = (3p/4)(ψm·iq + (Ld−Lq)·id·iq)`
//!   is the number of poles (6 for the paper's motor).
//! * **Voltage limit**: linear SVPWM gives a peak phase voltage of `Vdc/√3`
//!   ([`vmax_from_vdc`]); the drive may use
//!   `Vmax = (1 − voltage_reserve)·modulation_limit·Vdc/√3`
//!   ([`crate::DriveParams::vmax`], [`crate::table::TickLimits::voltage_factor`] per tick),
//!   and the steady state must satisfy `vd² + vq² ≤ Vmax²` (eq. 10). With the paper's model
//!   (ohmic drop neglected) this is the flux limit `λd² + λq² ≤ (Vmax/ω)²`
//!   ([`flux_limit_wb`]).
use num_traits::Float;

/// `2π/60`: rpm → rad/s.
pub const RPM_TO_RAD_S: f64 = core::f64::consts::PI / 30.0;

/// `√3`: DC-link volts per volt of peak phase voltage with linear SVPWM.
pub const SQRT_3: f64 = 1.732_050_807_568_877_2;

/// Six-step operation's modulation limit `2√3/π`: a peak phase voltage of `(2/π)·Vdc`.
pub const SIX_STEP_MODULATION: f64 = 1.102_657_790_843_584_2;

/// `1/√3`: peak phase voltage per volt of DC link with linear SVPWM.
pub const INV_SQRT_3: f64 = 0.577_350_269_189_625_8;

/// Electrical angular speed ω (rad/s) of a machine with `poles` poles turning at
/// `speed_rpm` (mechanical rpm): `ω = speed_rpm · 2π/60 · poles/2`.
pub fn electrical_speed_rad_s(speed_rpm: f64, poles: u32) -> f64 {
    speed_rpm * RPM_TO_RAD_S * f64::from(poles) / 2.0
}

/// Electrical rad/s per mechanical rpm: `2π/60 · poles/2`.
pub fn electrical_rad_s_per_rpm(poles: u32) -> f64 {
    RPM_TO_RAD_S * f64::from(poles) / 2.0
}

/// Torque constant `(3/2)·(p/2) = 3p/4` of `T = (3/2)(p/2)(ψd·iq − ψq·id)` (eq. 5 in its flux
/// form; peak dq amplitudes, three phases).
pub fn torque_const(poles: u32) -> f64 {
    0.75 * f64::from(poles)
}

/// Largest peak phase voltage (V) that linear SVPWM makes from the DC link: `Vdc/√3`.
pub fn vmax_from_vdc<F: Float>(vdc: F) -> F {
    vdc / (F::one() + F::one() + F::one()).sqrt()
}

/// Flux-linkage limit ρ = `Vmax/|ω|` (Wb) of eq. 10 without ohmic drop; `+∞` at standstill.
pub fn flux_limit_wb<F: Float>(vmax: F, omega: F) -> F {
    let w = omega.abs();
    if w > F::zero() {
        vmax / w
    } else {
        F::infinity()
    }
}
