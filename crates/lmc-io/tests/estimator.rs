//! The magnet-temperature estimator on seeded families of machines against an analytic plant
//! written out here (the voltage equation at a known temperature trajectory, with an
//! inverter residual along the current, voltage noise and a current-sensor gain error) —
//! never against the estimator's own output.
use lmc_core::estimator::EstimatorMode;
use lmc_core::thermal::ThermalParams;
use lmc_core::{MachineModel as _, Motor, MotorParams};
use lmc_io::AnyMotor;
use lmc_io::estimator::{Estimator, LogColumns};
use lmc_testkit::noise::gauss;
use rand::{Rng, SeedableRng};

/// The plant's thermal network, and the controller's belief of it: resistances ×1.3,
/// capacitances ×0.8 (one corner of a mismatch).
const PLANT: ThermalParams<f64> = ThermalParams::TRACTION_DEFAULT;
fn belief() -> ThermalParams<f64> {
    let p = PLANT;
    ThermalParams {
        c_winding_j_per_k: 0.8 * p.c_winding_j_per_k,
        c_magnet_j_per_k: 0.8 * p.c_magnet_j_per_k,
        c_housing_j_per_k: 0.8 * p.c_housing_j_per_k,
        r_winding_housing_k_per_w: 1.3 * p.r_winding_housing_k_per_w,
        r_magnet_housing_k_per_w: 1.3 * p.r_magnet_housing_k_per_w,
        r_housing_coolant_k_per_w: 1.3 * p.r_housing_coolant_k_per_w,
    }
}

/// What the test's drive logs, at `dt_s`, and the plant's magnet temperature per sample.
struct Drive {
    dt_s: f64,
    cols: [Vec<f64>; 5],
    truth: Vec<f64>,
}

/// ψd(id, iq, θm) of the plant.
type Flux<'a> = &'a dyn Fn(f64, f64, f64) -> f64;

/// A seeded drive of `motor` whose plant flux is `psi_d`: segments of 2–10 s at random
/// speeds (30–90 % of top speed, ramped over 1 s) and currents (a fifth of them coasting at
/// zero current); the plant's temperatures from [`PLANT`] heated by the motor's loss, from
/// 65 °C; voltages from `uq = rs(θw)·iq + ω·ψd(θm)` (+ `residual_v` along the current above
/// 3 % of `i_max`, + noise), currents read 0.5 % high.
fn drive(motor: &AnyMotor, psi_d: Flux<'_>, seed: u64, seconds: f64, residual_v: f64) -> Drive {
    use lmc_core::thermal::{Heat, ThermalNetwork};
    let d = *motor.drive();
    let dt_s = 1.0 / 2000.0;
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let mut noise = gauss(seed ^ 0x55);
    let mut plant = ThermalNetwork::new(PLANT, 65.0);
    let n = (seconds / dt_s) as usize;
    let mut cols: [Vec<f64>; 5] = Default::default();
    let mut truth = Vec::with_capacity(n);
    let (mut id, mut iq, mut rpm, mut target, mut left) = (0.0, 0.0, 0.5 * d.rpm_max, 0.0, 0.0);
    for k in 0..n {
        if left <= 0.0 {
            left = rng.random_range(2.0..10.0);
            target = rng.random_range(0.3..0.9) * d.rpm_max;
            let i = if rng.random_bool(0.2) {
                0.0
            } else {
                rng.random_range(0.05..0.5) * d.i_max
            };
            let beta: f64 = rng.random_range(0.1..0.8);
            (id, iq) = (-i * beta.sin(), i * beta.cos());
        }
        left -= dt_s;
        rpm += (target - rpm).clamp(-d.rpm_max * dt_s, d.rpm_max * dt_s);
        let t = plant.temps;
        let omega = motor.omega(rpm);
        if k % 200 == 0 {
            let rs = d.rs * (1.0 + d.rs_temp_coeff * (t.winding_c - d.temp_ref_c));
            let mut loss = motor.loss(id, iq, omega);
            loss.copper_w = 1.5 * rs * (id * id + iq * iq);
            plant.step(Heat::of(&loss), 65.0, 0.1);
        }
        let rs = d.rs * (1.0 + d.rs_temp_coeff * (t.winding_c - d.temp_ref_c));
        let i = id.hypot(iq);
        let fade = (i / (0.03 * d.i_max)).min(1.0);
        let along = if i > 0.0 { residual_v * fade / i } else { 0.0 };
        let uq = rs * iq + omega * psi_d(id, iq, t.magnet_c) + along * iq + 0.2 * noise();
        let ud = rs * id + along * id + 0.2 * noise();
        for (c, v) in cols.iter_mut().zip([1.005 * id, 1.005 * iq, ud, uq, rpm]) {
            c.push(v);
        }
        truth.push(t.magnet_c);
    }
    Drive { dt_s, cols, truth }
}

/// Worst and RMS |estimate − truth| after the first 60 s (K).
fn judge(est: &[f64], truth: &[f64], dt_s: f64) -> (f64, f64) {
    let skip = (60.0 / dt_s) as usize;
    let e: Vec<f64> = est[skip..]
        .iter()
        .zip(&truth[skip..])
        .map(|(a, b)| a - b)
        .collect();
    let worst = e.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let rms = (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt();
    (worst, rms)
}

/// `judge` of the magnet estimate of `mode` over drive `d`.
fn judged(motor: &AnyMotor, mode: EstimatorMode, d: &Drive) -> (f64, f64) {
    judge(&run(motor, mode, d).magnet_c, &d.truth, d.dt_s)
}

fn run(motor: &AnyMotor, mode: EstimatorMode, d: &Drive) -> lmc_io::estimator::RunOutput {
    let mut e = Estimator::new(motor, mode, &belief(), 65.0).unwrap();
    let log = LogColumns {
        id_a: &d.cols[0],
        iq_a: &d.cols[1],
        ud_v: &d.cols[2],
        uq_v: &d.cols[3],
        speed_rpm: &d.cols[4],
        coolant_c: &[65.0],
    };
    e.run(d.dt_s, &log).unwrap()
}

/// A seeded constant-parameter machine: 4–10 poles, ψm/Ld 0.6–1.4 of `i_max`, α_ψ −0.0009
/// … −0.0013 /K.
fn constant_machine(seed: u64) -> AnyMotor {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let mut p = MotorParams::PAPER;
    p.drive.poles = [4, 6, 8, 10][rng.random_range(0..4)];
    p.psi_m = rng.random_range(0.05..0.12);
    p.drive.i_max = rng.random_range(300.0..500.0);
    p.ld = p.psi_m / (rng.random_range(0.6..1.4) * p.drive.i_max);
    p.lq = p.ld * rng.random_range(1.5..2.5);
    p.drive.rs = rng.random_range(5e-3..2e-2);
    p.psi_m_temp_coeff = rng.random_range(-0.0013..-0.0009);
    AnyMotor::from(Motor::new(p).unwrap())
}

/// A constant machine's parameters and its plant's ψd(id, iq, θm), written out.
fn linear_plant(motor: &AnyMotor) -> (MotorParams, impl Fn(f64, f64, f64) -> f64 + use<>) {
    let AnyMotor::Constant(m) = motor else {
        unreachable!("a constant machine")
    };
    let p = *m.motor.params();
    let psi = move |id: f64, _iq: f64, th: f64| {
        p.ld * id + p.psi_m * (1.0 + p.psi_m_temp_coeff * (th - p.drive.temp_ref_c))
    };
    (p, psi)
}

#[test]
fn fused_tracks_a_seeded_family_of_constant_machines_within_5_k() {
    for seed in 0..6u64 {
        let motor = constant_machine(seed);
        let (p, psi) = linear_plant(&motor);
        let d = drive(&motor, &psi, seed, 1200.0, 0.8);
        let fused = judged(&motor, EstimatorMode::Fused, &d);
        let thermal = judged(&motor, EstimatorMode::Thermal, &d);
        let flux = judged(&motor, EstimatorMode::Flux, &d);
        let hottest = d.truth.iter().fold(0.0f64, |m, x| m.max(*x));
        println!(
            "seed {seed} poles {} alpha {:.5} magnet up to {hottest:.0} C: fused {fused:.2?} thermal {thermal:.2?} flux {flux:.2?} K",
            p.drive.poles, p.psi_m_temp_coeff
        );
        assert!(fused.0 <= 5.0, "seed {seed}: fused worst {fused:?}");
        assert!(fused.1 < flux.1, "seed {seed}: fusion helps the observer");
    }
}

#[test]
fn fused_tracks_a_saturated_flux_map_machine_with_maps_at_three_temperatures() {
    use lmc_io::temperature_maps::{TemperatureMap, TemperatureMaps};
    use lmc_testkit::saturated::{Grid, Saturated, params};
    let sat = Saturated {
        psi_m_temp_coeff: -0.0011,
        ..Saturated::STRONG
    };
    let grid = Grid::padded(400.0, 41);
    let maps = [-20.0, 80.0, 180.0]
        .iter()
        .map(|&t| TemperatureMap {
            magnet_temp_c: t,
            path: format!("sat_{t}.csv").into(),
            map: sat.map(&grid, t),
        })
        .collect();
    let maps = TemperatureMaps::new(maps, "sat.toml".as_ref()).unwrap();
    let m = lmc_io::NamedFluxMapMotor::with_temperature_maps("sat".into(), maps, params(400.0))
        .unwrap();
    let motor = AnyMotor::FluxMap(std::sync::Arc::new(m));
    let psi = move |id: f64, iq: f64, th: f64| sat.flux_at(id, iq, th).0;
    let d = drive(&motor, &psi, 7, 1200.0, 0.8);
    let fused = judged(&motor, EstimatorMode::Fused, &d);
    let flux = judged(&motor, EstimatorMode::Flux, &d);
    println!("saturated map: fused {fused:.2?} flux {flux:.2?} K");
    assert!(fused.0 <= 5.0, "{fused:?}");
}

#[test]
fn the_observer_alone_is_blind_at_low_speed_and_honest_in_deep_field_weakening() {
    // Ld·Imax = ψm: at id = −0.98·Imax the magnet's flux is nearly cancelled, and the
    // inductance's 2 % error is as large as many kelvin of magnet flux.
    let mut p = MotorParams::PAPER;
    p.psi_m_temp_coeff = -0.0011;
    p.ld = p.psi_m / p.drive.i_max;
    let motor = AnyMotor::from(Motor::new(p).unwrap());
    let d = *motor.drive();
    let truth = 120.0;
    let psi = p.psi_m * (1.0 + p.psi_m_temp_coeff * (truth - p.drive.temp_ref_c));
    for (name, rpm, id, iq) in [
        ("low speed", 40.0, -0.2 * d.i_max, 0.6 * d.i_max),
        (
            "deep field weakening",
            d.rpm_max,
            -0.98 * d.i_max,
            0.1 * d.i_max,
        ),
    ] {
        let omega = motor.omega(rpm);
        let n = 20_000;
        let i = f64::hypot(id, iq);
        // 1 V of inverter residual along the current, 2 % more inductance than the model.
        let uq = d.rs * iq + omega * (1.02 * p.ld * id + psi) + iq / i;
        let col = |v: f64| vec![v; n];
        let mut e = Estimator::new(&motor, EstimatorMode::Flux, &belief(), 65.0).unwrap();
        let out = e
            .run(
                1e-3,
                &LogColumns {
                    id_a: &col(id),
                    iq_a: &col(iq),
                    ud_v: &col(d.rs * id),
                    uq_v: &col(uq),
                    speed_rpm: &col(rpm),
                    coolant_c: &[65.0],
                },
            )
            .unwrap();
        let (est, sigma, seen) = (
            out.magnet_c[n - 1],
            out.magnet_sigma_k[n - 1],
            out.observed[n - 1],
        );
        println!(
            "{name}: estimate {est:.1} C, sigma {sigma:.1} K, observed {seen}; truth {truth} C"
        );
        assert!(sigma >= 10.0, "{name}: a large variance ({sigma} K)");
        assert!(
            (est - truth).abs() <= 3.0 * sigma,
            "{name}: not a wrong confident value ({est} ± {sigma})"
        );
        if name == "low speed" {
            assert!(!seen && est == 65.0, "{name}: blind, the start held");
        }
    }
}

#[test]
fn a_non_finite_sample_is_skipped_and_does_not_poison_what_follows() {
    let motor = constant_machine(1);
    let (_, psi) = linear_plant(&motor);
    let clean = drive(&motor, &psi, 11, 200.0, 0.0);
    let mut dirty = Drive {
        dt_s: clean.dt_s,
        cols: clean.cols.clone(),
        truth: clean.truth.clone(),
    };
    assert_eq!(dirty.truth.len(), clean.truth.len());
    for k in (1000..dirty.truth.len()).step_by(977) {
        dirty.cols[k % 5][k] = if k % 2 == 0 { f64::NAN } else { f64::INFINITY };
    }
    let a = run(&motor, EstimatorMode::Fused, &clean);
    let b = run(&motor, EstimatorMode::Fused, &dirty);
    assert!(b.magnet_c.iter().all(|x| x.is_finite()));
    let worst = a
        .magnet_c
        .iter()
        .zip(&b.magnet_c)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(
        worst < 0.5,
        "a few skipped samples move the estimate by {worst} K"
    );
}

#[test]
fn two_runs_continue_where_the_first_stopped_and_bad_logs_are_named() {
    let motor = constant_machine(2);
    let (_, psi) = linear_plant(&motor);
    let d = drive(&motor, &psi, 5, 100.0, 0.5);
    let whole = run(&motor, EstimatorMode::Fused, &d);
    let mut e = Estimator::new(&motor, EstimatorMode::Fused, &belief(), 65.0).unwrap();
    let half = d.truth.len() / 2;
    let cut = |a: usize, b: usize| LogColumns {
        id_a: &d.cols[0][a..b],
        iq_a: &d.cols[1][a..b],
        ud_v: &d.cols[2][a..b],
        uq_v: &d.cols[3][a..b],
        speed_rpm: &d.cols[4][a..b],
        coolant_c: &[65.0],
    };
    e.run(d.dt_s, &cut(0, half)).unwrap();
    let second = e.run(d.dt_s, &cut(half, d.truth.len())).unwrap();
    assert_eq!(second.magnet_c.last(), whole.magnet_c.last());
    let short = LogColumns {
        uq_v: &d.cols[3][..10],
        ..cut(0, half)
    };
    let err = e.run(d.dt_s, &short).unwrap_err().to_string();
    assert!(err.contains("uq_v"), "{err}");
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = e.run(dt, &cut(0, 10)).unwrap_err().to_string();
        assert!(err.contains("dt_s"), "{err}");
    }
    let coolant = LogColumns {
        coolant_c: &[65.0, 66.0],
        ..cut(0, 10)
    };
    assert!(
        e.run(d.dt_s, &coolant)
            .unwrap_err()
            .to_string()
            .contains("coolant_c")
    );
}
