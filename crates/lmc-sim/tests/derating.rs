//! Thermal derating in the simulated drive: a motor held at a heavy torque heats past its
//! limits without derating and stays at or below them with it (for either limit, on
//! motors with ψm/Ld inside and outside the current circle); a cold motor is never derated
//! and runs exactly as without.
use lmc_core::derating::{DEFAULT_BAND_K, ThermalDerating};
use lmc_core::rating::ThermalLimits;
use lmc_core::thermal::ThermalParams;
use lmc_core::{MachineModel, Motor};
use lmc_io::AnyMotor;
use lmc_io::thermal_file::ThermalSpec;
use lmc_sim::control::StrategyKind;
use lmc_sim::scenario::{self, ScenarioKind, ScenarioOptions};
use lmc_sim::sim::{Mechanics, PlantTemperature, Summary, run};

/// The paper motor, or one with ψm/Ld outside the current circle; both temperature-dependent.
fn motor(outside: bool) -> AnyMotor {
    let mut p = *Motor::paper().params();
    p.psi_m_temp_coeff = -0.0011;
    if outside {
        p.psi_m = 0.19;
        p.drive.rpm_max = 5000.0;
    }
    AnyMotor::from(Motor::new(p).unwrap())
}

/// A network 20× lighter than the traction default (heats in tens of seconds).
fn light_network() -> ThermalParams<f64> {
    let d = ThermalParams::TRACTION_DEFAULT;
    ThermalParams {
        c_winding_j_per_k: d.c_winding_j_per_k / 20.0,
        c_magnet_j_per_k: d.c_magnet_j_per_k / 20.0,
        c_housing_j_per_k: d.c_housing_j_per_k / 20.0,
        ..d
    }
}

/// `share` of the envelope held at `speed_rpm` for `duration_s` from 60 °C.
fn hold(
    m: &AnyMotor,
    (network, limits): (ThermalParams<f64>, ThermalLimits),
    derate: bool,
    (speed_rpm, share, duration_s): (f64, f64, f64),
) -> Summary {
    let spec = ThermalSpec {
        params: network,
        coolant_temp_c: 60.0,
        limits,
    };
    let mut options = ScenarioOptions {
        speed_rpm,
        ..Default::default()
    };
    options.temperature.plant = PlantTemperature::Thermal {
        spec,
        initial_c: 60.0,
    };
    options.temperature.derating =
        derate.then(|| ThermalDerating::new(spec.limits, DEFAULT_BAND_K).unwrap());
    let mut cfg =
        scenario::config(ScenarioKind::TorqueSteps, m, StrategyKind::Lmc, &options).unwrap();
    let envelope = m.max_torque(speed_rpm, m.drive().vdc).unwrap().torque_nm;
    cfg.mechanics = Mechanics::Dynamo {
        speed_rpm: vec![(0.0, speed_rpm)],
        torque_nm: vec![(0.0, share * envelope)],
    };
    cfg.duration_s = duration_s;
    run(&cfg, None).unwrap()
}

#[test]
fn derating_keeps_a_hot_drive_within_its_limits() {
    let magnet_115 = ThermalLimits {
        magnet_max_c: 115.0,
        ..ThermalLimits::DEFAULT
    };
    for (outside, limits, point, binding) in [
        (
            false,
            ThermalLimits::DEFAULT,
            (2000.0, 0.95, 40.0),
            "winding",
        ),
        (true, ThermalLimits::DEFAULT, (3000.0, 0.9, 40.0), "winding"),
        (false, magnet_115, (7000.0, 0.9, 40.0), "magnet"),
    ] {
        let m = motor(outside);
        let net = (light_network(), limits);
        // Idling at this speed is sustainable (its S1 rating is above zero): what derating
        // can keep within the limits (it cannot cool below the idle loss).
        let setup = lmc_core::rating::RatingSetup {
            network: net.0,
            coolant_c: 60.0,
            limits,
            vdc: m.drive().vdc,
        };
        let corners = lmc_core::rating::HeatCorners::new(&m, &setup).unwrap();
        let s1 = lmc_core::rating::rated_torque(
            &corners,
            &setup,
            lmc_core::rating::Hold::Continuous,
            point.0,
        )
        .unwrap();
        assert!(s1.torque_nm > 0.0, "{s1:?}");
        let free = hold(&m, net, false, point);
        let derated = hold(&m, net, true, point);
        let over = |s: &Summary| {
            (s.max_winding_c - limits.winding_max_c).max(s.max_magnet_c - limits.magnet_max_c)
        };
        assert!(over(&free) > 5.0, "not hot enough to test: {free:?}");
        assert!(
            over(&derated) <= 0.0,
            "derated, yet beyond a limit by {} K",
            over(&derated)
        );
        assert!(
            derated.derated_s > 1.0 && free.derated_s == 0.0,
            "{}",
            derated.derated_s
        );
        // It does only what it must: the torque falls to zero at the limit, so the drive
        // settles inside the band, not far below it.
        assert!(over(&derated) > -DEFAULT_BAND_K, "{}", over(&derated));
        let magnet_over = free.max_magnet_c - limits.magnet_max_c;
        let which = if magnet_over > free.max_winding_c - limits.winding_max_c {
            "magnet"
        } else {
            "winding"
        };
        assert_eq!(which, binding, "{free:?}");
    }
}

#[test]
fn a_cold_motor_is_never_derated() {
    let m = motor(false);
    let point = (2000.0, 0.9, 3.0);
    let net = (ThermalParams::TRACTION_DEFAULT, ThermalLimits::DEFAULT);
    let on = hold(&m, net, true, point);
    let off = hold(&m, net, false, point);
    assert_eq!(on.derated_s, 0.0);
    assert_eq!(on.dc_j, off.dc_j, "derating changed a cold run");
    assert!(on.max_winding_c < 100.0, "{on:?}");
}

/// The case: US06 twice on the fuel cell, heated from 25 °C with the set over
/// −40/20/80/150 °C, the paper motor with NdFeB magnets and the default network: the magnets
/// pass 150 °C without derating and stay at or below it with it.
#[test]
fn a_repeated_us06_keeps_the_magnets_at_their_limit() {
    let m = motor(false);
    let run_with = |derate: bool| {
        let spec = ThermalSpec::default();
        let mut options = ScenarioOptions {
            cycle: "us06",
            fuel_cell: true,
            repeat: 2,
            ..Default::default()
        };
        options.temperature.plant = PlantTemperature::Thermal {
            spec,
            initial_c: 25.0,
        };
        options.temperature.scheduled_c = Some(vec![-40.0, 20.0, 80.0, 150.0]);
        options.temperature.derating =
            derate.then(|| ThermalDerating::new(spec.limits, DEFAULT_BAND_K).unwrap());
        let cfg =
            scenario::config(ScenarioKind::DriveCycle, &m, StrategyKind::Lmc, &options).unwrap();
        run(&cfg, None).unwrap()
    };
    let (free, derated) = (run_with(false), run_with(true));
    println!(
        "magnets max {:.1} °C free, {:.1} °C derated ({:.1} s derated)",
        free.max_magnet_c, derated.max_magnet_c, derated.derated_s
    );
    assert!(free.max_magnet_c > 160.0, "{}", free.max_magnet_c);
    assert!(derated.max_magnet_c <= 150.0, "{}", derated.max_magnet_c);
    assert!(derated.derated_s > 0.0);
}
