//! The envelope (paper Fig. 3) against a brute-force search over the current plane.
mod common;

use common::{feasible, motors};
use lmc_core::MachineModel;
use lmc_core::constant::boundary::max_torque_by_bisection;
use lmc_core::constant::envelope::{EnvelopeRegion, max_torque_point};
use lmc_core::conventions::flux_limit_wb;
use lmc_core::{Motor, VoltageModel};

/// Largest torque over the feasible current plane by brute force: for each `id` of a
/// 0.01 A mesh (then a 0.1 mA mesh around the best), the largest feasible `iq` by
/// bisection on the feasibility test alone (feasibility is monotone in `iq ≥ 0` at fixed
/// `id`, and so is the torque where `ψm + (Ld−Lq)·id > 0`).
fn brute_force_max_torque(motor: &Motor, speed_rpm: f64, vdc: f64) -> (f64, f64, f64) {
    let p = motor.params();
    let m = motor.machine();
    let omega = motor.omega(speed_rpm);
    let vmax = motor.vmax(vdc);
    let best_at = |id: f64| -> Option<(f64, f64, f64)> {
        if !feasible(motor, id, 0.0, omega, vmax) || m.torque_factor(id) <= 0.0 {
            return None;
        }
        let (mut ok, mut bad) = (0.0, p.drive.i_max * 1.01);
        for _ in 0..60 {
            let mid = 0.5 * (ok + bad);
            if feasible(motor, id, mid, omega, vmax) {
                ok = mid
            } else {
                bad = mid
            }
        }
        Some((id, ok, m.torque(id, ok)))
    };
    let scan = |lo: f64, hi: f64, h: f64, best: &mut (f64, f64, f64)| {
        let n = ((hi - lo) / h).ceil() as usize;
        for k in 0..=n {
            if let Some(c) = best_at(lo + k as f64 * h) {
                if c.2 > best.2 {
                    *best = c;
                }
            }
        }
    };
    let mut best = (0.0, 0.0, f64::NEG_INFINITY);
    scan(-p.drive.i_max, p.drive.i_max, 0.01, &mut best);
    let id = best.0;
    scan(id - 0.02, id + 0.02, 0.0001, &mut best);
    best
}

#[test]
fn paper_motor_max_torque_matches_the_issue_values_and_brute_force() {
    let motor = Motor::paper();
    let m = motor.machine();
    for (speed, expect) in [
        (0.0, 265.65),
        (1000.0, 265.65),
        (1600.0, 265.65),
        (2000.0, 250.03),
        (6000.0, 72.94),
        (11000.0, 37.05),
    ] {
        let env = max_torque_point(&m, flux_limit_wb(motor.vmax(240.0), motor.omega(speed)));
        let (_, _, t_bf) = brute_force_max_torque(&motor, speed, 240.0);
        assert!(
            (env.torque_nm - expect).abs() < 0.005,
            "{speed} rpm: {} vs {expect}",
            env.torque_nm
        );
        assert!(
            env.torque_nm >= t_bf - 1e-9,
            "{speed} rpm: closed form {} below brute force {t_bf}",
            env.torque_nm
        );
        assert!(
            env.torque_nm - t_bf < 1e-4,
            "{speed} rpm: closed form {} vs brute force {t_bf}",
            env.torque_nm
        );
    }
}

#[test]
fn envelope_regions_follow_fig3() {
    let motor = Motor::paper();
    let m = motor.machine();
    let region = |speed: f64| {
        max_torque_point(&m, flux_limit_wb(motor.vmax(240.0), motor.omega(speed))).region
    };
    assert_eq!(region(1600.0), EnvelopeRegion::MtpaCircle);
    assert_eq!(region(1750.0), EnvelopeRegion::CircleEllipse);
    assert_eq!(region(3000.0), EnvelopeRegion::CircleEllipse);
    assert_eq!(region(6000.0), EnvelopeRegion::Mtpv);
    assert_eq!(region(11000.0), EnvelopeRegion::Mtpv);
}

#[test]
fn closed_form_envelope_agrees_with_brute_force_for_all_motors_and_voltages() {
    for (name, motor) in motors() {
        for vdc in [150.0, 240.0] {
            for speed in [800.0, 2500.0, 4000.0, 7000.0, 11000.0] {
                let env = max_torque_point(
                    &motor.machine(),
                    flux_limit_wb(motor.vmax(vdc), motor.omega(speed)),
                );
                let (_, _, t_bf) = brute_force_max_torque(&motor, speed, vdc);
                let d = env.torque_nm - t_bf;
                assert!(
                    (-1e-9..1e-4).contains(&d),
                    "{name} {vdc} V {speed} rpm: {} vs {t_bf}",
                    env.torque_nm
                );
                // The closed-form point itself is feasible (to rounding).
                let vmax = motor.vmax(vdc) * (1.0 + 1e-12);
                let p_ok = feasible(
                    &motor,
                    env.id,
                    env.iq * (1.0 - 1e-12),
                    motor.omega(speed),
                    vmax,
                );
                assert!(
                    p_ok,
                    "{name} {vdc} V {speed} rpm: envelope point infeasible"
                );
            }
        }
    }
}

#[test]
fn bisection_envelope_equals_closed_form_without_ohmic_drop() {
    let motor = Motor::paper();
    for speed in [500.0, 1700.0, 2500.0, 5000.0, 11000.0] {
        let omega = motor.omega(speed);
        let vmax = motor.vmax(240.0);
        let closed = max_torque_point(&motor.machine(), flux_limit_wb(vmax, omega)).torque_nm;
        let (t, _) = max_torque_by_bisection(&motor, omega, vmax, 1.0).unwrap();
        assert!(
            (t - closed).abs() < 1e-6 * closed,
            "{speed} rpm: {t} vs {closed}"
        );
        let (tr, _) = max_torque_by_bisection(&motor, omega, vmax, -1.0).unwrap();
        assert!(
            (tr + closed).abs() < 1e-6 * closed,
            "regen {speed} rpm: {tr} vs {closed}"
        );
    }
}

#[test]
fn ohmic_drop_costs_one_to_a_few_percent_of_torque_in_field_weakening() {
    let paper = Motor::paper();
    let rs = paper.with_voltage_model(VoltageModel::WithOhmicDrop);
    for speed in [3000.0, 6000.0, 11000.0] {
        let a = paper.max_torque(speed, 240.0).unwrap().torque_nm;
        let b = rs.max_torque(speed, 240.0).unwrap().torque_nm;
        let loss = 1.0 - b / a;
        println!(
            "{speed} rpm: ohmic drop costs {:.2} % of the torque limit",
            100.0 * loss
        );
        assert!(loss > 0.001 && loss < 0.05, "{speed} rpm: {a} vs {b}");
    }
    // At standstill-ish speeds the current limit rules and the model does not matter.
    let a = paper.max_torque(500.0, 240.0).unwrap().torque_nm;
    let b = rs.max_torque(500.0, 240.0).unwrap().torque_nm;
    assert!((a - b).abs() < 1e-6 * a);
}
