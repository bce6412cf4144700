//! The electro-thermal ratings against a brute-force search on the network: holds of the
//! exact machine (rebuilt at the temperatures reached, every step), stepped finely by
//! [`ThermalNetwork::step`], the rated torque bracketed by bisection on such holds — on a
//! seeded family of both kinds (4–10 poles, ψm/Ld inside and outside the current circle,
//! copper- and iron-heavy, temperature-dependent ψm and rs, networks scaled 0.5–2×).
use std::sync::Arc;

use lmc_core::rating::{Hold, RatingLimit, RatingSetup, ThermalLimits};
use lmc_core::thermal::{Heat, ThermalNetwork, ThermalParams};
use lmc_core::{AtTemperature, MachineModel, Motor, MotorParams, Temperatures};
use lmc_io::ratings::{RatingOverrides, rating_setup, thermal_envelope};
use lmc_io::temperature_maps::{TemperatureMap, TemperatureMaps};
use lmc_io::{AnyMotor, NamedFluxMapMotor, NamedMotor, parse_motor_spec};
use lmc_testkit::saturated::{self, Grid, Saturated};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// A seeded constant-parameter machine: poles 4–10, ψm/Ld inside (`k` even) or outside the
/// current circle, iron-heavy or copper-heavy, ψm and rs temperature-dependent.
fn constant_motor(k: usize, rng: &mut StdRng) -> AnyMotor {
    let mut p = MotorParams::PAPER;
    p.drive.poles = [4, 6, 8, 10][k % 4];
    p.drive.rpm_max = 11_000.0 * 6.0 / f64::from(p.drive.poles);
    p.psi_m = if k.is_multiple_of(2) { 0.074 } else { 0.19 }; // ψm/Ld 197 A or 507 A vs 400 A
    p.c_fe = if k.is_multiple_of(3) { 0.08 } else { 0.01 };
    p.drive.rs = 9.5e-3 * rng.random_range(0.5..=2.5);
    p.psi_m_temp_coeff = -0.0011;
    p.drive.rs_temp_coeff = lmc_core::drive::COPPER_RS_TEMP_COEFF;
    AnyMotor::from(NamedMotor {
        name: format!("c{k}"),
        motor: Motor::new(p).unwrap(),
        thermal: None,
    })
}

/// A seeded saturated flux-map machine with maps at 20/80/140 °C.
fn fluxmap_motor(k: usize, rng: &mut StdRng) -> AnyMotor {
    let m = Saturated {
        psi_m_temp_coeff: -0.0011,
        ..if k.is_multiple_of(2) {
            Saturated::MILD
        } else {
            Saturated::STRONG
        }
    };
    let mut params = saturated::params(400.0);
    params.drive.poles = [4, 8][k % 2];
    params.drive.rpm_max = 11_000.0 * 6.0 / f64::from(params.drive.poles);
    params.drive.rs *= rng.random_range(0.7..=2.0);
    params.drive.rs_temp_coeff = lmc_core::drive::COPPER_RS_TEMP_COEFF;
    let grid = Grid::half_disc(400.0, 25, 25);
    let path = std::path::Path::new("<test>");
    let maps = [20.0, 80.0, 140.0]
        .map(|t| TemperatureMap {
            magnet_temp_c: t,
            path: path.join(format!("{t}.csv")),
            map: m.map(&grid, t),
        })
        .to_vec();
    let maps = TemperatureMaps::new(maps, path).unwrap();
    let motor = NamedFluxMapMotor::with_temperature_maps(format!("f{k}"), maps, params).unwrap();
    AnyMotor::FluxMap(Arc::new(motor))
}

/// The default network with every value scaled by 0.5–2, the winding's heat capacity
/// by `c_winding` more (a small one makes short holds thermally limited).
fn network(rng: &mut StdRng, c_winding: f64) -> ThermalParams<f64> {
    let mut v = ThermalParams::TRACTION_DEFAULT
        .values()
        .map(|x| x * rng.random_range(0.5..=2.0));
    v[0] *= c_winding;
    ThermalParams::from_values(v).unwrap()
}

/// Whether `torque_nm` holds for `duration_s` from the zero-torque steady state, by brute
/// force: the exact machine at the temperatures reached every `dt_s`, fine backward-Euler
/// steps. `idle` is where the hold starts.
fn holds(
    motor: &AnyMotor,
    setup: &RatingSetup,
    torque_nm: f64,
    speed_rpm: f64,
    duration_s: f64,
    start: lmc_core::thermal::NodeTemps<f64>,
) -> bool {
    let (lo, hi) = motor.magnet_range_c();
    let mut net = ThermalNetwork::new(setup.network, setup.coolant_c);
    net.temps = start;
    let steps = 400;
    let dt = duration_s / steps as f64;
    for _ in 0..steps {
        let t = Temperatures {
            magnet_c: net.temps.magnet_c.clamp(lo, hi),
            winding_c: net.temps.winding_c,
        };
        let hot = motor.at_temperature(t).unwrap();
        let op = hot
            .optimal_current(torque_nm, speed_rpm, setup.vdc)
            .unwrap();
        if op.derated {
            return false;
        }
        let s = net.step(Heat::of(&op.loss), setup.coolant_c, dt);
        if s.winding_c > setup.limits.winding_max_c || s.magnet_c > setup.limits.magnet_max_c {
            return false;
        }
    }
    true
}

/// The brute-force steady state of a hold: a long simulated hold (40 slowest-node time
/// constants) of the exact machine, heat updated every step.
fn settles_within(motor: &AnyMotor, setup: &RatingSetup, torque_nm: f64, speed_rpm: f64) -> bool {
    let p = &setup.network;
    let slow = (p.c_housing_j_per_k * p.r_housing_coolant_k_per_w)
        .max(p.c_magnet_j_per_k * (p.r_magnet_housing_k_per_w + p.r_housing_coolant_k_per_w))
        .max(p.c_winding_j_per_k * (p.r_winding_housing_k_per_w + p.r_housing_coolant_k_per_w));
    let start = ThermalNetwork::new(setup.network, setup.coolant_c).temps;
    holds(motor, setup, torque_nm, speed_rpm, 40.0 * slow, start)
}

/// The brute force's bracket around the rating.
const BAND: f64 = 0.002;

/// The rating of a hold agrees with the brute force: the brute-force hold at 0.5 % below it
/// holds, and at 0.5 % above it fails (unless the rating is the electrical envelope).
fn check(motor: &AnyMotor, setup: &RatingSetup, hold: Hold, speed_rpm: f64) -> RatingLimit {
    let rated = thermal_envelope(motor, setup, hold, &[speed_rpm]).unwrap()[0];
    let start = zero_torque_state(motor, setup, speed_rpm);
    let brute = |torque: f64| match hold {
        Hold::Continuous => settles_within(motor, setup, torque, speed_rpm),
        Hold::For(d) => holds(motor, setup, torque, speed_rpm, d, start),
    };
    let name = motor.name();
    let t = rated.torque_nm;
    if t == 0.0 {
        let hot = start.winding_c > setup.limits.winding_max_c
            || start.magnet_c > setup.limits.magnet_max_c;
        assert!(
            hot,
            "{name} at {speed_rpm} rpm: no torque held, yet idling it stays within its limits ({start:?})"
        );
        return rated.limited_by;
    }
    assert!(
        brute((1.0 - BAND) * t),
        "{name} {hold:?} at {speed_rpm} rpm: {t:.2} N·m −{BAND} fails by brute force ({rated:?})"
    );
    println!(
        "{name} {hold:?} at {speed_rpm:.0} rpm: {t:.2} N·m, {:?}, end {:.1}/{:.1} °C",
        rated.limited_by, rated.temps.winding_c, rated.temps.magnet_c
    );
    if rated.limited_by != RatingLimit::Electrical {
        assert!(
            !brute((1.0 + BAND) * t),
            "{name} {hold:?} at {speed_rpm} rpm: {t:.2} N·m +{BAND} holds by brute force ({rated:?})"
        );
    }
    if let AnyMotor::Constant(_) = motor {
        // The brute-force rating itself (cheap on constant parameters): bisection on torque
        // of simulated holds, from zero to the envelope at the coolant.
        let cold = motor
            .at_temperature(Temperatures::both(setup.coolant_c))
            .unwrap();
        let top = cold.max_torque(speed_rpm, setup.vdc).unwrap().torque_nm;
        let (mut lo, mut hi) = (0.0, top);
        if brute(top) {
            lo = top;
        }
        while hi - lo > 1e-4 * top {
            let mid = 0.5 * (lo + hi);
            if brute(mid) { lo = mid } else { hi = mid }
        }
        assert!(
            (lo - t).abs() <= BAND * t,
            "{name} {hold:?} at {speed_rpm} rpm: rated {t:.3} N·m, brute-force bisection {lo:.3} N·m"
        );
    }
    rated.limited_by
}

/// The zero-torque steady state by brute force (a long hold from the coolant).
fn zero_torque_state(
    motor: &AnyMotor,
    setup: &RatingSetup,
    speed_rpm: f64,
) -> lmc_core::thermal::NodeTemps<f64> {
    let (lo, hi) = motor.magnet_range_c();
    let mut net = ThermalNetwork::new(setup.network, setup.coolant_c);
    for _ in 0..2000 {
        let t = Temperatures {
            magnet_c: net.temps.magnet_c.clamp(lo, hi),
            winding_c: net.temps.winding_c.min(250.0),
        };
        let op = motor
            .at_temperature(t)
            .unwrap()
            .optimal_current(0.0, speed_rpm, setup.vdc)
            .unwrap();
        net.step(Heat::of(&op.loss), setup.coolant_c, 50.0);
    }
    net.temps
}

#[test]
fn constant_motor_ratings_agree_with_brute_force_holds() {
    let mut rng = StdRng::seed_from_u64(32);
    let mut seen = Vec::new();
    for k in 0..6 {
        let motor = constant_motor(k, &mut rng);
        let c_winding = [1.0, 0.1, 0.25][k % 3];
        let overrides = RatingOverrides {
            network: Some(network(&mut rng, c_winding)),
            ..Default::default()
        };
        let setup = rating_setup(&motor, &overrides).unwrap();
        let rpm_max = motor.drive().rpm_max;
        for (hold, share) in [
            (Hold::Continuous, 0.3),
            (Hold::For(30.0), 0.15),
            (Hold::For(120.0), 0.5),
            (Hold::For(10.0), 0.8),
        ] {
            seen.push((hold, check(&motor, &setup, hold, share * rpm_max)));
        }
    }
    let limits = |short: bool| -> Vec<RatingLimit> {
        let s = seen
            .iter()
            .filter(|(h, _)| (*h != Hold::Continuous) == short);
        s.map(|(_, l)| *l).collect()
    };
    assert!(limits(false).contains(&RatingLimit::Magnet), "{seen:?}");
    for l in [RatingLimit::Winding, RatingLimit::Electrical] {
        assert!(
            limits(true).contains(&l),
            "no short-time rating limited by {l:?}: {seen:?}"
        );
    }
}

#[test]
fn flux_map_ratings_agree_with_brute_force_holds() {
    let mut rng = StdRng::seed_from_u64(320);
    for k in 0..2 {
        let motor = fluxmap_motor(k, &mut rng);
        let overrides = RatingOverrides {
            network: Some(network(&mut rng, 0.1)),
            ..Default::default()
        };
        let setup = rating_setup(&motor, &overrides).unwrap();
        let rpm_max = motor.drive().rpm_max;
        let limit = check(&motor, &setup, Hold::For(60.0), 0.25 * rpm_max);
        assert_ne!(limit, RatingLimit::Electrical, "{}", motor.name());
    }
}

#[test]
fn a_copper_only_s1_rating_is_the_closed_form_steady_state() {
    // No iron or stray loss, no temperature dependence: the winding limit is reached when
    // θc + (R_hc + R_wh)·P_cu = θmax, P_cu = 3/2·rs·I² at the MTPA current of the torque.
    let mut p = MotorParams::PAPER;
    p.c_fe = 0.0;
    p.drive.c_str = 0.0;
    p.drive.rs_temp_coeff = 0.0;
    p.psi_m_temp_coeff = 0.0;
    let motor = AnyMotor::from(Motor::new(p).unwrap());
    let overrides = RatingOverrides {
        winding_max_c: Some(150.0),
        ..Default::default()
    };
    let setup = rating_setup(&motor, &overrides).unwrap();
    let rated = thermal_envelope(&motor, &setup, Hold::Continuous, &[1000.0]).unwrap()[0];
    let n = &setup.network;
    let p_cu = (setup.limits.winding_max_c - setup.coolant_c)
        / (n.r_housing_coolant_k_per_w + n.r_winding_housing_k_per_w);
    let current = (p_cu / (1.5 * p.drive.rs)).sqrt();
    // The MTPA torque at that current, by a scan of the current angle.
    let best = (0..=20_000)
        .map(|k| {
            let beta = core::f64::consts::FRAC_PI_2 * f64::from(k) / 20_000.0;
            motor.torque_nm(-current * beta.sin(), current * beta.cos())
        })
        .fold(0.0f64, f64::max);
    assert_eq!(rated.limited_by, RatingLimit::Winding);
    assert!(
        (rated.torque_nm - best).abs() < 1e-3 * best,
        "S1 {} vs closed form {best} N·m",
        rated.torque_nm
    );
}

#[test]
fn the_thermal_table_is_part_of_the_motor_and_bad_keys_are_named() {
    let base = NamedMotor {
        name: "m".into(),
        motor: Motor::paper(),
        thermal: None,
    }
    .to_toml();
    let with = format!(
        "{base}\n[thermal]\nc_winding_j_per_k = 3000.0\nc_magnet_j_per_k = 6000.0\nc_housing_j_per_k = 20000.0\nr_winding_housing_k_per_w = 0.04\nr_magnet_housing_k_per_w = 0.12\nr_housing_coolant_k_per_w = 0.01\nwinding_max_c = 155.0\n"
    );
    let path = std::path::Path::new("m.toml");
    let motor = parse_motor_spec(&with, path).unwrap();
    let spec = motor.thermal().copied().unwrap();
    assert_eq!(spec.params.c_winding_j_per_k, 3000.0);
    assert_eq!(
        spec.limits,
        ThermalLimits {
            winding_max_c: 155.0,
            ..ThermalLimits::DEFAULT
        }
    );
    let again = parse_motor_spec(&motor.to_toml("x.csv"), path).unwrap();
    assert_eq!(again.thermal(), motor.thermal());
    for (bad, named) in [
        ("winding_max_c = 155.0", "winding_max_c = 40.0"),
        (
            "r_housing_coolant_k_per_w = 0.01",
            "r_housing_coolant_k_per_w = -0.01",
        ),
        ("c_winding_j_per_k = 3000.0", "c_windng_j_per_k = 3000.0"),
    ] {
        let text = with.replace(bad, named);
        let e = parse_motor_spec(&text, path).unwrap_err().to_string();
        let key = named.split(' ').next().unwrap();
        assert!(e.contains(key), "{named}: {e}");
    }
    let e = rating_setup(
        &motor,
        &RatingOverrides {
            magnet_max_c: Some(10.0),
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("magnet_max_c") && e.contains("coolant"), "{e}");
    let e = lmc_core::rating::Hold::of(Some(0.0))
        .unwrap_err()
        .to_string();
    assert!(e.contains("duration_s"), "{e}");
}
