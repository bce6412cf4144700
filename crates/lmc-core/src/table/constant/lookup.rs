//! The validated table ([`Table`]) and the per-tick lookup with the run-time DC-link
//! correction ([`Table::lookup`]; see the [module docs](super)).
use crate::sqrt::Sqrt;

use super::conic::TorqueConic;
use super::ellipse_start::EllipseStartGrid;
use super::layout::{MAX_SPEED_NODES, Stored, TableHeader};
use crate::constant::envelope::{
    EnvelopeRegion, max_torque_point_from, mtpa_on_circle, mtpv_flux_d,
};
use crate::constant::machine::Machine;
use crate::conventions::INV_SQRT_3;
use crate::error::TableError;
use crate::interp::{at_most, cell, cell_in_range, lerp, positive_finite};
use crate::nodes::Nodes;
use crate::table::{Command, Flags, PerTickTable, TickLimits};

/// Relative inward margin on both limits for per-tick outputs (absorbs f32 rounding).
pub const LIMIT_MARGIN: f32 = 1e-5;
/// Newton steps of each per-tick conic solve (at most; it stops when a step is below
/// [`CONIC_TOLERANCE`] of the limit's radius).
pub const CONIC_ITERATIONS: usize = 8;
/// Relative step size at which the per-tick conic solve stops.
pub const CONIC_TOLERANCE: f32 = 3e-4;
/// Halley steps of the per-tick fast ellipse intersection (at most; from the tabulated
/// start one usually suffices: `tests/ellipse_start.rs` counts how often,
/// see [`crate::table::ellipse_start`]).
pub const FAST_HALLEY_STEPS: usize = 4;
/// Predicted error (in units of ρ) at which the fast ellipse intersection stops.
pub const FAST_TOLERANCE: f32 = 1e-6;

/// The point of a limit curve at a given `id`, computed only when needed (one square root).
#[derive(Clone, Copy)]
enum OnLimit {
    Ellipse { rho: f32, lambda_d: f32 },
    Circle { r2: f32, id: f32 },
}

impl OnLimit {
    /// `iq` (A, ≥ 0) of the limit curve at this point.
    fn iq(self, inv_lq: f32) -> f32 {
        match self {
            OnLimit::Ellipse { rho, lambda_d } => {
                Sqrt::square_root((rho * rho - lambda_d * lambda_d).max(0.0)) * inv_lq
            }
            OnLimit::Circle { r2, id } => Sqrt::square_root((r2 - id * id).max(0.0)),
        }
    }
}

/// The two limits a per-tick correction can move onto.
#[derive(Clone, Copy)]
enum Limit {
    Ellipse,
    Circle,
}

/// A validated table borrowing its data (e.g. `&'static [f32]` in flash).
#[derive(Clone, Copy, Debug)]
pub struct Table<'a> {
    header: TableHeader,
    tmax_nm: &'a [f32],
    id_a: Nodes<'a>,
    // Derived once at construction.
    speed_step_inv: f32,
    /// `(n_torque − 1)/tmax_nm[i]`: torque (N·m) to torque-axis position, per speed node,
    /// so the per-tick path multiplies instead of dividing.
    torque_scale: [f32; MAX_SPEED_NODES],
    /// `n_speed − 2`, `n_torque − 2`: the last interpolation cells.
    last_speed_cell: i32,
    last_torque_cell: i32,
    /// `n_torque − 1` as f32.
    torque_span: f32,
    /// `1/Ld`, `1/Lq` (1/H): multiplications instead of divisions per tick.
    inv_ld: f32,
    inv_lq: f32,
    /// `Ld·Lq/(3p/4)`: torque to the `t` of the ellipse conic.
    ellipse_torque_scale: f32,
    /// `(1 − LIMIT_MARGIN)/√3`: Vmax per volt of Vdc, shrunk by the margin.
    vmax_per_vdc: f32,
    /// The electrical constants with the true current limit.
    machine: Machine<f32>,
    /// The same with the current limit shrunk by [`LIMIT_MARGIN`].
    limits: Machine<f32>,
    mtpa_circle: (f32, f32),
    /// The most torque within the true current circle (at MTPA on it), plus 1e-4: a request
    /// above it has no point within the circle, so the fast ellipse intersection, which
    /// would find only infeasible points, is skipped.
    fast_path_below_nm: f32,
    /// Start points of the per-tick ellipse intersection.
    ellipse_start: EllipseStartGrid,
    /// Flags every lookup carries ([`Table::with_flags`]).
    extra_flags: Flags,
}

impl<'a> Table<'a> {
    /// Validate and wrap table data: lengths match the layout, `tmax_nm` finite and ≥ 0,
    /// `id_a` finite in `[−Imax, 0]`, header constants finite and positive. Also builds
    /// the 2 KiB start grid of the fast ellipse intersection ([`EllipseStartGrid::new`]).
    pub fn new(
        header: TableHeader,
        tmax_nm: &'a [f32],
        id_a: &'a [f32],
    ) -> Result<Self, TableError> {
        let layout = header.layout;
        layout.validate()?;
        layout.check_lengths(tmax_nm.len(), id_a.len())?;
        let m = header.machine();
        if let Some((what, _)) = header
            .limits
            .positive_constants()
            .into_iter()
            .chain([("psi_m", m.psi_m), ("ld", m.ld), ("lq", m.lq)])
            .find(|c| !(c.1.is_finite() && c.1 > 0.0))
        {
            return Err(TableError::BadValue { what, index: 0 });
        }
        if m.ld > m.lq {
            return Err(TableError::BadValue {
                what: "ld",
                index: 0,
            });
        }
        check_voltage_factors(&header.limits)?;
        Stored::TmaxNm.check(tmax_nm.iter().copied(), m.i_max)?;
        Stored::IdA.check(id_a.iter().copied(), m.i_max)?;
        let limits = Machine {
            i_max: m.i_max * (1.0 - LIMIT_MARGIN),
            ..m
        };
        let tmax_peak = tmax_nm.iter().fold(0.0f32, |a, &b| a.max(b));
        let mut torque_scale = [0.0; MAX_SPEED_NODES];
        for (s, &t) in torque_scale.iter_mut().zip(tmax_nm) {
            *s = (layout.n_torque - 1) as f32 / t.max(1e-6 * tmax_peak).max(f32::MIN_POSITIVE);
        }
        Ok(Table {
            header,
            tmax_nm,
            id_a: Nodes::grid(id_a, layout.n_torque),
            speed_step_inv: (layout.n_speed - 1) as f32 / header.limits.rpm_max,
            torque_scale,
            last_speed_cell: layout.n_speed as i32 - 2,
            last_torque_cell: layout.n_torque as i32 - 2,
            torque_span: (layout.n_torque - 1) as f32,
            inv_ld: 1.0 / m.ld,
            inv_lq: 1.0 / m.lq,
            ellipse_torque_scale: m.ld * m.lq / m.torque_const,
            vmax_per_vdc: INV_SQRT_3 as f32 * header.voltage_factor() * (1.0 - LIMIT_MARGIN),
            machine: m,
            limits,
            mtpa_circle: mtpa_on_circle(&limits, limits.i_max),
            fast_path_below_nm: {
                let (id, iq) = mtpa_on_circle(&m, m.i_max);
                m.torque(id, iq) * (1.0 + 1e-4)
            },
            ellipse_start: EllipseStartGrid::new(&m),
            extra_flags: Flags::empty(),
        })
    }

    /// The same table, every lookup of which also carries `flags` (a set's blend outside its
    /// temperature range: [`Flags::TEMPERATURE_CLAMPED`]).
    pub fn with_flags(mut self, flags: Flags) -> Self {
        self.extra_flags = flags;
        self
    }

    /// The flags every lookup carries ([`Self::with_flags`]; empty for a plain table).
    pub fn carried_flags(&self) -> Flags {
        self.extra_flags
    }

    /// The header.
    pub fn header(&self) -> &TableHeader {
        &self.header
    }

    /// Maximum torque (N·m) at each speed node.
    pub fn tmax_nm(&self) -> &'a [f32] {
        self.tmax_nm
    }

    /// Optimal d current (A) at each node, row-major by speed.
    pub fn id_a(&self) -> &'a [f32] {
        self.id_a.values()
    }

    /// Bilinear table value (A) at `|speed_rpm|` (up to `rpm_max`; beyond it, the last node)
    /// and `|torque|` (N·m), over (speed, τ = |T|/T_max(speed)), τ clamped to 1. Finite for
    /// any input (NaN reads the first speed node and the last torque node).
    #[inline]
    pub fn interpolate(&self, speed_rpm: f32, torque_abs_nm: f32) -> f32 {
        self.interpolate_nonnegative(speed_rpm.abs(), torque_abs_nm.abs())
    }

    /// [`Self::interpolate`] at `speed_rpm ≥ 0` and `torque_abs_nm ≥ 0` (or NaN), as the
    /// per-tick path has them: no clamp at zero on either axis.
    #[inline]
    fn interpolate_nonnegative(&self, speed_rpm: f32, torque_abs_nm: f32) -> f32 {
        let (i, fx) = cell(speed_rpm * self.speed_step_inv, self.last_speed_cell);
        // One bounds check per pair of nodes (the cell is in range by construction; an
        // out-of-range one, impossible for a validated table, reads zeros).
        let (s0, s1) = match self.torque_scale.get(i..i + 2) {
            Some(&[s0, s1]) => (s0, s1),
            _ => (0.0, 0.0),
        };
        // ≥ 0: |T| ≥ 0 and the scales are positive (NaN → the last cell).
        let y = at_most(torque_abs_nm * lerp(s0, s1, fx), self.torque_span);
        let (j, fy) = cell_in_range(y, self.last_torque_cell);
        // The interior optimum is even in T (eq. 9 is even in iq, eq. 5 odd), so near zero
        // torque id*(T) = a + b·T² + O(T⁴): in the first cell interpolate in T², weight fy².
        let fy = if j == 0 { fy * fy } else { fy };
        let n = self.header.layout.n_torque;
        let row0 = i * n + j;
        // The cell's four nodes: [row0, row0 + 1] and [row0 + n, row0 + n + 1].
        let ([a, b], [c, d]) = self.id_a.quad(row0);
        lerp(lerp(a, b, fy), lerp(c, d, fy), fx)
    }

    /// The per-tick path: current references for `torque_nm` (N·m, either sign) at
    /// `speed_rpm` (rpm, either sign) and the actual DC-link voltage `vdc` (V), with the
    /// run-time correction described in the [module docs](crate::table). Never panics, never
    /// returns NaN, bounded work. Inlined where it is called (the C library's `lmc_lookup`
    /// then writes the command straight into the caller's).
    #[inline]
    pub fn lookup(&self, torque_nm: f32, speed_rpm: f32, vdc: f32) -> Command {
        let h = &self.header;
        let m = &self.machine;
        let l = &h.limits;
        let mut flags = self.extra_flags;
        let mut torque = torque_nm;
        if !torque.is_finite() {
            flags |= Flags::TORQUE_INVALID;
            torque = 0.0;
        }
        let mut speed = speed_rpm.abs();
        if !speed.is_finite() {
            flags |= Flags::SPEED_INVALID;
            speed = l.rpm_max;
            torque = 0.0;
        } else if speed > l.rpm_max {
            flags |= Flags::SPEED_BEYOND_TABLE;
        }
        let vdc = if positive_finite(vdc) {
            vdc
        } else {
            flags |= Flags::VDC_INVALID;
            0.0
        };
        let sign = if torque < 0.0 { -1.0 } else { 1.0 };
        let torque_abs = torque.abs();

        let omega = speed * l.rad_s_per_rpm;
        // Vmax at the actual DC-link voltage, shrunk by the margin.
        let vmax = vdc * self.vmax_per_vdc;
        let id = self.interpolate_nonnegative(at_most(speed, l.rpm_max), torque_abs);
        let iq = m.iq_for_torque(torque_abs, id);

        // Limits at the actual speed and voltage: ω²(λd² + λq²) ≤ Vmax² (no division).
        let limits = &self.limits;
        let v_ok = limits.flux_sq(id, iq) * (omega * omega) <= vmax * vmax;
        let i_ok = Machine::current_sq(id, iq) <= limits.i_max * limits.i_max;
        if v_ok && i_ok {
            return self.command(id, sign * iq, flags);
        }
        self.correct(torque_abs, sign, (id, iq), (omega, vmax), v_ok, flags)
    }

    /// Run-time correction of an infeasible table point (bounded, see module docs). Kept
    /// out of line so the plain lookup stays small.
    #[inline(never)]
    fn correct(
        &self,
        torque_abs: f32,
        sign: f32,
        table_point: (f32, f32),
        (omega, vmax): (f32, f32),
        v_ok: bool,
        flags: Flags,
    ) -> Command {
        // Flux limit ρ = Vmax/ω (Wb).
        let rho = if omega > 0.0 {
            vmax / omega
        } else {
            f32::INFINITY
        };
        if !v_ok && torque_abs < self.fast_path_below_nm {
            // Fast path (the run-time Vdc correction proper): if the torque is reachable on
            // the ellipse (not beyond MTPV), intersect its curve with the ellipse. 1/ρ is a
            // division independent of ρ's; only this path needs it.
            let inv_rho = if omega > 0.0 { omega / vmax } else { 0.0 };
            if let Some((id, iq)) = self.on_ellipse_fast(torque_abs, rho, inv_rho) {
                return self.command(id, sign * iq, flags | Flags::VOLTAGE_LIMITED);
            }
        }
        self.correct_bracketed(torque_abs, sign, table_point, rho, v_ok, flags)
    }

    /// The correction when the fast path did not apply: the envelope at the actual ρ, then
    /// the bracketed intersections with the ellipse and the circle.
    #[cold]
    #[inline(never)]
    fn correct_bracketed(
        &self,
        torque_abs: f32,
        sign: f32,
        table_point: (f32, f32),
        rho: f32,
        v_ok: bool,
        mut flags: Flags,
    ) -> Command {
        let m = &self.limits;
        let (env, mtpv) = max_torque_point_from(m, rho, self.mtpa_circle);
        if env.region == EnvelopeRegion::Unreachable {
            flags |= Flags::UNREACHABLE | Flags::DERATED;
            return self.command(env.id, 0.0, flags);
        }
        if torque_abs >= env.torque_nm {
            if torque_abs > env.torque_nm {
                flags |= Flags::DERATED;
            }
            flags |= match env.region {
                EnvelopeRegion::MtpaCircle => Flags::CURRENT_LIMITED,
                EnvelopeRegion::Mtpv => Flags::VOLTAGE_LIMITED,
                _ => Flags::VOLTAGE_LIMITED | Flags::CURRENT_LIMITED,
            };
            return self.command(env.id, sign * env.iq, flags);
        }
        // The torque is reachable: move along its curve to the nearest limit.
        let order = if v_ok {
            [Limit::Circle, Limit::Ellipse]
        } else {
            [Limit::Ellipse, Limit::Circle]
        };
        for limit in order {
            let (id, iq_curve, iq_on_limit) = match limit {
                Limit::Ellipse => {
                    let lambda_d_mtpv =
                        mtpv.map_or_else(|| mtpv_flux_d(m, rho), |(id, _)| m.flux_d(id));
                    self.on_ellipse(torque_abs, table_point, rho, lambda_d_mtpv)
                }
                Limit::Circle => self.on_circle(torque_abs, table_point.0),
            };
            flags |= match limit {
                Limit::Ellipse => Flags::VOLTAGE_LIMITED,
                Limit::Circle => Flags::CURRENT_LIMITED,
            };
            // Exact torque if the converged point is feasible; otherwise the point on the
            // limit curve at the same id (feasible by construction, torque a hair lower:
            // this happens only near tangency, where the torque along the limit is flat).
            if self.feasible((id, iq_curve), rho) {
                return self.command(id, sign * iq_curve, flags);
            }
            let iq = iq_on_limit.iq(self.inv_lq);
            if self.feasible((id, iq), rho) {
                return self.command(id, sign * iq, flags);
            }
        }
        flags |= Flags::FALLBACK | Flags::VOLTAGE_LIMITED | Flags::CURRENT_LIMITED;
        self.command(env.id, sign * env.iq, flags)
    }

    /// Within both limits (true limits, not shrunk by the margin).
    fn feasible(&self, (id, iq): (f32, f32), rho: f32) -> bool {
        let m = &self.machine;
        // ρ was shrunk by (1 − LIMIT_MARGIN); undo it (to first order, staying inside).
        let rho_true = rho * (1.0 + LIMIT_MARGIN);
        m.flux_sq(id, iq) <= rho_true * rho_true && Machine::current_sq(id, iq) <= m.i_max * m.i_max
    }

    /// The per-tick fast path of the ellipse intersection (the run-time Vdc correction):
    /// from the tabulated start ([`EllipseStartGrid::start`], computed from the inputs
    /// alone) at most [`FAST_HALLEY_STEPS`] Halley steps in normalised form, no bracket.
    /// `Some((id, iq))` only if they converged to [`FAST_TOLERANCE`] right of MTPV and the
    /// point (torque exact, `iq` from eq. 5) is within both limits; otherwise the caller
    /// takes the bracketed path.
    #[inline]
    fn on_ellipse_fast(&self, torque_abs: f32, rho: f32, inv_rho: f32) -> Option<(f32, f32)> {
        let m = &self.limits;
        let problem = self.ellipse_start.start(torque_abs, rho, inv_rho);
        if problem.beyond_mtpv() {
            return None; // derated: the Halley steps would find no root
        }
        let c = problem.solve(FAST_HALLEY_STEPS, FAST_TOLERANCE)?;
        let x = rho * c;
        let id = (x - m.psi_m) * self.inv_ld;
        let iq = m.iq_for_torque(torque_abs, id);
        self.feasible((id, iq), rho).then_some((id, iq))
    }

    /// The torque curve's intersection with the (margin-shrunk) voltage ellipse, right of
    /// MTPV: `(id, iq on the torque curve, iq on the ellipse)`. The conic solve gives `id`;
    /// `iq` from the torque equation makes the torque exact, and is on the ellipse to f32
    /// rounding once converged (`λq = √(ρ² − λd²)` alone loses all precision at small
    /// torques, so it is only the fallback).
    fn on_ellipse(
        &self,
        torque_abs: f32,
        (_, iq_table): (f32, f32),
        rho: f32,
        lambda_d_mtpv: f32,
    ) -> (f32, f32, OnLimit) {
        let m = &self.limits;
        let lo = lambda_d_mtpv;
        let t = torque_abs * self.ellipse_torque_scale;
        // Start on the ellipse at the table point's q flux: near the intersection the torque
        // curve is nearly flat in iq, so Newton then needs 2–3 steps.
        let lambda_q = m.flux_q(iq_table);
        let x0 = if lambda_q < rho {
            Sqrt::square_root(rho * rho - lambda_q * lambda_q)
        } else {
            0.5 * (lo + rho)
        };
        let conic = TorqueConic {
            r2: rho * rho,
            a: m.psi_m * m.lq,
            b: m.saliency(),
        };
        let lambda_d = conic.solve(t * t, lo, rho, x0, CONIC_ITERATIONS, CONIC_TOLERANCE * rho);
        let id = (lambda_d - m.psi_m) * self.inv_ld;
        (
            id,
            m.iq_for_torque(torque_abs, id),
            OnLimit::Ellipse { rho, lambda_d },
        )
    }

    /// The torque curve's intersection with the (margin-shrunk) current circle, on the side
    /// of MTPA where the table point lies: `(id, iq on the torque curve, iq on the circle)`.
    fn on_circle(&self, torque_abs: f32, id_table: f32) -> (f32, f32, OnLimit) {
        let m = &self.limits;
        let (id_c, _) = self.mtpa_circle;
        let r2 = m.i_max * m.i_max;
        let t = torque_abs / m.torque_const;
        let id = if id_table <= id_c {
            // Left arc, mirrored (x = −id) so the torque decreases along the bracket.
            let conic = TorqueConic {
                r2,
                a: m.psi_m,
                b: -m.saliency(),
            };
            -conic.solve(
                t * t,
                -id_c,
                m.i_max,
                -id_table,
                CONIC_ITERATIONS,
                CONIC_TOLERANCE * m.i_max,
            )
        } else {
            let hi = m.id_branch_limit().min(m.i_max);
            let conic = TorqueConic {
                r2,
                a: m.psi_m,
                b: m.saliency(),
            };
            conic.solve(
                t * t,
                id_c,
                hi,
                id_table,
                CONIC_ITERATIONS,
                CONIC_TOLERANCE * m.i_max,
            )
        };
        (
            id,
            m.iq_for_torque(torque_abs, id),
            OnLimit::Circle { r2, id },
        )
    }

    #[inline]
    fn command(&self, id: f32, iq: f32, flags: Flags) -> Command {
        Command {
            id_a: id,
            iq_a: iq,
            torque_nm: self.machine.torque(id, iq),
            flags,
        }
    }
}

/// A table's modulation limit and voltage reserve within their rules
/// ([`crate::rule::MODULATION_RULE`], [`crate::rule::RESERVE_RULE`]).
pub(crate) fn check_voltage_factors(limits: &TickLimits) -> Result<(), TableError> {
    match limits.first_rejected_factor() {
        Some((what, _)) => Err(TableError::BadValue { what, index: 0 }),
        None => Ok(()),
    }
}

impl PerTickTable for Table<'_> {
    fn kind_name(&self) -> &'static str {
        "constant"
    }
    #[inline]
    fn lookup(&self, torque_nm: f32, speed_rpm: f32, vdc: f32) -> Command {
        Table::lookup(self, torque_nm, speed_rpm, vdc)
    }
    fn limits(&self) -> &TickLimits {
        &self.header.limits
    }
    fn tmax_nm(&self) -> &[f32] {
        self.tmax_nm
    }
    fn carried_flags(&self) -> Flags {
        self.extra_flags
    }
    fn data_bytes(&self) -> usize {
        self.header.layout.data_bytes()
    }
}

#[cfg(test)]
mod tests {
    extern crate std;

    use super::*;
    use crate::constant::motor::Motor;
    use crate::model::MachineModel;
    use crate::table::{TableLayout, fill};

    /// The paper motor's default table data: header, `tmax_nm`, `id_a`.
    fn paper_data() -> (TableHeader, [f32; 64], [f32; 64 * 32]) {
        let (mut tmax, mut ids) = ([0.0f32; 64], [0.0f32; 64 * 32]);
        let header = fill(&Motor::paper(), TableLayout::DEFAULT, &mut tmax, &mut ids).unwrap();
        (header, tmax, ids)
    }

    /// The public interpolation is total (finite, within the table's d-current range, for
    /// any input) and even in speed and torque.
    #[test]
    fn interpolate_is_finite_for_any_input_and_even_in_speed_and_torque() {
        let (header, tmax, ids) = paper_data();
        let table = Table::new(header, &tmax, &ids).unwrap();
        let lowest = ids.iter().fold(0.0f32, |a, &b| a.min(b));
        let odd = [
            0.0,
            -0.0,
            1.0,
            -250.0,
            3000.0,
            -1e30,
            f32::NAN,
            f32::INFINITY,
        ];
        for &s in &odd {
            for &t in &odd {
                let id = table.interpolate(s, t);
                assert!(id.is_finite() && id <= 0.0 && id >= lowest, "{s} {t}: {id}");
            }
        }
        for (s, t) in [(3000.0f32, 100.0f32), (9000.0, 20.0), (500.0, 250.0)] {
            let id = table.interpolate(s, t);
            assert_eq!(table.interpolate(-s, t), id);
            assert_eq!(table.interpolate(s, -t), id);
        }
    }

    /// The fast ellipse path (private) must carry the run-time Vdc correction almost
    /// always, and agree with the bracketed solve it short-cuts; the public accuracy tests
    /// cannot tell the two paths apart.
    #[test]
    fn fast_ellipse_path_takes_most_vdc_sags_and_agrees_with_the_bracketed_solve() {
        let motor = Motor::paper();
        let (header, tmax, ids) = paper_data();
        let table = Table::new(header, &tmax, &ids).unwrap();
        let m = table.limits;
        let (mut needed, mut fast, mut worst) = (0, 0, 0.0f32);
        for speed in (1500..=11_000).step_by(250) {
            let speed = speed as f32;
            let tmax_240 = motor.max_torque(f64::from(speed), 240.0).unwrap().torque_nm as f32;
            for vdc in [150.0f32, 170.0, 190.0, 210.0, 230.0] {
                let omega = speed * header.limits.rad_s_per_rpm;
                let vmax = vdc * table.vmax_per_vdc;
                let (rho, inv_rho) = (vmax / omega, omega / vmax);
                for step in 1..40 {
                    let torque = tmax_240 * step as f32 / 40.0;
                    let id = table.interpolate(speed, torque);
                    let iq = m.iq_for_torque(torque, id);
                    if m.flux_sq(id, iq) <= rho * rho {
                        continue;
                    }
                    let (id_b, iq_b, _) =
                        table.on_ellipse(torque, (id, iq), rho, mtpv_flux_d(&m, rho));
                    if !table.feasible((id_b, iq_b), rho) {
                        continue; // beyond the reduced envelope: the fast path must give up
                    }
                    needed += 1;
                    if let Some((id_f, _)) = table.on_ellipse_fast(torque, rho, inv_rho) {
                        fast += 1;
                        worst = worst.max((id_f - id_b).abs());
                    }
                }
            }
        }
        std::println!(
            "fast path took {fast}/{needed} corrected points, worst |Δid| {worst:.2e} A vs bracketed"
        );
        assert!(needed > 1000, "only {needed} corrected points");
        assert!(fast * 100 >= needed * 95, "fast path took {fast}/{needed}");
        assert!(worst < 2e-3, "fast vs bracketed: worst |Δid| {worst} A");
    }
}
