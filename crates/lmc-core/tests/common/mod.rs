//! Brute-force references shared by the integration tests. Deliberately naive: grids,
//! no use of the solver under test.
#![allow(dead_code)]

use lmc_core::Motor;

/// Loss (W) at `(id, iq)` by eqs. 6–8 written out again here.
pub fn loss_w(motor: &Motor, id: f64, iq: f64, omega: f64) -> f64 {
    let p = motor.params();
    let i2 = id * id + iq * iq;
    let ld = p.ld * id + p.psi_m;
    let lq = p.lq * iq;
    1.5 * p.drive.rs * i2
        + p.c_fe * omega.abs().powf(p.gamma) * (ld * ld + lq * lq)
        + p.drive.c_str * omega * omega * i2
}

/// The inverter's loss (W) at `(id, iq)` and DC link `vdc` by the averaged two-level model
/// written out again: `(6/π)·(V0 + f_sw·e_sw·(Vdc/V_ref)/I_ref)·|i| + 1.5·r·|i|²` — zero for the
/// motor objective.
pub fn inverter_w(motor: &Motor, id: f64, iq: f64, vdc: f64) -> f64 {
    let d = &motor.params().drive;
    if d.objective == lmc_core::drive::Objective::Motor {
        return 0.0;
    }
    let inv = &d.inverter;
    let i = id.hypot(iq);
    let per_amp = inv.f_sw_hz * inv.e_sw_j * (vdc / inv.e_sw_ref_v) / inv.e_sw_ref_a;
    6.0 / std::f64::consts::PI * (inv.vce0_v + per_amp) * i + 1.5 * inv.r_on_ohm * i * i
}

/// The objective (W): the motor's loss, plus the inverter's for the drive objective.
pub fn objective_w(motor: &Motor, id: f64, iq: f64, omega: f64, vdc: f64) -> f64 {
    loss_w(motor, id, iq, omega) + inverter_w(motor, id, iq, vdc)
}

/// iq on the torque curve, from eq. 5 written out again.
pub fn iq_on_curve(motor: &Motor, torque: f64, id: f64) -> f64 {
    let p = motor.params();
    torque / (0.75 * p.drive.poles as f64 * (p.psi_m + (p.ld - p.lq) * id))
}

/// Whether `(id, iq)` meets the paper's limits (eqs. 13–14), without ohmic drop.
pub fn feasible(motor: &Motor, id: f64, iq: f64, omega: f64, vmax: f64) -> bool {
    let p = motor.params();
    let v2 = omega * omega * ((p.ld * id + p.psi_m).powi(2) + (p.lq * iq).powi(2));
    v2 <= vmax * vmax && id * id + iq * iq <= p.drive.i_max * p.drive.i_max
}

/// Upper end of the physical branch (u > 0), capped at Imax.
pub fn branch_end(motor: &Motor) -> f64 {
    let p = motor.params();
    if p.lq > p.ld {
        (p.psi_m / (p.lq - p.ld)).min(p.drive.i_max) * (1.0 - 1e-9)
    } else {
        p.drive.i_max
    }
}

/// Minimum of `f` over `[lo, hi]` by a two-level grid scan: `n` points, then `n` points
/// over the two cells around the best. Returns `(argmin, min)`; `f` returns `None` for
/// points to skip (infeasible).
pub fn scan_min(lo: f64, hi: f64, n: usize, f: impl Fn(f64) -> Option<f64>) -> Option<(f64, f64)> {
    let scan = |a: f64, b: f64, best: &mut Option<(f64, f64)>| {
        for k in 0..=n {
            let x = a + (b - a) * k as f64 / n as f64;
            if let Some(v) = f(x) {
                if best.is_none_or(|(_, bv)| v < bv) {
                    *best = Some((x, v));
                }
            }
        }
    };
    let mut best = None;
    scan(lo, hi, &mut best);
    let (x, _) = best?;
    let h = (hi - lo) / n as f64;
    scan((x - h).max(lo), (x + h).min(hi), &mut best);
    best
}

/// Motor variants used across tests: the paper's, strong iron loss (motor and drive objective),
/// and a surface PM.
pub fn motors() -> Vec<(&'static str, Motor)> {
    use lmc_core::MotorParams;
    vec![
        ("paper", Motor::paper()),
        (
            "strong-iron",
            Motor::new(MotorParams::STRONG_IRON_LOSS).unwrap(),
        ),
        (
            "strong-iron, motor objective",
            Motor::new(MotorParams {
                drive: lmc_core::DriveParams {
                    objective: lmc_core::drive::Objective::Motor,
                    ..MotorParams::STRONG_IRON_LOSS.drive
                },
                ..MotorParams::STRONG_IRON_LOSS
            })
            .unwrap(),
        ),
        (
            "surface-pm",
            Motor::new(MotorParams {
                ld: 600e-6,
                lq: 600e-6,
                ..MotorParams::STRONG_IRON_LOSS
            })
            .unwrap(),
        ),
    ]
}
