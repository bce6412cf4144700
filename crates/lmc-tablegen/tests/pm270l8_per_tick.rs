//! PM270L8 (the shared FEA map) through its per-tick table, judged on its own model: every
//! request of at least 2 % of the peak torque within 0.5 % of the exact torque, excess loss
//! p99 ≤ 1 %, never beyond a limit — at Vdc 60–150 % of the table's (above the table's too).
//!
//! `cargo test --release -p lmc-tablegen --test pm270l8_per_tick -- --nocapture` prints the
//! numbers (docs/results.md, "Per tick at the limit").
use lmc_core::MachineModel;
use lmc_core::table::PerTickTable as _;
use lmc_io::owned::OwnedAnyTable;
use lmc_tablegen::tick_check::{Request, TickStats, judge};
use rand::{Rng, SeedableRng, rngs::StdRng};

/// `n` seeded requests: speed ±rpm_max, Vdc `vdc_share` of the table's, torque 2–110 % of
/// the envelope at that speed and Vdc, either sign.
fn requests(model: &dyn MachineModel, n: usize, vdc_share: (f64, f64), seed: u64) -> Vec<Request> {
    let d = model.drive();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let speed_rpm = rng.random_range(-1.0..=1.0) * d.rpm_max;
        let vdc = rng.random_range(vdc_share.0..=vdc_share.1) * d.vdc;
        let Ok(env) = model.max_torque(speed_rpm, vdc) else {
            continue;
        };
        let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let torque_nm = sign * rng.random_range(0.02..=1.1) * env.torque_nm;
        out.push(Request {
            torque_nm,
            speed_rpm,
            vdc,
        });
    }
    out
}

/// Largest torque error relative to the exact torque over requests of at least 2 % of the
/// peak torque that the exact solver meets (not derated), and the worst request.
fn torque_error(
    model: &dyn MachineModel,
    requests: &[Request],
    table: &OwnedAnyTable,
) -> (f64, Option<Request>) {
    let peak = model.max_torque(0.0, model.drive().vdc).unwrap().torque_nm;
    let mut worst = (0.0, None);
    for r in requests {
        let Ok(exact) = model.optimal_current(r.torque_nm, r.speed_rpm, r.vdc) else {
            continue;
        };
        if exact.derated || r.torque_nm.abs() < 0.02 * peak {
            continue;
        }
        let c = table.lookup(r.torque_nm as f32, r.speed_rpm as f32, r.vdc as f32);
        let t = model.torque_nm(f64::from(c.id_a), f64::from(c.iq_a));
        let err = (t - exact.torque_nm).abs() / exact.torque_nm.abs();
        if err > worst.0 {
            worst = (err, Some(*r));
        }
    }
    worst
}

#[test]
fn pm270l8_meets_its_torque_loss_and_limits_at_vdc_60_to_150_percent() {
    let motor = lmc_testkit::pm270l8::any();
    let table = OwnedAnyTable::generate(&motor, None, None).unwrap();
    for (share, what) in [((0.6, 1.0), "Vdc 60-100 %"), ((1.0, 1.5), "Vdc 100-150 %")] {
        let r = requests(&motor, 800, share, 7);
        let s: TickStats = judge(&motor, &r, |a, b, c| table.lookup(a, b, c));
        let (err, at) = torque_error(&motor, &r, &table);
        println!(
            "PM270L8, {what}: {}; torque error over requests >= 2 % of peak: max {:.3} % (at {at:?})",
            s.summary(),
            100.0 * err
        );
        assert!(s.n >= 700, "{what}: {} judged", s.n);
        assert!(s.within_limits(1e-4), "{what}: {}", s.summary());
        assert!(
            err <= 0.005,
            "{what}: torque {:.3} % off at {at:?}",
            100.0 * err
        );
        assert!(s.excess_quantile(0.99) <= 0.01, "{what}: {}", s.summary());
    }
}
