//! Temperature in the simulator: the plant at fixed temperatures with one table and with the
//! scheduled table set; the thermal network as the plant's temperature, which changes nothing
//! for a motor without temperature coefficients (the plant is remade carrying its state).
use lmc_core::{Motor, Temperatures};
use lmc_io::AnyMotor;
use lmc_io::thermal_file::ThermalSpec;
use lmc_sim::control::StrategyKind;
use lmc_sim::scenario::{self, ScenarioKind, ScenarioOptions};
use lmc_sim::sim::{PlantTemperature, TemperatureSetup, run};

fn motor(psi_coeff: f64, rs_coeff: f64) -> AnyMotor {
    let mut p = *Motor::paper().params();
    p.psi_m_temp_coeff = psi_coeff;
    p.drive.rs_temp_coeff = rs_coeff;
    AnyMotor::from(Motor::new(p).unwrap())
}

#[test]
fn hot_magnets_miss_the_torque_with_one_table_not_with_the_scheduled_set() {
    let runs =
        scenario::temperature_runs(&motor(-0.0011, 0.00393), StrategyKind::Lmc, 2000.0).unwrap();
    assert_eq!(runs.len(), 8);
    let mut at_150 = (0.0, 0.0);
    for (t, scheduled, cfg) in runs {
        let s = run(&cfg, None).unwrap();
        if scheduled {
            assert!(
                s.mean_torque_error_nm < 0.5,
                "{t} °C scheduled: {}",
                s.mean_torque_error_nm
            );
        }
        if t == 150.0 {
            if scheduled {
                at_150.1 = s.mean_torque_error_nm
            } else {
                at_150.0 = s.mean_torque_error_nm
            }
        }
    }
    // ψm 14 % low at 150 °C: the one table's torque falls short by several N·m.
    assert!(at_150.0 > 10.0 * at_150.1 && at_150.0 > 3.0, "{at_150:?}");
}

#[test]
fn the_thermal_plant_changes_nothing_without_temperature_coefficients_and_heats_otherwise() {
    let options = |thermal: bool| ScenarioOptions {
        speed_rpm: 6000.0,
        temperature: TemperatureSetup {
            plant: if thermal {
                PlantTemperature::Thermal {
                    spec: ThermalSpec::default(),
                    initial_c: 20.0,
                }
            } else {
                PlantTemperature::Reference
            },
            ..Default::default()
        },
        ..Default::default()
    };
    let m = motor(0.0, 0.0);
    let mut cfg = scenario::config(
        ScenarioKind::TorqueSteps,
        &m,
        StrategyKind::Lmc,
        &options(true),
    )
    .unwrap();
    cfg.duration_s = 2.5; // past two plant remakes (every 1 s)
    let mut reference = scenario::config(
        ScenarioKind::TorqueSteps,
        &m,
        StrategyKind::Lmc,
        &options(false),
    )
    .unwrap();
    reference.duration_s = 2.5;
    let (a, b) = (run(&cfg, None).unwrap(), run(&reference, None).unwrap());
    assert!(a.max_winding_c > 20.0 && a.end_magnet_c > 20.0, "{a:?}");
    assert!(
        (a.dc_j - b.dc_j).abs() <= 1e-9 * b.dc_j.abs(),
        "{} vs {}",
        a.dc_j,
        b.dc_j
    );
    // With copper's coefficient the heated winding costs copper loss.
    let hot = motor(0.0, 0.00393);
    let mut cfg = scenario::config(
        ScenarioKind::TorqueSteps,
        &hot,
        StrategyKind::Lmc,
        &options(true),
    )
    .unwrap();
    cfg.duration_s = 2.5;
    cfg.temperature.plant = PlantTemperature::Fixed(Temperatures {
        magnet_c: 20.0,
        winding_c: 120.0,
    });
    let c = run(&cfg, None).unwrap();
    assert!(
        c.copper_j > b.copper_j * 1.3,
        "{} vs {}",
        c.copper_j,
        b.copper_j
    );
}

/// A set with a winding axis: the controller's references follow its winding estimate (the
/// set's blend at both temperatures, bit for bit), and at a hot winding they lie nearer the
/// exact optimum of the hot motor than the references blended at a cold one.
#[test]
fn the_controller_blends_a_winding_axis_at_its_winding_estimate() {
    use lmc_core::MachineModel as _;
    use lmc_io::PerTickTable as _;
    use lmc_sim::control::Strategy;
    let mut p = *Motor::paper().params();
    (p.psi_m_temp_coeff, p.c_fe) = (-0.0011, 4.0);
    let m = AnyMotor::from(Motor::new(p).unwrap());
    let (magnet, winding) = ([20.0, 100.0], [-40.0, 180.0]);
    let mut s = Strategy::new_over(StrategyKind::Lmc, &m, Some(&magnet), &winding).unwrap();
    let set =
        lmc_io::owned::OwnedTables::generate_over(&m, None, None, Some(&magnet), &winding).unwrap();
    let (blend, _) = set.blend_at_temperatures(60.0, Some(170.0)).unwrap();
    let hot = m.at_temperatures(Some(60.0), Some(170.0)).unwrap();
    let mut nearer = 0;
    for (t, n) in [(60.0, 3000.0), (100.0, 2500.0), (150.0, 2000.0)] {
        s.set_temperatures(60.0, Some(170.0)).unwrap();
        let a = s.references(t, n, 240.0);
        let c = blend.lookup(t as f32, n as f32, 240.0);
        assert_eq!((a.id_a, a.iq_a), (f64::from(c.id_a), f64::from(c.iq_a)));
        s.set_temperatures(60.0, Some(-30.0)).unwrap();
        let cold = s.references(t, n, 240.0);
        let exact = hot.optimal_current(t, n, 240.0).unwrap();
        nearer += usize::from((a.id_a - exact.id_a).abs() < (cold.id_a - exact.id_a).abs());
    }
    assert_eq!(nearer, 3);
    // Without a winding estimate the set blends at the reference winding temperature.
    s.set_magnet_temp(61.0).unwrap();
    let (at_ref, _) = set.blend_at_temperatures(61.0, None).unwrap();
    let c = at_ref.lookup(100.0, 2500.0, 240.0);
    assert_eq!(s.references(100.0, 2500.0, 240.0).id_a, f64::from(c.id_a));
}
