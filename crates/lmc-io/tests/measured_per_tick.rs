//! Per-tick tables made from measured maps — the analytic saturated machine of the test kit
//! with a local ridge of ψd (a real feature of the machine, part of the truth) sampled on a
//! bench grid with measurement noise (white and correlated along each id sweep, not part of
//! the truth), read through the CSV importer as a user's map is (made monotone where the
//! noise breaks it) — judged on the noise-free truth: torque, both limits, excess loss over
//! the truth's brute-force optimum.
use lmc_core::DriveParams;
use lmc_core::drive::Objective;
use lmc_core::fluxmap::params::FluxMapParams;
use lmc_core::fluxmap::solver::{max_torque, optimal_current};
use lmc_core::table::fluxmap::{FluxTable, FluxTableLayout, MIN_VDC_FRACTION, fill};
use lmc_io::{NamedFluxMapMotor, OwnedFluxMap};
use lmc_testkit::judge::quantile;
use lmc_testkit::noise::gauss;
use lmc_testkit::saturated::{self, Saturated};
use rand::{Rng, SeedableRng, rngs::StdRng};
use std::path::Path;

/// A family member: the analytic machine, its ridge and its drive.
struct Machine {
    sat: Saturated,
    /// Ridge of ψd: amplitude (Wb), centre (A), widths along id and iq (A).
    ridge: (f64, (f64, f64), (f64, f64)),
    poles: u32,
    params: FluxMapParams,
}

impl Machine {
    /// A seeded member: 4–10 poles, ψm/Ld from 0.6 to 1.4 of Imax (the characteristic
    /// current inside and outside the current circle), self- and cross-saturation, a ridge of
    /// 2–6 % of ψm within ±5 % of Imax of iq = 0, deep field weakening where the machine has
    /// it (top speed at 90 % of its no-load limit, else 2.2× the base speed).
    fn draw(rng: &mut StdRng) -> Machine {
        let i_max = rng.random_range(150.0..400.0);
        let poles = [4u32, 6, 8, 10][rng.random_range(0..4)];
        let psi_m = rng.random_range(0.05..0.09) * 6.0 / f64::from(poles);
        let ld = psi_m / (i_max * rng.random_range(0.6..1.4));
        let sat = Saturated {
            psi_m,
            ld,
            lq: ld * rng.random_range(1.5..3.0),
            i0: i_max,
            alpha: rng.random_range(0.0..0.25),
            beta: rng.random_range(0.0..0.25),
            kappa: rng.random_range(0.0..0.4),
            psi_m_temp_coeff: 0.0,
        };
        let step = i_max / 30.0;
        let ridge = (
            psi_m * rng.random_range(0.02..0.06),
            (
                -i_max * rng.random_range(0.05..0.6),
                i_max * rng.random_range(-0.05..0.05),
            ),
            (6.0 * step, 1.5 * step),
        );
        let kit = saturated::params(i_max);
        let per_rpm = std::f64::consts::PI / 30.0 * f64::from(poles) / 2.0;
        let vmax = kit.drive.vmax(kit.drive.vdc);
        let residual = sat.flux(-i_max, 0.0).0;
        let top = if residual > 0.0 {
            0.9 * vmax / residual / per_rpm
        } else {
            f64::INFINITY
        };
        let base = vmax / psi_m / per_rpm;
        let params = FluxMapParams {
            drive: DriveParams {
                poles,
                i_max,
                rpm_max: top.min(2.2 * base).min(20_000.0),
                objective: Objective::Motor,
                ..kit.drive
            },
            ..kit
        };
        Machine {
            sat,
            ridge,
            poles,
            params,
        }
    }

    /// The truth's fluxes (Wb): the analytic machine and its ridge.
    fn flux(&self, id: f64, iq: f64) -> (f64, f64) {
        let (a, (d0, q0), (wd, wq)) = self.ridge;
        let (d, q) = self.sat.flux(id, iq);
        let bump = a * (-((id - d0) / wd).powi(2) - ((iq - q0) / wq).powi(2)).exp();
        (d + bump, q)
    }

    /// The bench's CSV: the truth on a grid of Imax/30 over `id ∈ [−Imax, 0]`,
    /// `iq ∈ [−Imax, Imax]`, with white noise of rms `white` and a drift of rms `drift`, both
    /// relative to ψm, on both fluxes. The drift is correlated over the whole map (the rig
    /// warming, a sensor's offset wandering): a sum of six cosine modes of one to three half
    /// waves per axis with random phases and Gaussian weights.
    fn bench_csv(&self, seed: u64, white: f64, drift: f64) -> String {
        let i_max = self.params.drive.i_max;
        let grid = saturated::Grid::half_disc(i_max, 31, 61);
        let mut g = gauss(seed);
        let drift_field = |g: &mut dyn FnMut() -> f64| {
            let modes: Vec<[f64; 5]> = (0..6)
                .map(|k| {
                    let (kd, kq) = (1.0 + (k % 3) as f64, 1.0 + (k / 2) as f64);
                    [kd, kq, 3.0 * g(), 3.0 * g(), g()]
                })
                .collect();
            let rms = (modes.iter().map(|m| m[4] * m[4]).sum::<f64>() / 4.0).sqrt();
            move |d: f64, q: f64| {
                let (u, v) = (d / i_max, q / i_max);
                let pi = std::f64::consts::PI;
                modes
                    .iter()
                    .map(|m| m[4] * (m[0] * pi * u + m[2]).cos() * (m[1] * pi * v + m[3]).cos())
                    .sum::<f64>()
                    / rms
            }
        };
        let (drift_d, drift_q) = (drift_field(&mut g), drift_field(&mut g));
        let mut csv = String::from("id_a,iq_a,psi_d_wb,psi_q_wb\n");
        for &q in &grid.iq_a {
            for &d in &grid.id_a {
                let (pd, pq) = self.flux(d, q);
                let s = self.sat.psi_m;
                let pd = pd + s * (white * g() + drift * drift_d(d, q));
                let pq = pq + s * (white * g() + drift * drift_q(d, q));
                csv += &format!("{d:?},{q:?},{pd:?},{pq:?}\n");
            }
        }
        csv
    }

    fn omega(&self, rpm: f64) -> f64 {
        rpm * std::f64::consts::PI / 30.0 * f64::from(self.poles) / 2.0
    }

    fn torque(&self, id: f64, iq: f64) -> f64 {
        let (d, q) = self.flux(id, iq);
        0.75 * f64::from(self.poles) * (d * iq - q * id)
    }

    /// Eqs. 6–8 on the truth's fluxes (copper, iron, stray), the motor's objective.
    fn loss(&self, id: f64, iq: f64, w: f64) -> f64 {
        let p = &self.params;
        let lmc_core::fluxmap::params::IronLoss::Steinmetz { c_fe, gamma } = p.iron else {
            unreachable!("the kit's iron loss is eq. 7")
        };
        let (d, q) = self.flux(id, iq);
        let i2 = id * id + iq * iq;
        1.5 * p.drive.rs * i2
            + c_fe * w.abs().powf(gamma) * (d * d + q * q)
            + p.drive.c_str * w * w * i2
    }

    fn voltage(&self, id: f64, iq: f64, w: f64) -> f64 {
        let (d, q) = self.flux(id, iq);
        w.abs() * d.hypot(q)
    }

    /// iq ≥ 0 on the truth's torque curve of `t` at `id`, by bisection.
    fn iq(&self, t: f64, id: f64) -> Option<f64> {
        let i_max = self.params.drive.i_max;
        let hi = (i_max * i_max - id * id).max(0.0).sqrt();
        if self.torque(id, hi) < t {
            return None;
        }
        let (mut lo, mut hi) = (0.0, hi);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.torque(id, mid) < t {
                lo = mid
            } else {
                hi = mid
            }
        }
        Some(0.5 * (lo + hi))
    }

    /// The truth's optimum for `t` at `rpm`, `vdc`: a two-level scan of its torque curve.
    fn optimum_loss(&self, t: f64, rpm: f64, vdc: f64) -> Option<f64> {
        let i_max = self.params.drive.i_max;
        let (w, vmax) = (self.omega(rpm), self.params.drive.vmax(vdc));
        let eval = |id: f64| {
            let iq = self.iq(t, id)?;
            (self.voltage(id, iq, w) <= vmax).then(|| (id, self.loss(id, iq, w)))
        };
        let scan = |lo: f64, hi: f64, n: usize| {
            (0..=n)
                .filter_map(|k| eval(lo + (hi - lo) * k as f64 / n as f64))
                .min_by(|a, b| a.1.total_cmp(&b.1))
        };
        let best = scan(-i_max, 0.0, 1500)?;
        let h = i_max / 1500.0;
        scan((best.0 - h).max(-i_max), (best.0 + h).min(0.0), 300).map(|b| b.1)
    }
}

/// What a run of requests found, judged on the truth.
#[derive(Default)]
struct Judged {
    excess: Vec<f64>,
    torque: f64,
    voltage: f64,
    current: f64,
}

impl Judged {
    fn add(&mut self, m: &Machine, (id, iq): (f64, f64), t: f64, rpm: f64, vdc: f64, l_ref: f64) {
        let w = m.omega(rpm);
        let t_out = m.torque(id, iq);
        self.torque = self.torque.max((t_out - t).abs() / t);
        self.voltage = self
            .voltage
            .max(m.voltage(id, iq, w) / m.params.drive.vmax(vdc) - 1.0);
        self.current = self.current.max(id.hypot(iq) / m.params.drive.i_max - 1.0);
        let l_ref = m.optimum_loss(t_out.min(t), rpm, vdc).unwrap_or(l_ref);
        self.excess.push((m.loss(id, iq, w) - l_ref) / l_ref);
    }

    fn summary(&mut self) -> String {
        self.excess.sort_by(f64::total_cmp);
        format!(
            "excess loss median {:.3} %, p99 {:.3} %, max {:.3} %; torque off max {:.3} %; voltage beyond the true limit max {:.3} %, current {:.4} %",
            100.0 * quantile(&self.excess, 0.5),
            100.0 * quantile(&self.excess, 0.99),
            100.0 * quantile(&self.excess, 1.0),
            100.0 * self.torque,
            100.0 * self.voltage,
            100.0 * self.current
        )
    }
}

/// A family member's bench map read as a user's is, its motor and its default per-tick
/// table; then `requests` reachable requests at 60–100 % of its DC link, each given to
/// `judge` with the table's command, the exact solver's currents, and the command judged on
/// the map it was made from (torque off the request, relative; voltage over the limit,
/// relative, from the map's fluxes; loss over the exact optimum's, relative). A map with
/// noise is smoothed as it is read (its warnings say so), one without is not.
fn run_family(
    seed: u64,
    (white, drift): (f64, f64),
    requests: usize,
    mut judge: impl FnMut(&Machine, (f64, f64), (f64, f64), (f64, f64, f64), f64, f64, f64, f64),
) {
    let mut rng = StdRng::seed_from_u64(seed);
    for k in 0..6 {
        let m = Machine::draw(&mut rng);
        let csv = m.bench_csv(seed + k, white, drift);
        let map = OwnedFluxMap::parse(&csv, Path::new("bench.csv")).unwrap();
        let named =
            NamedFluxMapMotor::new("bench".into(), "bench.csv".into(), map, m.params).unwrap();
        let smoothed = named.warnings.iter().any(|w| w.contains("smoothed"));
        assert_eq!(smoothed, white + drift > 0.0, "{:?}", named.warnings);
        let motor = named.motor();
        let layout = FluxTableLayout::DEFAULT;
        let mut arrays = layout.lengths().map(|n| vec![0.0f32; n]);
        let d = m.params.drive;
        let header = fill(
            motor,
            layout,
            d.rpm_max / MIN_VDC_FRACTION,
            arrays.each_mut().map(|v| v.as_mut_slice()),
        )
        .unwrap();
        let table = FluxTable::new(header, arrays.each_ref().map(|v| v.as_slice())).unwrap();
        let margins = &arrays[lmc_core::table::fluxmap::N_ARRAYS - 1];
        let least = margins.iter().copied().fold(f32::INFINITY, f32::min);
        println!(
            "  machine {k}: {} poles, Imax {:.0} A, psi_m/Ld {:.2} Imax, rpm_max {:.0}, flux margin {:.3} % at most, {:.3} % at least",
            m.poles,
            d.i_max,
            m.sat.psi_m / m.sat.ld / d.i_max,
            d.rpm_max,
            100.0 * header.flux_margin,
            100.0 * least
        );
        let mut n = 0;
        while n < requests {
            let speed = rng.random_range(0.0..d.rpm_max);
            let vdc = d.vdc * rng.random_range(0.6..1.0);
            let Ok(env) = max_torque(motor, speed, vdc) else {
                continue;
            };
            let t = rng.random_range(0.02..0.98) * env.torque_nm;
            let Some(l_true) = m.optimum_loss(t, speed, vdc) else {
                continue;
            };
            let c = table.lookup(t as f32, speed as f32, vdc as f32);
            let op = optimal_current(motor, t, speed, vdc).unwrap();
            let tick = (f64::from(c.id_a), f64::from(c.iq_a));
            let (pd, pq) = motor.flux_wb(tick.0, tick.1);
            let w = m.omega(speed);
            let loss = |(id, iq): (f64, f64)| motor.loss(id, iq, w).total_w;
            let on_map = (
                (motor.torque_const() * (pd * tick.1 - pq * tick.0) - t).abs() / t,
                w * pd.hypot(pq) / d.vmax(vdc) - 1.0,
                loss(tick) / loss((op.id_a, op.iq_a)) - 1.0,
            );
            judge(&m, tick, (op.id_a, op.iq_a), on_map, t, speed, vdc, l_true);
            n += 1;
        }
    }
}

/// Ridges measured without noise: every per-tick target holds on the truth (torque within
/// 0.5 %, both limits within 0.5 %, excess loss median ≤ 0.2 %, p99 ≤ 2 %). The ridge sets a
/// flux margin only at the equivalent speeds whose flux limit passes it; with one margin
/// over the whole disc (before `flux_margin_eq`) the excess loss was median 0.17 %, p99
/// 2.1 %, max 2.5 % on this family.
#[test]
fn per_tick_tables_of_ridged_measured_maps_meet_the_targets_on_the_truth() {
    let (mut tick, mut exact) = (Judged::default(), Judged::default());
    run_family(29, (0.0, 0.0), 50, |m, c, op, _, t, speed, vdc, l_true| {
        tick.add(m, c, t, speed, vdc, l_true);
        exact.add(m, op, t, speed, vdc, l_true);
    });
    println!("ridged maps, per tick: {}", tick.summary());
    println!("ridged maps, exact solver: {}", exact.summary());
    let (median, p99) = (quantile(&tick.excess, 0.5), quantile(&tick.excess, 0.99));
    assert!(
        median <= 2e-3 && p99 <= 2e-2,
        "excess median {median:e}, p99 {p99:e}"
    );
    assert!(tick.torque <= 5e-3, "torque {:e}", tick.torque);
    assert!(
        tick.voltage <= 5e-3 && tick.current <= 1e-6,
        "{} {}",
        tick.voltage,
        tick.current
    );
}

/// Ridges measured with noise of 0.5 % of ψm (white, and a drift correlated over the whole
/// map, half the variance each): the map is read and smoothed ([`lmc_io::smooth`]; before
/// it, the table's flux grid could not follow the noise between the map's nodes and missed
/// the torque on the map given by up to 4.6 %), and the table made from it keeps the
/// per-tick targets on the map given — torque within 0.5 % of the request, the voltage and
/// current limits within 0.5 %, loss over the exact optimum median ≤ 0.2 %, p99 ≤ 2 %. On
/// the truth no operating point computed from the map can be better than the map: the drift
/// is indistinguishable from the machine, and near `iq = 0` deep in field weakening the
/// error of ψq times `|id|` is a large share of a small torque — the exact optimum on the
/// map misses the truth's torque as much as the table does; both are printed.
#[test]
fn per_tick_tables_of_noisy_measured_maps_keep_the_targets_on_the_map_given() {
    let (mut tick, mut exact) = (Judged::default(), Judged::default());
    let (mut torque_on_map, mut voltage_on_map) = (0.0f64, f64::NEG_INFINITY);
    let mut excess_on_map = Vec::new();
    let rms = 0.5e-2 / 2f64.sqrt();
    run_family(
        31,
        (rms, rms),
        40,
        |m, c, op, on_map, t, speed, vdc, l_true| {
            tick.add(m, c, t, speed, vdc, l_true);
            exact.add(m, op, t, speed, vdc, l_true);
            torque_on_map = torque_on_map.max(on_map.0);
            voltage_on_map = voltage_on_map.max(on_map.1);
            excess_on_map.push(on_map.2);
        },
    );
    println!("noisy maps, per tick on the truth: {}", tick.summary());
    println!("noisy maps, exact solver on the truth: {}", exact.summary());
    excess_on_map.sort_by(f64::total_cmp);
    let (median, p99) = (
        quantile(&excess_on_map, 0.5),
        quantile(&excess_on_map, 0.99),
    );
    println!(
        "noisy maps, per tick on the map given (smoothed): torque off max {:.3} %, voltage beyond its limit max {:.3} %, loss over the exact optimum median {:.3} %, p99 {:.3} %",
        100.0 * torque_on_map,
        100.0 * voltage_on_map,
        100.0 * median,
        100.0 * p99
    );
    assert!(
        torque_on_map <= 5e-3 && voltage_on_map <= 5e-3,
        "{torque_on_map:e} {voltage_on_map:e}"
    );
    assert!(
        median <= 2e-3 && p99 <= 2e-2,
        "median {median:e}, p99 {p99:e}"
    );
    assert!(tick.current <= 1e-6, "{}", tick.current);
}
