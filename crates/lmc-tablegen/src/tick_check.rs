//! The per-tick table judged on its model: random requests at 60–100 % of the table's
//! DC-link voltage go through the lookup a firmware runs, and each command is compared with
//! the exact solver's optimum on the same model — torque error, current- and voltage-limit
//! excess, excess loss. What `tablegen` checks before it writes a table, and what the
//! temperature tests measure (there on the model at the actual temperature).
use lmc_core::MachineModel;
use lmc_core::table::Command;

/// How far (relative) a per-tick command may lie beyond the current or voltage limit of the
/// model before the job refuses the table ([`crate::job`]; the verdict in `report.html`). The
/// constant-parameter lookup lands inside by construction; the flux-map lookup works on the
/// table's own flux grid, whose difference from the motor's map is the budget here.
pub const TICK_LIMIT_TOLERANCE: f64 = 0.01;
use rand::{Rng, SeedableRng, rngs::StdRng};

/// One per-tick request.
#[derive(Clone, Copy, Debug)]
pub struct Request {
    /// Torque (N·m, signed).
    pub torque_nm: f64,
    /// Mechanical speed (rpm, signed).
    pub speed_rpm: f64,
    /// Measured DC-link voltage (V).
    pub vdc: f64,
}

/// `n` seeded requests over the model's envelope: speed uniform in `−rpm_max ..= rpm_max`,
/// Vdc uniform in 60–100 % of the model's, torque uniform in ±110 % of the maximum there
/// (some requests beyond the envelope, which the lookup must derate).
pub fn random_requests(model: &dyn MachineModel, n: usize, seed: u64) -> Vec<Request> {
    let d = model.drive();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let speed_rpm = rng.random_range(-1.0..=1.0) * d.rpm_max;
        let vdc = rng.random_range(0.6..=1.0) * d.vdc;
        let Ok(env) = model.max_torque(speed_rpm, vdc) else {
            continue;
        };
        let torque_nm = rng.random_range(-1.1..=1.1) * env.torque_nm;
        out.push(Request {
            torque_nm,
            speed_rpm,
            vdc,
        });
    }
    out
}

/// What the lookup did over a set of requests, against the exact optimum.
#[derive(Clone, Debug, Default)]
pub struct TickStats {
    /// Requests judged.
    pub n: usize,
    /// Largest |torque − exact torque| relative to the exact torque (floored at 1 % of the
    /// largest torque), over requests the model can make (not derated by the exact solver).
    pub torque_error_max: f64,
    /// Largest current beyond the current limit, relative (≤ 0: never beyond).
    pub current_excess_max: f64,
    /// Largest voltage beyond the voltage limit at the request's Vdc, relative.
    pub voltage_excess_max: f64,
    /// Excess loss over the exact optimum, relative, sorted.
    pub excess_loss: Vec<f64>,
}

impl TickStats {
    /// The `q`-quantile of the excess loss (0 with no requests).
    pub fn excess_quantile(&self, q: f64) -> f64 {
        let n = self.excess_loss.len();
        if n == 0 {
            return 0.0;
        }
        self.excess_loss[((q * (n - 1) as f64).round() as usize).min(n - 1)]
    }

    /// Add `other`'s requests to these.
    pub fn add(&mut self, other: TickStats) {
        self.n += other.n;
        self.torque_error_max = self.torque_error_max.max(other.torque_error_max);
        self.current_excess_max = self.current_excess_max.max(other.current_excess_max);
        self.voltage_excess_max = self.voltage_excess_max.max(other.voltage_excess_max);
        self.excess_loss.extend(other.excess_loss);
        self.excess_loss.sort_by(f64::total_cmp);
    }

    /// Whether no command lies beyond a limit by more than `tolerance` (relative).
    pub fn within_limits(&self, tolerance: f64) -> bool {
        self.current_excess_max <= tolerance && self.voltage_excess_max <= tolerance
    }

    /// One line: the numbers a user needs.
    pub fn summary(&self) -> String {
        format!(
            "{} requests: torque error max {:.3} %, beyond the current limit max {:.4} %, beyond the voltage limit max {:.4} %, excess loss median {:.4} %, p99 {:.3} %, max {:.3} %",
            self.n,
            100.0 * self.torque_error_max,
            100.0 * self.current_excess_max,
            100.0 * self.voltage_excess_max,
            100.0 * self.excess_quantile(0.5),
            100.0 * self.excess_quantile(0.99),
            100.0 * self.excess_quantile(1.0)
        )
    }
}

/// Judge `lookup` (the per-tick call: torque, speed, Vdc → command) on `model` over
/// `requests`. Requests the exact solver refuses are skipped.
pub fn judge(
    model: &dyn MachineModel,
    requests: &[Request],
    lookup: impl Fn(f32, f32, f32) -> Command,
) -> TickStats {
    let mut s = TickStats::default();
    let t_scale = model
        .max_torque(0.0, model.drive().vdc)
        .map_or(1.0, |e| e.torque_nm);
    for r in requests {
        let Ok(exact) = model.optimal_current(r.torque_nm, r.speed_rpm, r.vdc) else {
            continue;
        };
        let c = lookup(r.torque_nm as f32, r.speed_rpm as f32, r.vdc as f32);
        let (id, iq) = (f64::from(c.id_a), f64::from(c.iq_a));
        let omega = model.omega(r.speed_rpm);
        s.n += 1;
        if !exact.derated {
            let err = (model.torque_nm(id, iq) - exact.torque_nm).abs()
                / exact.torque_nm.abs().max(0.01 * t_scale);
            s.torque_error_max = s.torque_error_max.max(err);
        }
        let current = id.hypot(iq) / model.i_max_a() - 1.0;
        let voltage = model.voltage_sq(id, iq, omega).sqrt() / model.vmax(r.vdc) - 1.0;
        s.current_excess_max = s.current_excess_max.max(current);
        s.voltage_excess_max = s.voltage_excess_max.max(voltage);
        let loss = model.objective_w(id, iq, omega, r.vdc);
        let best = model
            .objective_w(exact.id_a, exact.iq_a, omega, r.vdc)
            .max(1e-9);
        s.excess_loss.push((loss - best) / best);
    }
    s.excess_loss.sort_by(f64::total_cmp);
    s
}
