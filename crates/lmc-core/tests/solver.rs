//! The exact solver (A1 + exact boundary) against brute-force scans of the loss along the
//! torque curve over feasible points, plus symmetry, derating and bad input.
mod common;

use common::{branch_end, feasible, iq_on_curve, motors, objective_w, scan_min};
use lmc_core::DriveParams;
use lmc_core::MachineModel;
use lmc_core::constant::boundary::CurveLimits;
use lmc_core::constant::march::a2_march;
use lmc_core::constant::quartic::interior_optimum_id;
use lmc_core::conventions::flux_limit_wb;
use lmc_core::{ActiveConstraint, Motor, MotorParams, SolveError, VoltageModel, optimal_current};

/// Brute-force constrained optimum: the least objective (motor + inverter loss for the default
/// drive objective) over feasible points of a fine scan of the torque curve.
fn scan_feasible(motor: &Motor, torque: f64, speed: f64, vdc: f64) -> Option<(f64, f64)> {
    let omega = motor.omega(speed);
    let vmax = motor.vmax(vdc);
    scan_min(
        -motor.params().drive.i_max,
        branch_end(motor),
        40_000,
        |id| {
            let iq = iq_on_curve(motor, torque, id);
            feasible(motor, id, iq, omega, vmax).then(|| objective_w(motor, id, iq, omega, vdc))
        },
    )
}

#[test]
fn constrained_optimum_beats_every_feasible_scanned_point() {
    let mut worst_excess: f64 = 0.0;
    let mut worst_id: f64 = 0.0;
    let mut boundary_cases = 0;
    for (name, motor) in motors() {
        for vdc in [240.0, 180.0] {
            for speed in [1000.0, 2000.0, 3000.0, 4500.0, 6000.0, 9000.0, 11000.0] {
                let tmax = motor.max_torque(speed, vdc).unwrap().torque_nm;
                for frac in [0.05, 0.3, 0.6, 0.9, 0.99] {
                    let torque = frac * tmax;
                    let op = optimal_current(&motor, torque, speed, vdc).unwrap();
                    let omega = motor.omega(speed);
                    let vmax = motor.vmax(vdc);
                    assert!(!op.derated);
                    assert!((op.torque_nm - torque).abs() < 1e-9 * tmax);
                    assert!(
                        feasible(&motor, op.id_a, op.iq_a, omega, vmax * (1.0 + 1e-12)),
                        "{name}: infeasible result"
                    );
                    let (id_scan, loss_scan) = scan_feasible(&motor, torque, speed, vdc).unwrap();
                    let got = objective_w(&motor, op.id_a, op.iq_a, omega, vdc);
                    let excess = (got - loss_scan) / loss_scan;
                    assert!(
                        excess < 1e-9,
                        "{name} {vdc} V {speed} rpm {torque} Nm: {excess}"
                    );
                    worst_excess = worst_excess.max(excess);
                    worst_id = worst_id.max((op.id_a - id_scan).abs());
                    if op.constraint != ActiveConstraint::None {
                        boundary_cases += 1;
                        // A boundary point lies on the limit it reports.
                        if matches!(
                            op.constraint,
                            ActiveConstraint::Voltage | ActiveConstraint::VoltageAndCurrent
                        ) {
                            assert!((op.voltage_v / vmax - 1.0).abs() < 1e-6);
                        }
                    }
                }
            }
        }
    }
    println!(
        "exact solver vs feasible scan: worst |id diff| = {worst_id:.2e} A, worst excess loss = {worst_excess:.2e}; {boundary_cases} boundary cases"
    );
    assert!(boundary_cases > 20);
}

#[test]
fn boundary_point_is_on_the_ellipse_where_the_interior_optimum_is_outside() {
    // Paper Fig. 2: 80 N·m at high speed, table at 240 V, actual 210 V.
    let motor = Motor::paper();
    let m = motor.machine();
    let speed = 3000.0;
    let omega = motor.omega(speed);
    let k = motor.loss_coefficients(omega);
    let id_star = interior_optimum_id(&m, &k, 80.0);
    let iq_star = m.iq_for_torque(80.0, id_star);
    let rho = flux_limit_wb(motor.vmax(210.0), omega);
    assert!(
        m.flux_sq(id_star, iq_star) > rho * rho,
        "pick a point that needs the correction"
    );
    let at_240 = optimal_current(&motor, 80.0, speed, 240.0).unwrap();
    assert_eq!(
        at_240.constraint,
        ActiveConstraint::None,
        "point A is interior at 240 V"
    );
    let op = optimal_current(&motor, 80.0, speed, 210.0).unwrap();
    assert_eq!(op.constraint, ActiveConstraint::Voltage);
    assert!((m.flux_sq(op.id_a, op.iq_a).sqrt() / rho - 1.0).abs() < 1e-9);
    assert!(
        op.id_a < id_star,
        "the optimum moves left along the torque curve"
    );
}

#[test]
fn a2_march_converges_to_the_exact_intersection() {
    let motor = Motor::paper();
    let m = motor.machine();
    let (speed, torque, vdc) = (3000.0, 80.0, 210.0);
    let omega = motor.omega(speed);
    let k = motor.loss_coefficients(omega);
    let start = interior_optimum_id(&m, &k, torque);
    let exact = optimal_current(&motor, torque, speed, vdc).unwrap().id_a;
    let rho = flux_limit_wb(motor.vmax(vdc), omega);
    let mut last_err = f64::INFINITY;
    for delta in [1.0, 0.1, 0.01, 0.001] {
        let r = a2_march(&m, torque, start, rho, delta, 10_000_000);
        assert!(r.converged);
        let err = exact - r.id;
        assert!(err >= -1e-9 && err <= delta, "Δid {delta}: error {err}");
        assert!(err <= last_err + 1e-12);
        last_err = err;
    }
    // A bounded march reports when it ran out of steps.
    assert!(!a2_march(&m, torque, start, rho, 1e-6, 10).converged);
}

#[test]
fn regeneration_and_reverse_speed_mirror_motoring() {
    for (_, motor) in motors() {
        for (t, s) in [
            (50.0, 3000.0),
            (150.0, 2000.0),
            (30.0, 9000.0),
            (500.0, 6000.0),
        ] {
            let a = optimal_current(&motor, t, s, 220.0).unwrap();
            for (sign_t, sign_s) in [(-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
                let b = optimal_current(&motor, sign_t * t, sign_s * s, 220.0).unwrap();
                assert!((a.id_a - b.id_a).abs() < 1e-9 * (1.0 + a.id_a.abs()));
                assert!((a.iq_a - sign_t * b.iq_a).abs() < 1e-9 * (1.0 + a.iq_a.abs()));
                assert!((a.loss.total_w - b.loss.total_w).abs() < 1e-9 * a.loss.total_w);
                assert_eq!(a.derated, b.derated);
            }
        }
    }
}

#[test]
fn beyond_the_envelope_derates_to_the_limit_with_the_same_sign() {
    let motor = Motor::paper();
    for speed in [1000.0, 3000.0, 6000.0, 11000.0] {
        let tmax = motor.max_torque(speed, 240.0).unwrap().torque_nm;
        for sign in [1.0, -1.0] {
            let op = optimal_current(&motor, sign * 1000.0, speed, 240.0).unwrap();
            assert!(op.derated);
            assert_eq!(op.requested_torque_nm, sign * 1000.0);
            assert!(
                (op.torque_nm - sign * tmax).abs() < 1e-6 * tmax,
                "{speed}: {} vs {}",
                op.torque_nm,
                tmax
            );
            assert!(feasible(
                &motor,
                op.id_a,
                op.iq_a,
                motor.omega(speed),
                motor.vmax(240.0) * (1.0 + 1e-9)
            ));
        }
    }
}

#[test]
fn ohmic_drop_model_stays_within_its_own_voltage_limit() {
    let motor = Motor::paper().with_voltage_model(VoltageModel::WithOhmicDrop);
    for speed in [2000.0, 5000.0, 11000.0] {
        for t in [20.0, 60.0, 1000.0, -60.0] {
            let op = optimal_current(&motor, t, speed, 240.0).unwrap();
            let omega = motor.omega(speed);
            assert!(
                motor.voltage_sq(op.id_a, op.iq_a, omega).sqrt()
                    <= motor.vmax(240.0) * (1.0 + 1e-9)
            );
            assert!(op.current_a <= 400.0 * (1.0 + 1e-9));
            // And the exact curve scan agrees it is the best feasible point.
            let curve = CurveLimits::new(&motor, op.torque_nm, omega, motor.vmax(240.0));
            let (lo, hi) = curve.domain();
            for k in 0..=2000 {
                let id = lo + (hi - lo) * k as f64 / 2000.0;
                if curve.violation(id) <= 0.0 {
                    let l = motor.objective_w(id, curve.iq(id), omega, 240.0);
                    assert!(
                        motor.objective_w(op.id_a, op.iq_a, omega, 240.0) <= l * (1.0 + 1e-9),
                        "{speed} rpm {t} Nm: scan id {id} beats it"
                    );
                }
            }
        }
    }
}

#[test]
fn bad_operating_inputs_are_typed_errors() {
    let motor = Motor::paper();
    assert_eq!(
        optimal_current(&motor, f64::NAN, 1000.0, 240.0),
        Err(SolveError::NonFinite { input: "torque_nm" })
    );
    assert_eq!(
        optimal_current(&motor, 1.0, f64::INFINITY, 240.0),
        Err(SolveError::NonFinite { input: "speed_rpm" })
    );
    assert_eq!(
        optimal_current(&motor, 1.0, 1000.0, f64::NAN),
        Err(SolveError::NonFinite { input: "vdc" })
    );
    assert_eq!(
        optimal_current(&motor, 1.0, 1000.0, 0.0),
        Err(SolveError::VdcNotPositive { vdc: 0.0 })
    );
    assert_eq!(
        optimal_current(&motor, 1.0, 1000.0, -5.0),
        Err(SolveError::VdcNotPositive { vdc: -5.0 })
    );
    assert_eq!(
        optimal_current(&motor, 1.0, 12_000.0, 240.0),
        Err(SolveError::SpeedBeyondMax {
            speed_rpm: 12_000.0,
            rpm_max: 11_000.0
        })
    );
    // A motor with psi_m/Ld > Imax has a finite top speed at a given voltage.
    let weak = Motor::new(MotorParams {
        drive: DriveParams {
            i_max: 100.0,
            ..MotorParams::PAPER.drive
        },
        ..MotorParams::PAPER
    })
    .unwrap();
    assert!(matches!(
        optimal_current(&weak, 1.0, 11_000.0, 60.0),
        Err(SolveError::NoFeasiblePoint { .. })
    ));
    assert!(
        SolveError::VdcNotPositive { vdc: 0.0 }
            .to_string()
            .contains("vdc")
    );
}

/// Fuzz finding (exact_solver): a positive but vanishing Vdc (6.4e-39 V) at 9000 rpm. Only
/// the zero-flux point meets such a limit; the solver returns it, derated to zero torque,
/// within the f64 resolution of zero flux (voltage ≤ 1e-9 V).
#[test]
fn vanishing_vdc_gives_the_zero_flux_point() {
    let motor = Motor::new(MotorParams {
        ld: 825e-6,
        psi_m: 0.11,
        ..MotorParams::PAPER
    })
    .unwrap();
    let op = optimal_current(&motor, -30.0, 9000.0, 6.43e-39).unwrap();
    assert!(op.derated && op.torque_nm.abs() < 1e-9);
    assert!(op.voltage_v <= 1e-9, "{op:?}");
    assert!((op.id_a + 0.11 / 825e-6).abs() < 1e-6);
}
