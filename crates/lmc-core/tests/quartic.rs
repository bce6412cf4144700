//! The quartic of eq. 17 against its definition and against a brute-force scan of the loss
//! along constant-torque curves (the paper's check: "the two results agree").
mod common;

use common::{branch_end, iq_on_curve, loss_w, motors, scan_min};
use lmc_core::constant::loss::LossCoefficients;
use lmc_core::constant::quartic::{Quartic, interior_optimum_id, loss_slope_on_curve, mtpa_id};
use lmc_core::{Motor, MotorParams};

#[test]
fn quartic_equals_k3_u3_times_loss_slope() {
    for (_, motor) in motors() {
        let m = motor.machine();
        for speed in [0.0, 1500.0, 6000.0, 11000.0] {
            let k = motor.loss_coefficients(motor.omega(speed));
            for torque in [0.0, 40.0, -120.0, 260.0] {
                let q = Quartic::new(&m, &k, torque);
                for id in [-380.0, -200.0, -50.0, 0.0, 60.0] {
                    let (h, _) = loss_slope_on_curve(&m, &k, torque, id);
                    let u = m.torque_factor(id);
                    let expect = m.torque_const.powi(3) * u.powi(3) * h;
                    let scale = q.a.abs() * 4e8
                        + q.b.abs() * 8e6
                        + q.c.abs() * 4e4
                        + q.d.abs() * 200.0
                        + q.e.abs()
                        + 1e-30;
                    assert!(
                        (q.eval(id) - expect).abs() <= 1e-10 * scale,
                        "f({id}) = {} vs {expect}",
                        q.eval(id)
                    );
                }
            }
        }
    }
}

#[test]
fn printed_coefficient_a_matches_the_derivation() {
    // The paper's A survived the OCR: A = 27p³/64 (Ld−Lq)³ (3rs + 2c_str ω² + 2c_fe ω^γ Ld²).
    let motor = Motor::paper();
    let p = *motor.params();
    let omega = motor.omega(3000.0);
    let k = motor.loss_coefficients(omega);
    let q = Quartic::new(&motor.machine(), &k, 100.0);
    let poles = f64::from(p.drive.poles);
    let printed_a = 27.0 * poles.powi(3) / 64.0
        * (p.ld - p.lq).powi(3)
        * (3.0 * p.drive.rs
            + 2.0 * p.drive.c_str * omega * omega
            + 2.0 * p.c_fe * omega.powf(p.gamma) * p.ld * p.ld);
    assert!((q.a - printed_a).abs() <= 1e-12 * printed_a.abs());
    // And the torque terms of E: −(9p/4)ΔL rs T² − (3p/2)ΔL c_str ω² T² − (3p/2)ΔL c_fe ω^γ Lq² T².
    let t: f64 = 100.0;
    let dl = p.ld - p.lq;
    let printed_e_torque = -(9.0 * poles / 4.0) * dl * p.drive.rs * t * t
        - (3.0 * poles / 2.0) * dl * p.drive.c_str * omega * omega * t * t
        - (3.0 * poles / 2.0) * dl * p.c_fe * omega.powf(p.gamma) * p.lq * p.lq * t * t;
    let q0 = Quartic::new(&motor.machine(), &k, 0.0);
    assert!(((q.e - q0.e) - printed_e_torque).abs() <= 1e-12 * printed_e_torque.abs());
}

/// The paper's check, made quantitative: root of the quartic vs a brute-force scan of the
/// loss along each torque curve, for three motors over torque and speed.
#[test]
fn quartic_root_matches_brute_force_scan() {
    let mut worst_id: f64 = 0.0;
    let mut worst_excess: f64 = 0.0;
    let mut cases = 0;
    for (name, motor) in motors() {
        let m = motor.machine();
        let hi = branch_end(&motor);
        for speed in [
            0.0, 500.0, 1000.0, 2000.0, 3000.0, 4500.0, 6000.0, 8000.0, 11000.0,
        ] {
            let omega = motor.omega(speed);
            let k = motor.loss_coefficients(omega);
            for torque in [0.0, 5.0, 20.0, 60.0, 100.0, 150.0, 200.0, 265.0, -80.0] {
                let id = interior_optimum_id(&m, &k, torque);
                let loss = |x: f64| loss_w(&motor, x, iq_on_curve(&motor, torque, x), omega);
                // Unconstrained scan over a wide range of the physical branch.
                let (id_scan, loss_scan) =
                    scan_min(-1500.0, hi, 20_000, |x| Some(loss(x))).unwrap();
                let d = (id - id_scan).abs();
                let excess = (loss(id) - loss_scan) / loss_scan.max(1e-9);
                assert!(
                    d < 0.02,
                    "{name} {speed} rpm {torque} Nm: quartic id {id} vs scan {id_scan}"
                );
                assert!(
                    excess < 1e-9,
                    "{name} {speed} rpm {torque} Nm: quartic loss exceeds scan by {excess}"
                );
                worst_id = worst_id.max(d);
                worst_excess = worst_excess.max(excess);
                cases += 1;
            }
        }
    }
    println!(
        "quartic vs scan: {cases} cases, worst |id diff| = {worst_id:.2e} A, worst excess loss = {worst_excess:.2e} (relative)"
    );
}

#[test]
fn paper_motor_optimum_is_near_mtpa_strong_iron_loss_is_not() {
    let t = 100.0;
    let s = 3000.0;
    let paper = Motor::paper();
    let strong = Motor::new(MotorParams::STRONG_IRON_LOSS).unwrap();
    let shift = |motor: &Motor| {
        let m = motor.machine();
        let k = motor.loss_coefficients(motor.omega(s));
        interior_optimum_id(&m, &k, t) - mtpa_id(&m, t)
    };
    let a = shift(&paper);
    let b = shift(&strong);
    // Measured: -0.60 A at 3000 rpm, 100 N·m (Table 2 iron loss is only a few watts).
    assert!(a < 0.0 && a > -1.0, "paper motor: optimum {a} A from MTPA");
    assert!(b < -20.0, "strong iron loss: optimum only {b} A from MTPA");
}

#[test]
fn mtpa_is_the_least_current_on_the_torque_curve() {
    let motor = Motor::paper();
    let m = motor.machine();
    for torque in [1.0, 30.0, 100.0, 200.0, 265.0] {
        let id = mtpa_id(&m, torque);
        let (id_scan, _) = scan_min(-400.0, 0.0, 20_000, |x| {
            let iq = iq_on_curve(&motor, torque, x);
            Some(x * x + iq * iq)
        })
        .unwrap();
        assert!(
            (id - id_scan).abs() < 0.01,
            "T {torque}: mtpa {id} vs scan {id_scan}"
        );
    }
}

#[test]
fn surface_pm_degenerates_to_closed_form() {
    let motor = Motor::new(MotorParams {
        ld: 600e-6,
        lq: 600e-6,
        ..MotorParams::STRONG_IRON_LOSS
    })
    .unwrap();
    let m = motor.machine();
    let k: LossCoefficients<f64> = motor.loss_coefficients(motor.omega(4000.0));
    let q = Quartic::new(&m, &k, 50.0);
    assert_eq!(q.a, 0.0);
    assert_eq!(q.b, 0.0);
    assert_eq!(q.c, 0.0);
    let id = interior_optimum_id(&m, &k, 50.0);
    assert!((id + k.k3 / (2.0 * k.k1)).abs() < 1e-9);
}

#[test]
fn f32_root_agrees_with_f64() {
    let motor = Motor::new(MotorParams::STRONG_IRON_LOSS).unwrap();
    let m64 = motor.machine();
    let m32 = m64.to_f32();
    for speed in [1000.0, 5000.0, 11000.0] {
        let k = motor.loss_coefficients(motor.omega(speed));
        let k32 = LossCoefficients {
            k1: k.k1 as f32,
            k2: k.k2 as f32,
            k3: k.k3 as f32,
            k4: k.k4 as f32,
        };
        for torque in [0.0, 10.0, 100.0, 250.0] {
            let a = interior_optimum_id(&m64, &k, torque);
            let b = interior_optimum_id(&m32, &k32, torque as f32);
            assert!(
                (a - f64::from(b)).abs() < 1e-3 * (1.0 + a.abs()),
                "{a} vs {b}"
            );
        }
    }
}
