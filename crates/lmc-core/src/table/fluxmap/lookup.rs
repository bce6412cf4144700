//! One validated half of a flux-map table ([`FluxHalf`]) and its per-tick lookup (see the
//! [module docs](super)); [`super::FluxTable`] holds one or two.
use super::*;
use crate::conventions::{INV_SQRT_3, flux_limit_wb};
use crate::interp::{self, lerp, positive_finite};
use crate::nodes::Nodes;
use crate::sqrt::Sqrt;
use crate::table::{Command, Flags};

/// One half of a validated flux-map table borrowing its data: the `iq ≥ 0` half of a map (or
/// of its reflection `iq → −iq`, for the `iq < 0` half of a map whose halves differ), looked
/// up for either sign of torque.
#[derive(Clone, Copy, Debug)]
pub struct FluxHalf<'a> {
    h: FluxTableHeader,
    /// `1/Δid`, `1/Δiq` of the flux grid (1/A).
    inv_hd: f32,
    inv_hq: f32,
    /// The flux grid's last cells `n_fd − 2`, `n_fq − 2` and nodes per plane `n_fd·n_fq`.
    last_fd: i32,
    last_fq: i32,
    psi_plane: usize,
    /// Nodes per rpm of the interior rows and of the flux-limit rows; torque cells per τ.
    speed_scale: f32,
    eq_scale: f32,
    tau_scale: f32,
    /// The current-limited maximum torque `T_max(0)`, less the limit margin (N·m): an
    /// envelope below it is on the flux limit.
    current_limited_nm: f32,
    /// `(1 − r)·m`: the share of `Vdc/√3` the lookup may use before the flux margin.
    voltage_factor: f32,
    tmax_nm: Nodes<'a>,
    id_a: Nodes<'a>,
    iq_a: Nodes<'a>,
    tenv_nm: Nodes<'a>,
    id_fw_a: Nodes<'a>,
    iq_fw_a: Nodes<'a>,
    psi: Nodes<'a>,
    /// The torque above which the flux limit binds, per equivalent speed (empty for a table
    /// written before it).
    tbind_nm: Nodes<'a>,
    /// The flux margin per equivalent speed (empty for a table written before it: the
    /// header's everywhere).
    flux_margin_eq: Nodes<'a>,
    /// Flags every lookup carries ([`FluxHalf::with_flags`]).
    extra_flags: Flags,
}

/// `(cell, fraction)` of axis position `pos ≥ 0` (in node spacings; NaN gives cell 0,
/// fraction 1) on an axis of `n` nodes: the shared [`crate::interp::cell`], clamped at the far
/// end. For the axes whose positions cannot be negative (speeds); the flux grid's `id` axis
/// clamps at zero itself.
#[inline]
fn cell_from_zero(pos: f32, n: usize) -> (usize, f32) {
    interp::cell(pos, (n - 2) as i32)
}

/// A point between two rows of a table of rows of `n_torque`: the flat index `k0` of its cell
/// (row `r`, torque cell `c`; the next row's is `k0 + n_torque`), fractions along the rows
/// and the torques.
#[derive(Clone, Copy)]
struct TableCell {
    k0: usize,
    fr: f32,
    fc: f32,
}

impl TableCell {
    /// Table `t` (a grid of rows of `n_torque`) here, bilinearly (0 for an absent or empty
    /// array).
    #[inline(always)]
    fn of(&self, t: &Nodes<'_>) -> f32 {
        let ([a, b], [c, d]) = t.quad(self.k0);
        lerp(lerp(a, b, self.fc), lerp(c, d, self.fc), self.fr)
    }
}

/// A point `(id, iq)` and its flux state `[ψd, ψq, ∂ψd/∂id, ∂ψd/∂iq, ∂ψq/∂id, ∂ψq/∂iq]`
/// (from one flux-grid evaluation, the fluxes possibly moved to first order since).
type FluxPoint = (f32, f32, [f32; 6]);

/// An interior point at most this factor beyond the flux limit (in flux) starts the
/// flux-limit Newton steps itself, with the flux state it was judged by.
const NEAR_LIMIT: f32 = 1.05;

/// How far beyond the flux-limit table's equivalent-speed axis a request is.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Beyond {
    /// On the axis.
    No,
    /// Beyond its top `eq_speed_max` (a speed above the table's, or a DC link below
    /// [`super::MIN_VDC_FRACTION`] of it at speed).
    Table,
    /// Beyond [`FAR_BEYOND`] times its top: a flux limit below a quarter of the table's
    /// least (an invalid or nearly vanished DC link).
    Far,
}

/// An equivalent speed this many times the table's top is [`Beyond::Far`].
const FAR_BEYOND: f32 = 4.0;

/// How a command's torque is known: from the fluxes at its currents, or as the table's
/// envelope torque.
#[derive(Clone, Copy)]
enum Made {
    Flux(f32, f32),
    Torque(f32),
}

impl<'a> FluxHalf<'a> {
    /// Validate and wrap table data (`arrays` in the order of [`ARRAY_NAMES`]).
    pub fn new(h: FluxTableHeader, arrays: [&'a [f32]; N_ARRAYS]) -> Result<Self, FluxTableError> {
        if !h.layout.is_valid() {
            return Err(FluxTableError::BadLayout { layout: h.layout });
        }
        for ((a, n), array) in arrays.iter().zip(h.layout.lengths()).zip(ARRAY_NAMES) {
            // `tbind_nm` and `flux_margin_eq` may be absent (a table written before them).
            let absent = ARRAY_NAMES[N_ARRAYS_WITHOUT_TBIND..].contains(&array) && a.is_empty();
            if a.len() != n && !absent {
                return Err(FluxTableError::LengthMismatch {
                    array,
                    expected: n,
                    got: a.len(),
                });
            }
            if let Some(index) = a.iter().position(|v| !v.is_finite()) {
                return Err(FluxTableError::NonFiniteValue {
                    array,
                    index,
                    value: a[index],
                });
            }
        }
        let constants = h.constants();
        if let Some(&(name, value)) = constants.iter().find(|c| !(c.1.is_finite() && c.1 > 0.0)) {
            return Err(FluxTableError::BadConstant { name, value });
        }
        if let Some((name, value)) = h.limits.first_rejected_factor() {
            return Err(FluxTableError::BadConstant { name, value });
        }
        if !(0.0..=MAX_FLUX_MARGIN).contains(&h.flux_margin) {
            return Err(FluxTableError::BadConstant {
                name: "flux_margin",
                value: h.flux_margin,
            });
        }
        let margins = arrays[N_ARRAYS - 1];
        if let Some(index) = margins
            .iter()
            .position(|m| !(0.0..=h.flux_margin).contains(m))
        {
            return Err(FluxTableError::BadMargin {
                index,
                value: margins[index],
                most: h.flux_margin,
            });
        }
        let l = h.layout;
        let [
            tmax_nm,
            id_a,
            iq_a,
            tenv_nm,
            id_fw_a,
            iq_fw_a,
            psi,
            tbind_nm,
            flux_margin_eq,
        ] = arrays;
        Ok(FluxHalf {
            h,
            inv_hd: (l.n_fd - 1) as f32 / h.limits.i_max,
            inv_hq: (l.n_fq - 1) as f32 / h.limits.i_max,
            last_fd: l.n_fd as i32 - 2,
            last_fq: l.n_fq as i32 - 2,
            psi_plane: l.n_fd * l.n_fq,
            speed_scale: (l.n_speed - 1) as f32 / h.limits.rpm_max,
            eq_scale: (l.n_eq - 1) as f32 / h.eq_speed_max,
            tau_scale: (l.n_torque - 1) as f32,
            current_limited_nm: (1.0 - MARGIN) * tmax_nm.first().copied().unwrap_or(0.0),
            voltage_factor: h.voltage_factor(),
            tmax_nm: Nodes::new(tmax_nm),
            id_a: Nodes::grid(id_a, l.n_torque),
            iq_a: Nodes::grid(iq_a, l.n_torque),
            tenv_nm: Nodes::new(tenv_nm),
            id_fw_a: Nodes::grid(id_fw_a, l.n_torque),
            iq_fw_a: Nodes::grid(iq_fw_a, l.n_torque),
            psi: Nodes::grid(psi, l.n_fd),
            tbind_nm: Nodes::new(tbind_nm),
            flux_margin_eq: Nodes::new(flux_margin_eq),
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
    pub fn header(&self) -> &FluxTableHeader {
        &self.h
    }

    /// Maximum torque (N·m) at each speed node of the interior table.
    pub fn tmax_nm(&self) -> &'a [f32] {
        self.tmax_nm.values()
    }

    /// `(ψd, ψq)` (Wb) at `(id, iq)` (A) from the table's flux grid: the model the per-tick
    /// path works on (for checks against the motor's own map).
    pub fn flux_wb(&self, id_a: f32, iq_a: f32) -> (f32, f32) {
        let f = self.flux(id_a, iq_a.abs());
        (f[0], if iq_a < 0.0 { -f[1] } else { f[1] })
    }

    /// The arrays, in the order of [`ARRAY_NAMES`].
    pub fn arrays(&self) -> [&'a [f32]; N_ARRAYS] {
        [
            self.tmax_nm.values(),
            self.id_a.values(),
            self.iq_a.values(),
            self.tenv_nm.values(),
            self.id_fw_a.values(),
            self.iq_fw_a.values(),
            self.psi.values(),
            self.tbind_nm.values(),
            self.flux_margin_eq.values(),
        ]
    }

    /// `(ψd, ψq, ∂ψd/∂id, ∂ψd/∂iq, ∂ψq/∂id, ∂ψq/∂iq)` at `(id, iq)` from the flux grid.
    #[inline(always)]
    fn flux(&self, id: f32, iq: f32) -> [f32; 6] {
        let n_fd = self.h.layout.n_fd;
        let pos_d = interp::at_least_zero((id + self.h.limits.i_max) * self.inv_hd);
        let (i, fx) = interp::cell(pos_d, self.last_fd);
        let (j, fy) = interp::cell(iq.abs() * self.inv_hq, self.last_fq);
        let mut out = [0.0f32; 6];
        for p in 0..2 {
            let base = p * self.psi_plane + j * n_fd + i;
            let ([a, b], [c, d]) = self.psi.quad(base);
            let (lo, hi) = (lerp(a, b, fx), lerp(c, d, fx));
            out[p] = lerp(lo, hi, fy);
            out[2 + 2 * p] = lerp(b - a, d - c, fy) * self.inv_hd;
            out[3 + 2 * p] = (hi - lo) * self.inv_hq;
        }
        // ψd even, ψq odd in iq (a branch: on the iq ≥ 0 half it is never taken).
        if iq < 0.0 {
            out[1] = -out[1];
            out[3] = -out[3];
            out[4] = -out[4];
        }
        out
    }

    /// The cell of torque `torque ≥ 0` (τ = torque / scale, clamped to 1) in row cell
    /// `(r, fr)` of a table of rows of `n_torque` normalised by `scale`, and that scale.
    #[inline(always)]
    fn torque_cell(
        &self,
        scale: &Nodes<'_>,
        (r, fr): (usize, f32),
        torque: f32,
    ) -> (TableCell, f32) {
        let n_t = self.h.layout.n_torque;
        let [s0, s1] = scale.pair(r);
        let tmax = lerp(s0, s1, fr);
        let tau = if tmax > 0.0 { torque / tmax } else { 0.0 };
        let tau = if tau < 1.0 { tau } else { 1.0 };
        let (c, fc) = interp::cell_in_range(tau * self.tau_scale, n_t as i32 - 2);
        let k = r * n_t + c;
        (TableCell { k0: k, fr, fc }, tmax)
    }

    /// The per-tick path: current references for `torque_nm` (either sign) at `speed_rpm`
    /// (either sign) and the actual DC-link voltage `vdc`. Never panics, never NaN.
    ///
    /// The envelope `T_env` at the equivalent speed first: beyond it the request derates to
    /// the flux-limit table's envelope point. Otherwise a torque above `tbind_nm` at the
    /// equivalent speed tells (without a flux-grid evaluation) that the interior point is
    /// beyond the flux limit: the flux-limit table's point and Newton steps on torque and flux
    /// limit together (`flux_limited`). Below it, the interior point with a Newton
    /// step on the torque (one flux-grid evaluation, the fluxes updated to first order) and
    /// the voltage checked on those fluxes, the flux-limit path taken where that fails (a DC
    /// link below the table's, whose lower speed at the same equivalent speed moves the
    /// interior point out a little).
    pub fn lookup(&self, torque_nm: f32, speed_rpm: f32, vdc: f32) -> Command {
        let h = &self.h;
        let (torque, speed, vdc, mut flags) = sanitise(torque_nm, speed_rpm, vdc, h.limits.rpm_max);
        flags |= self.extra_flags;
        let sign = if torque < 0.0 { -1.0 } else { 1.0 };
        let t = torque.abs();
        let omega = speed * h.limits.rad_s_per_rpm;
        let eq = if vdc > 0.0 {
            speed * h.limits.vdc / vdc
        } else {
            f32::INFINITY
        };
        let eq_cell = self.eq_cell(eq);
        let vmax = self.vmax_v(vdc, eq_cell);
        let [e0, e1] = self.tenv_nm.pair(eq_cell.0);
        let tenv = lerp(e0, e1, eq_cell.1);
        if t > tenv || eq > h.eq_speed_max {
            flags |= Flags::DERATED;
            let beyond = match eq {
                e if e > FAR_BEYOND * h.eq_speed_max => Beyond::Far,
                e if e > h.eq_speed_max => Beyond::Table,
                _ => Beyond::No,
            };
            return self.derated(t, tenv, beyond, eq_cell, vmax, omega, sign, flags);
        }
        // The interior point where the flux limit may not bind; kept as the flux-limit
        // Newton steps' start if it is found just beyond the limit.
        let mut near = None;
        if t <= self.bind_torque(eq_cell) {
            let (id, iq, f) = self.interior_point(t, speed);
            let (flux2, limit2) = (omega * omega * (f[0] * f[0] + f[1] * f[1]), vmax * vmax);
            if flux2 <= limit2 {
                return self.finish(id, iq, Made::Flux(f[0], f[1]), sign, flags);
            }
            if flux2 <= NEAR_LIMIT * NEAR_LIMIT * limit2 {
                near = Some((id, iq, f));
            }
        }
        flags |= Flags::VOLTAGE_LIMITED;
        let point = self.flux_limited(t, eq_cell, flux_limit_wb(vmax, omega), near);
        if self.short_near_envelope(point, t, tenv) {
            flags |= Flags::DERATED;
            return self.derated(tenv, tenv, Beyond::No, eq_cell, vmax, omega, sign, flags);
        }
        let (id, iq, pd, pq) = point;
        self.finish(id, iq, Made::Flux(pd, pq), sign, flags)
    }

    /// Whether the flux-limited point `(id, iq, ψd, ψq)` for `t` falls short of it by more
    /// than [`SHORT_OF_TORQUE`] with `t` within [`ENVELOPE_BAND`] of the interpolated envelope
    /// `tenv`: between the table's equivalent speeds the interpolated envelope lies above the
    /// envelope (it is convex in speed), and a request between the two is beyond the flux
    /// limit's reach; it takes the envelope point instead (flagged derated).
    #[inline(always)]
    fn short_near_envelope(
        &self,
        (id, iq, pd, pq): (f32, f32, f32, f32),
        t: f32,
        tenv: f32,
    ) -> bool {
        let made = self.made_nm(id, iq, pd, pq);
        t > (1.0 - ENVELOPE_BAND) * tenv && made < (1.0 - SHORT_OF_TORQUE) * t
    }

    /// The voltage limit the lookup keeps to at DC link `vdc` (V) and equivalent-speed cell
    /// `eq_cell`: `Vdc/√3` times the drive's factor and `1 − flux margin` there, less
    /// [`MARGIN`].
    #[inline(always)]
    fn vmax_v(&self, vdc: f32, eq_cell: (usize, f32)) -> f32 {
        vdc * (1.0 - MARGIN)
            * INV_SQRT_3 as f32
            * self.voltage_factor
            * (1.0 - self.margin(eq_cell))
    }

    /// The cell of equivalent speed `eq` (rpm, ≥ 0 or +∞) on the flux-limit table's axis,
    /// clamped to its top.
    #[inline(always)]
    fn eq_cell(&self, eq: f32) -> (usize, f32) {
        let h = &self.h;
        let eq_pos = (if eq < h.eq_speed_max {
            eq
        } else {
            h.eq_speed_max
        }) * self.eq_scale;
        cell_from_zero(eq_pos, h.layout.n_eq)
    }

    /// `flux_margin_eq` at equivalent-speed cell `(r, fr)`; the header's margin for a table
    /// without it.
    #[inline(always)]
    fn margin(&self, (r, fr): (usize, f32)) -> f32 {
        if self.flux_margin_eq.values().is_empty() {
            return self.h.flux_margin;
        }
        let [m0, m1] = self.flux_margin_eq.pair(r);
        lerp(m0, m1, fr)
    }

    /// `tbind_nm` at equivalent-speed cell `(r, fr)` ([`TBIND_ABSENT`] for a table without it).
    #[inline(always)]
    fn bind_torque(&self, (r, fr): (usize, f32)) -> f32 {
        if self.tbind_nm.values().is_empty() {
            return TBIND_ABSENT;
        }
        let [b0, b1] = self.tbind_nm.pair(r);
        lerp(b0, b1, fr)
    }

    /// The interior (current-limit only) point for torque `t ≥ 0` at `speed` (rpm, ≥ 0):
    /// interpolated, then a Newton step on the torque ([`Self::torque_step`]).
    #[inline(always)]
    fn interior_point(&self, t: f32, speed: f32) -> FluxPoint {
        let h = &self.h;
        let row = (if speed < h.limits.rpm_max {
            speed
        } else {
            h.limits.rpm_max
        }) * self.speed_scale;
        let row = cell_from_zero(row, h.layout.n_speed);
        let (mut at, tmax) = self.torque_cell(&self.tmax_nm, row, t);
        if t > tmax {
            // A DC link above the table's: the torque is beyond the table's envelope at this
            // speed, its interior optimum that of the fastest speed node that holds it.
            (at, _) = self.torque_cell(&self.tmax_nm, self.row_holding(t, row.0 + 1), t);
        }
        self.torque_step(at.of(&self.id_a), at.of(&self.iq_a), t)
    }

    /// The fastest speed node below `above` whose envelope `tmax_nm` holds `t` (node 0 if
    /// none), by bisection (the envelope falls with speed): `(node, 0)` as a row cell.
    #[inline(never)] // off the common path: only at a DC link above the table's
    fn row_holding(&self, t: f32, above: usize) -> (usize, f32) {
        let (mut lo, mut hi) = (
            0usize,
            above.min(self.tmax_nm.values().len().saturating_sub(1)),
        );
        while hi > lo + 1 {
            let mid = (lo + hi) / 2;
            if self.tmax_nm.values().get(mid).is_some_and(|&m| m >= t) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        (lo, 0.0)
    }

    /// A request `t` beyond the envelope `tenv` (or `beyond` the table's equivalent speeds):
    /// the flux-limit table's envelope point at `eq_cell`, moved onto the flux limit where the
    /// envelope is voltage-limited (one step only [`Beyond::Far`]), scaled onto the current
    /// circle where it is current-limited. Where the point on the flux limit makes more than `t`, the
    /// envelope between the table's equivalent speeds lies above the interpolated `tenv` and
    /// `t` is within reach: the flux-limited point for `t` instead, not derated (unless it
    /// falls short by [`SHORT_OF_TORQUE`]).
    #[allow(clippy::too_many_arguments)] // the lookup's state, passed on once
    #[inline]
    fn derated(
        &self,
        t: f32,
        tenv: f32,
        beyond: Beyond,
        (r, fr): (usize, f32),
        vmax: f32,
        omega: f32,
        sign: f32,
        mut flags: Flags,
    ) -> Command {
        let (id, iq) = self.envelope_point(r, fr);
        // The envelope is on the flux limit where it is below the current-limited maximum.
        if tenv < self.current_limited_nm || beyond != Beyond::No {
            flags |= Flags::VOLTAGE_LIMITED;
            let lambda = flux_limit_wb(vmax, omega);
            if beyond == Beyond::Far {
                // A flux limit below 1/FAR_BEYOND of the table's least (an invalid or nearly
                // vanished DC link): the table's least-flux point and one gradient step
                // towards the limit; more steps would chase it through the worst case.
                let (id, iq, pd, pq) = self.flux_circle_step(id, iq, lambda).0;
                return self.finish(id, iq, Made::Flux(pd, pq), sign, flags);
            }
            let (id, iq, pd, pq) = self.onto_flux_circle(id, iq, lambda);
            let made = self.made_nm(id, iq, pd, pq);
            if made > t && beyond == Beyond::No {
                let point = self.flux_limited(t, (r, fr), lambda, None);
                let made = self.made_nm(point.0, point.1, point.2, point.3);
                if made >= (1.0 - SHORT_OF_TORQUE) * t {
                    let (id, iq, pd, pq) = point;
                    let flags = flags - Flags::DERATED;
                    return self.finish(id, iq, Made::Flux(pd, pq), sign, flags);
                }
            }
            return self.finish(id, iq, Made::Flux(pd, pq), sign, flags);
        }
        // On the current circle: the interpolated envelope point (a chord) scaled onto it
        // makes the envelope torque (stationary along the circle at its maximum).
        let i_lim = self.h.limits.i_max * (1.0 - MARGIN);
        let r = Sqrt::square_root(id * id + iq * iq);
        let s = if r > 0.0 { i_lim / r } else { 1.0 };
        self.finish(id * s, iq * s, Made::Torque(tenv), sign, flags)
    }

    /// The point on the flux limit `λ` for torque `t`: [`Self::onto_flux_limit`] from `near`
    /// (an interior point just beyond the limit, its flux state already evaluated: the first
    /// step costs no evaluation) or else the flux-limit table's point at `eq_cell`; where its
    /// last step was long (a coarse table's start far off), the fluxes at the final point
    /// evaluated again and, if beyond the limit, the point moved onto it along the flux
    /// gradient. `(id, iq, ψd, ψq)`.
    #[inline]
    fn flux_limited(
        &self,
        t: f32,
        eq_cell: (usize, f32),
        lambda: f32,
        near: Option<FluxPoint>,
    ) -> (f32, f32, f32, f32) {
        let (mut id, mut iq) = match near {
            Some((mut id, mut iq, f)) => {
                // The first step with the flux state the interior point was judged by.
                if let Some((pd, pq, false)) = self.step_on_limit(&f, &mut id, &mut iq, t, lambda) {
                    return (id, iq, pd, pq);
                }
                (id, iq)
            }
            None => {
                let (at, _) = self.torque_cell(&self.tenv_nm, eq_cell, t);
                (at.of(&self.id_fw_a), at.of(&self.iq_fw_a))
            }
        };
        match self.onto_flux_limit(&mut id, &mut iq, t, lambda) {
            (pd, pq, false) => (id, iq, pd, pq),
            (_, _, true) => self.onto_flux_circle(id, iq, lambda),
        }
    }

    /// A Newton step on the torque `t` in iq from `(id, iq)` through the flux grid: the new
    /// point and its flux state, the fluxes updated to first order.
    #[inline(always)] // once, on the interior path: a call there cost the C library 29 instructions
    fn torque_step(&self, id: f32, iq: f32, t: f32) -> FluxPoint {
        let k = self.h.limits.torque_const;
        let mut f = self.flux(id, iq);
        let mut iq = iq;
        let dg = k * (f[3] * iq + f[0] - f[5] * id);
        if dg > 1e-9 {
            let diq = -(k * (f[0] * iq - f[1] * id) - t) / dg;
            iq += diq;
            f[0] += f[3] * diq;
            f[1] += f[5] * diq;
        }
        (id, iq, f)
    }

    /// The torque (N·m) the currents `(id, iq)` make with the fluxes `(ψd, ψq)`:
    /// `¾·p·(ψd·iq − ψq·id)`.
    #[inline(always)]
    fn made_nm(&self, id: f32, iq: f32, pd: f32, pq: f32) -> f32 {
        self.h.limits.torque_const * (pd * iq - pq * id)
    }

    /// The command: `(id, iq)` scaled onto the current circle if outside it (flagged), the
    /// torque these currents make, the sign of the request restored.
    #[inline]
    fn finish(&self, id: f32, iq: f32, made: Made, sign: f32, mut flags: Flags) -> Command {
        let i_lim = self.h.limits.i_max * (1.0 - MARGIN);
        let i2 = id * id + iq * iq;
        // Inside the circle the currents are finite: one comparison on the common path.
        let (id, iq) = if i2 <= i_lim * i_lim {
            (id, iq)
        } else if i2 < f32::INFINITY {
            flags |= Flags::CURRENT_LIMITED;
            let s = i_lim / Sqrt::square_root(i2);
            (id * s, iq * s)
        } else {
            // ∞ (flagged, as beyond the circle) or NaN: no current.
            if i2 > 0.0 {
                flags |= Flags::CURRENT_LIMITED;
            }
            (0.0, 0.0)
        };
        let torque = match made {
            Made::Flux(pd, pq) => self.made_nm(id, iq, pd, pq),
            Made::Torque(t) => t,
        };
        Command {
            id_a: id,
            iq_a: sign * iq,
            torque_nm: sign * if torque.is_finite() { torque } else { 0.0 },
            flags,
        }
    }

    /// The envelope point (τ = 1) of the flux-limit table between rows `r` and `r + 1` at
    /// fraction `fr`: one column, interpolated linearly.
    #[inline]
    fn envelope_point(&self, r: usize, fr: f32) -> (f32, f32) {
        let n_t = self.h.layout.n_torque;
        let at =
            |t: &Nodes<'_>, row: usize| t.values().get(row * n_t + n_t - 1).copied().unwrap_or(0.0);
        (
            lerp(at(&self.id_fw_a, r), at(&self.id_fw_a, r + 1), fr),
            lerp(at(&self.iq_fw_a, r), at(&self.iq_fw_a, r + 1), fr),
        )
    }

    /// The envelope point `(id, iq)` moved onto the flux limit `|ψ| = λ` if beyond it: one
    /// Newton step along the gradient of `|ψ|²` (at most [`MAX_STEP`] of `Imax`; at the
    /// maximum torque per flux the torque is stationary along the limit, so this costs little
    /// torque). Between the table's equivalent speeds the interpolated envelope point lies up
    /// to ~1 % beyond the limit; this brings it back. Returns `(id, iq, ψd, ψq)`, the fluxes
    /// to first order.
    fn onto_flux_circle(&self, id: f32, iq: f32, lambda: f32) -> (f32, f32, f32, f32) {
        let (mut id, mut iq) = (id, iq);
        // A step cut to MAX_STEP did not reach the limit (a coarse table's envelope point far
        // off), a long one may miss it to second order: step again from there, at most
        // FLUX_CIRCLE_STEPS more times.
        for _ in 0..FLUX_CIRCLE_STEPS {
            match self.flux_circle_step(id, iq, lambda) {
                (next, true) => (id, iq) = (next.0, next.1),
                (done, false) => return done,
            }
        }
        self.flux_circle_step(id, iq, lambda).0
    }

    /// One step of [`Self::onto_flux_circle`]: `((id, iq, ψd, ψq), whether it was longer than
    /// [`SETTLED_STEP`] (or cut to [`MAX_STEP`]))`.
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must take the no-move branch
    #[inline(always)]
    fn flux_circle_step(&self, id: f32, iq: f32, lambda: f32) -> ((f32, f32, f32, f32), bool) {
        let f = self.flux(id, iq);
        let excess = f[0] * f[0] + f[1] * f[1] - lambda * lambda;
        let gd = 2.0 * (f[0] * f[2] + f[1] * f[4]);
        let gq = 2.0 * (f[0] * f[3] + f[1] * f[5]);
        let g2 = gd * gd + gq * gq;
        if !(excess > 0.0 && g2 > 1e-12) {
            return ((id, iq, f[0], f[1]), false);
        }
        // The step −(excess/|g|²)·g, shortened to MAX_STEP·Imax if longer.
        let (max_step, settled) = (
            MAX_STEP * self.h.limits.i_max,
            SETTLED_STEP * self.h.limits.i_max,
        );
        let scale = excess / g2;
        let cut = scale * scale * g2 > max_step * max_step;
        // Longer than SETTLED_STEP: its first-order fluxes may miss; evaluate again.
        let unsettled = scale * scale * g2 > settled * settled;
        let scale = if cut {
            max_step / Sqrt::square_root(g2)
        } else {
            scale
        };
        let (dd, dq) = (-scale * gd, -scale * gq);
        (
            (
                id + dd,
                iq + dq,
                f[0] + f[2] * dd + f[3] * dq,
                f[1] + f[4] * dd + f[5] * dq,
            ),
            unsettled,
        )
    }

    /// Newton steps on `(T(id, iq) − t, |ψ|² − λ²)` from `(id, iq)` ([`Self::step_on_limit`]),
    /// one flux-grid evaluation each, until one is shorter than [`SETTLED_STEP`] (at most
    /// [`FLUX_NEWTON_STEPS`]). Returns `(ψd, ψq)` at the final point (the last evaluation
    /// moved to first order by the last step) and whether it is unsettled.
    fn onto_flux_limit(&self, id: &mut f32, iq: &mut f32, t: f32, lambda: f32) -> (f32, f32, bool) {
        let mut last = (0.0, 0.0, true);
        for _ in 0..FLUX_NEWTON_STEPS {
            let f = self.flux(*id, *iq);
            // Unsettled until a short step was taken (a break before any step leaves the start).
            last = (f[0], f[1], last.2);
            match self.step_on_limit(&f, id, iq, t, lambda) {
                Some(step) => last = step,
                None => break,
            }
            if !last.2 {
                break;
            }
        }
        last
    }

    /// One Newton step on `(T(id, iq) − t, |ψ|² − λ²)` from `(id, iq)` with its flux state
    /// `f`, at most [`MAX_STEP`] of `Imax` long (the table's point is close; a long step means
    /// a near-singular Jacobian, near the envelope), kept inside `−Imax ≤ id ≤ 0 ≤ iq`:
    /// `Some((ψd, ψq, unsettled))` at the new point (the fluxes to first order; unsettled: the
    /// step was longer than [`SETTLED_STEP`]), `None` (no move) where the Jacobian is
    /// singular or the step NaN.
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // a NaN determinant must take the stopping branch
    #[inline(always)]
    fn step_on_limit(
        &self,
        f: &[f32; 6],
        id: &mut f32,
        iq: &mut f32,
        t: f32,
        lambda: f32,
    ) -> Option<(f32, f32, bool)> {
        let k = self.h.limits.torque_const;
        let (i_max, max_step) = (self.h.limits.i_max, MAX_STEP * self.h.limits.i_max);
        let r1 = k * (f[0] * *iq - f[1] * *id) - t;
        let r2 = f[0] * f[0] + f[1] * f[1] - lambda * lambda;
        let t_d = k * (f[2] * *iq - f[4] * *id - f[1]);
        let t_q = k * (f[3] * *iq + f[0] - f[5] * *id);
        let p_d = 2.0 * (f[0] * f[2] + f[1] * f[4]);
        let p_q = 2.0 * (f[0] * f[3] + f[1] * f[5]);
        let det = t_d * p_q - t_q * p_d;
        if !(det.abs() > 1e-12) {
            return None;
        }
        let did = -(r1 * p_q - r2 * t_q) / det;
        let diq = -(t_d * r2 - p_d * r1) / det;
        // A long step (near the corner of the limits the table's point may be 10 % of Imax
        // off) is shortened to MAX_STEP·Imax along its direction: damped Newton.
        let (ad, aq) = (did.abs(), diq.abs());
        // max without the fmaxf call (a NaN of one gives the other, as fmaxf).
        let long = if ad > aq { ad } else { aq };
        if !(long <= max_step) && !(long > max_step) {
            return None; // NaN
        }
        // Settled: a last step this short leaves the first-order fluxes exact enough.
        let unsettled = long > SETTLED_STEP * i_max;
        let shrink = if long > max_step {
            max_step / long
        } else {
            1.0
        };
        let (did, diq) = (did * shrink, diq * shrink);
        let id_next = *id + did;
        let id_next = if id_next >= 0.0 {
            0.0
        } else if id_next > -i_max {
            id_next
        } else {
            -i_max
        };
        let iq_next = if *iq + diq > 0.0 { *iq + diq } else { 0.0 };
        let (dd, dq) = (id_next - *id, iq_next - *iq);
        (*id, *iq) = (id_next, iq_next);
        Some((
            f[0] + f[2] * dd + f[3] * dq,
            f[1] + f[4] * dd + f[5] * dq,
            unsettled,
        ))
    }
}

/// Sanitised inputs `(torque, |speed|, vdc, flags)`: NaN/∞ torque → 0; NaN/∞ speed →
/// `rpm_max` with zero torque; Vdc NaN/∞/≤ 0 → 0 V; each flagged, and speeds beyond the
/// table flagged.
fn sanitise(torque_nm: f32, speed_rpm: f32, vdc: f32, rpm_max: f32) -> (f32, f32, f32, Flags) {
    let mut flags = Flags::empty();
    let mut torque = if torque_nm.is_finite() {
        torque_nm
    } else {
        flags |= Flags::TORQUE_INVALID;
        0.0
    };
    let speed = if speed_rpm.is_finite() {
        speed_rpm.abs()
    } else {
        flags |= Flags::SPEED_INVALID | Flags::TORQUE_INVALID;
        torque = 0.0;
        rpm_max
    };
    let vdc = if positive_finite(vdc) {
        vdc
    } else {
        flags |= Flags::VDC_INVALID;
        0.0
    };
    if speed > rpm_max {
        flags |= Flags::SPEED_BEYOND_TABLE;
    }
    (torque, speed, vdc, flags)
}

/// Equivalent speeds sampled inside each cell of the flux-limit table when `tbind_nm` is
/// filled ([`FluxHalf::fill_bind_torques`]).
const BIND_SAMPLES: usize = 8;

impl FluxHalf<'_> {
    /// Fill `tbind_nm` (`out`, `n_eq` values): at each node the onset of the flux limit
    /// ([`Self::bind_onset`]), then, cell by cell, both nodes raised by what the linear
    /// interpolation between them falls short of the onset at [`BIND_SAMPLES`] equivalent
    /// speeds inside the cell. Raising a node only raises its other cell's interpolation, so
    /// one pass leaves `tbind_nm` at or above the onset everywhere sampled: a request the
    /// test sends to the flux-limit path is beyond the limit at the table's Vdc (and, at a
    /// lower Vdc, whose lower speed moves the interior point out, the more so); one below it
    /// near the onset takes the interior path and its voltage check.
    pub(crate) fn fill_bind_torques(&self, out: &mut [f32]) {
        let n = self.h.layout.n_eq;
        let node_eq = |k: usize| self.h.eq_speed_max * k as f32 / (n - 1) as f32;
        let tenv = |k: usize| self.tenv_nm.values().get(k).copied().unwrap_or(0.0);
        for (k, b) in out.iter_mut().enumerate() {
            *b = self.bind_onset(node_eq(k), tenv(k));
        }
        for k in 0..n.saturating_sub(1).min(out.len().saturating_sub(1)) {
            let mut short = 0.0f32;
            for s in 1..BIND_SAMPLES {
                let f = s as f32 / BIND_SAMPLES as f32;
                let onset = self.bind_onset(
                    lerp(node_eq(k), node_eq(k + 1), f),
                    lerp(tenv(k), tenv(k + 1), f),
                );
                short = short.max(onset - lerp(out[k], out[k + 1], f));
            }
            out[k] += short;
            out[k + 1] += short;
        }
    }

    /// The onset of the flux limit at equivalent speed `eq` (rpm) for torques up to `tenv`:
    /// the smallest torque at which the lookup's interior point (at speed `min(eq,
    /// rpm_max)`, the table's Vdc, through this table's own interior rows and flux grid) is
    /// beyond the flux limit, from above (the first torque found beyond it); `tenv` where no
    /// such torque is. Scanned in `4·(n_torque − 1)` steps, then bisected.
    fn bind_onset(&self, eq: f32, tenv: f32) -> f32 {
        let h = &self.h;
        let speed = if eq < h.limits.rpm_max {
            eq
        } else {
            h.limits.rpm_max
        };
        let omega = eq * h.limits.rad_s_per_rpm;
        let vmax = self.vmax_v(h.limits.vdc, self.eq_cell(eq));
        let beyond = |t: f32| {
            let (_, _, f) = self.interior_point(t, speed);
            omega * omega * (f[0] * f[0] + f[1] * f[1]) > vmax * vmax
        };
        if beyond(0.0) {
            return 0.0;
        }
        let n = 4 * (h.layout.n_torque - 1);
        let mut lo = 0.0;
        for j in 1..=n {
            let hi = tenv * j as f32 / n as f32;
            if beyond(hi) {
                // The end beyond the limit, as near the onset as resolved.
                return crate::numeric::bisect_to_edge(beyond, (hi, lo), 32);
            }
            lo = hi;
        }
        tenv
    }
}
