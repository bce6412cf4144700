//! lmc's flux-map solver beside femagtools (another open tool) on the same FEA data: the
//! PM270L8 map's MTPA and its peak torque at the 200 A current limit, from
//! `data/flux-maps/pm270l8/femagtools_mtpa.csv` (written by `scripts/femagtools_reference.py`
//! with femagtools' `PmRelMachinePsidq`, which interpolates by scipy's cubic
//! `RectBivariateSpline`; lmc uses a C¹ Hermite interpolant, so on this coarse 6 × 6 grid the two
//! differ by their interpolation).

use lmc_core::MachineModel;
use lmc_core::fluxmap::solver::{max_torque, mtpa};

#[test]
fn mtpa_and_peak_torque_agree_with_femagtools() {
    let dir = lmc_testkit::pm270l8::dir();
    let m = lmc_testkit::pm270l8::motor();
    let motor = m.motor();
    let text = std::fs::read_to_string(dir.join("femagtools_mtpa.csv")).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("torque"))
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let (mut worst_i, mut worst_t) = (0.0f64, 0.0f64);
    let (last, mtpa_rows) = rows.split_last().unwrap();
    for r in mtpa_rows {
        let (t, id_f, iq_f) = (r[0], r[1], r[2]);
        let (id, iq) = mtpa(motor, t).unwrap();
        assert!((motor.torque_nm(id, iq) - t).abs() < 1e-6 * t);
        let di = (id - id_f).hypot(iq - iq_f) / id_f.hypot(iq_f);
        // femagtools' current for this torque, on lmc's interpolant.
        let dt = (motor.torque_nm(id_f, iq_f) - t).abs() / t;
        println!(
            "{t:>6.1} N·m: lmc ({id:8.3}, {iq:8.3}) A, femagtools ({id_f:8.3}, {iq_f:8.3}) A: |di| {:.2} % of |i|; femagtools' point makes {:.2} % other torque on lmc's map",
            100.0 * di,
            100.0 * dt
        );
        // Below 50 N·m the MTPA point lies within the first 40 A cell of the grid, where the
        // two interpolants differ most.
        let (tol_i, tol_t) = if t >= 50.0 {
            (0.015, 0.005)
        } else {
            (0.05, 0.03)
        };
        assert!(di < tol_i && dt < tol_t, "{t} N·m: {di} {dt}");
        worst_i = worst_i.max(di);
        worst_t = worst_t.max(dt);
    }
    let env = max_torque(motor, 0.0, motor.params().drive.vdc).unwrap();
    let dpeak = (env.torque_nm - last[0]).abs() / last[0];
    println!(
        "peak torque at 200 A: lmc {:.3} N·m at ({:.2}, {:.2}) A, femagtools {:.3} N·m at ({:.2}, {:.2}) A: {:.3} %",
        env.torque_nm,
        env.id,
        env.iq,
        last[0],
        last[1],
        last[2],
        100.0 * dpeak
    );
    assert!(dpeak < 0.002, "peak torque differs by {dpeak}");
    println!(
        "worst |di| {:.2} %, worst torque of femagtools' points {:.2} %",
        100.0 * worst_i,
        100.0 * worst_t
    );
}
