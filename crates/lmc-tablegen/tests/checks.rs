//! The table's cross-checks can fail: both pass the exact optimum of the motor they check,
//! and both reject the optimum of a different motor (the strong-iron preset, whose optimum
//! sits amps away from the paper motor's at speed).
use lmc_core::{ActiveConstraint, Motor, MotorParams, optimal_current};
use lmc_tablegen::generate::GridPoint;
use lmc_tablegen::kkt::{self, CrossRow};
use lmc_tablegen::scan::scan_point;

const POINTS: [(f64, f64); 3] = [(100.0, 3000.0), (60.0, 6000.0), (25.0, 9000.0)];
/// Points where the optimum is interior (on the voltage limit both motors share one point,
/// so only the loss value differs, which the scan does not compare across motors).
const INTERIOR_POINTS: [(f64, f64); 3] = [(100.0, 1000.0), (50.0, 2000.0), (200.0, 800.0)];

fn strong_iron() -> Motor {
    Motor::new(MotorParams::STRONG_IRON_LOSS).unwrap()
}

fn grid_point(motor: &Motor, torque_nm: f64, speed_rpm: f64) -> GridPoint {
    let op = optimal_current(motor, torque_nm, speed_rpm, 240.0).unwrap();
    GridPoint {
        speed_rpm,
        tau: 0.5,
        torque_nm,
        op,
        table_id_a: op.id_a as f32,
    }
}

#[test]
fn kkt_check_passes_the_right_optimum_and_rejects_another_motors() {
    let (paper, strong) = (Motor::paper(), strong_iron());
    for (torque, speed) in POINTS {
        let op = optimal_current(&paper, torque, speed, 240.0).unwrap();
        let row = |kkt| CrossRow {
            speed_rpm: speed,
            torque_nm: torque,
            op,
            kkt,
        };
        let right = row(kkt::solve(&paper, torque, speed, 240.0));
        assert!(right.agrees(), "{torque} N·m {speed} rpm: {right:?}");
        let wrong = row(kkt::solve(&strong, torque, speed, 240.0));
        assert!(
            !wrong.agrees(),
            "{torque} N·m {speed} rpm: a {:.2} A difference passed",
            wrong.current_diff_a()
        );
    }
}

#[test]
fn scan_check_passes_the_right_optimum_and_rejects_another_motors() {
    let (paper, strong) = (Motor::paper(), strong_iron());
    for (torque, speed) in INTERIOR_POINTS {
        let right = grid_point(&paper, torque, speed);
        assert_eq!(
            right.op.constraint,
            ActiveConstraint::None,
            "{torque} N·m {speed} rpm"
        );
        assert!(scan_point(&paper, &right).agrees());
        assert!(scan_point(&strong, &grid_point(&strong, torque, speed)).agrees());
        // The paper motor's optimum checked against the strong-iron motor's mesh.
        let wrong = scan_point(&strong, &grid_point(&paper, torque, speed));
        assert!(!wrong.agrees(), "{torque} N·m {speed} rpm: {wrong:?}");
    }
}
