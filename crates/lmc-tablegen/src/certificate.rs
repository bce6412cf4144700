//! The KKT cross-check as a **certificate** of each table point: feasible within a stated
//! tolerance, and with a loss above a rigorous lower bound (the SOCP's projected dual, see
//! [`crate::kkt`]) by at most a stated gap.
//!
//! A point is
//!
//! * [`Verdict::Certified`] when it meets the current circle, the voltage limit and its
//!   torque within [`FEASIBILITY_TOL`] and `loss − lower bound ≤ GAP_REL·loss + floor`
//!   ([`GAP_REL`], [`gap_floor_w`]);
//! * [`Verdict::Infeasible`] when it breaks a limit or misses its torque beyond the tolerance;
//! * [`Verdict::Beaten`] when clarabel found a point whose loss, once moved onto the exact
//!   torque curve and into the exact limits ([`exactly_feasible_near`]), is lower than the
//!   table's by more than the gap — a real disagreement;
//! * [`Verdict::Uncertified`] otherwise: clarabel could not give a tight enough bound even
//!   after the re-solves of [`Attempt::ALL`]. That is clarabel's failure, not the table's.
//!
//! The current difference to clarabel's point is reported, and judged only where the loss
//! valley is not flat: along the torque curve the loss has curvature
//! `κ = d²P/d id² = 2·k1 + 6·k2·iq²·(Ld − Lq)²/u²` (W/A²), so a current difference `Δi`
//! is worth `½·κ·Δi²` of loss; a difference beyond [`CURRENT_TOL_A`] that is worth more
//! than the gap makes the check re-solve, as an inaccurate clarabel point would.
use lmc_core::{MachineModel, Motor};

use crate::kkt::{Attempt, KktSolution, Problem, solve_problem};

/// Relative feasibility tolerance of a table point: current `≤ Imax·(1 + tol)`, voltage
/// `≤ Vmax·(1 + tol)`, `|T − T_cmd| ≤ tol·max(|T_cmd|, 1e-3·T_peak)`. The exact solver
/// puts boundary points on the limits to ~1e-12; the f32 table is not checked here.
pub const FEASIBILITY_TOL: f64 = 1e-6;
/// Largest certified gap, relative to the point's loss.
pub const GAP_REL: f64 = 1e-6;
/// Absolute gap floor as a fraction of the rated copper loss `1.5·rs·Imax²` (for points of
/// near-zero loss, e.g. zero torque at standstill).
pub const GAP_FLOOR_REL: f64 = 1e-9;
/// Current differences to clarabel beyond this (A) are judged where the valley is steep.
pub const CURRENT_TOL_A: f64 = 0.05;

/// Rated copper loss `1.5·rs·Imax²` (W), the motor's loss scale.
pub fn rated_copper_w(motor: &Motor) -> f64 {
    let p = motor.params();
    1.5 * p.drive.rs * p.drive.i_max * p.drive.i_max
}

/// The absolute gap floor (W): [`GAP_FLOOR_REL`] of [`rated_copper_w`].
pub fn gap_floor_w(motor: &Motor) -> f64 {
    GAP_FLOOR_REL * rated_copper_w(motor)
}

/// The nominal loss `L0` (W) the SOCP is scaled by: the point's own loss, at least 1e-6 of
/// the rated copper loss.
pub fn loss_scale_w(motor: &Motor, loss_w: f64) -> f64 {
    let floor = 1e-6 * rated_copper_w(motor);
    if loss_w.is_finite() && loss_w > floor {
        loss_w
    } else {
        floor
    }
}

/// How far a point is from meeting each constraint (relative; ≤ 0 means met).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Feasibility {
    /// `|i|/Imax − 1`.
    pub current: f64,
    /// `|v|/Vmax − 1` under the motor's voltage model.
    pub voltage: f64,
    /// `|T − T_cmd|/max(|T_cmd|, 1e-3·T_peak)`.
    pub torque: f64,
}

impl Feasibility {
    /// The point `(id_a, iq_a)` against the limits at `speed_rpm`, `vdc` and `torque_nm`.
    pub fn of(
        motor: &Motor,
        torque_nm: f64,
        speed_rpm: f64,
        vdc: f64,
        (id_a, iq_a): (f64, f64),
    ) -> Feasibility {
        let m = motor.machine();
        let omega = motor.omega(speed_rpm);
        let (mtpa_d, mtpa_q) = lmc_core::constant::envelope::mtpa_on_circle(&m, m.i_max);
        let t_peak = m.torque(mtpa_d, mtpa_q);
        let t_scale = torque_nm.abs().max(1e-3 * t_peak);
        let (vd, vq) = motor.voltage_v(id_a, iq_a, omega);
        Feasibility {
            current: id_a.hypot(iq_a) / motor.i_max_a() - 1.0,
            voltage: vd.hypot(vq) / motor.vmax(vdc) - 1.0,
            torque: (motor.torque_nm(id_a, iq_a) - torque_nm).abs() / t_scale,
        }
    }

    /// The largest of the three (NaN counts as +∞).
    pub fn worst(&self) -> f64 {
        let w = self.current.max(self.voltage).max(self.torque);
        if w.is_nan()
            || [self.current, self.voltage, self.torque]
                .iter()
                .any(|v| v.is_nan())
        {
            f64::INFINITY
        } else {
            w
        }
    }

    /// Whether every constraint is met within `tol`.
    pub fn within(&self, tol: f64) -> bool {
        self.worst() <= tol
    }
}

/// The judgement of one table point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Feasible, and its loss is within the gap of the certified lower bound.
    Certified,
    /// Feasible, but clarabel gave no bound tight enough (nor a better point).
    Uncertified,
    /// The table point breaks a limit or misses its torque beyond [`FEASIBILITY_TOL`].
    Infeasible,
    /// clarabel found a feasible point with less loss, beyond the gap.
    Beaten,
}

impl Verdict {
    /// The name written to `crosscheck.csv`.
    pub const fn name(self) -> &'static str {
        match self {
            Verdict::Certified => "certified",
            Verdict::Uncertified => "uncertified",
            Verdict::Infeasible => "infeasible",
            Verdict::Beaten => "beaten",
        }
    }

    /// Whether the table fails on this point (exit code 2 of `tablegen`).
    pub const fn fails(self) -> bool {
        matches!(self, Verdict::Infeasible | Verdict::Beaten)
    }
}

/// The certificate of one table point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Certificate {
    /// Speed (rpm).
    pub speed_rpm: f64,
    /// Commanded torque (N·m).
    pub torque_nm: f64,
    /// The table point's d current (A).
    pub id_a: f64,
    /// Its q current (A).
    pub iq_a: f64,
    /// Its loss under the checked motor's model (W).
    pub loss_w: f64,
    /// Its distance from the constraints.
    pub feasibility: Feasibility,
    /// The clarabel solve with the best lower bound.
    pub kkt: KktSolution,
    /// The best lower bound over all attempts (W).
    pub lower_bound_w: f64,
    /// The gap the verdict allows (W).
    pub allowed_gap_w: f64,
    /// Loss curvature along the torque curve at the point (W/A²).
    pub curvature_w_per_a2: f64,
    /// How many clarabel solves were made (1 = no re-solve).
    pub attempts: u8,
    /// The verdict.
    pub verdict: Verdict,
}

impl Certificate {
    /// `loss − lower bound` (W): ≥ 0 up to rounding for a feasible point.
    pub fn gap_w(&self) -> f64 {
        self.loss_w - self.lower_bound_w
    }

    /// The gap relative to the point's loss (to the allowed gap where that is larger).
    pub fn gap_rel(&self) -> f64 {
        self.gap_w() / self.loss_w.max(self.allowed_gap_w)
    }

    /// `max(|Δid|, |Δiq|)` to clarabel's point (A).
    pub fn current_diff_a(&self) -> f64 {
        (self.id_a - self.kkt.id_a)
            .abs()
            .max((self.iq_a - self.kkt.iq_a).abs())
    }

    /// Whether the current difference exceeds [`CURRENT_TOL_A`] where the valley is steep
    /// enough for it to be worth more than the allowed gap.
    pub fn current_disagrees(&self) -> bool {
        let d = self.current_diff_a();
        !(d <= CURRENT_TOL_A || 0.5 * self.curvature_w_per_a2 * d * d <= self.allowed_gap_w)
    }
}

/// The loss curvature `d²P/d id²` (W/A²) along the torque curve through `(id, iq)` at
/// electrical speed `omega` (see the module docs).
pub fn curvature_w_per_a2(motor: &Motor, (id, iq): (f64, f64), omega: f64) -> f64 {
    let m = motor.machine();
    let k = motor.loss_coefficients(omega);
    let (dl, u) = (m.saliency(), m.torque_factor(id));
    2.0 * k.k1 + 6.0 * k.k2 * iq * iq * dl * dl / (u * u)
}

/// Certify the table point `(id_a, iq_a)` for `torque_nm` at `speed_rpm` and `vdc`,
/// re-solving with each [`Attempt`] until it is certified, beaten, or none is left.
pub fn certify(
    motor: &Motor,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
    (id_a, iq_a): (f64, f64),
) -> Certificate {
    let omega = motor.omega(speed_rpm);
    let loss_w = motor.objective_w(id_a, iq_a, omega, vdc);
    let feasibility = Feasibility::of(motor, torque_nm, speed_rpm, vdc, (id_a, iq_a));
    let l0 = loss_scale_w(motor, loss_w);
    let allowed_gap_w = GAP_REL * loss_w.max(0.0) + gap_floor_w(motor);
    let mut cert: Option<Certificate> = None;
    for (n, attempt) in Attempt::ALL.into_iter().enumerate() {
        let relaxation = match attempt {
            Attempt::Relaxed => (2.0 * feasibility.worst()).clamp(1e-12, FEASIBILITY_TOL),
            _ => 0.0,
        };
        let problem = Problem::new(motor, torque_nm, speed_rpm, vdc, relaxation, l0);
        let kkt = solve_problem(motor, speed_rpm, &problem, attempt);
        let beaten = beats(
            motor,
            torque_nm,
            speed_rpm,
            vdc,
            &kkt,
            id_a,
            loss_w - allowed_gap_w,
        );
        let c = Certificate {
            speed_rpm,
            torque_nm,
            id_a,
            iq_a,
            loss_w,
            feasibility,
            kkt: match cert {
                Some(c) if !beaten && c.kkt.lower_bound_w >= kkt.lower_bound_w => c.kkt,
                _ => kkt,
            },
            lower_bound_w: cert.map_or(kkt.lower_bound_w, |c| {
                c.lower_bound_w.max(kkt.lower_bound_w)
            }),
            allowed_gap_w,
            curvature_w_per_a2: curvature_w_per_a2(motor, (id_a, iq_a), omega),
            attempts: n as u8 + 1,
            verdict: Verdict::Uncertified,
        };
        let c = Certificate {
            verdict: judge(&c, beaten),
            ..c
        };
        cert = Some(c);
        if c.verdict != Verdict::Uncertified && !c.current_disagrees() {
            break;
        }
    }
    cert.expect("Attempt::ALL is not empty")
}

/// Whether clarabel's point, moved onto the torque curve and into the exact limits
/// ([`exactly_feasible_near`]), has a loss below `below_w`.
fn beats(
    motor: &Motor,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
    kkt: &KktSolution,
    table_id_a: f64,
    below_w: f64,
) -> bool {
    if kkt.loss_w.partial_cmp(&below_w) != Some(core::cmp::Ordering::Less) {
        return false;
    }
    exactly_feasible_near(motor, torque_nm, speed_rpm, vdc, kkt.id_a, table_id_a)
        .is_some_and(|(id, iq)| motor.objective_w(id, iq, motor.omega(speed_rpm), vdc) < below_w)
}

/// A point of the torque curve of `torque_nm` that meets both limits exactly, as near to
/// `id_a` as the curve allows: `id_a` itself if feasible, else the feasible end of the
/// segment towards `anchor_id_a` (found by bisection; `None` if the anchor's curve point is
/// not feasible either). An interior-point solution is feasible only to its tolerance,
/// and where a torque curve touches a limit (the envelope) a violation ε buys a segment
/// of length O(√ε) and a loss gain of the same order: only exactly feasible points count.
pub fn exactly_feasible_near(
    motor: &Motor,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
    id_a: f64,
    anchor_id_a: f64,
) -> Option<(f64, f64)> {
    let m = motor.machine();
    let (omega, vmax, i_max) = (motor.omega(speed_rpm), motor.vmax(vdc), m.i_max);
    let point = |id: f64| (id, m.iq_for_torque(torque_nm, id));
    let ok = |id: f64| {
        let (id, iq) = point(id);
        m.torque_factor(id) > 0.0
            && id * id + iq * iq <= i_max * i_max
            && motor.voltage_sq(id, iq, omega) <= vmax * vmax
    };
    if !id_a.is_finite() {
        return None;
    }
    if ok(id_a) {
        return Some(point(id_a));
    }
    if !ok(anchor_id_a) {
        return None;
    }
    let (mut good, mut bad) = (anchor_id_a, id_a);
    for _ in 0..80 {
        let mid = 0.5 * (good + bad);
        if ok(mid) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    Some(point(good))
}

fn judge(c: &Certificate, beaten: bool) -> Verdict {
    if !c.feasibility.within(FEASIBILITY_TOL) {
        Verdict::Infeasible
    } else if beaten {
        Verdict::Beaten
    } else if c.gap_w() <= c.allowed_gap_w {
        Verdict::Certified
    } else {
        Verdict::Uncertified
    }
}
