//! The simulator: current tracking, energy balance, the voltage limit under a Vdc sag, the
//! loss ordering of strategies, and MCAP logs read back.
use lmc_core::MachineModel;
use std::path::Path;

mod common;
use common::{f, read_topic};

use lmc_core::{Motor, MotorParams};
use lmc_io::AnyMotor;
use lmc_sim::control::StrategyKind;
use lmc_sim::data::DataSource;
use lmc_sim::log::{CHANNELS, McapLog};
use lmc_sim::plant::{expm2, expm2_reference};
use lmc_sim::scenario::{self, ScenarioOptions};
use lmc_sim::sim::run;
use nalgebra::Matrix2;

#[test]
fn closed_form_exponential_matches_nalgebra() {
    let motor = Motor::paper();
    let p = motor.params();
    for omega in [0.0, 10.0, 500.0, 3456.0, -2000.0] {
        let a = Matrix2::new(
            -p.drive.rs / p.ld,
            omega * p.lq / p.ld,
            -omega * p.ld / p.lq,
            -p.drive.rs / p.lq,
        );
        let (x, y) = (expm2(&a, 125e-6), expm2_reference(&a, 125e-6));
        assert!((x - y).norm() < 1e-12, "ω = {omega}: {x} vs {y}");
    }
    let real = Matrix2::new(-3.0, 1.0, 0.5, -2.0); // real eigenvalues: the hyperbolic branch
    assert!((expm2(&real, 0.7) - expm2_reference(&real, 0.7)).norm() < 1e-12);
}

#[test]
fn torque_step_settles_and_energy_balances() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("steps.mcap");
    let motor = Motor::paper();
    let cfg = scenario::torque_steps(&AnyMotor::from(motor), StrategyKind::Lmc, 2000.0).unwrap();
    let mut log = McapLog::create(&path).unwrap();
    let s = run(&cfg, Some(&mut log)).unwrap();
    log.finish().unwrap();
    // The log is an ordinary output file, readable as tablegen's are (not tempfile's 0600).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o644, "{mode:o}");
    }
    // Energy balance: the paper's measured loss equals the model's loss plus stored energy.
    assert!(
        s.energy_balance_error().abs() < 1e-5,
        "energy balance error {}",
        s.energy_balance_error()
    );
    assert!(s.dc_j > 0.0 && s.shaft_j > 0.0 && s.motor_loss_j() > 0.0);
    // Step at t = 0.25 s (25 % -> 50 % of the envelope): iq within 2 % of the step size
    // within 3 ms, and within 0.5 A in steady state before the next step.
    let meas = read_topic(&path, "/plant/current");
    let refs = read_topic(&path, "/control/current_ref");
    assert_eq!(meas.len(), refs.len());
    assert_eq!(meas.len() as u64 * CHANNELS.len() as u64, s.messages);
    let at = |t: f64| meas.iter().position(|m| m.0 >= t).unwrap();
    let (k0, k1) = (at(0.25), at(0.449));
    let iq_ref = f(&refs[k0 + 20].1, "iq_a");
    let iq_before = f(&meas[k0 - 1].1, "iq_a");
    let step = (iq_ref - iq_before).abs();
    assert!(step > 30.0, "step {step}");
    let settled = (k0..k1)
        .find(|&k| (k..k1).all(|j| (f(&meas[j].1, "iq_a") - iq_ref).abs() <= 0.02 * step))
        .unwrap();
    let settle_s = meas[settled].0 - meas[k0].0;
    println!(
        "iq step {step:.1} A settles to 2 % in {:.2} ms",
        settle_s * 1e3
    );
    assert!(settle_s < 3e-3, "settling {settle_s} s");
    let ss = (f(&meas[k1].1, "iq_a") - iq_ref).abs();
    assert!(ss < 0.5, "steady-state error {ss} A");
}

#[test]
fn vdc_sag_keeps_references_inside_the_shrunken_ellipse() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sag.mcap");
    let motor = Motor::paper();
    let m = motor.machine();
    let cfg = scenario::vdc_sag(&AnyMotor::from(motor), StrategyKind::Lmc).unwrap();
    let mut log = McapLog::create(&path).unwrap();
    run(&cfg, Some(&mut log)).unwrap();
    log.finish().unwrap();
    let refs = read_topic(&path, "/control/current_ref");
    let volts = read_topic(&path, "/control/voltage");
    let dc = read_topic(&path, "/dc_link");
    let omega = motor.omega(3000.0);
    let mut limited = 0;
    for ((r, v), d) in refs.iter().zip(&volts).zip(&dc) {
        let vdc = f(&d.1, "vdc_v");
        let vmax = vdc / 3f64.sqrt();
        // The inverter never applies more than Vdc/√3 (one period late, so allow the
        // previous period's Vdc: it only falls).
        assert!(f(&v.1, "vd_v").hypot(f(&v.1, "vq_v")) <= vmax * 1.001 + 0.5);
        // The references always fit the ellipse of the measured Vdc.
        let flux = m.flux_sq(f(&r.1, "id_a"), f(&r.1, "iq_a")).sqrt();
        assert!(
            omega * flux <= vmax * (1.0 + 1e-5),
            "reference outside the ellipse at t = {}",
            r.0
        );
        if r.0 > 0.15 && (f(&r.1, "flags") as u16) & lmc_core::Flags::VOLTAGE_LIMITED.bits() != 0 {
            limited += 1;
        }
    }
    assert!(
        limited > 100,
        "after the sag the references should sit on the 210 V ellipse"
    );
}

#[test]
fn lmc_loses_less_than_mtpa_on_the_strong_iron_motor() {
    let motor = Motor::new(MotorParams::STRONG_IRON_LOSS).unwrap();
    let lmc = run(
        &scenario::torque_steps(&AnyMotor::from(motor), StrategyKind::Lmc, 2000.0).unwrap(),
        None,
    )
    .unwrap();
    let mtpa = run(
        &scenario::torque_steps(&AnyMotor::from(motor), StrategyKind::Mtpa, 2000.0).unwrap(),
        None,
    )
    .unwrap();
    let exact = run(
        &scenario::torque_steps(&AnyMotor::from(motor), StrategyKind::Exact, 2000.0).unwrap(),
        None,
    )
    .unwrap();
    println!(
        "strong iron, torque-steps 2000 rpm: loss lmc {:.2} J, exact {:.2} J, mtpa {:.2} J",
        lmc.motor_loss_j(),
        exact.motor_loss_j(),
        mtpa.motor_loss_j()
    );
    assert!(lmc.motor_loss_j() < 0.97 * mtpa.motor_loss_j());
    assert!((lmc.motor_loss_j() / exact.motor_loss_j() - 1.0).abs() < 0.01);
}

#[test]
fn drive_cycle_data_loads_and_a_short_run_is_sane() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data");
    let paper = AnyMotor::from(Motor::paper());
    let o = |cycle| ScenarioOptions {
        cycle,
        data: DataSource::Dir(&data),
        ..Default::default()
    };
    let mut cfg = scenario::drive_cycle(&paper, StrategyKind::Lmc, &o("udds")).unwrap();
    cfg.duration_s = 60.0;
    let s = run(&cfg, None).unwrap();
    assert!(s.dc_j > 0.0 && s.energy_balance_error().abs() < 1e-4);
    let err = scenario::drive_cycle(&paper, StrategyKind::Lmc, &o("nope")).unwrap_err();
    assert!(err.to_string().contains("unknown cycle `nope`"), "{err}");
}

/// The built-in data are the files of `data/`, parsed alike.
#[test]
fn builtin_data_equal_the_data_folder() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data");
    let (b, d) = (DataSource::Builtin, DataSource::Dir(&dir));
    for (name, file, text) in lmc_sim::data::CYCLES {
        assert_eq!(
            std::fs::read_to_string(dir.join("cycles").join(file)).unwrap(),
            text
        );
        assert_eq!(b.cycle(name).unwrap().points, d.cycle(name).unwrap().points);
    }
    assert_eq!(b.vehicle().unwrap(), d.vehicle().unwrap());
    assert_eq!(b.fuel_cell().unwrap(), d.fuel_cell().unwrap());
}

/// `vdc` makes the DC link stiff and the table is made at it; `gear_ratio` rescales the
/// motor speed of the same trace (speed ∝ ratio at equal wheel speed); bad values are errors.
#[test]
fn drive_cycle_options_stiff_dc_link_and_gear_ratio() {
    let paper = AnyMotor::from(Motor::paper());
    let base = ScenarioOptions {
        cycle: "udds",
        ..Default::default()
    };
    let stiff = ScenarioOptions {
        vdc: Some(200.0),
        ..base.clone()
    };
    let cfg = scenario::drive_cycle(&paper, StrategyKind::Lmc, &stiff).unwrap();
    assert!(matches!(cfg.dc_link, lmc_sim::dclink::DcLink::Constant(v) if v == 200.0));
    assert_eq!(cfg.motor.drive().vdc, 200.0);
    // By default the link is stiff at the motor's own vdc; `fuel_cell` asks for the stack,
    // whose open-circuit voltage the table is made at; both at once are an error.
    let own = scenario::drive_cycle(&paper, StrategyKind::Lmc, &base).unwrap();
    let vdc = paper.drive().vdc;
    assert!(matches!(own.dc_link, lmc_sim::dclink::DcLink::Constant(v) if v == vdc));
    let stack = ScenarioOptions {
        fuel_cell: true,
        ..base.clone()
    };
    let cfg = scenario::drive_cycle(&paper, StrategyKind::Lmc, &stack).unwrap();
    let lmc_sim::dclink::DcLink::FuelCell(fc) = &cfg.dc_link else {
        panic!("fuel_cell asks for the stack");
    };
    assert_eq!(cfg.motor.drive().vdc, fc.open_circuit_voltage());
    let both = ScenarioOptions {
        fuel_cell: true,
        ..stiff.clone()
    };
    let e = scenario::drive_cycle(&paper, StrategyKind::Lmc, &both).unwrap_err();
    assert!(e.to_string().contains("exclude each other"), "{e}");
    let veh = |o: &ScenarioOptions<'_>| match scenario::drive_cycle(&paper, StrategyKind::Lmc, o)
        .unwrap()
        .mechanics
    {
        lmc_sim::sim::Mechanics::Vehicle(v) => v.vehicle,
        _ => panic!("a drive cycle has a vehicle"),
    };
    let v0 = veh(&base);
    let r0 = v0.gear_over_radius * v0.wheel_radius_m.unwrap();
    let v1 = veh(&ScenarioOptions {
        gear_ratio: Some(2.0 * r0),
        ..base.clone()
    });
    assert!((v1.gear_over_radius / v0.gear_over_radius - 2.0).abs() < 1e-12);
    for bad in [0.0, -1.0, f64::NAN] {
        let o = ScenarioOptions {
            gear_ratio: Some(bad),
            ..base.clone()
        };
        let e = scenario::drive_cycle(&paper, StrategyKind::Lmc, &o).unwrap_err();
        assert!(e.to_string().contains("gear_ratio"), "{e}");
    }
    let o = ScenarioOptions {
        vehicle_toml: Some("[vehicle]\n"),
        ..base
    };
    assert!(scenario::drive_cycle(&paper, StrategyKind::Lmc, &o).is_err());
}

/// Faults: the run goes on, nothing becomes NaN, the inverter never applies more than
/// Vdc/√3, references stay within the current limit and the trouble is flagged.
#[test]
fn faults_keep_the_simulation_bounded_and_flagged() {
    use lmc_sim::dclink::DcLink;
    use lmc_sim::sim::Faults;
    let motor = Motor::paper();
    let check = |name: &str, s: &lmc_sim::sim::Summary| {
        for v in [
            s.dc_j,
            s.shaft_j,
            s.copper_j,
            s.iron_j,
            s.stray_j,
            s.measured_loss_j,
            s.rms_tracking_a,
            s.max_current_a,
        ] {
            assert!(v.is_finite(), "{name}: non-finite summary {s:?}");
        }
        assert!(
            s.max_applied_ratio <= 1.0 + 1e-9,
            "{name}: applied voltage over the limit"
        );
        assert!(
            s.max_reference_a <= 400.0 * (1.0 + 1e-6),
            "{name}: reference beyond the current limit"
        );
    };
    // Vdc collapsing to near zero at 3000 rpm, 80 N·m.
    let collapse = scenario::dynamo(
        &AnyMotor::from(motor),
        StrategyKind::Lmc,
        vec![(0.0, 3000.0)],
        vec![(0.0, 80.0)],
        DcLink::Profile(vec![(0.0, 240.0), (0.05, 240.0), (0.07, 0.5), (0.2, 0.5)]),
        0.2,
    );
    let s = run(&collapse, None).unwrap();
    check("vdc collapse", &s);
    assert!(s.voltage_limited_refreshes > 0);
    // A NaN torque command.
    let nan = scenario::dynamo(
        &AnyMotor::from(motor),
        StrategyKind::Lmc,
        vec![(0.0, 2000.0)],
        vec![(0.0, 50.0), (0.05, f64::NAN), (0.1, 50.0)],
        DcLink::Constant(240.0),
        0.15,
    );
    let s = run(&nan, None).unwrap();
    check("nan torque", &s);
    assert!(
        s.invalid_input_refreshes >= 40,
        "NaN command not flagged: {}",
        s.invalid_input_refreshes
    );
    // A speed above rpm_max.
    let over = scenario::dynamo(
        &AnyMotor::from(motor),
        StrategyKind::Lmc,
        vec![(0.0, 10_000.0), (0.1, 14_000.0)],
        vec![(0.0, 30.0)],
        DcLink::Constant(240.0),
        0.15,
    );
    let s = run(&over, None).unwrap();
    check("over-speed", &s);
    assert!(s.invalid_input_refreshes > 0, "over-speed not flagged");
    // A current sensor stuck at zero from 50 ms on.
    let mut stuck =
        scenario::torque_steps(&AnyMotor::from(motor), StrategyKind::Lmc, 2000.0).unwrap();
    stuck.duration_s = 0.3;
    stuck.faults = Faults {
        sensor_stuck: Some((0.05, 0.0, 0.0)),
    };
    let s = run(&stuck, None).unwrap();
    check("stuck sensor", &s);
    assert!(
        s.saturated_ticks > 0,
        "a stuck sensor winds the controller up to the voltage limit"
    );
    // The exact strategy under the same faults.
    let mut exact = collapse.clone();
    exact.strategy = StrategyKind::Exact;
    check("exact vdc collapse", &run(&exact, None).unwrap());
}

#[test]
fn a_log_that_cannot_be_written_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, b"x").unwrap();
    assert!(McapLog::create(&blocker.join("run.mcap")).is_err());
    // A log dropped before finish (a failed run) leaves no file behind.
    let path = dir.path().join("run.mcap");
    let log = McapLog::create(&path).unwrap();
    drop(log);
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("file")], "{names:?}");
}

/// The motor's voltage reserve is what keeps the current controller out of saturation in
/// field weakening: torque steps at 6000 rpm on the motor as given (the other scenarios raise
/// its reserve to 5 %), reserve 0 against 5 %; the inverter never applies more than m·Vdc/√3.
#[test]
fn a_voltage_reserve_keeps_the_current_controller_out_of_saturation() {
    let paper = AnyMotor::from(Motor::paper());
    let run_with = |r: f64| {
        let motor = paper.with_voltage_reserve(r).unwrap();
        let cfg = scenario::headroom(&motor, StrategyKind::Lmc, 6000.0).unwrap();
        assert_eq!(
            cfg.motor.drive().voltage_reserve,
            r,
            "headroom keeps the motor's own"
        );
        run(&cfg, None).unwrap()
    };
    let (none, five) = (run_with(0.0), run_with(0.05));
    let ticks = 1.3 * lmc_sim::sim::CONTROL_HZ;
    for (r, s) in [(0.0, &none), (0.05, &five)] {
        println!(
            "reserve {r}: saturated {:.1} % of the ticks, RMS tracking error {:.2} A, max |v_req|/Vmax {:.3}",
            100.0 * s.saturated_ticks as f64 / ticks,
            s.rms_tracking_a,
            s.max_voltage_ratio
        );
        assert!(s.max_applied_ratio <= 1.0 + 1e-9);
    }
    assert!(
        five.saturated_ticks < none.saturated_ticks,
        "{} vs {}",
        five.saturated_ticks,
        none.saturated_ticks
    );
    assert!(five.rms_tracking_a < none.rms_tracking_a);
    assert!(paper.with_voltage_reserve(0.5).is_err() && paper.with_voltage_reserve(-0.1).is_err());
}

/// A log reads back what was written: every channel, in order, the values to `float32`
/// precision; a JSON log as lmc-sim wrote it before 0.5 reads the same way; a file that is
/// not MCAP is an error naming it.
#[test]
fn a_log_reads_back_what_was_written_and_old_json_logs_too() {
    use lmc_sim::log::{self, Record};
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let mut out = McapLog::create(&path).unwrap();
    let record = |k: u64| {
        let mut r = Record::default();
        r.speed.rpm = 1000.0 + k as f64 / 3.0;
        r.loss.measured_w = -(k as f64) * 1e-3;
        r
    };
    for k in 0..100_000 {
        out.write(k * 125_000, &record(k)).unwrap();
    }
    out.finish().unwrap();
    let mut calls = Vec::new();
    let read = log::read(&path, |done, total| calls.push((done, total))).unwrap();
    assert_eq!(read.len(), log::CHANNELS.len());
    assert_eq!(calls.last(), Some(&(800_000, 800_000)));
    assert!(calls.len() >= 12, "{calls:?}");
    let speed = &read["/speed"];
    assert_eq!(speed.fields[0].0, "rpm");
    for (k, (t, rpm)) in speed.t_s.iter().zip(&speed.fields[0].1).enumerate() {
        assert!((t - k as f64 * 125e-6).abs() < 1e-12);
        assert!((rpm - record(k as u64).speed.rpm).abs() <= 1e-7 * rpm);
    }
    let names: Vec<&str> = read["/loss"]
        .fields
        .iter()
        .map(|(f, _)| f.as_str())
        .collect();
    assert_eq!(names, <log::Loss as log::Channel>::FIELDS);
    // A JSON log of the earlier format.
    let json = dir.path().join("old.mcap");
    let mut w = mcap::Writer::new(std::fs::File::create(&json).unwrap()).unwrap();
    let sid = w.add_schema("lmc.speed", "jsonschema", b"{}").unwrap();
    let ch = w
        .add_channel(sid, "/speed", "json", &Default::default())
        .unwrap();
    for k in 0..3u64 {
        let header = mcap::records::MessageHeader {
            channel_id: ch,
            sequence: k as u32,
            log_time: k * 1000,
            publish_time: k * 1000,
        };
        let data = format!("{{\"rpm\":{}}}", 10 * k);
        w.write_to_known_channel(&header, data.as_bytes()).unwrap();
    }
    w.finish().unwrap();
    drop(w);
    let old = log::read(&json, |_, _| {}).unwrap();
    assert_eq!(
        old["/speed"].fields,
        vec![("rpm".to_string(), vec![0.0, 10.0, 20.0])]
    );
    let bad = dir.path().join("not.mcap");
    std::fs::write(&bad, b"not an mcap file").unwrap();
    let e = log::read(&bad, |_, _| {}).unwrap_err().to_string();
    assert!(
        e.contains("not.mcap") && e.contains("cannot read log"),
        "{e}"
    );
}
