//! The exact solver on a flux map (f64, offline): the loss-minimizing `(id, iq)` for a
//! torque, speed and DC-link voltage within the current circle and the voltage limit
//! `|v(id, iq)| ≤ Vdc/√3`, the maximum torque (MTPA on the circle, circle ∩ voltage limit,
//! MTPV), MTPA, derating, four quadrants — the same [`OperatingPoint`] as the paper motor's
//! [`crate::constant::solver`].
//!
//! On a map the loss along a torque curve need not be convex and the quartic does not hold.
//! So: **bracket globally, refine locally, bounded work.** Each torque curve is walked at
//! [`SCAN_POINTS`] + 1 values of `id` in `[−Imax, 0]` (iq from the torque by safeguarded
//! Newton on the map, at most [`IQ_ITERATIONS`] steps); the best feasible node is refined by
//! golden section ([`REFINE_ITERATIONS`]) over its two neighbouring cells, cut at the
//! feasibility edge by bisection ([`EDGE_BISECTIONS`]) where a neighbour is infeasible. A
//! second local minimum more than a cell away from the best node is found only if it is
//! better at a node. **Both halves as measured**: a negative torque is solved on the map's
//! `iq < 0` half, reflected (`iq → −iq`, torque → −torque, see `side_of`) so that every
//! search runs on `iq ≥ 0`; on a map whose halves are mirror images (one half measured and
//! mirrored, [`crate::fluxmap::map::FluxMap::halves_mirror_images`]) a negative torque is
//! the mirror of the positive solution, bit for bit, as before. Negative speed uses
//! |speed| (exact without ohmic drop).
use crate::drive::DriveParams;
use crate::error::SolveError;
use crate::fluxmap::motor::FluxMapMotor;
use crate::model::{FluxAndInductance, MachineModel, active_limits};
use crate::numeric::{NewtonStep, bisect_to_edge, golden_section_min, newton_in_bracket};
use crate::operating_point::LossBreakdown;
use crate::operating_point::{
    EnvelopePoint, EnvelopeRegion, OperatingPoint, check_operating_inputs,
};
#[allow(unused_imports)] // no_std: the float methods come from num_traits
use num_traits::Float;

/// Intervals of the global scan along `id`.
pub const SCAN_POINTS: usize = 48;
/// Newton steps of the iq solve on a torque curve.
pub const IQ_ITERATIONS: usize = 40;
/// Golden-section steps of the local refinement.
pub const REFINE_ITERATIONS: usize = 60;
/// Bisection steps to a feasibility edge.
pub const EDGE_BISECTIONS: usize = 60;

/// What a search minimises along the torque curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Target {
    /// The drive's objective: the motor's loss, plus the inverter's for
    /// [`crate::drive::Objective::Drive`].
    Loss,
    /// `|i|²` (MTPA with exact field weakening).
    Current,
}

/// The half of the map a torque of this sign is solved on, as a factor on iq: `+1` the
/// `iq ≥ 0` half; `−1` the `iq ≤ 0` half, evaluated at `(id, −iq)` with the torque's sign
/// flipped, for a negative torque on a map whose halves are not mirror images.
fn side_of(motor: &FluxMapMotor<'_>, torque_nm: f64) -> f64 {
    if torque_nm < 0.0 && !motor.halves_mirrored() {
        -1.0
    } else {
        1.0
    }
}

/// One torque curve at one speed and voltage limit.
struct Curve<'m, 'a> {
    motor: &'m FluxMapMotor<'a>,
    torque_abs: f64,
    /// The half searched ([`side_of`]): the map is read at `(id, side·iq)`.
    side: f64,
    omega: f64,
    vmax: f64,
    /// The DC link (V) the inverter's switching loss is taken at.
    vdc: f64,
    target: Target,
}

impl<'m, 'a> Curve<'m, 'a> {
    /// The curve of `torque_nm` (either sign: its magnitude on its half) at `speed_rpm` (its
    /// magnitude) for `target`, within the voltage limit `vmax` (`f64::INFINITY`: none), the
    /// inverter's switching loss at `vdc`.
    fn new(
        motor: &'m FluxMapMotor<'a>,
        target: Target,
        torque_nm: f64,
        speed_rpm: f64,
        (vmax, vdc): (f64, f64),
    ) -> Self {
        Curve {
            motor,
            torque_abs: torque_nm.abs(),
            side: side_of(motor, torque_nm),
            omega: motor.omega(speed_rpm.abs()),
            vmax,
            vdc,
            target,
        }
    }

    /// `|iq|` on the curve at `id` inside the current circle (on its half), if the circle
    /// reaches it.
    fn iq(&self, id: f64) -> Option<f64> {
        let i_max = self.motor.params().drive.i_max;
        let hi = (i_max * i_max - id * id).max(0.0).sqrt();
        // The reflected torque s·T(id, s·iq) and its slope ∂T/∂iq(id, s·iq).
        let t = |iq: f64| {
            let (v, dv) = self.motor.torque_and_slope(id, self.side * iq);
            (self.side * v, dv)
        };
        if self.torque_abs <= 0.0 {
            return Some(0.0);
        }
        if t(hi).0 < self.torque_abs {
            return None;
        }
        let f = |iq: f64| {
            let (v, dv) = t(iq);
            (v - self.torque_abs, dv)
        };
        let tol = 1e-12 * i_max;
        let done = |s: &NewtonStep<f64>| (s.to - s.from).abs() <= tol || s.hi - s.lo <= tol;
        Some(newton_in_bracket(
            f,
            false,
            (0.0, hi),
            0.5 * hi,
            IQ_ITERATIONS,
            done,
        ))
    }

    fn voltage_ok(&self, id: f64, iq: f64) -> bool {
        self.motor.voltage_sq(id, self.side * iq, self.omega) <= self.vmax * self.vmax
    }

    /// The objective at `id`, `+∞` where the curve leaves a limit.
    fn cost(&self, id: f64) -> f64 {
        match self.iq(id) {
            Some(iq) if self.voltage_ok(id, iq) => match self.target {
                Target::Loss => {
                    let motor_w = self.motor.loss(id, self.side * iq, self.omega).total_w;
                    let d = &self.motor.params().drive;
                    d.objective_w(motor_w, id, iq, self.vdc)
                }
                Target::Current => id * id + iq * iq,
            },
            _ => f64::INFINITY,
        }
    }

    /// The best feasible `id` of the curve: around the best feasible scan node, or around
    /// `seed` (a known feasible `id`, e.g. the envelope's) when no node is feasible — near the
    /// envelope the feasible part of the curve can be narrower than a scan cell.
    fn best_id(&self, seed: Option<f64>) -> Option<f64> {
        let i_max = self.motor.params().drive.i_max;
        let h = i_max / SCAN_POINTS as f64;
        let node = |k: usize| -i_max + h * k as f64;
        let costs: [f64; SCAN_POINTS + 1] = core::array::from_fn(|k| self.cost(node(k)));
        let best_node = (0..=SCAN_POINTS)
            .filter(|&k| costs[k].is_finite())
            .min_by(|&a, &b| costs[a].total_cmp(&costs[b]))
            .map(node);
        let centre = best_node.or(seed.filter(|&id| self.cost(id).is_finite()))?;
        let feasible = |id: f64| self.cost(id).is_finite();
        let side = |to: f64| {
            let to = to.clamp(-i_max, 0.0);
            if feasible(to) {
                to
            } else {
                bisect_to_edge(feasible, (centre, to), EDGE_BISECTIONS)
            }
        };
        let (a, b) = (side(centre - h), side(centre + h));
        let (x, fx) = golden_section_min(|id| self.cost(id), (a, b), REFINE_ITERATIONS);
        let candidates = [
            (x, fx),
            (a, self.cost(a)),
            (b, self.cost(b)),
            (centre, self.cost(centre)),
        ];
        candidates
            .into_iter()
            .filter(|c| c.1.is_finite())
            .min_by(|p, q| p.1.total_cmp(&q.1))
            .map(|c| c.0)
    }
}

fn check_inputs(
    m: &FluxMapMotor<'_>,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
) -> Result<(), SolveError> {
    check_operating_inputs(&m.params().drive, torque_nm, speed_rpm, vdc)
}

/// The optimum of the objective for `torque_nm` (either sign) at `speed_rpm` within the current
/// limit only (no voltage limit), the inverter's switching loss taken at DC link `vdc`: the
/// interior table's point. `None` beyond the current circle's torque.
pub fn interior_optimum(
    motor: &FluxMapMotor<'_>,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
) -> Option<(f64, f64)> {
    let c = Curve::new(
        motor,
        Target::Loss,
        torque_nm,
        speed_rpm,
        (f64::INFINITY, vdc),
    );
    let id = c.best_id(None)?;
    let sign = if torque_nm < 0.0 { -1.0 } else { 1.0 };
    Some((id, sign * c.iq(id)?))
}

/// The loss-minimizing operating point of `motor` for `torque_nm` (either sign) at
/// `speed_rpm` (either sign) and `vdc`; beyond the envelope the torque is reduced to its
/// limit and the point flagged `derated`. Errors as [`crate::constant::solver::optimal_current`].
pub fn optimal_current(
    motor: &FluxMapMotor<'_>,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
) -> Result<OperatingPoint, SolveError> {
    check_inputs(motor, torque_nm, speed_rpm, vdc)?;
    let limits = (motor.vmax(vdc), vdc);
    let curve = |t: f64| Curve::new(motor, Target::Loss, t, speed_rpm, limits);
    let sign = if torque_nm < 0.0 { -1.0 } else { 1.0 };
    let c = curve(torque_nm);
    if let Some(id) = c.best_id(None) {
        let iq = c.iq(id).unwrap_or(0.0);
        return Ok(finish(motor, &c, id, sign * iq, torque_nm, false));
    }
    let env = envelope_of_half(motor, speed_rpm, vdc, c.side)?;
    if torque_nm.abs() <= env.torque_nm {
        if let Some(id) = c.best_id(Some(env.id)) {
            let iq = c.iq(id).unwrap_or(0.0);
            return Ok(finish(motor, &c, id, sign * iq, torque_nm, false));
        }
    }
    // Beyond the envelope: the envelope's own point, feasible by construction.
    let c = curve(sign * env.torque_nm);
    Ok(finish(motor, &c, env.id, sign * env.iq, torque_nm, true))
}

/// The operating point at `(id, iq)` on curve `c` ([`crate::model::finish`], the
/// torque from the map).
fn finish(
    m: &FluxMapMotor<'_>,
    c: &Curve<'_, '_>,
    id: f64,
    iq: f64,
    requested: f64,
    derated: bool,
) -> OperatingPoint {
    let t = m.torque_nm(id, iq);
    crate::model::finish(m, id, iq, t, requested, (c.omega, c.vmax, c.vdc), derated)
}

/// The largest `|iq|` at `id` on the half `side` ([`side_of`]) inside the circle and the
/// voltage limit, if `(id, 0)` meets the voltage limit.
fn iq_limit(m: &FluxMapMotor<'_>, id: f64, omega: f64, vmax: f64, side: f64) -> Option<f64> {
    let i_max = m.params().drive.i_max;
    let hi = (i_max * i_max - id * id).max(0.0).sqrt();
    let ok = |iq: f64| m.voltage_sq(id, side * iq, omega) <= vmax * vmax;
    if !ok(0.0) {
        return None;
    }
    if ok(hi) {
        return Some(hi);
    }
    Some(bisect_to_edge(ok, (0.0, hi), EDGE_BISECTIONS))
}

/// Maximum motoring torque at `speed_rpm` and `vdc`, with its current and region: the
/// torque at the largest feasible iq, maximised over `id` (scan + golden section).
pub fn max_torque(
    motor: &FluxMapMotor<'_>,
    speed_rpm: f64,
    vdc: f64,
) -> Result<EnvelopePoint<f64>, SolveError> {
    check_inputs(motor, 0.0, speed_rpm, vdc)?;
    let omega = motor.omega(speed_rpm.abs());
    max_torque_at(motor, omega, motor.vmax(vdc))
        .ok_or(SolveError::NoFeasiblePoint { speed_rpm, vdc })
}

/// [`max_torque`] at electrical speed `omega` (rad/s) and voltage limit `vmax` (V), without
/// the API-edge checks (any speed, e.g. the equivalent speeds of a flux-limit table); `None`
/// where no current in the circle meets the voltage limit.
pub fn max_torque_at(
    motor: &FluxMapMotor<'_>,
    omega: f64,
    vmax: f64,
) -> Option<EnvelopePoint<f64>> {
    max_torque_on(motor, omega, vmax, 1.0)
}

/// The largest torque magnitude on the half `side` ([`side_of`]; `+1`: motoring), its `id`
/// and `|iq|`: [`max_torque_at`] on the reflected half.
fn max_torque_on(
    motor: &FluxMapMotor<'_>,
    omega: f64,
    vmax: f64,
    side: f64,
) -> Option<EnvelopePoint<f64>> {
    let i_max = motor.params().drive.i_max;
    let neg_torque = |id: f64| match iq_limit(motor, id, omega, vmax, side) {
        Some(iq) => -side * motor.torque_nm(id, side * iq),
        None => f64::INFINITY,
    };
    let node = |k: usize| -i_max + i_max * k as f64 / SCAN_POINTS as f64;
    let k = (0..=SCAN_POINTS)
        .map(|k| (k, neg_torque(node(k))))
        .filter(|c| c.1.is_finite())
        .min_by(|p, q| p.1.total_cmp(&q.1))?
        .0;
    let (a, b) = (node(k.saturating_sub(1)), node((k + 1).min(SCAN_POINTS)));
    let (x, fx) = golden_section_min(neg_torque, (a, b), REFINE_ITERATIONS);
    let id = if fx <= neg_torque(node(k)) {
        x
    } else {
        node(k)
    };
    let iq = iq_limit(motor, id, omega, vmax, side).unwrap_or(0.0);
    let (v_on, i_on, ..) = active_limits(motor, id, side * iq, omega, vmax);
    let region = EnvelopeRegion::from_limits(v_on, i_on);
    Some(EnvelopePoint {
        id,
        iq,
        torque_nm: side * motor.torque_nm(id, side * iq),
        region,
    })
}

/// The envelope point of the half `side` at `speed_rpm` and `vdc` (`+1`: [`max_torque`]).
fn envelope_of_half(
    motor: &FluxMapMotor<'_>,
    speed_rpm: f64,
    vdc: f64,
    side: f64,
) -> Result<EnvelopePoint<f64>, SolveError> {
    if side > 0.0 {
        return max_torque(motor, speed_rpm, vdc);
    }
    let omega = motor.omega(speed_rpm.abs());
    max_torque_on(motor, omega, motor.vmax(vdc), side)
        .ok_or(SolveError::NoFeasiblePoint { speed_rpm, vdc })
}

/// `iq ≥ 0` (A) on the torque curve of `torque_nm ≥ 0` at `id` inside the current circle (no
/// voltage limit), if the circle reaches the curve there.
pub fn iq_on_torque_curve(motor: &FluxMapMotor<'_>, torque_nm: f64, id: f64) -> Option<f64> {
    Curve::new(
        motor,
        Target::Loss,
        torque_nm.abs(),
        0.0,
        (f64::INFINITY, 0.0),
    )
    .iq(id)
}

/// MTPA: the least current (A) that makes `torque_nm` (either sign), ignoring the voltage
/// limit; `None` beyond the current circle.
pub fn mtpa(motor: &FluxMapMotor<'_>, torque_nm: f64) -> Option<(f64, f64)> {
    let c = Curve::new(motor, Target::Current, torque_nm, 0.0, (f64::INFINITY, 0.0));
    let id = c.best_id(None)?;
    let iq = c.iq(id)?;
    Some((id, if torque_nm < 0.0 { -iq } else { iq }))
}

/// MTPA with exact field weakening: the least-current point of the torque curve within both
/// limits at `speed_rpm` and `vdc` (the industrial baseline LMC is compared with); `None`
/// beyond the envelope.
pub fn mtpa_field_weakening(
    motor: &FluxMapMotor<'_>,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
) -> Option<(f64, f64)> {
    let limits = (motor.vmax(vdc), vdc);
    let c = Curve::new(motor, Target::Current, torque_nm, speed_rpm, limits);
    let id = c.best_id(None).or_else(|| {
        let env = envelope_of_half(motor, speed_rpm, vdc, c.side).ok()?;
        c.best_id(Some(env.id))
    })?;
    let iq = c.iq(id)?;
    Some((id, if torque_nm < 0.0 { -iq } else { iq }))
}

/// The flux-map kind of the machine seam: the map's physics
/// ([`crate::fluxmap::motor`]) and this module's solver.
impl MachineModel for FluxMapMotor<'_> {
    fn drive(&self) -> &DriveParams {
        &self.params().drive
    }

    fn flux_wb(&self, id_a: f64, iq_a: f64) -> (f64, f64) {
        FluxMapMotor::flux_wb(self, id_a, iq_a)
    }

    /// The interpolant's derivatives (cross-saturation included).
    fn flux_and_inductance(&self, id_a: f64, iq_a: f64) -> FluxAndInductance {
        let (d, q) = self.map().flux(id_a, iq_a);
        ([d.value, q.value], [[d.d_id, d.d_iq], [q.d_id, q.d_iq]])
    }

    fn torque_nm(&self, id_a: f64, iq_a: f64) -> f64 {
        self.torque_and_slope(id_a, iq_a).0
    }

    fn loss(&self, id_a: f64, iq_a: f64, omega: f64) -> LossBreakdown {
        FluxMapMotor::loss(self, id_a, iq_a, omega)
    }

    fn optimal_current(
        &self,
        torque_nm: f64,
        speed_rpm: f64,
        vdc: f64,
    ) -> Result<OperatingPoint, SolveError> {
        optimal_current(self, torque_nm, speed_rpm, vdc)
    }

    fn max_torque(&self, speed_rpm: f64, vdc: f64) -> Result<EnvelopePoint<f64>, SolveError> {
        max_torque(self, speed_rpm, vdc)
    }

    fn mtpa(&self, torque_nm: f64) -> Option<(f64, f64)> {
        mtpa(self, torque_nm)
    }

    fn mtpa_field_weakening(&self, torque_nm: f64, speed_rpm: f64, vdc: f64) -> Option<(f64, f64)> {
        mtpa_field_weakening(self, torque_nm, speed_rpm, vdc)
    }
}
