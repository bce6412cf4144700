//! The per-tick table: accuracy against the exact solver over random off-grid points at
//! reduced DC-link voltages, limits never violated, and any input giving a safe output.
use lmc_core::MachineModel;
use lmc_core::table::{Flags, LIMIT_MARGIN, fill};
use lmc_core::{Motor, MotorParams, Table, TableLayout, optimal_current};
use proptest::prelude::*;
use rand::{Rng, SeedableRng, rngs::StdRng};

struct Owned {
    header: lmc_core::TableHeader,
    tmax: Vec<f32>,
    id: Vec<f32>,
}

fn build(motor: &Motor, layout: TableLayout) -> Owned {
    let mut tmax = vec![0.0; layout.n_speed];
    let mut id = vec![0.0; layout.id_len()];
    let header = fill(motor, layout, &mut tmax, &mut id).unwrap();
    Owned { header, tmax, id }
}

impl Owned {
    fn table(&self) -> Table<'_> {
        Table::new(self.header, &self.tmax, &self.id).unwrap()
    }
}

/// Output within the true current circle and the actual voltage ellipse, checked in f64
/// (1 µV of slack for f32 rounding; below 1 V of DC link the ellipse shrinks to the
/// zero-flux point, which f32 meets only to its flux resolution, 1e-7 Wb).
fn within_limits(motor: &Motor, id: f32, iq: f32, speed_rpm: f64, vdc: f64) -> bool {
    let abs_v = if vdc >= 1.0 {
        1e-6
    } else {
        1e-6 + 1e-7 * motor.omega(speed_rpm).abs()
    };
    let slack = lmc_testkit::judge::Slack { rel: 0.0, abs_v };
    let point = (f64::from(id), f64::from(iq));
    lmc_testkit::judge::within_limits(motor, point, speed_rpm, vdc, slack)
}

struct Stats {
    excess: Vec<f64>,
    worst_torque_err: f64,
    reachable: usize,
    derated: usize,
}

fn sweep(motor: &Motor, owned: &Owned, n: usize, seed: u64) -> Stats {
    let table = owned.table();
    let p = *motor.params();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut st = Stats {
        excess: Vec::new(),
        worst_torque_err: 0.0,
        reachable: 0,
        derated: 0,
    };
    for _ in 0..n {
        let speed: f64 = rng.random_range(0.0..p.drive.rpm_max);
        let vdc: f64 = p.drive.vdc * rng.random_range(0.6..1.0);
        let tlim = motor.max_torque(speed, vdc).unwrap().torque_nm;
        let frac: f64 = rng.random_range(-1.1..1.1);
        let torque = frac * tlim;
        let cmd = table.lookup(torque as f32, speed as f32, vdc as f32);
        // Evaluate against what the f32 inputs really were.
        let (speed, vdc, torque) = (
            f64::from(speed as f32),
            f64::from(vdc as f32),
            f64::from(torque as f32),
        );
        assert!(cmd.id_a.is_finite() && cmd.iq_a.is_finite() && cmd.torque_nm.is_finite());
        assert!(
            within_limits(motor, cmd.id_a, cmd.iq_a, speed, vdc),
            "outside limits: {cmd:?} at {torque} Nm {speed} rpm {vdc} V"
        );
        assert!(
            !cmd.flags.intersects(Flags::UNREACHABLE | Flags::FALLBACK),
            "{cmd:?}"
        );
        let exact = optimal_current(motor, torque, speed, vdc).unwrap();
        let t_out = f64::from(cmd.torque_nm);
        if exact.derated {
            st.derated += 1;
            assert!(
                cmd.flags.contains(Flags::DERATED)
                    || (t_out - exact.torque_nm).abs() <= 1e-3 * tlim
            );
            assert!(
                (t_out - exact.torque_nm).abs() <= 2e-3 * tlim,
                "derated torque {t_out} vs {}",
                exact.torque_nm
            );
            continue;
        }
        st.reachable += 1;
        let terr = (t_out - torque).abs() / torque.abs().max(1.0);
        st.worst_torque_err = st.worst_torque_err.max(terr);
        assert!(
            terr <= 1e-3,
            "torque {t_out} vs {torque} at {speed} rpm {vdc} V: {cmd:?}"
        );
        let loss = motor
            .loss(f64::from(cmd.id_a), f64::from(cmd.iq_a), motor.omega(speed))
            .total_w;
        st.excess
            .push((loss - exact.loss.total_w) / exact.loss.total_w);
    }
    st.excess.sort_by(f64::total_cmp);
    st
}

use lmc_testkit::judge::quantile as pct;

#[test]
fn default_table_meets_the_accuracy_targets() {
    let layout = TableLayout::DEFAULT;
    assert!(layout.data_bytes() <= 16 * 1024);
    for (name, params) in [
        ("paper", MotorParams::PAPER),
        ("strong-iron", MotorParams::STRONG_IRON_LOSS),
    ] {
        let motor = Motor::new(params).unwrap();
        let owned = build(&motor, layout);
        let st = sweep(&motor, &owned, 20_000, 7);
        let (med, p99, max) = (
            pct(&st.excess, 0.5),
            pct(&st.excess, 0.99),
            pct(&st.excess, 1.0),
        );
        println!(
            "{name}: table {}x{} = {} B; {} reachable, {} derated; excess loss median {:.4} %, p99 {:.4} %, max {:.4} %; worst torque error {:.2e}",
            layout.n_speed,
            layout.n_torque,
            layout.data_bytes(),
            st.reachable,
            st.derated,
            100.0 * med,
            100.0 * p99,
            100.0 * max,
            st.worst_torque_err
        );
        assert!(med <= 0.0005, "{name}: median excess {med}");
        assert!(p99 <= 0.01, "{name}: p99 excess {p99}");
    }
}

#[test]
fn on_grid_table_values_reproduce_the_exact_solver() {
    let motor = Motor::paper();
    let layout = TableLayout {
        n_speed: 12,
        n_torque: 9,
    };
    let owned = build(&motor, layout);
    let table = owned.table();
    for i in 0..layout.n_speed {
        let speed = layout.speed_rpm(11_000.0, i);
        let tmax = owned.tmax[i];
        for j in 0..layout.n_torque - 1 {
            let t = tmax * layout.tau(j) as f32;
            let cmd = table.lookup(t, speed as f32, 240.0);
            let exact = optimal_current(&motor, f64::from(t), speed, 240.0).unwrap();
            if j == 0 {
                // The drive objective's zero-torque node is fitted to its first cell
                // (`constant::fill`): its objective within 1 % of the exact one, or of the
                // first torque node's where that is larger (0 W at standstill), not equal.
                let w = motor.omega(speed);
                let (id, iq) = (f64::from(cmd.id_a), f64::from(cmd.iq_a));
                let got = motor.objective_w(id, iq, w, 240.0);
                let best = motor.objective_w(exact.id_a, exact.iq_a, w, 240.0);
                let t1 = f64::from(tmax * layout.tau(1) as f32);
                let next = optimal_current(&motor, t1, speed, 240.0).unwrap();
                let scale = best.max(motor.objective_w(next.id_a, next.iq_a, w, 240.0));
                assert!(got - best <= 0.01 * scale, "{speed} rpm: {got} vs {best} W");
                continue;
            }
            assert!(
                (f64::from(cmd.id_a) - exact.id_a).abs() < 0.05,
                "{speed} rpm {t} Nm: {} vs {}",
                cmd.id_a,
                exact.id_a
            );
        }
    }
}

#[test]
fn vdc_sag_moves_the_point_onto_the_smaller_ellipse() {
    // Paper Fig. 2: point A (80 N·m, table at 240 V) is outside the 210 V ellipse and moves
    // to B on it, along the same torque curve.
    let motor = Motor::paper();
    let owned = build(&motor, TableLayout::DEFAULT);
    let table = owned.table();
    let a = table.lookup(80.0, 3000.0, 240.0);
    let b = table.lookup(80.0, 3000.0, 210.0);
    assert!(!a.flags.contains(Flags::VOLTAGE_LIMITED));
    assert!(b.flags.contains(Flags::VOLTAGE_LIMITED));
    assert!(b.id_a < a.id_a);
    assert!((b.torque_nm - 80.0).abs() < 0.08);
    let exact = optimal_current(&motor, 80.0, 3000.0, 210.0).unwrap();
    assert!(
        (f64::from(b.id_a) - exact.id_a).abs() < 0.05,
        "{} vs {}",
        b.id_a,
        exact.id_a
    );
}

#[test]
fn invalid_inputs_give_safe_flagged_outputs() {
    let motor = Motor::paper();
    let owned = build(&motor, TableLayout::DEFAULT);
    let t = owned.table();
    let c = t.lookup(f32::NAN, 3000.0, 240.0);
    assert!(c.flags.contains(Flags::TORQUE_INVALID) && c.torque_nm == 0.0);
    let c = t.lookup(100.0, f32::NAN, 240.0);
    assert!(c.flags.contains(Flags::SPEED_INVALID) && c.torque_nm.abs() < 1e-3);
    let c = t.lookup(100.0, 3000.0, f32::NAN);
    assert!(c.flags.contains(Flags::VDC_INVALID));
    let c = t.lookup(100.0, 3000.0, -10.0);
    assert!(c.flags.contains(Flags::VDC_INVALID | Flags::DERATED) && c.torque_nm.abs() < 1e-3);
    assert!(within_limits(&motor, c.id_a, c.iq_a, 3000.0, 0.0));
    let c = t.lookup(30.0, 14_000.0, 240.0);
    assert!(c.flags.contains(Flags::SPEED_BEYOND_TABLE));
    assert!(within_limits(
        &motor,
        c.id_a,
        c.iq_a,
        f64::from(14_000.0f32),
        240.0
    ));
    let c = t.lookup(1e9, 1000.0, 240.0);
    assert!(c.flags.contains(Flags::DERATED) && c.torque_nm <= 265.7);
}

#[test]
fn table_new_rejects_bad_data() {
    let motor = Motor::paper();
    let owned = build(
        &motor,
        TableLayout {
            n_speed: 4,
            n_torque: 3,
        },
    );
    assert!(Table::new(owned.header, &owned.tmax[..3], &owned.id).is_err());
    let mut bad = owned.id.clone();
    bad[5] = f32::NAN;
    assert!(Table::new(owned.header, &owned.tmax, &bad).is_err());
    bad[5] = 10.0;
    assert!(Table::new(owned.header, &owned.tmax, &bad).is_err());
    let mut h = owned.header;
    h.limits.vdc = 0.0;
    assert!(Table::new(h, &owned.tmax, &owned.id).is_err());
    let mut h = owned.header;
    h.layout.n_torque = 1;
    assert!(Table::new(h, &owned.tmax, &owned.id).is_err());
    const { assert!(LIMIT_MARGIN < 1e-4) };
}

#[test]
fn the_layout_rule_holds_at_and_past_each_limit() {
    use lmc_core::TableError;
    use lmc_core::table::{MAX_SPEED_NODES, MAX_TORQUE_NODES};
    let motor = Motor::paper();
    let at = |n_speed, n_torque| TableLayout { n_speed, n_torque };
    for ok in [at(2, 2), at(MAX_SPEED_NODES, 2), at(2, MAX_TORQUE_NODES)] {
        ok.validate().unwrap();
        let owned = build(&motor, ok);
        let table = owned.table();
        // The last node is used: a command at the top speed reads the last row.
        let top = table.lookup(1.0, motor.params().drive.rpm_max as f32, 240.0);
        assert!(top.id_a.is_finite() && top.torque_nm > 0.9, "{top:?}");
    }
    for bad in [
        at(1, 32),
        at(64, 1),
        at(0, 0),
        at(MAX_SPEED_NODES + 1, 32),
        at(64, MAX_TORQUE_NODES + 1),
        at(usize::MAX, usize::MAX),
    ] {
        let e = bad.validate().unwrap_err();
        assert!(matches!(e, TableError::BadLayout { .. }), "{e:?}");
        assert!(e.to_string().contains("2..=128") && e.to_string().contains("2..=512"));
        let (mut tmax, mut id) = (vec![0.0; 4], vec![0.0; 16]);
        assert!(matches!(
            fill(&motor, bad, &mut tmax, &mut id),
            Err(TableError::BadLayout { .. })
        ));
    }
}

fn any_f32() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => -12_000.0f32..12_000.0,
        1 => proptest::num::f32::ANY,
        1 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
        1 => Just(f32::NEG_INFINITY),
        1 => Just(0.0f32),
        1 => -1e30f32..1e30,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]
    #[test]
    fn any_input_gives_finite_in_limit_output(t in any_f32(), s in any_f32(), v in prop_oneof![3 => 0.0f32..400.0, 1 => any_f32()]) {
        thread_local! {
            static OWNED: Owned = build(&Motor::paper(), TableLayout::DEFAULT);
        }
        OWNED.with(|owned| {
            let motor = Motor::paper();
            let c = owned.table().lookup(t, s, v);
            prop_assert!(c.id_a.is_finite() && c.iq_a.is_finite() && c.torque_nm.is_finite());
            let speed = if s.is_finite() { f64::from(s) } else { 11_000.0 };
            let vdc = if v.is_finite() && v > 0.0 { f64::from(v) } else { 0.0 };
            // Beyond 4x rpm_max the f32 resolution of the flux (~1e-8 Wb) times the speed
            // exceeds any voltage: there only the current limit and the flag are promised.
            if speed.abs() <= 44_000.0 {
                prop_assert!(within_limits(&motor, c.id_a, c.iq_a, speed, vdc), "{:?} at t={} s={} v={}", c, t, s, v);
            } else {
                prop_assert!(c.flags.contains(Flags::SPEED_BEYOND_TABLE));
                prop_assert!(f64::from(c.id_a).hypot(f64::from(c.iq_a)) <= 400.0);
            }
            if t.is_finite() && s.is_finite() && c.flags.is_empty() {
                prop_assert!((c.torque_nm - t).abs() <= 1e-3 * t.abs().max(1.0));
            }
            Ok(())
        })?;
    }
}

/// Inputs over the whole f32 space: ordinary ranges, NaN, ±∞, zero, negative and huge.
fn wild(rng: &mut StdRng, typical: f32) -> f32 {
    match rng.random_range(0..10) {
        0 => f32::NAN,
        1 => f32::INFINITY,
        2 => f32::NEG_INFINITY,
        3 => 0.0,
        4 => f32::from_bits(rng.random::<u32>()),
        5 => rng.random_range(-1e30f32..1e30),
        _ => rng.random_range(-1.2 * typical..1.2 * typical),
    }
}

/// Count invariant violations of `n` random lookups (see the fuzz target `lookup`).
fn sweep_invariants(n: u64, seed: u64) -> (u64, u64) {
    let motor = Motor::paper();
    let owned = build(&motor, TableLayout::DEFAULT);
    let table = owned.table();
    let mut rng = StdRng::seed_from_u64(seed);
    let (mut bad, mut flagged) = (0u64, 0u64);
    for _ in 0..n {
        let (t, s, v) = (
            wild(&mut rng, 300.0),
            wild(&mut rng, 11_000.0),
            wild(&mut rng, 240.0),
        );
        let c = table.lookup(t, s, v);
        let mut ok = c.id_a.is_finite() && c.iq_a.is_finite() && c.torque_nm.is_finite();
        ok &= f64::from(c.id_a).hypot(f64::from(c.iq_a)) <= 400.0;
        ok &= t.is_finite() || c.flags.contains(Flags::TORQUE_INVALID);
        ok &= s.is_finite() || c.flags.contains(Flags::SPEED_INVALID);
        ok &= (v.is_finite() && v > 0.0) || c.flags.contains(Flags::VDC_INVALID);
        if s.is_finite() && s.abs() <= 44_000.0 && v.is_finite() && v > 0.0 {
            ok &= within_limits(&motor, c.id_a, c.iq_a, f64::from(s), f64::from(v));
        }
        if t.is_finite() && c.flags.is_empty() {
            ok &= (c.torque_nm - t).abs() <= 1e-3 * t.abs().max(1.0);
        }
        bad += u64::from(!ok);
        flagged += u64::from(!c.flags.is_empty());
    }
    (bad, flagged)
}

#[test]
fn sweep_1e5_lookups_over_the_whole_input_space() {
    let (bad, flagged) = sweep_invariants(100_000, 11);
    println!("1e5 sweep: {bad} violations, {flagged} flagged outputs");
    assert_eq!(bad, 0);
}

/// `cargo test --release -p lmc-core --test table -- --ignored --nocapture`
#[test]
#[ignore = "long: 1e7 lookups (~1 min in release)"]
fn sweep_1e7_lookups_over_the_whole_input_space() {
    let (bad, flagged) = sweep_invariants(10_000_000, 12);
    println!("1e7 sweep: {bad} violations, {flagged} flagged outputs");
    assert_eq!(bad, 0);
}
