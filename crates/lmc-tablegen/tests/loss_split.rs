//! The loss split at the corner and top speed, checked against the loss equations written
//! out (eqs. 6–8) and a brute-force corner; and its sanity rules: silent on the documented
//! family of plausible motors, loud on the motor that copied the paper's
//! coefficients (8 poles, 12 000 rpm).
use lmc_core::conventions::RPM_TO_RAD_S;
use lmc_core::{MachineModel, Motor, MotorParams};
use lmc_tablegen::family::family;
use lmc_tablegen::loss_split::{corner_rpm, loss_split};

/// The 8-pole 12 000 rpm 400 V motor of the issue with the paper motor's loss coefficients.
fn copied() -> Motor {
    let mut p = MotorParams::PAPER;
    (p.ld, p.lq, p.psi_m) = (0.18e-3, 0.45e-3, 0.06);
    p.drive.rs = 0.012;
    p.drive.poles = 8;
    p.drive.i_max = 600.0;
    p.drive.vdc = 400.0;
    p.drive.rpm_max = 12_000.0;
    Motor::new(p).unwrap()
}

#[test]
fn the_split_is_the_loss_equations_at_the_optimum() {
    for m in [Motor::paper(), copied()] {
        let p = *m.params();
        for s in loss_split(&m).unwrap() {
            let op = m
                .optimal_current(s.torque_nm, s.speed_rpm, p.drive.vdc)
                .unwrap();
            let omega = s.speed_rpm * RPM_TO_RAD_S * f64::from(p.drive.poles) / 2.0;
            let i_sq = op.id_a * op.id_a + op.iq_a * op.iq_a;
            // eq. 6 and eq. 8 written out: 3/2·rs·|i|², c_str·ω²·|i|².
            assert!((s.copper_w - 1.5 * p.drive.rs * i_sq).abs() <= 1e-9 * s.copper_w);
            assert!(
                (s.stray_w - p.drive.c_str * omega * omega * i_sq).abs()
                    <= 1e-9 * s.stray_w.max(1.0)
            );
            assert!(
                (s.shaft_w - s.torque_nm * s.speed_rpm * RPM_TO_RAD_S).abs() < 1e-9 * s.shaft_w
            );
            let eff = s.drive_efficiency();
            assert!(eff > 0.0 && eff < 1.0);
        }
        // Brute force: the envelope holds the peak torque up to the corner, not 1 % beyond.
        let c = corner_rpm(&m).unwrap();
        let peak = m.max_torque(0.0, p.drive.vdc).unwrap().torque_nm;
        for k in 0..=20 {
            let rpm = c * f64::from(k) / 20.0;
            assert!(m.max_torque(rpm, p.drive.vdc).unwrap().torque_nm >= 0.999 * peak - 1e-9);
        }
        assert!(m.max_torque(1.01 * c, p.drive.vdc).unwrap().torque_nm < 0.999 * peak);
    }
}

#[test]
fn a_copied_stray_coefficient_is_warned_about_and_plausible_motors_are_not() {
    let warnings: Vec<String> = loss_split(&copied())
        .unwrap()
        .iter()
        .flat_map(|s| s.warnings())
        .collect();
    assert!(
        ["corner", "top speed"].iter().all(|at| warnings
            .iter()
            .any(|w| w.contains("stray loss") && w.contains("c_str") && w.contains(at))),
        "{warnings:?}"
    );
    let mut warned = Vec::new();
    for nm in family(34, 60).into_iter().chain([lmc_tablegen::NamedMotor {
        name: "paper".into(),
        motor: Motor::paper(),
        thermal: None,
    }]) {
        let w: Vec<String> = loss_split(&nm.motor)
            .unwrap()
            .iter()
            .flat_map(|s| s.warnings())
            .collect();
        if !w.is_empty() {
            warned.push((nm.name, w));
        }
    }
    assert!(warned.is_empty(), "{warned:#?}");
}
