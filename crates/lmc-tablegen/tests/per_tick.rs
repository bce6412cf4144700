//! The per-tick flux-map table judged on its own model (`lmc_tablegen::tick_check`) for
//! machines a new user brings: deep field weakening, finite speed, a coarse FEA map.
use lmc_core::DriveParams;
use lmc_core::fluxmap::params::{FluxMapParams, IronLoss};
use lmc_core::table::PerTickTable as _;
use lmc_io::owned::OwnedAnyTable;
use lmc_io::{AnyMotor, NamedFluxMapMotor, OwnedFluxMap};
use lmc_tablegen::tick_check::{judge, random_requests};
use std::sync::Arc;

fn map(psi_m: f64, n: usize, i_max: f64) -> OwnedFluxMap {
    let id_a: Vec<f64> = (0..n)
        .map(|k| -i_max + i_max * k as f64 / (n - 1) as f64)
        .collect();
    let iq_a: Vec<f64> = (0..n)
        .map(|k| -i_max + 2.0 * i_max * k as f64 / (n - 1) as f64)
        .collect();
    let (mut d, mut q) = (vec![], vec![]);
    let (ld, lq, i0) = (375e-6, 835e-6, 400.0);
    for &iq in &iq_a {
        for &id in &id_a {
            d.push(psi_m + ld * id - 0.15 * ld * id * id / i0 - 0.15 * ld / i0 * iq * iq);
            q.push(lq * iq - 0.2 * lq * iq.powi(3) / (i0 * i0) - 0.3 * ld / i0 * id * iq);
        }
    }
    OwnedFluxMap {
        id_a,
        iq_a,
        psi_d_wb: d,
        psi_q_wb: q,
        torque_nm: None,
        losses_w: Default::default(),
        mirrored: false,
        regularized: Vec::new(),
        smoothed: Vec::new(),
        extrapolated: None,
    }
}

/// Saturated machines from a co-energy (lmc-core's flux-map tests), ψm/Ld inside the current
/// circle (deep field weakening to MTPV, 10 poles) and outside it (finite speed): the per-tick
/// table lands on its model's limits and torque at 60–100 % Vdc.
#[test]
fn deep_field_weakening_machines_land_on_the_limits_per_tick() {
    use lmc_core::drive::Objective;
    let cases = [(0.9, 10), (0.7, 10), (1.2, 8)];
    for (objective, (ratio, poles)) in [Objective::Motor, Objective::Drive]
        .into_iter()
        .flat_map(|o| cases.map(|c| (o, c)))
    {
        let i_max = 197.3 / ratio;
        let p = FluxMapParams {
            iron: IronLoss::Steinmetz {
                c_fe: 1.5,
                gamma: 1.6,
            },
            drive: DriveParams {
                poles,
                i_max,
                rpm_max: if ratio < 1.0 { 9000.0 } else { 2500.0 },
                inverter: lmc_core::inverter::InverterParams::for_rating(i_max, 240.0),
                objective,
                ..DriveParams::PAPER
            },
        };
        let m = AnyMotor::FluxMap(Arc::new(
            NamedFluxMapMotor::new("d".into(), "x".into(), map(0.074, 25, i_max), p).unwrap(),
        ));
        let t = OwnedAnyTable::generate(&m, None, None).unwrap();
        let r = random_requests(&m, 1000, 3);
        let s = judge(&m, &r, |a, b, c| t.lookup(a, b, c));
        println!(
            "psi/Ld = {ratio} Imax, {poles} poles, {objective} objective: {}",
            s.summary()
        );
        if objective == Objective::Drive {
            // The exact drive optimum against the dense two-level scan of the objective.
            let pb = indicatif::ProgressBar::hidden();
            let layout = lmc_core::TableLayout {
                n_speed: 12,
                n_torque: 8,
            };
            let g = lmc_tablegen::generate::generate(&m, layout, (None, None), &pb).unwrap();
            let rows = lmc_tablegen::check::scan_table(&g, &pb);
            let scan = lmc_tablegen::check::ScanSummary::of(&rows);
            assert!(scan.passed() && scan.scanned > 50, "{scan:?}");
        }
        assert!(s.within_limits(1e-4), "{}", s.summary());
        assert!(s.torque_error_max < 0.002, "{}", s.summary());
        assert!(s.excess_quantile(0.99) < 0.02, "{}", s.summary());
    }
}

/// The PM270L8 FEA map (6 × 11 nodes): near the corner of the current and voltage limits the
/// flux-limit table's start lies up to 10 % of Imax from the optimum; the damped Newton steps
/// reach it (they used to stop there, 5.5 % beyond the voltage limit; 14 % on a 16 × 8 table).
/// On the coarse table `tbind_nm` between its far-apart nodes must not send a request whose
/// interior point is within the limit to the flux-limit path (it did, 4.9 % off the torque),
/// nor a derated point stay beyond the limit after a long projection step (0.22 %). Torque
/// within 1.5 %: what is left is the 41 × 41 grid's ψq against the map's interpolant at
/// iq ≈ 1 A in deep field weakening (1.25 % at 3 N·m).
#[test]
fn the_coarse_fea_map_stays_within_the_tablegen_tolerance_per_tick() {
    let m = lmc_testkit::pm270l8::any();
    let requests = random_requests(&m, 1000, 1);
    // The default layout, and a coarse one (16 × 8: starts up to 35 A off; the Newton steps
    // used to stop there, 14 % beyond the voltage limit).
    for (n_speed, n_torque) in [(None, None), (Some(16), Some(8))] {
        let t = OwnedAnyTable::generate(&m, n_speed, n_torque).unwrap();
        let s = judge(&m, &requests, |a, b, c| t.lookup(a, b, c));
        println!("PM270L8 {n_speed:?} x {n_torque:?}: {}", s.summary());
        assert!(s.within_limits(1e-4), "{}", s.summary());
        assert!(s.torque_error_max < 0.015, "{}", s.summary());
        assert!(s.excess_quantile(0.5) < 0.002, "{}", s.summary());
    }
}
