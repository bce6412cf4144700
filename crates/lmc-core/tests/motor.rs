//! Motor parameter validation and the model's conventions.
use lmc_core::DriveParams;
use lmc_core::conventions::{electrical_speed_rad_s, vmax_from_vdc};
use lmc_core::error::ParamProblem;
use lmc_core::{Motor, MotorParams, Param};

fn err(p: MotorParams) -> lmc_core::ParamError {
    Motor::new(p).unwrap_err()
}

#[test]
fn each_bad_parameter_is_named() {
    let base = MotorParams::PAPER;
    let cases: Vec<(MotorParams, Param, ParamProblem)> = vec![
        (
            MotorParams { ld: -1e-6, ..base },
            Param::Ld,
            ParamProblem::NotPositive,
        ),
        (
            MotorParams { lq: 0.0, ..base },
            Param::Lq,
            ParamProblem::NotPositive,
        ),
        (
            MotorParams {
                drive: DriveParams {
                    rs: f64::NAN,
                    ..base.drive
                },
                ..base
            },
            Param::Rs,
            ParamProblem::NotFinite,
        ),
        (
            MotorParams {
                psi_m: f64::INFINITY,
                ..base
            },
            Param::PsiM,
            ParamProblem::NotFinite,
        ),
        (
            MotorParams {
                drive: DriveParams {
                    poles: 0,
                    ..base.drive
                },
                ..base
            },
            Param::Poles,
            ParamProblem::NotEvenPoleCount,
        ),
        (
            MotorParams {
                drive: DriveParams {
                    poles: 7,
                    ..base.drive
                },
                ..base
            },
            Param::Poles,
            ParamProblem::NotEvenPoleCount,
        ),
        (
            MotorParams {
                drive: DriveParams {
                    i_max: -400.0,
                    ..base.drive
                },
                ..base
            },
            Param::IMax,
            ParamProblem::NotPositive,
        ),
        (
            MotorParams {
                drive: DriveParams {
                    vdc: 0.0,
                    ..base.drive
                },
                ..base
            },
            Param::Vdc,
            ParamProblem::NotPositive,
        ),
        (
            MotorParams { c_fe: -0.1, ..base },
            Param::CFe,
            ParamProblem::Negative,
        ),
        (
            MotorParams {
                drive: DriveParams {
                    c_str: f64::NAN,
                    ..base.drive
                },
                ..base
            },
            Param::CStr,
            ParamProblem::NotFinite,
        ),
        (
            MotorParams { gamma: 9.0, ..base },
            Param::Gamma,
            ParamProblem::OutOfRange { min: 0.5, max: 3.0 },
        ),
        (
            MotorParams {
                drive: DriveParams {
                    rpm_max: 0.0,
                    ..base.drive
                },
                ..base
            },
            Param::RpmMax,
            ParamProblem::NotPositive,
        ),
        (
            MotorParams { ld: 900e-6, ..base },
            Param::Ld,
            ParamProblem::LdGreaterThanLq { lq: 835e-6 },
        ),
    ];
    for (p, param, problem) in cases {
        let e = err(p);
        assert_eq!(e.param, param);
        assert_eq!(e.problem, problem);
        assert!(
            e.to_string().contains(&format!("`{}`", param.name())),
            "{e}"
        );
    }
}

#[test]
fn zero_loss_coefficients_and_surface_pm_are_accepted() {
    assert!(
        Motor::new(MotorParams {
            c_fe: 0.0,
            drive: DriveParams {
                c_str: 0.0,
                ..MotorParams::PAPER.drive
            },
            ..MotorParams::PAPER
        })
        .is_ok()
    );
    assert!(
        Motor::new(MotorParams {
            ld: 835e-6,
            ..MotorParams::PAPER
        })
        .is_ok()
    );
    assert_eq!(Motor::paper().params(), &MotorParams::PAPER);
}

#[test]
fn conventions_electrical_speed_and_vmax() {
    // 6 poles: 1000 rpm = 104.72 rad/s mechanical = 314.16 rad/s electrical.
    assert!((electrical_speed_rad_s(1000.0, 6) - 100.0 * std::f64::consts::PI).abs() < 1e-9);
    assert!((vmax_from_vdc(240.0_f64) - 138.564_064_605_510_2).abs() < 1e-9);
}

#[test]
fn loss_breakdown_equals_k_form_of_eq9() {
    let motor = Motor::new(MotorParams::STRONG_IRON_LOSS).unwrap();
    for (id, iq, speed) in [
        (-100.0, 150.0, 3000.0),
        (0.0, 0.0, 6000.0),
        (-250.0, 300.0, -1500.0),
    ] {
        let omega = motor.omega(speed);
        let b = motor.loss(id, iq, omega);
        let k = motor.loss_coefficients(omega);
        assert!((b.total_w - k.total(id, iq)).abs() < 1e-9 * (1.0 + b.total_w));
        assert!((b.total_w - (b.copper_w + b.iron_w + b.stray_w)).abs() < 1e-9 * (1.0 + b.total_w));
        assert!((b.copper_w - 1.5 * 9.5e-3 * (id * id + iq * iq)).abs() < 1e-9);
    }
}

#[test]
fn torque_and_voltage_equations() {
    let motor = Motor::paper();
    let m = motor.machine();
    // eq. 5 with p = 6: T = 4.5 (ψm iq + (Ld − Lq) id iq)
    let t = m.torque(-100.0, 200.0);
    assert!((t - 4.5 * (0.074 * 200.0 + (375e-6 - 835e-6) * -100.0 * 200.0)).abs() < 1e-12);
    // eqs. 3–4
    let omega = 1000.0;
    let (vd, vq) = motor.steady_state_voltage(-100.0, 200.0, omega);
    assert!((vd + omega * 835e-6 * 200.0).abs() < 1e-12);
    assert!((vq - omega * (375e-6 * -100.0 + 0.074)).abs() < 1e-12);
}
