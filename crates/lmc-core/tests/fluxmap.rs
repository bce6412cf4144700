//! Flux-map motors against analytic truth: a smooth saturated IPMSM with self- and
//! cross-saturation built from a co-energy (so reciprocal), sampled on a grid; the paper's
//! constant-parameter motor sampled as a map.
use lmc_core::DriveParams;
use lmc_core::fluxmap::motor::FluxMapMotor;
use lmc_core::fluxmap::params::FluxMapParams;
use lmc_core::fluxmap::solver::{max_torque, mtpa, optimal_current};
use lmc_core::{MachineModel, Motor, MotorParams, optimal_current as paper_optimum};
use lmc_testkit::saturated::OwnedFluxMap;
use rand::{Rng, SeedableRng, rngs::StdRng};

/// The analytic machine of the test kit ([`lmc_testkit::saturated`]): a co-energy with self-
/// and cross-saturation, `ψd = ∂W'/∂id`, `ψq = ∂W'/∂iq`; [`Analytic::MILD`] on the paper
/// motor's ψm, Ld, Lq.
use lmc_testkit::saturated::{self, Saturated as Analytic};

const SAT: Analytic = Analytic::MILD;

const POLES: u32 = 6;
const RS: f64 = 9.5e-3;
const C_FE: f64 = 1.5;
const GAMMA: f64 = 1.6;
const C_STR: f64 = 3e-8;

/// The kit's drive (the paper's constants at `i_max`, eq. 7 iron loss c_fe 1.5, γ 1.6): the
/// constants [`Truth`] writes out again, with the motor's loss as the objective (the truth
/// here is the motor's; the drive objective has its own test in `drive_objective.rs`).
fn params(i_max: f64) -> FluxMapParams {
    let kit = saturated::params(i_max);
    FluxMapParams {
        drive: DriveParams {
            objective: lmc_core::drive::Objective::Motor,
            ..kit.drive
        },
        ..kit
    }
}

/// `flux` on `n_id × n_iq` nodes over the half disc of `i_max`.
fn sample(
    flux: impl Fn(f64, f64) -> (f64, f64),
    n_id: usize,
    n_iq: usize,
    i_max: f64,
) -> OwnedFluxMap {
    saturated::sample(flux, &saturated::Grid::half_disc(i_max, n_id, n_iq))
}

/// The truth of the analytic machine: torque, voltage and loss in closed form, and the
/// optimum by a two-level brute-force scan of the torque curve.
struct Truth {
    a: Analytic,
    i_max: f64,
}

impl Truth {
    fn torque(&self, id: f64, iq: f64) -> f64 {
        let (d, q) = self.a.flux(id, iq);
        0.75 * f64::from(POLES) * (d * iq - q * id)
    }
    fn omega(rpm: f64) -> f64 {
        rpm * std::f64::consts::PI / 30.0 * f64::from(POLES) / 2.0
    }
    fn loss(&self, id: f64, iq: f64, w: f64) -> f64 {
        let (d, q) = self.a.flux(id, iq);
        let i2 = id * id + iq * iq;
        1.5 * RS * i2 + C_FE * w.abs().powf(GAMMA) * (d * d + q * q) + C_STR * w * w * i2
    }
    fn voltage(&self, id: f64, iq: f64, w: f64) -> f64 {
        let (d, q) = self.a.flux(id, iq);
        w.abs() * d.hypot(q)
    }
    /// iq ≥ 0 on the torque curve at id within the circle, by bisection.
    fn iq(&self, t: f64, id: f64) -> Option<f64> {
        let hi = (self.i_max * self.i_max - id * id).max(0.0).sqrt();
        if self.torque(id, hi) < t {
            return None;
        }
        let (mut lo, mut hi) = (0.0, hi);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if self.torque(id, mid) < t {
                lo = mid
            } else {
                hi = mid
            }
        }
        Some(0.5 * (lo + hi))
    }
    fn optimum(&self, t: f64, rpm: f64, vdc: f64) -> Option<(f64, f64, f64)> {
        let w = Self::omega(rpm);
        let vmax = vdc / 3f64.sqrt();
        let eval = |id: f64| {
            let iq = self.iq(t, id)?;
            (self.voltage(id, iq, w) <= vmax).then(|| (id, iq, self.loss(id, iq, w)))
        };
        let scan = |lo: f64, hi: f64, n: usize| {
            (0..=n)
                .filter_map(|k| eval(lo + (hi - lo) * k as f64 / n as f64))
                .min_by(|a, b| a.2.total_cmp(&b.2))
        };
        let best = scan(-self.i_max, 0.0, 2000)?;
        let h = self.i_max / 2000.0;
        scan((best.0 - h).max(-self.i_max), (best.0 + h).min(0.0), 2000)
    }
}

/// A reachable request drawn at 60–100 % of 240 V: `(speed, vdc, t, envelope, true optimum's
/// loss)` with `t` a fraction in `frac` of the envelope; `None` (draws consumed) where the
/// motor or the truth has no answer.
fn reachable_request(
    rng: &mut StdRng,
    motor: &FluxMapMotor<'_>,
    truth: &Truth,
    speed_max: f64,
    frac: std::ops::Range<f64>,
) -> Option<(f64, f64, f64, f64, f64)> {
    let speed = rng.random_range(0.0..speed_max);
    let vdc = 240.0 * rng.random_range(0.6..1.0);
    let env = max_torque(motor, speed, vdc).ok()?;
    let t = rng.random_range(frac) * env.torque_nm;
    let (_, _, l_true) = truth.optimum(t, speed, vdc)?;
    Some((speed, vdc, t, env.torque_nm, l_true))
}

/// The default per-tick table of `motor`, its flux-limit table up to `eq_speed_max` (rpm):
/// header and arrays.
fn per_tick_arrays(
    motor: &FluxMapMotor<'_>,
    eq_speed_max: f64,
) -> (
    lmc_core::table::fluxmap::FluxTableHeader,
    [Vec<f32>; lmc_core::table::fluxmap::N_ARRAYS],
) {
    let layout = lmc_core::table::fluxmap::FluxTableLayout::DEFAULT;
    let mut arrays = layout.lengths().map(|n| vec![0.0f32; n]);
    let header = lmc_core::table::fluxmap::fill(
        motor,
        layout,
        eq_speed_max,
        arrays.each_mut().map(|v| v.as_mut_slice()),
    )
    .unwrap();
    (header, arrays)
}

#[test]
fn interpolation_error_on_held_out_nodes_of_a_fine_map() {
    let i_max = 400.0;
    let fine = sample(|d, q| SAT.flux(d, q), 49, 49, i_max);
    let coarse = sample(|d, q| SAT.flux(d, q), 25, 25, i_max);
    let map = coarse.map().unwrap();
    let motor = FluxMapMotor::new(map, params(i_max)).unwrap();
    let truth = Truth { a: SAT, i_max };
    let psi_scale = SAT.psi_m.max(SAT.lq * i_max);
    let t_peak = 0.75 * 6.0 * SAT.psi_m * i_max;
    let (mut worst_psi, mut worst_t) = (0.0f64, 0.0f64);
    for (j, &q) in fine.iq_a.iter().enumerate() {
        for (i, &d) in fine.id_a.iter().enumerate() {
            if i % 2 == 0 && j % 2 == 0 {
                continue; // a node of the coarse map
            }
            let (pd, pq) = motor.flux_wb(d, q);
            let k = j * fine.id_a.len() + i;
            worst_psi = worst_psi.max(
                (pd - fine.psi_d_wb[k])
                    .abs()
                    .max((pq - fine.psi_q_wb[k]).abs()),
            );
            worst_t = worst_t.max((motor.torque_nm(d, q) - truth.torque(d, q)).abs());
        }
    }
    println!(
        "25x25 map of the analytic machine, 1776 held-out nodes of a 49x49 map: worst |dpsi| {:.2e} Wb ({:.2e} of {:.3} Wb), worst |dT| {:.3e} N·m ({:.2e} of {:.1} N·m)",
        worst_psi,
        worst_psi / psi_scale,
        psi_scale,
        worst_t,
        worst_t / t_peak,
        t_peak
    );
    assert!(worst_psi / psi_scale < 1e-3 && worst_t / t_peak < 1e-3);
}

#[test]
fn a_constant_parameter_motor_sampled_as_a_map_gives_todays_optimum() {
    // Both on the motor objective (this file's `params`).
    let paper = Motor::new(MotorParams {
        drive: DriveParams {
            objective: lmc_core::drive::Objective::Motor,
            ..MotorParams::STRONG_IRON_LOSS.drive
        },
        ..MotorParams::STRONG_IRON_LOSS
    })
    .unwrap();
    let p = *paper.params();
    let m = paper.machine();
    let grid = sample(|d, q| (m.flux_d(d), m.flux_q(q)), 9, 17, p.drive.i_max);
    let motor = FluxMapMotor::new(grid.map().unwrap(), params(p.drive.i_max)).unwrap();
    let mut rng = StdRng::seed_from_u64(13);
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let speed = rng.random_range(0.0..p.drive.rpm_max);
        let vdc = p.drive.vdc * rng.random_range(0.6..1.0);
        let tmax = paper.max_torque(speed, vdc).unwrap().torque_nm;
        let t = rng.random_range(-1.0..1.0) * tmax;
        let a = paper_optimum(&paper, t, speed, vdc).unwrap();
        let b = optimal_current(&motor, t, speed, vdc).unwrap();
        assert!((b.torque_nm - t).abs() <= 1e-6 * tmax, "{b:?} vs {t}");
        let excess = (b.loss.total_w - a.loss.total_w) / a.loss.total_w;
        worst = worst.max(excess.abs());
        assert!(
            excess.abs() < 1e-6,
            "{t} N·m {speed} rpm {vdc} V: {a:?} {b:?}"
        );
        let env = max_torque(&motor, speed, vdc).unwrap();
        assert!(
            (env.torque_nm - tmax).abs() <= 1e-6 * tmax,
            "{env:?} vs {tmax}"
        );
    }
    let (id, iq) = mtpa(&motor, 150.0).unwrap();
    let id_ref = lmc_core::constant::quartic::mtpa_id(&m, 150.0);
    assert!((id - id_ref).abs() < 1e-4 && (m.torque(id, iq) - 150.0).abs() < 1e-6);
    println!(
        "paper motor as a 9x17 map: 200 random points, worst |loss - today's| {worst:.2e} relative"
    );
}

#[test]
fn saturated_machine_on_a_25x25_map_meets_the_accuracy_targets() {
    let i_max = 400.0;
    let grid = sample(|d, q| SAT.flux(d, q), 25, 25, i_max);
    let motor = FluxMapMotor::new(grid.map().unwrap(), params(i_max)).unwrap();
    let truth = Truth { a: SAT, i_max };
    let mut rng = StdRng::seed_from_u64(7);
    let (mut excess, mut worst_t, mut worst_v, mut n) = (Vec::new(), 0.0f64, f64::NEG_INFINITY, 0);
    while n < 150 {
        let Some((speed, vdc, t, _, l_true)) =
            reachable_request(&mut rng, &motor, &truth, 11_000.0, 0.02..0.98)
        else {
            continue;
        };
        let op = optimal_current(&motor, t, speed, vdc).unwrap();
        assert!(!op.derated);
        let w = Truth::omega(speed);
        assert!(op.id_a.hypot(op.iq_a) <= i_max * (1.0 + 1e-12));
        worst_v = worst_v.max(truth.voltage(op.id_a, op.iq_a, w) / (vdc / 3f64.sqrt()) - 1.0);
        worst_t = worst_t.max((truth.torque(op.id_a, op.iq_a) - t).abs() / t);
        excess.push((truth.loss(op.id_a, op.iq_a, w) - l_true) / l_true);
        n += 1;
    }
    excess.sort_by(f64::total_cmp);
    let (med, max) = (excess[excess.len() / 2], excess[excess.len() - 1]);
    println!(
        "saturated machine, 25x25 map, {n} random points at 60-100 % Vdc, judged on the analytic truth: excess loss median {:.4} %, max {:.4} %; torque error max {:.3} %; voltage beyond the true limit max {:.3} %",
        100.0 * med,
        100.0 * max,
        100.0 * worst_t,
        100.0 * worst_v
    );
    assert!(
        med <= 1e-3 && max <= 1e-2,
        "excess loss median {med:e}, max {max:e}"
    );
    assert!(
        worst_t <= 2e-3 && worst_v <= 3e-3,
        "torque {worst_t:e}, voltage {worst_v:e}"
    );
}

#[test]
fn beyond_the_envelope_a_map_motor_derates_with_the_same_sign() {
    let grid = sample(|d, q| SAT.flux(d, q), 25, 25, 400.0);
    let motor = FluxMapMotor::new(grid.map().unwrap(), params(400.0)).unwrap();
    for (t, rpm) in [(1e4, 3000.0), (-1e4, 3000.0), (1e4, -6000.0)] {
        let op = optimal_current(&motor, t, rpm, 240.0).unwrap();
        let env = max_torque(&motor, rpm, 240.0).unwrap();
        assert!(op.derated && op.torque_nm.signum() == t.signum());
        assert!((op.torque_nm.abs() - env.torque_nm).abs() < 1e-9 * env.torque_nm);
    }
    let up = optimal_current(&motor, 80.0, 3000.0, 240.0).unwrap();
    let down = optimal_current(&motor, -80.0, 3000.0, 240.0).unwrap();
    assert!((up.id_a - down.id_a).abs() < 1e-9 && (up.iq_a + down.iq_a).abs() < 1e-9);
    assert!(optimal_current(&motor, f64::NAN, 1.0, 240.0).is_err());
    assert!(optimal_current(&motor, 1.0, 20_000.0, 240.0).is_err());
}

#[test]
fn per_tick_table_of_a_saturated_map_meets_the_accuracy_targets() {
    use lmc_core::table::fluxmap::{FluxTable, FluxTableLayout};
    let i_max = 400.0;
    let grid = sample(|d, q| SAT.flux(d, q), 25, 25, i_max);
    let motor = FluxMapMotor::new(grid.map().unwrap(), params(i_max)).unwrap();
    let layout = FluxTableLayout::DEFAULT;
    let (header, arrays) = per_tick_arrays(&motor, 11_000.0 / 0.55);
    let table = FluxTable::new(header, arrays.each_ref().map(|v| v.as_slice())).unwrap();
    let truth = Truth { a: SAT, i_max };
    let mut rng = StdRng::seed_from_u64(11);
    let (mut excess, mut worst_t, mut worst_v, mut n, mut derated) =
        (Vec::new(), 0.0f64, f64::NEG_INFINITY, 0, 0);
    while n < 400 {
        let Some((speed, vdc, t, env_nm, l_true)) =
            reachable_request(&mut rng, &motor, &truth, 11_000.0, 0.02..1.0)
        else {
            continue;
        };
        let cmd = table.lookup(t as f32, speed as f32, vdc as f32);
        let (id, iq) = (f64::from(cmd.id_a), f64::from(cmd.iq_a));
        let w = Truth::omega(speed);
        assert!(id.hypot(iq) <= i_max * (1.0 + 1e-6), "{cmd:?}");
        worst_v = worst_v.max(truth.voltage(id, iq, w) / (vdc / 3f64.sqrt()) - 1.0);
        let t_out = truth.torque(id, iq);
        if cmd.flags.contains(lmc_core::Flags::DERATED) {
            derated += 1;
        } else {
            if (t_out - t).abs() / t > 5e-3 {
                eprintln!(
                    "torque {t:.3} -> {t_out:.3} at {speed:.0} rpm {vdc:.1} V: {cmd:?}; env {:.2}",
                    env_nm
                );
            }
            worst_t = worst_t.max((t_out - t).abs() / t);
        }
        // Loss against the truth's optimum for the torque actually made.
        let l_out = truth.loss(id, iq, w);
        let l_ref = truth
            .optimum(t_out.min(t), speed, vdc)
            .map_or(l_true, |o| o.2);
        excess.push((l_out - l_ref) / l_ref);
        n += 1;
    }
    excess.sort_by(f64::total_cmp);
    let pct = |q: f64| excess[((excess.len() - 1) as f64 * q).round() as usize];
    println!(
        "per-tick flux-map table ({} B) of the 25x25 saturated map, {n} random points at 60-100 % Vdc vs the analytic truth: excess loss median {:.4} %, p99 {:.4} %, max {:.4} %; torque error max {:.3} % ({derated} derated); voltage beyond the true limit max {:.3} %",
        layout.data_bytes(),
        100.0 * pct(0.5),
        100.0 * pct(0.99),
        100.0 * pct(1.0),
        100.0 * worst_t,
        100.0 * worst_v
    );
    assert!(
        worst_v <= 5e-3 && worst_t <= 5e-3,
        "voltage {worst_v:e}, torque {worst_t:e}"
    );
    assert!(
        pct(0.5) <= 2e-3 && pct(0.99) <= 2e-2,
        "excess median {:e} p99 {:e}",
        pct(0.5),
        pct(0.99)
    );
    // Beyond the envelope (110–300 % of it): derated, flagged, inside both true limits (0.5 %),
    // making the true envelope torque within 2 % (the chord between the table's envelope
    // points near the base speed, where the envelope is on both limits, lies inside them).
    let (mut worst_v, mut worst_t, mut worst_above) =
        (f64::NEG_INFINITY, 0.0f64, f64::NEG_INFINITY);
    for _ in 0..300 {
        let speed = rng.random_range(0.0..11_000.0f64);
        let vdc = 240.0 * rng.random_range(0.6..1.0f64);
        let Ok(env) = max_torque(&motor, speed, vdc) else {
            continue;
        };
        let t = rng.random_range(1.1..3.0) * env.torque_nm;
        let cmd = table.lookup(t as f32, speed as f32, vdc as f32);
        let (id, iq) = (f64::from(cmd.id_a), f64::from(cmd.iq_a));
        assert!(cmd.flags.contains(lmc_core::Flags::DERATED), "{cmd:?}");
        assert!(id.hypot(iq) <= i_max * (1.0 + 1e-6), "{cmd:?}");
        worst_v =
            worst_v.max(truth.voltage(id, iq, Truth::omega(speed)) / (vdc / 3f64.sqrt()) - 1.0);
        let e = (truth.torque(id, iq) - env.torque_nm) / env.torque_nm;
        worst_t = worst_t.max(e.abs());
        worst_above = worst_above.max(e);
    }
    println!(
        "beyond the envelope: voltage beyond the true limit max {:.3} %, torque off the envelope max {:.3} % (above it at most {:.3} %)",
        100.0 * worst_v,
        100.0 * worst_t,
        100.0 * worst_above
    );
    assert!(
        worst_v <= 5e-3 && worst_t <= 2e-2 && worst_above <= 5e-3,
        "voltage {worst_v:e}, torque {worst_t:e}, above {worst_above:e}"
    );
}

/// `tbind_nm` against the analytic truth: at equivalent speeds across the flux-limit table
/// (the table's Vdc), the torque above which the truth's optimum with the current limit
/// only is beyond the voltage limit, by bisection. The table's is never below it by more
/// than 0.2 % of the maximum torque (its flux margin and interpolated interior rows set it a
/// little off; below the onset a request would take the flux-limit path with its interior
/// point within the limit) and at most 5 % above it (raised where the interpolation between
/// nodes fell short: requests there take the interior path and its voltage check).
#[test]
fn bind_torques_are_where_the_true_interior_optimum_meets_the_voltage_limit() {
    let i_max = 400.0;
    let grid = sample(|d, q| SAT.flux(d, q), 25, 25, i_max);
    let motor = FluxMapMotor::new(grid.map().unwrap(), params(i_max)).unwrap();
    let eq_max = 11_000.0 / 0.55;
    let (header, arrays) = per_tick_arrays(&motor, eq_max);
    let truth = Truth { a: SAT, i_max };
    let [_, _, _, tenv, _, _, _, tbind, _] = &arrays;
    let n_eq = header.layout.n_eq;
    let (t_scale, vmax) = (f64::from(tenv[0]), 240.0 / 3f64.sqrt());
    let (mut bound, mut below, mut above) = (0, 0.0f64, 0.0f64);
    for k in (1..n_eq).step_by(3) {
        let eq = eq_max * k as f64 / (n_eq - 1) as f64;
        let w = Truth::omega(eq);
        let beyond = |t: f64| {
            let (id, iq, _) = truth.optimum(t, eq.min(11_000.0), 1e12).unwrap();
            truth.voltage(id, iq, w) > vmax
        };
        let top = f64::from(tenv[k]);
        let onset = if beyond(0.0) {
            0.0
        } else if !beyond(top) {
            top
        } else {
            let (mut lo, mut hi) = (0.0, top);
            for _ in 0..12 {
                let mid = 0.5 * (lo + hi);
                if beyond(mid) { hi = mid } else { lo = mid }
            }
            bound += 1;
            0.5 * (lo + hi)
        };
        let gap = (f64::from(tbind[k]) - onset) / t_scale;
        (below, above) = (below.max(-gap), above.max(gap));
    }
    println!(
        "tbind_nm vs the truth's onset of the flux limit: at most {:.3} % of Tmax below it, {:.3} % above ({bound} nodes where it binds below the envelope)",
        100.0 * below,
        100.0 * above
    );
    assert!(
        bound >= 3 && below <= 2e-3 && above <= 0.05,
        "{bound} bound, below {below:e}, above {above:e}"
    );
}

/// A seeded family of saturated machines of the co-energy kind above (ψm 0.05–0.09 Wb, Ld
/// 250–450 µH, Lq/Ld 1.5–3, self-saturation α, β 0–0.25, cross-saturation κ 0–0.4), each
/// sampled on an *uneven* 21 × 31 grid, through the exact solver and the per-tick table,
/// judged on each machine's analytic truth.
#[test]
fn a_family_of_saturated_machines_on_uneven_maps_meets_the_targets() {
    use lmc_core::table::fluxmap::{FluxTable, MIN_VDC_FRACTION};
    let i_max = 400.0;
    let mut rng = StdRng::seed_from_u64(99);
    let (mut solver_excess, mut tick_excess) = (Vec::new(), Vec::new());
    let (mut worst_t, mut worst_v, mut worst_tick_t, mut worst_tick_v) =
        (0.0f64, f64::NEG_INFINITY, 0.0f64, f64::NEG_INFINITY);
    for _ in 0..5 {
        let ld = rng.random_range(250e-6..450e-6);
        let a = Analytic {
            psi_m: rng.random_range(0.05..0.09),
            ld,
            lq: ld * rng.random_range(1.5..3.0),
            i0: i_max,
            alpha: rng.random_range(0.0..0.25),
            beta: rng.random_range(0.0..0.25),
            kappa: rng.random_range(0.0..0.4),
            psi_m_temp_coeff: 0.0,
        };
        // Uneven axes: denser towards -Imax in id and towards 0 in iq.
        let id: Vec<f64> = (0..21)
            .map(|k| -i_max + i_max * (k as f64 / 20.0).powf(1.3))
            .collect();
        let iq: Vec<f64> = (0..31)
            .map(|k| {
                let u = -1.0 + 2.0 * k as f64 / 30.0;
                i_max * u.signum() * u.abs().powf(1.2)
            })
            .collect();
        let grid = saturated::sample(|d, q| a.flux(d, q), &saturated::Grid { id_a: id, iq_a: iq });
        // rpm_max below the top speed (ψd at id = −Imax, iq = 0) if there is one.
        let residual = a.flux(-i_max, 0.0).0;
        let per_rpm = std::f64::consts::PI / 30.0 * f64::from(POLES) / 2.0;
        let top = if residual > 0.0 {
            240.0 / 3f64.sqrt() / residual / per_rpm
        } else {
            f64::INFINITY
        };
        let base = params(i_max);
        let p = FluxMapParams {
            drive: DriveParams {
                rpm_max: (0.9 * top).min(11_000.0),
                ..base.drive
            },
            ..base
        };
        let motor = FluxMapMotor::new(grid.map().unwrap(), p).unwrap();
        let (header, arrays) = per_tick_arrays(&motor, p.drive.rpm_max / MIN_VDC_FRACTION);
        let table = FluxTable::new(header, arrays.each_ref().map(|v| v.as_slice())).unwrap();
        let truth = Truth { a, i_max };
        let mut n = 0;
        while n < 30 {
            let Some((speed, vdc, t, _, l_true)) =
                reachable_request(&mut rng, &motor, &truth, p.drive.rpm_max, 0.02..0.98)
            else {
                continue;
            };
            let w = Truth::omega(speed);
            let vlim = vdc / 3f64.sqrt();
            let op = optimal_current(&motor, t, speed, vdc).unwrap();
            worst_t = worst_t.max((truth.torque(op.id_a, op.iq_a) - t).abs() / t);
            worst_v = worst_v.max(truth.voltage(op.id_a, op.iq_a, w) / vlim - 1.0);
            solver_excess.push((truth.loss(op.id_a, op.iq_a, w) - l_true) / l_true);
            let c = table.lookup(t as f32, speed as f32, vdc as f32);
            let (id, iq) = (f64::from(c.id_a), f64::from(c.iq_a));
            assert!(id.hypot(iq) <= i_max * (1.0 + 1e-6), "{c:?}");
            let t_out = truth.torque(id, iq);
            worst_tick_t = worst_tick_t.max((t_out - t).abs() / t);
            worst_tick_v = worst_tick_v.max(truth.voltage(id, iq, w) / vlim - 1.0);
            let l_ref = truth
                .optimum(t_out.min(t), speed, vdc)
                .map_or(l_true, |o| o.2);
            tick_excess.push((truth.loss(id, iq, w) - l_ref) / l_ref);
            n += 1;
        }
    }
    for v in [&mut solver_excess, &mut tick_excess] {
        v.sort_by(f64::total_cmp);
    }
    let q = |v: &[f64], f: f64| v[((v.len() - 1) as f64 * f).round() as usize];
    println!(
        "5 saturated machines, uneven 21x31 maps, 150 points: solver excess median {:.4} %, max {:.4} %, torque {:.3} %, voltage {:.3} %; per tick excess median {:.4} %, p99 {:.4} %, torque {:.3} %, voltage {:.3} %",
        100.0 * q(&solver_excess, 0.5),
        100.0 * q(&solver_excess, 1.0),
        100.0 * worst_t,
        100.0 * worst_v,
        100.0 * q(&tick_excess, 0.5),
        100.0 * q(&tick_excess, 0.99),
        100.0 * worst_tick_t,
        100.0 * worst_tick_v
    );
    assert!(q(&solver_excess, 0.5) <= 1e-3 && q(&solver_excess, 1.0) <= 1e-2);
    assert!(worst_t <= 2e-3 && worst_v <= 3e-3);
    assert!(q(&tick_excess, 0.5) <= 2e-3 && q(&tick_excess, 0.99) <= 2e-2);
    assert!(worst_tick_t <= 5e-3 && worst_tick_v <= 5e-3);
}

/// `flux_margin_eq` holds relative margins no larger than the header's (its largest): a
/// value above it or below zero is a typed error naming the node, and the table's own
/// margins are within it, the largest equal to it.
#[test]
fn a_flux_margin_beyond_the_headers_is_refused() {
    use lmc_core::table::fluxmap::{FluxTable, FluxTableError, N_ARRAYS};
    let i_max = 400.0;
    let grid = sample(|d, q| SAT.flux(d, q), 25, 25, i_max);
    let motor = FluxMapMotor::new(grid.map().unwrap(), params(i_max)).unwrap();
    let (header, mut arrays) = per_tick_arrays(&motor, 11_000.0 / 0.55);
    let most = arrays[N_ARRAYS - 1].iter().copied().fold(0.0f32, f32::max);
    assert_eq!(most, header.flux_margin);
    for bad in [header.flux_margin + 1e-3, -1e-6] {
        arrays[N_ARRAYS - 1][3] = bad;
        let e = FluxTable::new(header, arrays.each_ref().map(|v| v.as_slice())).unwrap_err();
        assert!(
            matches!(e, FluxTableError::BadMargin { index: 3, value, .. } if value == bad),
            "{e:?}"
        );
        assert!(e.to_string().contains("flux_margin_eq"), "{e}");
    }
}
