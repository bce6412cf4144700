//! A seeded sample of the random motor family ([`lmc_tablegen::family`]) through the whole
//! pipeline: the default table with both cross-checks (no false failures), the exact
//! solver against a brute-force scan at random operating points (never worse), and the
//! per-tick f32 table at 60–100 % of the DC-link voltage (never outside the limits; excess
//! loss over the exact optimum median ≤ 0.01 %, p99 ≤ 0.1 %, max ≤ 1 %).
//!
//! `FAMILY_MOTORS=1000 cargo test --release -p lmc-tablegen --test family -- --ignored
//! --nocapture` (or `scripts/family.sh`) runs the long version.
use indicatif::ProgressBar;
use lmc_core::MachineModel;
use lmc_core::constant::solver::top_speed_rpm;
use lmc_core::table::Flags;
use lmc_core::{Motor, TableLayout, optimal_current};
use lmc_tablegen::NamedMotor;
use lmc_tablegen::certificate::Verdict;
use lmc_tablegen::check::{KktSummary, ScanSummary, certify_table, scan_table};
use lmc_tablegen::family::family;
use lmc_tablegen::generate::generate;
use lmc_tablegen::scan::{ScanVerdict, scan_point};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Motors in the test command's sample (about half a minute on two cores).
const SAMPLE: usize = 150;
/// Random operating points per motor for the exact solver against brute force.
const EXACT_POINTS: usize = 12;
/// Random operating points per motor for the per-tick table.
const TICK_POINTS: usize = 600;

#[derive(Debug, Default)]
struct MotorResult {
    name: String,
    kkt: KktSummary,
    scan: ScanSummary,
    exact_checked: usize,
    exact_worse: usize,
    tick_violations: usize,
    excess: Vec<f64>,
    worst_torque_err: f64,
    worst_point: String,
    worst_torque_point: String,
    worst_derating: f64,
    worst_derating_point: String,
}

/// Output within the current circle and the actual voltage ellipse, checked in f64 with
/// 1e-6 relative slack for the f32 rounding of the inputs and outputs.
fn within_limits(motor: &Motor, point: (f64, f64), speed_rpm: f64, vdc: f64) -> bool {
    let slack = lmc_testkit::judge::Slack {
        rel: 1e-6,
        abs_v: 1e-6,
    };
    lmc_testkit::judge::within_limits(motor, point, speed_rpm, vdc, slack)
}

fn check_motor(nm: &NamedMotor, seed: u64) -> MotorResult {
    let motor = &nm.motor;
    let p = *motor.params();
    let hidden = ProgressBar::hidden();
    let any = lmc_tablegen::lmc_io::AnyMotor::from(nm.clone());
    let g = generate(&any, TableLayout::DEFAULT, (None, None), &hidden)
        .unwrap_or_else(|e| panic!("{}: {e}\n{p:?}", nm.name));
    let certs = certify_table(&g, &hidden).expect("constant parameters: the loss is convex");
    for c in certs.iter().filter(|c| c.verdict != Verdict::Certified) {
        println!(
            "{}: {} at {} N·m, {} rpm: gap {:.2e} of the loss (allowed {:.2e} W), {} attempts, clarabel {}",
            nm.name,
            c.verdict.name(),
            c.torque_nm,
            c.speed_rpm,
            c.gap_rel(),
            c.allowed_gap_w,
            c.attempts,
            c.kkt.status.name()
        );
    }
    let mut r = MotorResult {
        name: nm.name.clone(),
        kkt: KktSummary::of(&certs),
        scan: ScanSummary::of(&scan_table(&g, &hidden)),
        ..MotorResult::default()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for _ in 0..EXACT_POINTS {
        let speed = rng.random_range(0.0..p.drive.rpm_max);
        let vdc = p.drive.vdc * rng.random_range(0.6..1.0);
        // Above the top speed of the reduced Vdc nothing is reachable.
        let Ok(env) = motor.max_torque(speed, vdc) else {
            continue;
        };
        let torque = rng.random_range(-1.0..1.0) * env.torque_nm;
        let op = optimal_current(motor, torque, speed, vdc).unwrap();
        let s = scan_point(motor, torque, speed, vdc, (op.id_a, op.iq_a));
        r.exact_checked += usize::from(s.verdict != ScanVerdict::Unscanned);
        r.exact_worse += usize::from(s.verdict == ScanVerdict::Beaten);
    }
    let table = g.table().unwrap();
    let m = motor.machine();
    let (pd, pq) = lmc_core::constant::envelope::mtpa_on_circle(&m, m.i_max);
    let t_peak = m.torque(pd, pq);
    for _ in 0..TICK_POINTS {
        let speed = f64::from(rng.random_range(0.0..p.drive.rpm_max) as f32);
        let vdc = f64::from((p.drive.vdc * rng.random_range(0.6..1.0)) as f32);
        let Ok(env) = motor.max_torque(speed, vdc) else {
            // Above the top speed of the reduced Vdc: flagged, never a plain value.
            let cmd = table.lookup(1.0, speed as f32, vdc as f32);
            r.tick_violations += usize::from(!cmd.flags.contains(Flags::UNREACHABLE));
            continue;
        };
        let torque = f64::from((rng.random_range(-1.1..1.1) * env.torque_nm) as f32);
        let cmd = table.lookup(torque as f32, speed as f32, vdc as f32);
        let out = (f64::from(cmd.id_a), f64::from(cmd.iq_a));
        if cmd.flags.contains(Flags::UNREACHABLE) {
            // Allowed only within the per-tick limit margin of the top speed at this Vdc.
            let top = top_speed_rpm(motor, vdc).unwrap_or(f64::INFINITY);
            r.tick_violations += usize::from(speed < top * (1.0 - 1e-4));
            continue;
        }
        let bad_flags = cmd.flags.contains(Flags::FALLBACK);
        if !within_limits(motor, out, speed, vdc) || bad_flags {
            r.tick_violations += 1;
            eprintln!("{}: {cmd:?} at {torque} N·m {speed} rpm {vdc} V", nm.name);
            continue;
        }
        let exact = optimal_current(motor, torque, speed, vdc).unwrap();
        if exact.derated {
            continue;
        }
        let t_out = m.torque(out.0, out.1);
        let detail = || {
            format!(
                "{torque} N·m at {speed} rpm, {vdc} V: {cmd:?}, exact limit {} N·m, peak {t_peak} N·m",
                env.torque_nm
            )
        };
        if cmd.flags.contains(Flags::DERATED) {
            // Derated by the per-tick limit margin (1e-5) though the exact envelope just
            // reaches the command: near the top speed the torque is that sensitive.
            let deficit = (torque.abs() - t_out.abs()) / t_peak;
            if deficit > r.worst_derating {
                r.worst_derating = deficit;
                r.worst_derating_point = detail();
            }
        } else {
            let terr = (t_out - torque).abs() / torque.abs().max(1e-3 * t_peak);
            if terr > r.worst_torque_err {
                r.worst_torque_err = terr;
                r.worst_torque_point = detail();
            }
        }
        // Judged on the objective the table minimizes (the drive's: motor + inverter loss).
        let omega = motor.omega(speed);
        let loss = motor.objective_w(out.0, out.1, omega, vdc);
        let best = motor.objective_w(exact.id_a, exact.iq_a, omega, vdc);
        let excess = (loss - best) / best;
        if r.excess.iter().all(|&e| e < excess) {
            r.worst_point = format!(
                "{torque:.3} N·m at {speed:.1} rpm, {vdc:.2} V: table ({:.4}, {:.4}) A {loss:.4} W, exact ({:.4}, {:.4}) A {:.4} W, {:?}",
                out.0, out.1, exact.id_a, exact.iq_a, best, cmd.flags
            );
        }
        r.excess.push(excess);
    }
    r
}

use lmc_testkit::judge::quantile as pct;

/// The worst excess loss a per-tick table may have (the motor objective's target); `max_excess`
/// of [`run_family`].
const MAX_EXCESS: f64 = 1e-2;

fn run_family(n: usize, objective: lmc_core::drive::Objective, max_excess: f64) {
    let mut motors = family(2026, n);
    for m in &mut motors {
        let mut p = *m.motor.params();
        p.drive.objective = objective;
        m.motor = lmc_core::Motor::new(p).unwrap();
    }
    // FAMILY_ONLY=3,17 keeps those motors of the sample (to look at one again).
    if let Ok(only) = std::env::var("FAMILY_ONLY") {
        let keep: Vec<String> = only
            .split(',')
            .map(|k| format!("family-2026-{k}"))
            .collect();
        motors.retain(|m| keep.contains(&m.name));
    }
    let n = motors.len();
    let results: Vec<MotorResult> = motors
        .par_iter()
        .enumerate()
        .map(|(_, nm)| {
            let k: u64 = nm
                .name
                .rsplit('-')
                .next()
                .and_then(|k| k.parse().ok())
                .unwrap_or(0);
            check_motor(nm, k)
        })
        .collect();
    let mut excess: Vec<f64> = results.iter().flat_map(|r| r.excess.clone()).collect();
    excess.sort_by(f64::total_cmp);
    let sum = |f: &dyn Fn(&MotorResult) -> usize| results.iter().map(f).sum::<usize>();
    let worst = |f: &dyn Fn(&MotorResult) -> f64| {
        results
            .iter()
            .map(|r| (f(r), r.name.as_str()))
            .fold(
                (f64::NEG_INFINITY, ""),
                |a, b| if b.0 > a.0 { b } else { a },
            )
    };
    let worst_excess = worst(&|r| r.excess.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    let worst_torque = worst(&|r| r.worst_torque_err);
    if let Some(r) = results.iter().find(|r| r.name == worst_torque.1) {
        println!("largest torque error: {}: {}", r.name, r.worst_torque_point);
    }
    let worst_derating = worst(&|r| r.worst_derating);
    if let Some(r) = results.iter().find(|r| r.name == worst_derating.1) {
        println!(
            "largest derating below the exact envelope: {}: {}",
            r.name, r.worst_derating_point
        );
    }
    if let Some(r) = results.iter().find(|r| r.name == worst_excess.1) {
        println!("largest excess loss: {}: {}", r.name, r.worst_point);
    }
    println!(
        "family of {n}: kkt {} points, {} certified, {} uncertified, {} infeasible, {} beaten, {} re-solved; worst certified gap {:.2e} ({}); scan {} beaten; exact vs brute force {} checked, {} worse; per tick {} points, {} violations, excess loss median {:.4} %, p99 {:.4} %, max {:.4} % ({}); worst torque error {:.2e}; worst derating below the exact envelope {:.2e} of the peak torque",
        sum(&|r| r.kkt.points),
        sum(&|r| r.kkt.certified),
        sum(&|r| r.kkt.uncertified),
        sum(&|r| r.kkt.infeasible),
        sum(&|r| r.kkt.beaten),
        sum(&|r| r.kkt.resolved),
        worst(&|r| r.kkt.worst_gap_rel).0,
        worst(&|r| r.kkt.worst_gap_rel).1,
        sum(&|r| r.scan.beaten),
        sum(&|r| r.exact_checked),
        sum(&|r| r.exact_worse),
        excess.len(),
        sum(&|r| r.tick_violations),
        100.0 * pct(&excess, 0.5),
        100.0 * pct(&excess, 0.99),
        100.0 * worst_excess.0,
        worst_excess.1,
        worst_torque.0,
        worst_derating.0,
    );
    for r in &results {
        assert!(r.kkt.passed(), "{}: {:?}", r.name, r.kkt);
        assert!(r.scan.passed(), "{}: {:?}", r.name, r.scan);
        assert_eq!(r.exact_worse, 0, "{}", r.name);
        assert_eq!(r.tick_violations, 0, "{}", r.name);
        assert!(
            r.worst_torque_err <= 1e-3,
            "{}: torque error {:e}",
            r.name,
            r.worst_torque_err
        );
        assert!(
            r.worst_derating <= 2e-3,
            "{}: derated {:e} of the peak torque",
            r.name,
            r.worst_derating
        );
    }
    assert!(
        pct(&excess, 0.5) <= 1e-4,
        "median excess loss {:e}",
        pct(&excess, 0.5)
    );
    assert!(
        pct(&excess, 0.99) <= 1e-3,
        "p99 excess loss {:e}",
        pct(&excess, 0.99)
    );
    assert!(
        worst_excess.0 <= max_excess,
        "max excess loss {:?}",
        worst_excess
    );
}

#[test]
fn a_seeded_sample_of_the_family_passes_every_check() {
    run_family(SAMPLE, lmc_core::drive::Objective::Drive, MAX_EXCESS);
}

/// The paper's objective (the motor's loss alone) on a third of the sample: the certificate,
/// the scan and the per-tick check on that objective, to the same targets.
#[test]
fn a_seeded_sample_of_the_family_on_the_motor_objective_passes_every_check() {
    run_family(SAMPLE / 3, lmc_core::drive::Objective::Motor, MAX_EXCESS);
}

#[test]
#[ignore = "long: 1000 motors, run in release (scripts/family.sh)"]
fn the_whole_family_passes_every_check() {
    let n = std::env::var("FAMILY_MOTORS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1000);
    run_family(n, lmc_core::drive::Objective::Drive, MAX_EXCESS);
}
