//! The magnet-temperature estimators in the simulator, on a real inverter: judged against
//! the plant's own thermal network, which the controller believes 30 % off; the inverter's
//! voltage errors checked against their fundamental, and the energy balance kept.
use lmc_core::{Motor, MotorParams};
use lmc_io::AnyMotor;
use lmc_io::thermal_file::ThermalSpec;
use lmc_sim::control::StrategyKind;
use lmc_sim::estimation::EstimatorKind;
use lmc_sim::estimator_scenario::mismatched;
use lmc_sim::inverter::VoltageErrors;
use lmc_sim::scenario::{self, ScenarioKind, ScenarioOptions};
use lmc_sim::sim::{PlantTemperature, TemperatureSetup, run};
use nalgebra::Vector2;

fn ndfeb(p: MotorParams) -> AnyMotor {
    AnyMotor::from(
        Motor::new(MotorParams {
            psi_m_temp_coeff: -0.0011,
            ..p
        })
        .unwrap(),
    )
}

fn heated(estimator: EstimatorKind, corner: (f64, f64), soak_c: f64) -> TemperatureSetup {
    let spec = ThermalSpec::default();
    TemperatureSetup {
        plant: PlantTemperature::Thermal {
            spec,
            initial_c: soak_c,
        },
        scheduled_c: Some(vec![-40.0, 20.0, 80.0, 150.0]),
        estimator,
        controller_thermal: Some(mismatched(&spec.params, corner.0, corner.1)),
        ..Default::default()
    }
}

#[test]
fn fused_estimate_stays_within_5_k_of_the_plant_on_a_us06_at_both_corners_and_a_hot_restart() {
    for (p, corner, soak) in [
        (MotorParams::PAPER, (1.3, 0.8), 65.0),
        (MotorParams::STRONG_IRON_LOSS, (0.75, 1.2), 65.0),
        (MotorParams::PAPER, (0.75, 1.2), 90.0),
    ] {
        let o = ScenarioOptions {
            cycle: "us06",
            temperature: heated(EstimatorKind::Fused, corner, soak),
            ..Default::default()
        };
        let mut cfg =
            scenario::config(ScenarioKind::DriveCycle, &ndfeb(p), StrategyKind::Lmc, &o).unwrap();
        cfg.log_every = 0;
        assert!(
            cfg.inverter.errors.is_some(),
            "an estimator faces a real inverter"
        );
        let s = run(&cfg, None).unwrap();
        let [fused, thermal, flux] = s.estimates;
        println!(
            "c_fe {} corner {corner:?} soak {soak}: magnet max {:.0} C; fused {:.2}/{:.2} thermal {:.2}/{:.2} flux {:.2}/{:.2} K; torque {:.3} %",
            p.c_fe,
            s.max_magnet_c,
            fused.magnet_worst_k,
            fused.magnet_rms_k,
            thermal.magnet_worst_k,
            thermal.magnet_rms_k,
            flux.magnet_worst_k,
            flux.magnet_rms_k,
            100.0 * s.reference_torque.mean_relative()
        );
        assert!(fused.steps > 5000, "judged after the first minute");
        assert!(fused.magnet_worst_k <= 5.0, "{fused:?}");
        assert!(
            thermal.magnet_worst_k > 2.0 * fused.magnet_worst_k,
            "{thermal:?}"
        );
        assert!(
            s.reference_torque.mean_relative() < 0.005,
            "{:?}",
            s.reference_torque
        );
        assert!(
            s.energy_balance_error().abs() < 1e-4,
            "{}",
            s.energy_balance_error()
        );
    }
}

#[test]
fn the_truth_needs_no_estimator_and_an_ideal_inverter_stays_the_default() {
    let o = ScenarioOptions::default();
    let m = ndfeb(MotorParams::PAPER);
    let cfg = scenario::config(ScenarioKind::TorqueSteps, &m, StrategyKind::Lmc, &o).unwrap();
    assert!(cfg.inverter.errors.is_none());
    let o = ScenarioOptions {
        dead_time_s: Some(3e-6),
        ..Default::default()
    };
    let cfg = scenario::config(ScenarioKind::TorqueSteps, &m, StrategyKind::Lmc, &o).unwrap();
    let e = cfg.inverter.errors.unwrap();
    assert_eq!(
        (e.dead_time_s, e.compensated_dead_time_s),
        (3e-6, 0.8 * 3e-6)
    );
    for bad in [-1e-6, f64::NAN, 1.0] {
        let o = ScenarioOptions {
            dead_time_s: Some(bad),
            ..Default::default()
        };
        let err = scenario::config(ScenarioKind::TorqueSteps, &m, StrategyKind::Lmc, &o);
        assert!(err.unwrap_err().to_string().contains("dead_time_s"));
    }
}

#[test]
fn the_dead_time_error_has_the_square_waves_fundamental_along_the_current() {
    // Per phase a square wave of ±(t_d·f_sw·Vdc + vce0) against the current's sign: its
    // fundamental is (4/π) times that, along the current vector (averaged over the angle).
    let p = lmc_core::inverter::InverterParams::for_rating(400.0, 240.0);
    let e = VoltageErrors {
        ripple_a: 1e-3,
        ..VoltageErrors::new(2e-6, 400.0)
    };
    let i = Vector2::new(-120.0, 200.0);
    let n = 3600;
    let mean = (0..n)
        .map(|k| e.loss_dq(&p, i, std::f64::consts::TAU * k as f64 / n as f64, 240.0))
        .fold(Vector2::zeros(), |a, v| a + v)
        / n as f64;
    let want = 4.0 / std::f64::consts::PI * (2e-6 * 8e3 * 240.0 + 1.5);
    assert!((mean.norm() - want).abs() < 0.01 * want, "{mean} vs {want}");
    assert!(mean.normalize().dot(&i.normalize()) > 0.9999);
    let residual = e.loss_dq(&p, i, 0.3, 240.0) - e.compensation_dq(&p, i, 0.3, 240.0);
    assert!(residual.norm() < 0.3 * e.loss_dq(&p, i, 0.3, 240.0).norm());
}
