//! Tables over magnet temperature, judged on the model at the actual temperatures: random
//! requests at Vdc 60–100 %, magnet −40…150 °C (constant kind) or anywhere in the maps' range
//! (flux-map kind, between maps included), winding −40…180 °C, through the set's blended
//! working table (what firmware runs) against the exact optimum at those temperatures — and,
//! beside it, through one table made at the reference temperature.
//!
//! `cargo test --release -p lmc-tablegen --test temperature -- --nocapture` prints the numbers
//! (docs/results.md, "Temperature").
use lmc_core::AtTemperature as _;
use lmc_core::table::PerTickTable as _;
use std::path::Path;
use std::sync::Arc;

use lmc_core::drive::{COPPER_RS_TEMP_COEFF, DEFAULT_TEMP_REF_C};
use lmc_core::fluxmap::params::{FluxMapParams, IronLoss};
use lmc_core::{DriveParams, MachineModel, Motor, Temperatures};
use lmc_io::owned::{OwnedAnyTable, OwnedTables};
use lmc_io::temperature_maps::{TemperatureMap, TemperatureMaps};
use lmc_io::{AnyMotor, NamedFluxMapMotor};
use lmc_tablegen::tick_check::{TickStats, judge, random_requests};
use lmc_testkit::saturated::{self, Grid, Saturated};
use rand::{Rng, SeedableRng, rngs::StdRng};

const SET_TEMPS_C: [f64; 4] = [-40.0, 20.0, 80.0, 150.0];

/// A family motor with NdFeB-like ψm and copper rs coefficients, its top speed (finite-speed
/// machines) above `rpm_max` even with the cold magnets of −40 °C.
fn temperature_motor(rng: &mut StdRng) -> Motor {
    loop {
        let mut p = *lmc_tablegen::family::draw(rng).params();
        p.psi_m_temp_coeff = rng.random_range(-0.0012..-0.0009);
        p.drive.rs_temp_coeff = COPPER_RS_TEMP_COEFF;
        let cold = p.psi_m * (1.0 + p.psi_m_temp_coeff * (-40.0 - DEFAULT_TEMP_REF_C));
        let excess = cold - p.ld * p.drive.i_max;
        if excess > 0.0 {
            let per_rpm = lmc_core::conventions::electrical_rad_s_per_rpm(p.drive.poles);
            let top = p.drive.vmax(p.drive.vdc) / excess / per_rpm;
            p.drive.rpm_max = p.drive.rpm_max.min(0.9 * top);
        }
        if let Ok(m) = Motor::new(p) {
            return m;
        }
    }
}

/// Requests on the machine at `t`, and the stats of the set's blend and of `single` there.
fn judge_at(
    motor: &AnyMotor,
    t: Temperatures,
    set: &OwnedTables,
    single: &OwnedAnyTable,
    seed: u64,
    n: usize,
) -> (TickStats, TickStats) {
    let hot = motor.at_temperature(t).unwrap();
    let requests = random_requests(&hot, n, seed);
    let (blend, _) = set.blend_at(t.magnet_c as f32).unwrap();
    (
        judge(&hot, &requests, |a, b, c| blend.lookup(a, b, c)),
        judge(&hot, &requests, |a, b, c| single.lookup(a, b, c)),
    )
}

fn report(what: &str, set: &TickStats, single: &TickStats) {
    println!("{what}, the set's blend: {}", set.summary());
    println!(
        "{what}, one table at the reference temperature: {}",
        single.summary()
    );
}

#[test]
fn a_constant_family_over_temperature_meets_the_targets_where_one_table_does_not() {
    let mut rng = StdRng::seed_from_u64(2026);
    let (mut set_stats, mut single_stats) = (TickStats::default(), TickStats::default());
    let (mut finite, mut infinite) = (0, 0);
    for k in 0..16 {
        let motor = temperature_motor(&mut rng);
        let p = motor.params();
        if p.psi_m > p.ld * p.drive.i_max {
            finite += 1
        } else {
            infinite += 1
        }
        let any = AnyMotor::from(motor);
        let set = OwnedTables::generate(&any, None, None, Some(&SET_TEMPS_C)).unwrap();
        let single = OwnedAnyTable::generate(&any, None, None).unwrap();
        for j in 0..8 {
            let t = Temperatures {
                magnet_c: rng.random_range(-40.0..=150.0),
                winding_c: rng.random_range(-40.0..=180.0),
            };
            let (a, b) = judge_at(&any, t, &set, &single, 100 * k + j, 25);
            set_stats.add(a);
            single_stats.add(b);
        }
    }
    println!(
        "16 constant motors ({finite} finite-speed, {infinite} infinite-speed), tables at {SET_TEMPS_C:?} °C"
    );
    report("constant family", &set_stats, &single_stats);
    assert!(set_stats.n > 2000);
    assert!(
        set_stats.torque_error_max <= 0.005,
        "{}",
        set_stats.summary()
    );
    assert!(set_stats.within_limits(1e-5), "{}", set_stats.summary());
    assert!(
        set_stats.excess_quantile(0.5) <= 0.002,
        "{}",
        set_stats.summary()
    );
    assert!(
        set_stats.excess_quantile(0.99) <= 0.02,
        "{}",
        set_stats.summary()
    );
    // What the set is for: one table misses the torque by percent somewhere in the range.
    assert!(
        single_stats.torque_error_max > 0.02,
        "{}",
        single_stats.summary()
    );
}

/// The test kit's saturated IPMSM ([`lmc_testkit::saturated`]) with the paper motor's
/// inductances, its magnet flux following the temperature linearly, on an 8-pole drive.
const SATURATED: Saturated = Saturated {
    psi_m_temp_coeff: -0.0011,
    ..Saturated::MILD
};

fn flux_params(i_max: f64, rpm_max: f64) -> FluxMapParams {
    let kit = saturated::params(i_max);
    FluxMapParams {
        drive: DriveParams {
            poles: 8,
            rpm_max,
            ..kit.drive
        },
        ..kit
    }
}

/// The flux-map motor of `m`'s 25 × 25 maps at `maps_c` (°C) with `params`.
fn maps_motor(m: &Saturated, params: FluxMapParams, maps_c: &[f64]) -> AnyMotor {
    let path = Path::new("<test>");
    let grid = Grid::half_disc(params.drive.i_max, 25, 25);
    let maps = maps_c
        .iter()
        .map(|&t| TemperatureMap {
            magnet_temp_c: t,
            path: path.join(format!("{t}.csv")),
            map: m.map(&grid, t),
        })
        .collect();
    let maps = TemperatureMaps::new(maps, path).unwrap();
    let motor = NamedFluxMapMotor::with_temperature_maps("sat".into(), maps, params).unwrap();
    AnyMotor::FluxMap(Arc::new(motor))
}

/// The truth at `t`: the analytic machine `m` at θm on a fine 61 × 61 grid, rs at θw.
fn truth_at(m: &Saturated, params: FluxMapParams, t: Temperatures) -> AnyMotor {
    let grid = Grid::half_disc(params.drive.i_max, 61, 61);
    let path = Path::new("<test>");
    let fine = NamedFluxMapMotor::new(
        "truth".into(),
        path.into(),
        m.map(&grid, t.magnet_c),
        params,
    )
    .unwrap();
    AnyMotor::FluxMap(Arc::new(fine))
        .at_temperature(Temperatures { magnet_c: 0.0, ..t })
        .unwrap()
}

#[test]
fn saturated_machines_with_maps_at_three_temperatures_are_judged_on_their_truth() {
    let maps_c = [-20.0, 60.0, 140.0];
    // ψm/Ld = 197 A: inside the 400 A circle (infinite speed, deep field weakening), outside
    // the 150 A one (finite speed).
    let machines = [(400.0, 9000.0), (150.0, 3000.0)];
    let mut rng = StdRng::seed_from_u64(7);
    let (mut set_stats, mut single_stats) = (TickStats::default(), TickStats::default());
    for (i_max, rpm_max) in machines {
        let m = SATURATED;
        let params = flux_params(i_max, rpm_max);
        let motor = maps_motor(&m, params, &maps_c);
        let set =
            OwnedTables::generate(&motor, None, None, Some(&[-20.0, 20.0, 60.0, 100.0, 140.0]))
                .unwrap();
        let single = OwnedAnyTable::generate(&motor, None, None).unwrap();
        for j in 0..6 {
            let t = Temperatures {
                magnet_c: rng.random_range(-20.0..=140.0),
                winding_c: rng.random_range(-40.0..=180.0),
            };
            let truth = truth_at(&m, params, t);
            let requests = random_requests(&truth, 25, 50 + j);
            let (blend, _) = set.blend_at(t.magnet_c as f32).unwrap();
            set_stats.add(judge(&truth, &requests, |a, b, c| blend.lookup(a, b, c)));
            single_stats.add(judge(&truth, &requests, |a, b, c| single.lookup(a, b, c)));
        }
    }
    report("saturated flux-map machines", &set_stats, &single_stats);
    assert!(set_stats.n >= 250);
    assert!(set_stats.within_limits(1e-4), "{}", set_stats.summary());
    assert!(
        set_stats.torque_error_max <= 0.005,
        "{}",
        set_stats.summary()
    );
    assert!(
        set_stats.excess_quantile(0.5) <= 0.002,
        "{}",
        set_stats.summary()
    );
    assert!(
        set_stats.excess_quantile(0.99) <= 0.02,
        "{}",
        set_stats.summary()
    );
    assert!(
        single_stats.torque_error_max > set_stats.torque_error_max,
        "{}",
        single_stats.summary()
    );
}

#[test]
fn bad_temperatures_and_lists_are_errors_naming_them() {
    let mut p = *Motor::paper().params();
    p.psi_m_temp_coeff = -0.0011;
    let m = AnyMotor::from(Motor::new(p).unwrap());
    for bad in [f64::NAN, f64::INFINITY, -100.0, 400.0] {
        let e = m.at_temperatures(Some(bad), None).unwrap_err().to_string();
        assert!(e.contains("magnet_temp_c"), "{e}");
        let e = m.at_temperatures(None, Some(bad)).unwrap_err().to_string();
        assert!(e.contains("winding_temp_c"), "{e}");
    }
    for list in [
        &[20.0, -40.0][..],
        &[20.0, 20.0],
        &[20.0],
        &[f64::NAN, 20.0],
    ] {
        let e = OwnedTables::generate(&m, None, None, Some(list))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("temperature") || e.contains("slices"),
            "{list:?}: {e}"
        );
    }
    // At the reference temperature the motor is unchanged.
    let same = m.at_temperatures(Some(20.0), Some(20.0)).unwrap();
    assert_eq!(same.drive(), m.drive());
    let AnyMotor::Constant(c) = &*same else {
        panic!()
    };
    assert_eq!(c.motor.params().psi_m, 0.074);
}

/// What the winding temperature does to the optimum the per-tick path ignores: the set's
/// blend at magnet 80 °C judged on the motor with its winding at 20 °C and at 180 °C.
#[test]
fn the_winding_temperature_moves_the_optimum_little() {
    let mut rng = StdRng::seed_from_u64(99);
    let (mut cool, mut hot) = (TickStats::default(), TickStats::default());
    for k in 0..8 {
        let any = AnyMotor::from(temperature_motor(&mut rng));
        let set = OwnedTables::generate(&any, None, None, Some(&SET_TEMPS_C)).unwrap();
        let (blend, _) = set.blend_at(80.0).unwrap();
        for (winding_c, stats) in [(20.0, &mut cool), (180.0, &mut hot)] {
            let m = any
                .at_temperature(Temperatures {
                    magnet_c: 80.0,
                    winding_c,
                })
                .unwrap();
            let requests = random_requests(&m, 200, k);
            stats.add(judge(&m, &requests, |a, b, c| blend.lookup(a, b, c)));
        }
    }
    println!("winding 20 °C: {}", cool.summary());
    println!("winding 180 °C: {}", hot.summary());
    assert!(
        hot.excess_quantile(0.5) < 0.002 && hot.excess_quantile(0.99) < 0.02,
        "{}",
        hot.summary()
    );
}

/// One machine of the hot-winding family: the test kit's saturation (mild or strong) on
/// `poles` poles, ψm/Ld = 197 A inside (`i_max` 400 A) or outside (150 A) the current
/// circle, strong iron loss, `rs` 1–2.5× the paper's with copper's coefficient, maps at
/// 20/80/140 °C as a new user measures them.
fn hot_winding_machine(k: usize, rng: &mut StdRng) -> (Saturated, FluxMapParams) {
    let base = if k.is_multiple_of(2) {
        Saturated::MILD
    } else {
        Saturated::STRONG
    };
    let m = Saturated {
        psi_m_temp_coeff: -0.0011,
        ..base
    };
    let poles = [4u32, 6, 8, 10][k % 4];
    let (i_max, rpm_8_poles) = if k % 3 == 2 {
        (150.0, 3000.0)
    } else {
        (400.0, 9000.0)
    };
    let kit = saturated::params(i_max);
    let params = FluxMapParams {
        iron: IronLoss::Steinmetz {
            c_fe: rng.random_range(1.5..=6.0),
            gamma: 1.6,
        },
        drive: DriveParams {
            poles,
            rpm_max: rpm_8_poles * 8.0 / f64::from(poles),
            rs: kit.drive.rs * rng.random_range(0.5..=3.0),
            rs_temp_coeff: COPPER_RS_TEMP_COEFF,
            ..kit.drive
        },
    };
    (m, params)
}

/// Tables of the hot-winding family over magnet temperature, with the winding axis
/// `winding_c` (empty: none), judged on the truth at random magnet (20…140 °C) and winding
/// (−40…180 °C) temperatures.
fn hot_winding_family(winding_c: &[f64], machines: usize, per_machine: usize) -> TickStats {
    let maps_c = [20.0, 80.0, 140.0];
    let mut rng = StdRng::seed_from_u64(31);
    let mut stats = TickStats::default();
    for k in 0..machines {
        let (m, params) = hot_winding_machine(k, &mut rng);
        let motor = maps_motor(&m, params, &maps_c);
        let set = OwnedTables::generate_over(&motor, None, None, Some(&maps_c), winding_c).unwrap();
        for j in 0..per_machine {
            let t = Temperatures {
                magnet_c: rng.random_range(20.0..=140.0),
                winding_c: rng.random_range(-40.0..=180.0),
            };
            let truth = truth_at(&m, params, t);
            let requests = random_requests(&truth, 25, 300 + (k * per_machine + j) as u64);
            let (blend, _) = set
                .blend_at_temperatures(t.magnet_c as f32, Some(t.winding_c as f32))
                .unwrap();
            stats.add(judge(&truth, &requests, |a, b, c| blend.lookup(a, b, c)));
        }
    }
    stats
}

/// The winding axis where the winding is what moves the optimum: saturated machines with
/// strong iron loss, the winding anywhere in −40…180 °C. `cargo test --release -p
/// lmc-tablegen --test temperature hot_windings -- --nocapture` prints both (docs/results.md).
#[test]
fn hot_windings_cost_less_with_a_winding_axis() {
    let without = hot_winding_family(&[], 4, 6);
    let with = hot_winding_family(&[-40.0, 180.0], 4, 6);
    println!("hot windings, no winding axis: {}", without.summary());
    println!(
        "hot windings, winding axis -40/180 degC: {}",
        with.summary()
    );
    assert!(with.n >= 500);
    assert!(with.within_limits(1e-4), "{}", with.summary());
    assert!(with.torque_error_max <= 0.005, "{}", with.summary());
    assert!(with.excess_quantile(0.99) <= 0.02, "{}", with.summary());
    // The axis is what lowers the loss: the same requests cost less with it.
    assert!(
        with.excess_quantile(0.5) < 0.8 * without.excess_quantile(0.5)
            && with.excess_quantile(0.99) < without.excess_quantile(0.99),
        "with: {}; without: {}",
        with.summary(),
        without.summary()
    );
}

#[test]
fn winding_lists_are_checked_and_name_what_is_wrong() {
    let mut p = *Motor::paper().params();
    p.psi_m_temp_coeff = -0.0011;
    let m = AnyMotor::from(Motor::new(p).unwrap());
    let magnets = [20.0, 100.0];
    let cases: [(&[f64], &[f64], &str); 4] = [
        (&magnets, &[100.0, 20.0], "increasing"),
        (&magnets, &[20.0, f64::NAN], "winding_temp_c"),
        (&magnets, &[20.0, 900.0], "winding_temp_c"),
        (
            &[-40.0, 0.0, 20.0, 60.0, 100.0, 140.0],
            &[-40.0, 70.0, 180.0],
            "slices",
        ),
    ];
    for (magnet, winding, what) in cases {
        let e = OwnedTables::generate_over(&m, Some(8), Some(8), Some(magnet), winding)
            .unwrap_err()
            .to_string();
        assert!(e.contains(what), "{magnet:?} {winding:?}: {e}");
    }
    // A winding axis alone: the magnet axis is the reference temperature.
    let set = OwnedTables::generate_over(&m, Some(8), Some(8), None, &[20.0, 150.0]).unwrap();
    assert_eq!(set.magnet_temps_c(), Some(&[20.0f32][..]));
    assert_eq!(set.winding_temps_c(), Some(&[20.0f32, 150.0][..]));
}
