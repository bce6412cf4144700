//! The magnet-temperature estimator ([`lmc_core::estimator`]) for a constant-parameter
//! motor: the flux observer every control tick ([`lmc_estimator_tick`]), the slow task
//! ([`lmc_estimator_slow`], e.g. 10 Hz: the period's heat from the motor's loss model, the
//! Kalman predict and update), and its estimate ([`lmc_estimator_magnet_c`]) for
//! [`crate::lmc_table_from_set`]. The state lives in an [`lmc_estimator`] the caller declares
//! (no allocation); [`lmc_estimator_init`] checks every parameter.
use lmc_core::estimator::flux_model::{LinearFlux, Winding};
use lmc_core::estimator::fusion::FusionConfig;
use lmc_core::estimator::heat::{ConstantLoss, PeriodHeat as _};
use lmc_core::estimator::observer::{ObserverConfig, Sample};
use lmc_core::estimator::{EstimatorConfig, EstimatorMode, TemperatureEstimator};
use lmc_core::thermal::ThermalParams;

use crate::status::lmc_status;

/// 64-bit words of an [`lmc_estimator`].
pub const LMC_ESTIMATOR_WORDS: usize = 64;

/// The estimator's state, opaque: declare one (static or on the stack) and pass it to
/// [`lmc_estimator_init`].
#[repr(C)]
pub struct lmc_estimator {
    _storage: [u64; LMC_ESTIMATOR_WORDS],
}

/// What the estimator knows of the motor, its inverter and its thermal network (SI, °C);
/// `mode` 0 fused, 1 the thermal network alone, 2 the observer alone. The values the host
/// uses for a motor are `lmc_io::estimator::config_for` (Python: `lmc.TemperatureEstimator`).
#[repr(C)]
#[derive(Clone, Copy)]
pub struct lmc_estimator_params {
    /// d and q inductance (H).
    pub ld_h: f32,
    /// q inductance (H).
    pub lq_h: f32,
    /// Magnet flux at `temp_ref_c` (Wb).
    pub psi_m_wb: f32,
    /// Its temperature coefficient (1/K, < 0 for NdFeB).
    pub psi_m_temp_coeff: f32,
    /// Winding resistance at `temp_ref_c` (Ω).
    pub rs_ohm: f32,
    /// Its temperature coefficient (1/K).
    pub rs_temp_coeff: f32,
    /// Reference temperature (°C).
    pub temp_ref_c: f32,
    /// The magnet temperatures the model covers (°C).
    pub magnet_min_c: f32,
    /// Upper end of that range (°C).
    pub magnet_max_c: f32,
    /// Iron-loss coefficient, exponent, stray-loss coefficient (paper eqs. 7–8).
    pub c_fe: f32,
    /// Iron-loss speed exponent.
    pub gamma: f32,
    /// Stray-loss coefficient.
    pub c_str: f32,
    /// The thermal network in `[thermal]` key order: C winding, magnet, housing (J/K),
    /// R winding–housing, magnet–housing, housing–coolant (K/W).
    pub thermal: [f32; 6],
    /// Observer: ΔU (V), its knee (A), voltage noise (V), rs error, inductance error, blind σ (K).
    pub observer: [f32; 6],
    /// Fusion: walk of winding, magnet, housing (K/√s), heat error, initial σ (K), ΔU σ (V),
    /// δL σ, gate (σ), correlation time (s).
    pub fusion: [f32; 9],
    /// 0 fused, 1 thermal, 2 flux.
    pub mode: u32,
}

/// `"ESTM"`.
const MAGIC: u32 = 0x4553_544d;

#[repr(C)]
#[derive(Clone, Copy)]
struct Handle {
    magic: u32,
    est: TemperatureEstimator,
    flux: LinearFlux,
    loss: ConstantLoss,
}

const _: () = assert!(core::mem::size_of::<Handle>() <= 8 * LMC_ESTIMATOR_WORDS);
const _: () = assert!(core::mem::align_of::<Handle>() <= core::mem::align_of::<lmc_estimator>());

/// The handle behind `est`, if `lmc_estimator_init` made one there.
///
/// # Safety
/// `est` is NULL or points at a readable `lmc_estimator`.
unsafe fn get<'a>(est: *const lmc_estimator) -> Result<&'a Handle, lmc_status> {
    if est.is_null() {
        return Err(lmc_status::LMC_ERR_NULL_POINTER);
    }
    let h = est.cast::<Handle>();
    // SAFETY: non-null, readable, aligned (lmc_estimator is u64-aligned, Handle needs less).
    if unsafe { (*h).magic } != MAGIC {
        return Err(lmc_status::LMC_ERR_NOT_AN_ESTIMATOR);
    }
    // SAFETY: the magic says `lmc_estimator_init` wrote a Handle here.
    Ok(unsafe { &*h })
}

/// The same, mutable.
///
/// # Safety
/// `est` is NULL or points at a writable `lmc_estimator`.
unsafe fn get_mut<'a>(est: *mut lmc_estimator) -> Result<&'a mut Handle, lmc_status> {
    // SAFETY: the caller's contract; `get` checks NULL and the magic.
    unsafe { get(est) }?;
    // SAFETY: checked above; the caller gives exclusive access for the call.
    Ok(unsafe { &mut *est.cast::<Handle>() })
}

fn handle_of(p: &lmc_estimator_params, initial_c: f32) -> Option<Handle> {
    let finite = [
        p.ld_h,
        p.lq_h,
        p.psi_m_wb,
        p.psi_m_temp_coeff,
        p.rs_ohm,
        p.rs_temp_coeff,
    ]
    .iter()
    .chain(&[
        p.temp_ref_c,
        p.magnet_min_c,
        p.magnet_max_c,
        p.c_fe,
        p.gamma,
        p.c_str,
    ])
    .chain(&p.observer)
    .chain(&p.fusion)
    .chain(&[initial_c])
    .all(|x| x.is_finite());
    let positive = p.thermal.iter().all(|x| x.is_finite() && *x > 0.0)
        && p.observer.iter().all(|x| *x >= 0.0)
        && p.fusion.iter().all(|x| *x >= 0.0)
        && p.ld_h > 0.0
        && p.lq_h > 0.0
        && p.psi_m_wb > 0.0
        && p.rs_ohm > 0.0;
    let mode = *EstimatorMode::ALL.get(p.mode as usize)?;
    if !(finite && positive && p.magnet_min_c < p.magnet_max_c) {
        return None;
    }
    let winding = Winding {
        rs_ohm: p.rs_ohm,
        rs_temp_coeff: p.rs_temp_coeff,
        temp_ref_c: p.temp_ref_c,
    };
    let [o, f] = [&p.observer[..], &p.fusion[..]];
    let cfg = EstimatorConfig {
        mode,
        observer: ObserverConfig {
            voltage_error_v: o[0],
            voltage_error_knee_a: o[1],
            voltage_noise_v: o[2],
            resistance_error: o[3],
            inductance_error: o[4],
            blind_sigma_k: o[5],
        },
        fusion: FusionConfig {
            walk_k_per_sqrt_s: [f[0], f[1], f[2]],
            heat_error: f[3],
            initial_sigma_k: f[4],
            inverter_sigma_v: f[5],
            inductance_sigma: f[6],
            gate_sigma: f[7],
            correlation_s: f[8],
        },
    };
    let t = p.thermal;
    let thermal = ThermalParams {
        c_winding_j_per_k: t[0],
        c_magnet_j_per_k: t[1],
        c_housing_j_per_k: t[2],
        r_winding_housing_k_per_w: t[3],
        r_magnet_housing_k_per_w: t[4],
        r_housing_coolant_k_per_w: t[5],
    };
    Some(Handle {
        magic: MAGIC,
        est: TemperatureEstimator::new(thermal, cfg, initial_c),
        flux: LinearFlux {
            ld_h: p.ld_h,
            lq_h: p.lq_h,
            psi_m_wb: p.psi_m_wb,
            psi_m_temp_coeff: p.psi_m_temp_coeff,
            winding,
            range_c: (p.magnet_min_c, p.magnet_max_c),
        },
        loss: ConstantLoss {
            ld_h: p.ld_h,
            lq_h: p.lq_h,
            psi_m_wb: p.psi_m_wb,
            c_fe: p.c_fe,
            gamma: p.gamma,
            c_str: p.c_str,
            winding,
        },
    })
}

/// Make an estimator in `est` from `params`, every node at `initial_c` (°C).
/// `LMC_ERR_BAD_VALUE` for a parameter that is not finite, a non-positive inductance, flux,
/// resistance or thermal value, a negative trust, a range out of order or an unknown mode;
/// `est` is then left unusable.
///
/// # Safety
/// `est` is NULL or points at a writable `lmc_estimator`; `params` NULL or readable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lmc_estimator_init(
    est: *mut lmc_estimator,
    params: *const lmc_estimator_params,
    initial_c: f32,
) -> lmc_status {
    if est.is_null() || params.is_null() {
        return lmc_status::LMC_ERR_NULL_POINTER;
    }
    // SAFETY: non-null and readable (the caller's contract).
    let p = unsafe { *params };
    let h = est.cast::<Handle>();
    match handle_of(&p, initial_c) {
        // SAFETY: non-null, writable, aligned for Handle (size and alignment asserted).
        Some(handle) => unsafe { h.write(handle) },
        None => {
            // SAFETY: as above; only the magic is cleared.
            unsafe { (&raw mut (*h).magic).write(0) };
            return lmc_status::LMC_ERR_BAD_VALUE;
        }
    }
    lmc_status::LMC_OK
}

/// One control tick: measured currents (A), the voltage the drive believes reaches the motor
/// over the period they were sampled in (its command of one tick before less its dead-time
/// compensation, V, peak dq), the electrical speed (rad/s). A NaN or ∞ sample is skipped
/// (still `LMC_OK`). Bounded work.
///
/// # Safety
/// `est` is NULL or points at a writable `lmc_estimator`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lmc_estimator_tick(
    est: *mut lmc_estimator,
    id_a: f32,
    iq_a: f32,
    ud_v: f32,
    uq_v: f32,
    omega_rad_s: f32,
) -> lmc_status {
    // SAFETY: the caller's contract.
    let h = match unsafe { get_mut(est) } {
        Ok(h) => h,
        Err(s) => return s,
    };
    h.est.tick(&Sample {
        id_a,
        iq_a,
        ud_v,
        uq_v,
        omega_rad_s,
    });
    lmc_status::LMC_OK
}

/// The slow task, `dt_s` after the last (s), the coolant at `coolant_c` (°C): the period's
/// heat from the motor's loss at its mean operating point, then the filter. A non-finite or
/// non-positive `dt_s` or coolant leaves the network as it was.
///
/// # Safety
/// `est` is NULL or points at a writable `lmc_estimator`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lmc_estimator_slow(
    est: *mut lmc_estimator,
    coolant_c: f32,
    dt_s: f32,
) -> lmc_status {
    // SAFETY: the caller's contract.
    let h = match unsafe { get_mut(est) } {
        Ok(h) => h,
        Err(s) => return s,
    };
    let heat = h.loss.heat(&h.est.period(), h.est.winding_c());
    h.est.slow(&h.flux, heat, coolant_c, dt_s);
    lmc_status::LMC_OK
}

/// The magnet estimate (°C); NaN only for `est` NULL or not made by `lmc_estimator_init`.
///
/// # Safety
/// `est` is NULL or points at a readable `lmc_estimator`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lmc_estimator_magnet_c(est: *const lmc_estimator) -> f32 {
    // SAFETY: the caller's contract.
    unsafe { get(est) }.map_or(f32::NAN, |h| h.est.magnet_c())
}

/// The winding estimate (°C); NaN only for `est` NULL or not made by `lmc_estimator_init`.
///
/// # Safety
/// `est` is NULL or points at a readable `lmc_estimator`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lmc_estimator_winding_c(est: *const lmc_estimator) -> f32 {
    // SAFETY: the caller's contract.
    unsafe { get(est) }.map_or(f32::NAN, |h| h.est.winding_c())
}
