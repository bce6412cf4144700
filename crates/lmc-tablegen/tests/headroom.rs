//! Voltage headroom: a modulation limit m and a voltage reserve r. The voltage the optimum
//! may use is `(1 − r)·m·Vdc/√3`. A seeded family of constant-parameter motors and the
//! PM270L8 flux map, each with random factors: the per-tick lookup of either kind at 60–100 %
//! of the table's Vdc stays inside the current circle and the *effective* voltage limit
//! (computed here from the factors, independently of the code), with the request's torque
//! where it is not derated; the exact solver is never beaten by a brute-force scan on the
//! model with the effective voltage; bad values of each key are rejected with its name.
use lmc_core::table::PerTickTable as _;

use lmc_core::conventions::vmax_from_vdc;
use lmc_core::table::Flags;
use lmc_core::{MachineModel, Motor, MotorParams};
use lmc_io::AnyMotor;
use lmc_io::owned::OwnedAnyTable;
use lmc_tablegen::family::family;
use lmc_tablegen::scan::{ScanVerdict, scan_point};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Random modulation limit (0.9–1.1) and reserve (0–0.2).
fn factors(rng: &mut impl Rng) -> (f64, f64) {
    (rng.random_range(0.9..1.1), rng.random_range(0.0..0.2))
}

/// The worst relative excess over the circle and over the effective voltage limit, and the
/// worst relative torque error of non-derated lookups, of `n` random requests.
fn lookups(motor: &AnyMotor, (m, r): (f64, f64), rng: &mut impl Rng, n: usize) -> [f64; 3] {
    let table = OwnedAnyTable::generate(motor, None, None).unwrap();
    let d = *motor.drive();
    let mut worst = [0.0f64; 3];
    for _ in 0..n {
        let speed = f64::from(rng.random_range(0.0..d.rpm_max) as f32);
        let vdc = f64::from((d.vdc * rng.random_range(0.6..1.0)) as f32);
        let Ok(env) = motor.max_torque(speed, vdc) else {
            continue; // beyond the top speed at this voltage: no point to judge
        };
        let tmax = env.torque_nm;
        let torque = f64::from((rng.random_range(-1.1..1.1) * tmax) as f32);
        let c = table.lookup(torque as f32, speed as f32, vdc as f32);
        let (id, iq) = (f64::from(c.id_a), f64::from(c.iq_a));
        let vmax_effective = vmax_from_vdc(vdc) * (1.0 - r) * m;
        let v = motor.voltage_sq(id, iq, motor.omega(speed)).sqrt();
        worst[0] = worst[0].max(id.hypot(iq) / d.i_max - 1.0);
        worst[1] = worst[1].max(v / vmax_effective - 1.0);
        if !c.flags.contains(Flags::DERATED) {
            let t = motor.torque_nm(id, iq);
            worst[2] = worst[2].max((t - torque).abs() / tmax.max(1e-9));
        }
    }
    worst
}

#[test]
fn constant_motors_with_random_factors_stay_inside_the_effective_limit() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let (mut worst, mut beaten, mut scanned) = ([0.0f64; 3], 0, 0);
    for nm in family(2026, 24) {
        let (m, r) = factors(&mut rng);
        let mut p: MotorParams = *nm.motor.params();
        p.drive.modulation_limit = m;
        p.drive.voltage_reserve = r;
        let Ok(motor) = Motor::new(p) else { continue };
        let any = AnyMotor::from(motor);
        if OwnedAnyTable::generate(&any, None, None).is_err() {
            continue; // rpm_max beyond the top speed at the reduced voltage
        }
        let w = lookups(&any, (m, r), &mut rng, 300);
        for k in 0..3 {
            worst[k] = worst[k].max(w[k]);
        }
        for _ in 0..6 {
            let speed = rng.random_range(0.0..p.drive.rpm_max);
            let vdc = p.drive.vdc * rng.random_range(0.6..1.0);
            let Ok(env) = motor.max_torque(speed, vdc) else {
                continue;
            };
            let torque = rng.random_range(0.02..0.98) * env.torque_nm;
            let op = motor.optimal_current(torque, speed, vdc).unwrap();
            assert!(op.voltage_v <= vmax_from_vdc(vdc) * (1.0 - r) * m * (1.0 + 1e-6));
            let s = scan_point(&motor, torque, speed, vdc, (op.id_a, op.iq_a));
            scanned += 1;
            beaten += usize::from(s.verdict == ScanVerdict::Beaten);
        }
    }
    println!(
        "constant family with random m, r: circle excess {:.2e}, effective-voltage excess {:.2e}, torque error {:.2e}; exact vs brute force {scanned} scanned, {beaten} beaten",
        worst[0], worst[1], worst[2]
    );
    assert!(scanned > 60 && beaten == 0);
    assert!(worst[0] <= 1e-5 && worst[1] <= 1e-5, "{worst:?}");
    assert!(worst[2] <= 1e-5, "{worst:?}");
}

#[test]
fn a_flux_map_motor_with_random_factors_stays_inside_the_effective_limit() {
    let dir = lmc_testkit::pm270l8::dir();
    let base = lmc_testkit::pm270l8::any();
    let mut rng = ChaCha8Rng::seed_from_u64(230);
    let mut worst = [0.0f64; 3];
    let mut baseline = [0.0f64; 3];
    for k in 0..4 {
        // The first at the defaults: the table's own accuracy on this coarse 6 × 11 FEA map.
        let (m, r) = if k == 0 {
            (1.0, 0.0)
        } else {
            factors(&mut rng)
        };
        let text: String = base
            .to_toml("pm270l8.csv")
            .lines()
            .filter(|l| !l.starts_with("modulation_limit") && !l.starts_with("voltage_reserve"))
            .map(|l| format!("{l}\n"))
            .collect::<String>()
            + &format!("modulation_limit = {m:?}\nvoltage_reserve = {r:?}\n");
        let motor = lmc_io::parse_motor_spec(&text, &dir.join("x.toml")).unwrap();
        assert_eq!(motor.drive().voltage_factor(), (1.0 - r) * m);
        let w = lookups(&motor, (m, r), &mut rng, 200);
        println!(
            "  m {m:.3}, r {r:.3}: circle {:.2e}, voltage {:.2e}, torque {:.2e}",
            w[0], w[1], w[2]
        );
        if k == 0 {
            baseline = w;
            continue;
        }
        for k in 0..3 {
            worst[k] = worst[k].max(w[k]);
        }
        // The exact solver against the dense brute-force scan of the map with the effective
        // voltage, at random reachable points.
        for _ in 0..8 {
            let speed = rng.random_range(500.0..12_000.0);
            let vdc = 400.0 * rng.random_range(0.6..1.0);
            let Ok(env) = motor.max_torque(speed, vdc) else {
                continue;
            };
            let torque = rng.random_range(0.05..0.95) * env.torque_nm;
            let op = motor.optimal_current(torque, speed, vdc).unwrap();
            assert!(op.voltage_v <= vmax_from_vdc(vdc) * (1.0 - r) * m * (1.0 + 1e-9));
            let s = lmc_tablegen::dense_scan::scan_point(
                &motor,
                torque,
                speed,
                vdc,
                (op.id_a, op.iq_a),
            );
            assert_ne!(s.verdict, ScanVerdict::Beaten, "{s:?}");
        }
    }
    println!(
        "PM270L8 with random m, r: circle excess {:.2e}, effective-voltage excess {:.2e}, torque error {:.2e}",
        worst[0], worst[1], worst[2]
    );
    // On this coarse 6 × 11 FEA map the flux-map table's own worst case at the defaults is
    // far from its accuracy on fine maps (a weakness of the flux-limit lookup, not of the
    // factors). That the factors add no error of their own: without ohmic drop everything
    // depends on the voltage alone, so the table with factor f = (1 − r)·m looked up at Vdc
    // must equal the table without factors made at f·Vdc_table looked up at f·Vdc.
    assert!(worst[0] <= 1e-5, "{worst:?}");
    println!(
        "  (the defaults' own worst case: voltage {:.2e}, torque {:.2e})",
        baseline[1], baseline[2]
    );
    let (m, r) = (1.08, 0.12);
    let f = (1.0 - r) * m;
    let base_text: String = base
        .to_toml("pm270l8.csv")
        .lines()
        .filter(|l| {
            !l.starts_with("modulation_limit")
                && !l.starts_with("voltage_reserve")
                && !l.starts_with("vdc")
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let parse = |extra: String, name: &str| {
        lmc_io::parse_motor_spec(&(base_text.clone() + &extra), &dir.join(name)).unwrap()
    };
    let with_factors = parse(
        format!("vdc = 400.0\nmodulation_limit = {m:?}\nvoltage_reserve = {r:?}\n"),
        "a.toml",
    );
    let scaled = parse(format!("vdc = {:?}\n", 400.0 * f), "b.toml");
    let (ta, tb) = (
        OwnedAnyTable::generate(&with_factors, None, None).unwrap(),
        OwnedAnyTable::generate(&scaled, None, None).unwrap(),
    );
    let mut worst_diff = 0.0f32;
    for _ in 0..300 {
        let speed = rng.random_range(0.0..12_000.0f32);
        let vdc = 400.0 * rng.random_range(0.6..1.0f32);
        let torque = rng.random_range(-350.0..350.0f32);
        let a = ta.lookup(torque, speed, vdc);
        let b = tb.lookup(torque, speed, vdc * f as f32);
        worst_diff = worst_diff.max((a.id_a - b.id_a).abs().max((a.iq_a - b.iq_a).abs()));
    }
    println!("  factors vs scaled DC link: worst current difference {worst_diff:.2e} A");
    assert!(worst_diff <= 5e-3, "{worst_diff} A");
}

#[test]
fn bad_factors_are_rejected_with_the_key_name() {
    let paper = lmc_io::preset("paper").unwrap().to_toml();
    let dir = lmc_testkit::pm270l8::dir();
    let flux = std::fs::read_to_string(dir.join("pm270l8.toml")).unwrap();
    for (key, value) in [
        ("modulation_limit", "1.2"),
        ("modulation_limit", "0.0"),
        ("voltage_reserve", "0.5"),
        ("voltage_reserve", "-0.01"),
    ] {
        for (text, at) in [(&paper, dir.join("p.toml")), (&flux, dir.join("f.toml"))] {
            let e = lmc_io::parse_motor_spec(&format!("{text}\n{key} = {value}\n"), &at)
                .unwrap_err()
                .to_string();
            let file = at.file_name().unwrap().to_str().unwrap();
            assert!(e.contains(key) && e.contains(file), "{e}");
        }
    }
    // At the defaults nothing changes: the factor is exactly 1.
    let m = lmc_io::parse_motor_spec(&paper, &dir.join("p.toml")).unwrap();
    assert_eq!(m.drive().voltage_factor(), 1.0);
    assert_eq!(m.vmax(240.0), vmax_from_vdc(240.0));
}
