//! A documented random family of plausible constant-parameter IPM/SPM motors, for testing
//! the generator, its checks and the per-tick table on motors nobody tuned them for.
//!
//! One motor of the family (all draws independent; "log" means log-uniform):
//!
//! | quantity | distribution |
//! |---|---|
//! | poles | even, uniform in 4 ..= 16 |
//! | `ld` | log 0.05 – 2 mH |
//! | `lq/ld` | exactly 1 (surface PM) with probability 0.15, else uniform 1 – 4 |
//! | `i_max` | log 50 – 1000 A (peak) |
//! | `psi_m` | the characteristic current `psi_m/ld` uniform in 0.5 – 2 `i_max` |
//! | `vdc` | log 48 – 800 V |
//! | `rpm_max` | uniform 2 – 5 × the base speed (field weakening), but at most 0.7 – 0.95 (uniform) of the finite top speed when `psi_m > ld·i_max` |
//! | `gamma` | uniform 1.2 – 2 |
//! | `rs`, `c_fe`, `c_str` | copper, iron and stray loss at the rated point of 0.3 – 3 %, 0.2 – 3 % and 0 – 2 % (uniform) of the rated power |
//!
//! The rated point is MTPA at `i_max` at the base speed (where its flux reaches the
//! voltage limit `Vdc/(√3·ω)`); the rated power is its torque times the base speed. A draw
//! whose base speed is below 100 rpm or above 30 000 rpm, or whose `rpm_max` exceeds
//! 100 000 rpm, is not a traction motor and is drawn again. The voltage model is the
//! paper's (no ohmic drop). Seeded with ChaCha8, so a seed names the same motors on every
//! machine and version of this crate.
use lmc_core::DriveParams;
use lmc_core::constant::envelope::mtpa_on_circle;
use lmc_core::conventions::{electrical_rad_s_per_rpm, vmax_from_vdc};
use lmc_core::{Motor, MotorParams, VoltageModel};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::NamedMotor;

/// Draw `n` motors of the family from `seed`.
pub fn family(seed: u64, n: usize) -> Vec<NamedMotor> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|k| NamedMotor {
            name: format!("family-{seed}-{k}"),
            motor: draw(&mut rng),
            thermal: None,
        })
        .collect()
}

fn log_uniform(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    (rng.random_range(lo.ln()..hi.ln())).exp()
}

/// One motor of the family (drawing again until it is plausible).
pub fn draw(rng: &mut impl Rng) -> Motor {
    loop {
        if let Some(m) = try_draw(rng) {
            return m;
        }
    }
}

fn try_draw(rng: &mut impl Rng) -> Option<Motor> {
    let poles = 2 * rng.random_range(2u32..=8);
    let ld = log_uniform(rng, 0.05e-3, 2e-3);
    let ratio = if rng.random_bool(0.15) {
        1.0
    } else {
        rng.random_range(1.0..4.0)
    };
    let i_max = log_uniform(rng, 50.0, 1000.0);
    let psi_m = rng.random_range(0.5..2.0) * i_max * ld;
    let vdc = log_uniform(rng, 48.0, 800.0);
    let mut p = MotorParams {
        psi_m_temp_coeff: 0.0,
        ld,
        lq: ld * ratio,
        psi_m,
        c_fe: 0.0,
        gamma: rng.random_range(1.2..2.0),
        drive: DriveParams {
            temp_ref_c: lmc_core::drive::DEFAULT_TEMP_REF_C,
            rs_temp_coeff: lmc_core::drive::COPPER_RS_TEMP_COEFF,
            poles,
            rs: 1.0,
            i_max,
            vdc,
            rpm_max: 1.0,
            c_str: 0.0,
            voltage_model: VoltageModel::NoOhmicDrop,
            modulation_limit: 1.0,
            voltage_reserve: 0.0,
            inverter: lmc_core::inverter::InverterParams::for_rating(i_max, vdc),
            objective: lmc_core::drive::Objective::Drive,
        },
    };
    let m = Motor::new(p).ok()?.machine();
    let (id, iq) = mtpa_on_circle(&m, i_max);
    let flux_sq = m.flux_sq(id, iq);
    let omega_base = vmax_from_vdc(vdc) / flux_sq.sqrt();
    let per_rpm = electrical_rad_s_per_rpm(poles);
    let base_rpm = omega_base / per_rpm;
    let mut rpm_max = rng.random_range(2.0..5.0) * base_rpm;
    if psi_m > ld * i_max {
        let top_rpm = vmax_from_vdc(vdc) / (psi_m - ld * i_max) / per_rpm;
        rpm_max = rpm_max.min(rng.random_range(0.7..0.95) * top_rpm);
    }
    let rated_w = m.torque(id, iq) * omega_base / (f64::from(poles) / 2.0);
    p.drive.rs = rng.random_range(0.003..0.03) * rated_w / (1.5 * i_max * i_max);
    p.c_fe = rng.random_range(0.002..0.03) * rated_w / (omega_base.powf(p.gamma) * flux_sq);
    p.drive.c_str =
        rng.random_range(0.0..0.02) * rated_w / (omega_base * omega_base * i_max * i_max);
    p.drive.rpm_max = rpm_max;
    let plausible = (100.0..=30_000.0).contains(&base_rpm) && rpm_max <= 100_000.0;
    plausible.then(|| Motor::new(p).ok()).flatten()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_family_spans_its_documented_ranges() {
        let motors = family(1, 400);
        let p: Vec<MotorParams> = motors.iter().map(|m| *m.motor.params()).collect();
        let range = |f: &dyn Fn(&MotorParams) -> f64| {
            p.iter()
                .map(f)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                })
        };
        let (lo, hi) = range(&|p| f64::from(p.drive.poles));
        assert!(lo == 4.0 && hi == 16.0);
        let (lo, hi) = range(&|p| p.ld);
        assert!(lo < 0.1e-3 && hi > 1.5e-3 && lo >= 0.05e-3 && hi <= 2e-3);
        assert!(p.iter().any(|p| p.lq == p.ld) && p.iter().any(|p| p.lq > 3.5 * p.ld));
        let (lo, hi) = range(&|p| p.drive.vdc);
        assert!(lo < 60.0 && hi > 600.0);
        let (lo, hi) = range(&|p| p.psi_m / p.ld / p.drive.i_max);
        assert!(lo < 0.6 && hi > 1.9);
        // Both kinds: finite top speed and none.
        assert!(p.iter().any(|p| p.psi_m > p.ld * p.drive.i_max));
        assert!(p.iter().any(|p| p.psi_m < p.ld * p.drive.i_max));
        // Same seed, same motors.
        assert_eq!(family(1, 3)[2].motor, motors[2].motor);
    }
}
