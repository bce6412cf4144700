//! The per-tick ellipse intersection in normalised form (`lmc_core::table::ellipse_start`) against
//! brute force: the MTPV closed form against a scan, the grid start plus Halley steps
//! against a scan-and-bisect root of the quartic written out again here.
mod common;

use common::motors;
use lmc_core::Machine;
use lmc_core::table::ellipse_start::{EllipseStartGrid, mtpv_cosine, mtpv_torque};
use lmc_core::table::{FAST_HALLEY_STEPS, FAST_TOLERANCE};
use proptest::prelude::*;
use rand::{Rng, SeedableRng, rngs::StdRng};

/// `√(1 − c²)·(1 + k·c)`: the normalised torque on the flux circle, written out again.
fn torque_on_circle(k: f64, c: f64) -> f64 {
    (1.0 - c * c).max(0.0).sqrt() * (1.0 + k * c)
}

/// `k_min` of the grid for machine `m`: `(Ld − Lq)·ρ_max/(ψm·Lq)`.
fn k_min(m: &Machine<f64>) -> f64 {
    let rho_max = ((m.psi_m + m.ld * m.i_max).powi(2) + (m.lq * m.i_max).powi(2)).sqrt();
    m.saliency() * rho_max / (m.psi_m * m.lq)
}

/// The root right of MTPV of `torque_on_circle(k, c) = τ`: scan down from `c = 1` for the
/// first sign change, then bisect. `None` if the scan finds none (τ beyond MTPV).
fn reference_root(k: f64, tau: f64) -> Option<f64> {
    let f = |c: f64| torque_on_circle(k, c) - tau;
    let n = 20_000;
    let mut hi = 1.0; // f(1) = −τ ≤ 0
    for step in 1..=n {
        let lo = 1.0 - 2.0 * step as f64 / n as f64;
        if f(lo) >= 0.0 {
            let (mut a, mut b) = (lo, hi);
            for _ in 0..80 {
                let mid = 0.5 * (a + b);
                if f(mid) >= 0.0 {
                    a = mid;
                } else {
                    b = mid;
                }
            }
            return Some(0.5 * (a + b));
        }
        hi = lo;
    }
    None
}

/// Per-tick inputs `(torque_nm, ρ, 1/ρ)` that make the normalised problem `(k, τ)`.
fn inputs_for(m: &Machine<f64>, k: f64, tau: f64) -> (f32, f32, f32) {
    let a = m.psi_m * m.lq;
    let rho = if m.saliency() < 0.0 {
        k * a / m.saliency()
    } else {
        0.05
    };
    let torque = tau * a * rho * m.torque_const / (m.ld * m.lq);
    (torque as f32, rho as f32, (1.0 / rho) as f32)
}

#[test]
fn mtpv_closed_form_maximises_the_torque_on_the_circle() {
    for i in 0..=30 {
        let k = -3.0 * i as f64 / 30.0;
        let (c_scan, t_scan) = (0..=200_000)
            .map(|j| -1.0 + 2.0 * j as f64 / 200_000.0)
            .map(|c| (c, torque_on_circle(k, c)))
            .fold(
                (0.0, f64::MIN),
                |best, p| if p.1 > best.1 { p } else { best },
            );
        let c_m = mtpv_cosine(k);
        assert!(
            (c_m - c_scan).abs() < 2e-4,
            "k {k}: c_m {c_m} vs scan {c_scan}"
        );
        assert!(
            (mtpv_torque(k) - t_scan).abs() < 1e-9,
            "k {k}: τ_m {} vs scan {t_scan}",
            mtpv_torque(k)
        );
        assert!(mtpv_torque(k) >= torque_on_circle(k, c_scan) - 1e-12);
    }
}

#[test]
fn grid_start_and_halley_steps_find_the_root_right_of_mtpv() {
    for (name, motor) in motors() {
        let m = motor.machine();
        let grid = EllipseStartGrid::new(&m.to_f32());
        let salient = m.saliency() < 0.0;
        let mut rng = StdRng::seed_from_u64(7);
        let (mut solved, mut total, mut worst) = (0usize, 0usize, 0.0f64);
        let mut first_step = 0usize;
        for _ in 0..4000 {
            let k = if salient {
                rng.random_range(k_min(&m)..0.0)
            } else {
                0.0
            };
            let tau = rng.random_range(0.0..1.0) * mtpv_torque(k);
            let (torque, rho, inv_rho) = inputs_for(&m, k, tau);
            let problem = grid.start(torque, rho, inv_rho);
            let c_ref = reference_root(k, f64::from(problem.tau)).expect("τ ≤ τ_m has a root");
            total += 1;
            if problem.solve(1, FAST_TOLERANCE).is_some() {
                first_step += 1;
            }
            if let Some(c) = problem.solve(FAST_HALLEY_STEPS, FAST_TOLERANCE) {
                solved += 1;
                worst = worst.max((f64::from(c) - c_ref).abs());
            } else {
                // The fast path may give up near the tangency, or where the root has id > 0
                // (near the asymptote u → 0 of the torque curve, at large ρ and small
                // torque); a table point (id ≤ 0) moving left never needs that root.
                let id_root = (f64::from(rho) * c_ref - m.psi_m) / m.ld;
                assert!(
                    tau > 0.9 * mtpv_torque(k) || id_root > 0.0,
                    "{name}: gave up at k {k}, τ/τ_m {}, root id {id_root} A",
                    tau / mtpv_torque(k)
                );
            }
        }
        println!(
            "{name}: {solved}/{total} solved ({first_step} after one Halley step), worst |Δc| {worst:.2e}"
        );
        assert!(worst < 2e-5, "{name}: worst |Δc| {worst}");
        assert!(
            solved * 100 >= total * 99,
            "{name}: only {solved}/{total} solved"
        );
    }
}

#[test]
fn torque_beyond_mtpv_gives_no_root() {
    let m = motors()[0].1.machine();
    let grid = EllipseStartGrid::new(&m.to_f32());
    let mut rng = StdRng::seed_from_u64(8);
    for _ in 0..4000 {
        let k = rng.random_range(k_min(&m)..0.0);
        let tau = mtpv_torque(k) * rng.random_range(1.0005..2.0);
        let (torque, rho, inv_rho) = inputs_for(&m, k, tau);
        let problem = grid.start(torque, rho, inv_rho);
        assert_eq!(
            problem.solve(FAST_HALLEY_STEPS, FAST_TOLERANCE),
            None,
            "k {k}, τ/τ_m {}",
            tau / mtpv_torque(k)
        );
    }
}

/// The derated test of the per-tick path (`beyond_mtpv`, τ_m interpolated between the grid's
/// k nodes) against the closed form `mtpv_torque` in f64. Both of its errors are safe and cost
/// only time: a τ just beyond τ_m not told derated tries the Halley steps, which find no root;
/// a τ just below it told derated takes the bracketed solve. Both bands must stay narrow, and
/// outside them the test must be right.
#[test]
fn derated_test_agrees_with_the_closed_form_mtpv_torque() {
    for (name, motor) in motors() {
        let m = motor.machine();
        if m.saliency() >= 0.0 {
            continue;
        }
        let grid = EllipseStartGrid::new(&m.to_f32());
        let mut rng = StdRng::seed_from_u64(9);
        let (mut above, mut below) = (0.0f64, 0.0f64);
        for _ in 0..4000 {
            let k = rng.random_range(k_min(&m)..0.0);
            let tau = mtpv_torque(k) * rng.random_range(0.9..1.1);
            let (torque, rho, inv_rho) = inputs_for(&m, k, tau);
            let problem = grid.start(torque, rho, inv_rho);
            let ratio = f64::from(problem.tau) / mtpv_torque(f64::from(problem.k));
            match (ratio >= 1.0, problem.beyond_mtpv()) {
                (true, false) => above = above.max(ratio - 1.0),
                (false, true) => below = below.max(1.0 - ratio),
                _ => {}
            }
        }
        println!(
            "{name}: τ up to {above:.1e} beyond τ_m not told derated, up to {below:.1e} below it told derated"
        );
        // 16 k nodes: τ_m is convex in k, so the chords lie above it (0.24 % on the paper motor).
        assert!(
            above < 5e-3 && below < 5e-3,
            "{name}: bands {above}, {below}"
        );
    }
}

#[test]
fn degenerate_machine_gives_no_fast_solution_and_no_panic() {
    let good = motors()[0].1.machine().to_f32();
    for m in [
        Machine { psi_m: 0.0, ..good },
        Machine { lq: 0.0, ..good },
        Machine {
            ld: f32::NAN,
            ..good
        },
        Machine {
            i_max: f32::INFINITY,
            ..good
        },
    ] {
        let grid = EllipseStartGrid::new(&m);
        for (torque, rho) in [(0.0, 0.05), (50.0, 0.05), (200.0, 0.01)] {
            let problem = grid.start(torque, rho, 1.0 / rho);
            assert_eq!(
                problem.solve(FAST_HALLEY_STEPS, FAST_TOLERANCE),
                None,
                "{m:?}"
            );
        }
    }
}

proptest! {
    #[test]
    fn start_is_finite_and_on_the_circle_for_any_finite_input(
        torque in 0.0f32..1e6,
        rho in 1e-6f32..1e3,
    ) {
        let m = motors()[0].1.machine().to_f32();
        let grid = EllipseStartGrid::new(&m);
        let problem = grid.start(torque, rho, 1.0 / rho);
        prop_assert!(problem.c0.is_finite() && (-1.0..=1.0).contains(&problem.c0));
        if let Some(c) = problem.solve(FAST_HALLEY_STEPS, FAST_TOLERANCE) {
            prop_assert!(c.is_finite());
        }
    }
}
