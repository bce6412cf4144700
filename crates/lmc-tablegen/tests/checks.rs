//! The table's cross-checks can fail: both pass the exact optimum of the motor they check,
//! and both reject the optimum of a different motor (the strong-iron preset, whose optimum
//! sits amps away from the paper motor's at speed). The KKT certificate also rejects a
//! point that breaks a limit.
use lmc_core::{ActiveConstraint, Motor, MotorParams, optimal_current};
use lmc_tablegen::certificate::{Verdict, certify};
use lmc_tablegen::scan::{ScanVerdict, scan_point};

/// Points where the two motors' optima differ by amperes (checked in the test: where both
/// sit on the same end of the feasible segment, e.g. 60 N·m at 6000 rpm, one optimum is the
/// other's, and no check may reject it).
const POINTS: [(f64, f64); 3] = [(100.0, 3000.0), (20.0, 6000.0), (200.0, 1500.0)];
/// Points where the optimum is interior (on the voltage limit both motors share one point,
/// so only the loss value differs, which the scan does not compare across motors).
const INTERIOR_POINTS: [(f64, f64); 3] = [(100.0, 1000.0), (50.0, 2000.0), (200.0, 800.0)];

fn strong_iron() -> Motor {
    Motor::new(MotorParams::STRONG_IRON_LOSS).unwrap()
}

fn optimum(motor: &Motor, torque_nm: f64, speed_rpm: f64) -> (f64, f64) {
    let op = optimal_current(motor, torque_nm, speed_rpm, 240.0).unwrap();
    (op.id_a, op.iq_a)
}

#[test]
fn kkt_check_certifies_the_right_optimum_and_rejects_another_motors() {
    let (paper, strong) = (Motor::paper(), strong_iron());
    for (torque, speed) in POINTS {
        let (a, b) = (
            optimum(&paper, torque, speed),
            optimum(&strong, torque, speed),
        );
        assert!(
            (a.0 - b.0).abs() > 1.0,
            "{torque} N·m {speed} rpm: optima {a:?} {b:?}"
        );
        let right = certify(&paper, torque, speed, 240.0, optimum(&paper, torque, speed));
        assert_eq!(right.verdict, Verdict::Certified, "{right:?}");
        assert!(right.gap_w() <= right.allowed_gap_w);
        // The paper motor's optimum judged under the strong-iron motor's loss model.
        let wrong = certify(
            &strong,
            torque,
            speed,
            240.0,
            optimum(&paper, torque, speed),
        );
        assert_eq!(
            wrong.verdict,
            Verdict::Beaten,
            "{torque} N·m {speed} rpm: {:.2} A away, gap {:.2e}, passed",
            wrong.current_diff_a(),
            wrong.gap_rel()
        );
    }
}

#[test]
fn kkt_check_rejects_a_point_outside_the_limits_or_off_its_torque() {
    let paper = Motor::paper();
    let (torque, speed) = (60.0, 6000.0);
    let (id, iq) = optimum(&paper, torque, speed);
    // Less field weakening: the same torque, outside the voltage ellipse.
    let iq_out = paper.machine().iq_for_torque(torque, id + 5.0);
    let c = certify(&paper, torque, speed, 240.0, (id + 5.0, iq_out));
    assert_eq!(c.verdict, Verdict::Infeasible, "{c:?}");
    assert!(c.feasibility.voltage > 1e-3);
    let c = certify(&paper, torque, speed, 240.0, (id, 0.9 * iq));
    assert_eq!(c.verdict, Verdict::Infeasible, "{c:?}");
    assert!(c.feasibility.torque > 0.05);
}

#[test]
fn scan_check_passes_the_right_optimum_and_rejects_another_motors() {
    let (paper, strong) = (Motor::paper(), strong_iron());
    for (torque, speed) in INTERIOR_POINTS {
        let op = optimal_current(&paper, torque, speed, 240.0).unwrap();
        assert_eq!(
            op.constraint,
            ActiveConstraint::None,
            "{torque} N·m {speed} rpm"
        );
        let right = scan_point(&paper, torque, speed, 240.0, optimum(&paper, torque, speed));
        assert_eq!(right.verdict, ScanVerdict::Pass, "{right:?}");
        let own = scan_point(
            &strong,
            torque,
            speed,
            240.0,
            optimum(&strong, torque, speed),
        );
        assert_eq!(own.verdict, ScanVerdict::Pass, "{own:?}");
        // The paper motor's optimum checked against the strong-iron motor's mesh.
        let wrong = scan_point(
            &strong,
            torque,
            speed,
            240.0,
            optimum(&paper, torque, speed),
        );
        assert_eq!(
            wrong.verdict,
            ScanVerdict::Beaten,
            "{torque} N·m {speed} rpm: {wrong:?}"
        );
    }
}
