//! The flux-map plant against analytic truth: a constant-parameter machine sampled as a map
//! must behave as the exact linear plant; on a strongly saturated machine (flux from a
//! co-energy, so reciprocal) the inverted map must invert the analytic flux, the energy
//! must balance and torque steps must settle on their commands.
use lmc_core::MachineModel;
use std::sync::Arc;

use lmc_core::fluxmap::params::{FluxMapParams, IronLoss};
use lmc_core::{Motor, VoltageModel};
use lmc_io::{AnyMotor, NamedFluxMapMotor};
use lmc_sim::control::StrategyKind;
use lmc_sim::data::DataSource;
use lmc_sim::log::McapLog;
use lmc_sim::plant::Plant;
use lmc_sim::plant::inverse_map::InverseFluxMap;
use lmc_sim::scenario::{self, ScenarioOptions};
use lmc_sim::sim::run;
use lmc_testkit::saturated::{Grid, Saturated, sample};
use nalgebra::Vector2;

mod common;

/// The strongly saturated machine of the test kit ([`Saturated::STRONG`]: the incremental
/// Lq falls to 25 % of its small-signal value at 400 A and stays positive over the whole grid,
/// to 1.1·Imax).
fn saturated(id: f64, iq: f64) -> (f64, f64) {
    Saturated::STRONG.flux(id, iq)
}

/// The paper's motor as flux: `(Ld·id + ψm, Lq·iq)`.
fn linear(id: f64, iq: f64) -> (f64, f64) {
    let m = Motor::paper();
    let p = m.params();
    (p.ld * id + p.psi_m, p.lq * iq)
}

/// A flux-map motor of `flux` sampled on an `n × n` grid over id ∈ [−1.1·Imax, 0.1·Imax],
/// iq ∈ [−1.1·Imax, 1.1·Imax], with the paper motor's constants and eq. 7 iron loss.
fn map_motor(flux: impl Fn(f64, f64) -> (f64, f64), n: usize, c_fe: f64) -> AnyMotor {
    let p = *Motor::paper().params();
    let map = sample(flux, &Grid::padded(p.drive.i_max, n));
    let params = FluxMapParams {
        iron: IronLoss::Steinmetz {
            c_fe,
            gamma: p.gamma,
        },
        drive: lmc_core::DriveParams {
            voltage_model: VoltageModel::NoOhmicDrop,
            ..p.drive
        },
    };
    let m = NamedFluxMapMotor::new("test".into(), "test.csv".into(), map, params).unwrap();
    AnyMotor::FluxMap(Arc::new(m))
}

/// A deterministic pseudo-random sequence in [−1, 1).
fn noise(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Exactness: with the current affine in the flux, the exponential integrator of the
/// flux-map plant is the exact solution, so it must follow the closed-form linear plant
/// step for step under any voltage (here the steady-state voltage of a wandering current
/// target plus ±5 V noise, at speeds from standstill to 9000 rpm).
#[test]
fn a_linear_machine_as_a_map_follows_the_exact_linear_plant() {
    let paper = Motor::paper();
    let constant = AnyMotor::from(paper);
    let mapped = map_motor(linear, 9, paper.params().c_fe);
    let dt = 125e-6;
    let (mut a, mut b) = (
        Plant::new(&constant, dt).unwrap(),
        Plant::new(&mapped, dt).unwrap(),
    );
    let mut seed = 7;
    let mut worst: f64 = 0.0;
    for (k, rpm) in (0..6000).map(|k| (k, 1500.0 * (k / 1000) as f64)) {
        let omega = paper.omega(rpm);
        let phase = k as f64 * 2e-3;
        let (id_t, iq_t) = (-150.0 + 100.0 * phase.sin(), 200.0 * (0.7 * phase).cos());
        let (vd, vq) = paper.steady_state_voltage(id_t, iq_t, omega);
        let v = Vector2::new(vd + 5.0 * noise(&mut seed), vq + 5.0 * noise(&mut seed));
        let (sa, sb) = (a.step(v, omega), b.step(v, omega));
        worst = worst
            .max((sa.i1 - sb.i1).norm())
            .max((sa.psi_mean - sb.psi_mean).norm() * 1e3);
        assert!((sa.field_energy_j - sb.field_energy_j).abs() < 1e-6);
    }
    println!("largest current difference {worst:.2e} A");
    assert!(
        worst < 1e-6,
        "flux-map plant departs from the exact plant by {worst} A"
    );
}

/// The inverted table of the saturated machine against the analytic flux: within 0.1 A
/// over 80 % of the current circle, and within 20 A up to the circle, where the flux
/// rectangle's unreachable corners bend it (the plant polishes its value by Newton steps on
/// the forward map, checked below); its slopes invert the incremental inductances.
#[test]
fn the_inverted_table_inverts_the_saturated_flux() {
    let m = map_motor(saturated, 25, 1.5);
    let AnyMotor::FluxMap(named) = &m else {
        unreachable!()
    };
    let inverse = InverseFluxMap::new(named.motor()).unwrap();
    let (mut inner, mut outer, mut worst_slope): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut seed = 3;
    for _ in 0..2000 {
        // Uniform over the half disc id ≤ 0 of radius Imax.
        let r = 400.0 * (0.5 + 0.5 * noise(&mut seed)).sqrt();
        let phi = std::f64::consts::FRAC_PI_2 * (2.0 + noise(&mut seed));
        let (id, iq) = (r * phi.cos(), r * phi.sin());
        let (d, q) = saturated(id, iq);
        let (ci, cq) = inverse.current(d, q);
        let e = (ci.value - id).hypot(cq.value - iq);
        if r <= 320.0 {
            inner = inner.max(e);
            // (∂i/∂ψ)·(∂ψ/∂i) = I, the latter by central differences of the analytic flux.
            let h = 1e-3;
            let (dp, dm) = (saturated(id + h, iq), saturated(id - h, iq));
            let (qp, qm) = (saturated(id, iq + h), saturated(id, iq - h));
            let l = [
                [(dp.0 - dm.0) / (2.0 * h), (qp.0 - qm.0) / (2.0 * h)],
                [(dp.1 - dm.1) / (2.0 * h), (qp.1 - qm.1) / (2.0 * h)],
            ];
            let g = nalgebra::Matrix2::new(ci.d_id, ci.d_iq, cq.d_id, cq.d_iq);
            let l = nalgebra::Matrix2::new(l[0][0], l[0][1], l[1][0], l[1][1]);
            let e = (g * l - nalgebra::Matrix2::identity()).abs().max();
            worst_slope = worst_slope.max(e);
        } else {
            outer = outer.max(e);
        }
    }
    println!(
        "inverted table: {inner:.2e} A within 0.8·Imax, {outer:.2e} A beyond; slope product error {worst_slope:.2e}"
    );
    assert!(inner < 0.1, "inverse current error {inner} A");
    assert!(
        outer < 20.0,
        "inverse current error {outer} A near the circle"
    );
    assert!(worst_slope < 0.02, "inverse slopes off by {worst_slope}");
}

/// The saturated plant, its flux steered along a wandering target, against the analytic machine: its current
/// reproduces its flux state through the analytic flux (to the map's interpolation error,
/// 2e-5 Wb), and the field energy it reports, `Σ 1.5·ī·Δψ`, is the change of the analytic
/// magnetic energy `1.5·(ψ·i − W'(i))` (the machine is reciprocal, so that is a state
/// function) to 1e-4 of the energy swing.
#[test]
fn the_saturated_plant_keeps_flux_current_and_energy_consistent() {
    let (psi_m, ld, lq, i0, a, b, k) = (0.074, 375e-6, 835e-6, 400.0, 0.3, 0.25, 0.3);
    let coenergy = |id: f64, iq: f64| {
        psi_m * id + 0.5 * ld * id * id - a / 3.0 * ld * id.powi(3) / i0 + 0.5 * lq * iq * iq
            - 0.25 * b * lq * iq.powi(4) / (i0 * i0)
            - 0.5 * k * ld / i0 * id * iq * iq
    };
    let energy = |i: Vector2<f64>| {
        let (d, q) = saturated(i.x, i.y);
        1.5 * (d * i.x + q * i.y - coenergy(i.x, i.y))
    };
    let m = map_motor(saturated, 25, 1.5);
    let mut plant = Plant::new(&m, 125e-6).unwrap();
    let w0 = energy(plant.current());
    let (mut sum, mut swing, mut worst_flux): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut seed = 11;
    let omega = m.omega(3000.0);
    for k in 0..8000 {
        let phase = k as f64 * 1.5e-3;
        let (id_t, iq_t) = (-200.0 + 150.0 * phase.sin(), 380.0 * (0.6 * phase).cos());
        // Flux tracking: v = rs·i_t − (ω·ψq, −ω·ψd) + g·(ψ_t − ψ) + noise.
        let (d, q) = saturated(id_t, iq_t);
        let psi = plant.flux();
        let g = 300.0;
        let v = Vector2::new(
            0.0095 * id_t - omega * psi.y + g * (d - psi.x) + 3.0 * noise(&mut seed),
            0.0095 * iq_t + omega * psi.x + g * (q - psi.y) + 3.0 * noise(&mut seed),
        );
        let step = plant.step(v, omega);
        sum += step.field_energy_j;
        swing = swing.max((energy(step.i1) - w0).abs());
        let (d, q) = saturated(step.i1.x, step.i1.y);
        worst_flux = worst_flux.max((Vector2::new(d, q) - plant.flux()).norm());
    }
    let analytic = energy(plant.current()) - w0;
    println!(
        "flux mismatch {worst_flux:.2e} Wb; field energy {sum:.4} J vs analytic {analytic:.4} J (swing {swing:.3} J)"
    );
    assert!(
        worst_flux < 2e-5,
        "current and flux disagree by {worst_flux} Wb"
    );
    assert!(
        swing > 1.0,
        "the run should move the field energy (swing {swing} J)"
    );
    assert!((sum - analytic).abs() < 1e-4 * swing);
}

/// Torque steps on the saturated machine with the lmc flux table: the energy balance of the
/// paper's measured loss closes, and the electromagnetic torque (from the plant's flux and
/// current) settles on each command within 1 % of the largest step.
#[test]
fn torque_steps_on_a_saturated_map_settle_and_balance() {
    let m = map_motor(saturated, 25, 1.5);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("steps.mcap");
    let cfg = scenario::torque_steps(&m, StrategyKind::Lmc, 3000.0).unwrap();
    let mut log = McapLog::create(&path).unwrap();
    let s = run(&cfg, Some(&mut log)).unwrap();
    log.finish().unwrap();
    println!("energy balance error {:.2e}", s.energy_balance_error());
    assert!(s.energy_balance_error().abs() < 1e-6);
    assert!(s.iron_j > 0.0 && s.copper_j > 0.0 && s.shaft_j > 0.0);
    let torque: Vec<(f64, f64, f64)> = common::read_topic(&path, "/torque")
        .iter()
        .map(|(t, m)| {
            (
                *t,
                common::f(m, "command_nm"),
                common::f(m, "electromagnetic_nm"),
            )
        })
        .collect();
    let t_max = torque.iter().map(|t| t.1.abs()).fold(0.0, f64::max);
    assert!(t_max > 50.0, "largest command {t_max} N·m");
    // 10 ms before each step change (steps every 0.2 s from 0.05 s on).
    for k in 0..6 {
        let t_check = 0.24 + 0.2 * k as f64;
        let row = torque.iter().find(|t| t.0 >= t_check).unwrap();
        let err = (row.2 - row.1).abs();
        assert!(
            err < 0.01 * t_max,
            "at {t_check} s: torque {} vs command {} N·m",
            row.2,
            row.1
        );
    }
}

/// The current controller's gains follow the incremental inductances: at a saturated
/// operating point a q-current step settles to 2 % within 3 ms, as on the linear machine.
#[test]
fn a_current_step_on_the_saturated_machine_settles_fast() {
    let m = map_motor(saturated, 25, 1.5);
    let mut cfg = scenario::dynamo(
        &m,
        StrategyKind::Exact,
        vec![(0.0, 2000.0)],
        vec![(0.0, 60.0), (0.05, 140.0)],
        lmc_sim::dclink::DcLink::Constant(240.0),
        0.08,
    );
    cfg.log_every = 1;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("step.mcap");
    let mut log = McapLog::create(&path).unwrap();
    run(&cfg, Some(&mut log)).unwrap();
    log.finish().unwrap();
    let meas = common::series(&path, "/plant/current", "iq_a");
    let refs = common::series(&path, "/control/current_ref", "iq_a");
    let at = |t: f64| meas.iter().position(|m| m.0 >= t).unwrap();
    let (k0, k1) = (at(0.05), at(0.079));
    let (before, target) = (meas[k0 - 1].1, refs[k0 + 20].1);
    let step = (target - before).abs();
    assert!(step > 50.0, "step {step} A");
    let settled = (k0..k1)
        .find(|&k| (k..k1).all(|j| (meas[j].1 - target).abs() <= 0.02 * step))
        .unwrap();
    let settle_s = meas[settled].0 - meas[k0].0;
    println!(
        "iq step {step:.1} A settles to 2 % in {:.2} ms",
        settle_s * 1e3
    );
    assert!(settle_s < 3e-3, "settling {settle_s} s");
}

/// The PM270L8 flux map (data/flux-maps) in the FCEV on the first 200 s of UDDS with the
/// fuel-cell DC link: every strategy's energy balance closes, the vehicle follows the trace
/// and the lmc table loses no more in the motor than MTPA with exact field weakening.
#[test]
fn a_flux_map_motor_drives_a_cycle() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let motor = lmc_sim::sim::motor_of(Some(&lmc_testkit::pm270l8::toml_path())).unwrap();
    let summary = |kind| {
        let data = root.join("data");
        let o = ScenarioOptions {
            cycle: "udds",
            data: DataSource::Dir(&data),
            fuel_cell: true,
            ..Default::default()
        };
        let mut cfg = scenario::drive_cycle(&motor, kind, &o).unwrap();
        cfg.duration_s = 200.0;
        cfg.log_every = 0;
        run(&cfg, None).unwrap()
    };
    let (lmc, mtpa) = (summary(StrategyKind::Lmc), summary(StrategyKind::Mtpa));
    for (name, s) in [("lmc", &lmc), ("mtpa", &mtpa)] {
        println!(
            "{name}: dc {:.2} Wh, motor loss {:.3} Wh, inverter {:.3} Wh, balance {:.1e}, rms {:.3} A",
            s.dc_j / 3600.0,
            s.motor_loss_j() / 3600.0,
            s.inverter_j / 3600.0,
            s.energy_balance_error(),
            s.rms_tracking_a
        );
        assert!(s.energy_balance_error().abs() < 1e-6, "{name}: {s:?}");
        assert!(
            s.dc_j > 0.0 && s.iron_j > 0.0 && s.rms_tracking_a < 2.0,
            "{name}: {s:?}"
        );
        assert!(
            s.max_current_a < 1.05 * motor.drive().i_max,
            "{name}: {s:?}"
        );
    }
    // Same trace, same shaft work to 0.5 %; the lmc table's motor loss is not above MTPA's.
    assert!((lmc.shaft_j - mtpa.shaft_j).abs() < 5e-3 * mtpa.shaft_j.abs());
    assert!(lmc.motor_loss_j() <= mtpa.motor_loss_j() * (1.0 + 1e-4));
}

/// A seeded family of co-energy machines (ψm 0.05–0.09 Wb, Ld 250–450 µH, Lq/Ld 1.5–3,
/// self-saturation α, β 0–0.2, cross-saturation κ 0–0.3: incremental inductances positive
/// definite over the whole grid), each sampled on a 21 × 25 map, through torque steps at a
/// random speed with the lmc flux table: the energy balance closes, the current stays in its
/// limit and the torque made by the plant settles on each command.
#[test]
fn a_family_of_saturated_maps_runs_torque_steps() {
    let mut seed = 2026;
    let mut draw = |lo: f64, hi: f64| lo + (hi - lo) * 0.5 * (1.0 + noise(&mut seed));
    for k in 0..4 {
        let (psi_m, ld) = (draw(0.05, 0.09), draw(250e-6, 450e-6));
        let lq = ld * draw(1.5, 3.0);
        let (a, b, kappa) = (draw(0.0, 0.2), draw(0.0, 0.2), draw(0.0, 0.3));
        let i0 = 400.0;
        let flux = move |id: f64, iq: f64| {
            (
                psi_m + ld * id - a * ld * id * id / i0 - 0.5 * kappa * ld / i0 * iq * iq,
                lq * iq - b * lq * iq.powi(3) / (i0 * i0) - kappa * ld / i0 * id * iq,
            )
        };
        let m = map_motor(flux, 21, 1.5);
        let speed = draw(1000.0, 9000.0);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("steps.mcap");
        let cfg = scenario::torque_steps(&m, StrategyKind::Lmc, speed).unwrap();
        let mut log = McapLog::create(&path).unwrap();
        let s = run(&cfg, Some(&mut log)).unwrap();
        log.finish().unwrap();
        let torque: Vec<(f64, f64, f64)> = common::read_topic(&path, "/torque")
            .iter()
            .map(|(t, m)| {
                (
                    *t,
                    common::f(m, "command_nm"),
                    common::f(m, "electromagnetic_nm"),
                )
            })
            .collect();
        let t_max = torque.iter().map(|t| t.1.abs()).fold(0.0, f64::max);
        let worst = (0..6)
            .map(|j| {
                let row = torque
                    .iter()
                    .find(|t| t.0 >= 0.24 + 0.2 * j as f64)
                    .unwrap();
                (row.2 - row.1).abs() / t_max
            })
            .fold(0.0, f64::max);
        println!(
            "machine {k} (psi_m {psi_m:.3}, Ld {:.0} uH, Lq/Ld {:.2}, a {a:.2}, b {b:.2}, k {kappa:.2}) at {speed:.0} rpm: balance {:.1e}, torque settles within {:.3} % of {t_max:.1} N·m",
            ld * 1e6,
            lq / ld,
            s.energy_balance_error(),
            100.0 * worst
        );
        assert!(s.energy_balance_error().abs() < 1e-6, "machine {k}: {s:?}");
        assert!(s.max_current_a < 1.05 * 400.0, "machine {k}: {s:?}");
        assert!(
            t_max > 20.0 && worst < 0.01,
            "machine {k}: torque off by {worst}"
        );
    }
}
