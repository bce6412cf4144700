//! Filling the flux-map per-tick table ([`crate::table::fluxmap::FluxTable`]) offline (f64
//! solver, f32 output): the interior and flux-limit tables, the flux grid and its measured
//! margin against the map, the bind torques.
use crate::table::TickLimits;
use crate::table::fluxmap::{
    FluxTable, FluxTableHeader, FluxTableLayout, MAX_FLUX_MARGIN, N_ARRAYS,
};

/// The smallest DC-link voltage, as a fraction of the table's, that a default flux-map table
/// serves: its flux-limit table reaches the equivalent speed `rpm_max / MIN_VDC_FRACTION`.
pub const MIN_VDC_FRACTION: f64 = 0.55;

/// Fill a flux-map table for `motor` at its Vdc into caller buffers `out` (lengths
/// [`FluxTableLayout::lengths`]), the flux-limit table up to the equivalent speed
/// `eq_speed_max` (rpm; `rpm_max/0.5` serves DC-link voltages down to half the table's).
pub fn fill(
    motor: &crate::fluxmap::motor::FluxMapMotor<'_>,
    layout: FluxTableLayout,
    eq_speed_max: f64,
    out: [&mut [f32]; N_ARRAYS],
) -> Result<FluxTableHeader, crate::SolveError> {
    use crate::fluxmap::solver::{interior_optimum, max_torque, max_torque_at, optimal_current};
    let p = *motor.params();
    let [tmax, ids, iqs, tenv, id_fw, iq_fw, psi, tbind, margins] = out;
    // The flux grid first: its margins against the motor's map, per equivalent speed, set the
    // voltage the rest of the table is made for, `(1 − margin)` of the motor's there.
    fill_flux_grid(motor, layout, psi);
    let mut header = FluxTableHeader {
        limits: TickLimits::for_drive(&p.drive, motor.torque_const()),
        eq_speed_max: eq_speed_max as f32,
        flux_margin: 0.0,
        layout,
    };
    let grid_only = [
        &*tmax,
        &*ids,
        &*iqs,
        &*tenv,
        &*id_fw,
        &*iq_fw,
        &*psi,
        &[],
        &[],
    ];
    header.flux_margin = match FluxTable::new(header, grid_only) {
        Ok(table) => fill_margins(motor, &table, margins),
        Err(_) => {
            margins.fill(0.0);
            0.0
        }
    };
    // The DC link the motor is solved at for equivalent speed `eq` (rpm).
    let vdc_at = |eq: f64| p.drive.vdc * (1.0 - margin_at(margins, eq / eq_speed_max));
    let n_t = layout.n_torque;
    let tau = |j: usize| j as f64 / (n_t - 1) as f64;
    for i in 0..layout.n_speed {
        let speed = (p.drive.rpm_max * i as f64 / (layout.n_speed - 1) as f64).min(p.drive.rpm_max);
        let env = max_torque(motor, speed, vdc_at(speed))?;
        tmax[i] = env.torque_nm as f32;
        for j in 0..n_t {
            // The optimum with the current limit only, the inverter's switching loss at the
            // table's DC link.
            let t = tau(j) * env.torque_nm;
            let (id, iq) = match interior_optimum(motor, t, speed, p.drive.vdc) {
                Some(point) => point,
                None => {
                    let op = optimal_current(motor, t, speed, 1e12)?;
                    (op.id_a, op.iq_a)
                }
            };
            ids[i * n_t + j] = id as f32;
            iqs[i * n_t + j] = iq as f32;
        }
    }
    for k in 0..layout.n_eq {
        let speed = eq_speed_max * k as f64 / (layout.n_eq - 1) as f64;
        let vmax = motor.vmax(p.drive.vdc * (1.0 - f64::from(margins[k])));
        let env = max_torque_at(motor, motor.omega(speed), vmax);
        let t_env = env.map_or(0.0, |e| e.torque_nm);
        tenv[k] = t_env as f32;
        let lambda = vmax / motor.omega(speed).max(1e-9);
        for j in 0..n_t {
            let t = tau(j) * t_env;
            let crossing = flux_limit_crossing(motor, t, lambda);
            let id = crossing.or_else(|| env.map(|e| e.id)).unwrap_or(0.0);
            let iq = crate::fluxmap::solver::iq_on_torque_curve(motor, t, id)
                .or_else(|| env.map(|e| e.iq))
                .unwrap_or(0.0);
            id_fw[k * n_t + j] = id as f32;
            iq_fw[k * n_t + j] = iq as f32;
        }
    }
    let filled = [
        &*tmax,
        &*ids,
        &*iqs,
        &*tenv,
        &*id_fw,
        &*iq_fw,
        &*psi,
        &[],
        &*margins,
    ];
    if let Ok(table) = FluxTable::new(header, filled) {
        table.fill_bind_torques(tbind);
    }
    Ok(header)
}

/// The flux grid `psi` (ψd plane, then ψq) of the motor on the table's nodes.
fn fill_flux_grid(
    motor: &crate::fluxmap::motor::FluxMapMotor<'_>,
    layout: FluxTableLayout,
    psi: &mut [f32],
) {
    let i_max = motor.params().drive.i_max;
    let plane = layout.n_fd * layout.n_fq;
    for j in 0..layout.n_fq {
        for i in 0..layout.n_fd {
            let id = -i_max + i_max * i as f64 / (layout.n_fd - 1) as f64;
            let iq = i_max * j as f64 / (layout.n_fq - 1) as f64;
            let (d, q) = motor.flux_wb(id, iq);
            psi[j * layout.n_fd + i] = d as f32;
            psi[plane + j * layout.n_fd + i] = q as f32;
        }
    }
}

/// `margins[k]` at the fraction `u ∈ [0, 1]` of the equivalent-speed axis, linearly.
fn margin_at(margins: &[f32], u: f64) -> f64 {
    let pos = u.clamp(0.0, 1.0) * (margins.len() - 1) as f64;
    let k = (pos as usize).min(margins.len().saturating_sub(2));
    let f = pos - k as f64;
    let m = |k: usize| f64::from(margins.get(k).copied().unwrap_or(0.0));
    m(k) + (m(k + 1) - m(k)) * f
}

/// The points of the current disc (`iq ≥ 0`) on a grid four times finer than the table's
/// flux grid, each as `(|ψ_table|, |ψ_motor|/|ψ_table| − 1)`.
fn for_fine_points(
    motor: &crate::fluxmap::motor::FluxMapMotor<'_>,
    table: &FluxTable<'_>,
    mut visit: impl FnMut(f64, f64),
) {
    let l = table.header().layout;
    let i_max = f64::from(table.header().limits.i_max);
    let (nd, nq) = (4 * (l.n_fd - 1), 4 * (l.n_fq - 1));
    for j in 0..=nq {
        for i in 0..=nd {
            let (id, iq) = (
                -i_max + i_max * i as f64 / nd as f64,
                i_max * j as f64 / nq as f64,
            );
            if id * id + iq * iq > i_max * i_max {
                continue;
            }
            let (md, mq) = motor.flux_wb(id, iq);
            let (td, tq) = table.flux_wb(id as f32, iq as f32);
            let (m, t) = (
                num_traits::Float::hypot(md, mq),
                num_traits::Float::hypot(f64::from(td), f64::from(tq)),
            );
            if t > 1e-9 {
                visit(t, m / t - 1.0);
            }
        }
    }
}

/// Fill `margins` (`n_eq` values, [`FluxTableHeader::flux_margin`] per equivalent speed) and
/// return their largest. At node `k`, of flux limit `λ_k = Vmax/ω(eq_k)`, the margin is
/// `1.1·max(|ψ_motor|/|ψ_table| − 1, 0)` (a tenth added for the points between samples) over
/// the points of [`for_fine_points`] whose table flux can be on a flux limit the lookup
/// interpolates from node `k`: `|ψ_table| ∈ [(1 − m)·λ_{k+1}, λ_{k−1}]`, `m` the disc's
/// worst. A lookup between nodes `k` and `k + 1` keeps to the smaller of their margins or
/// more, and both bands hold every point on its flux limit, so a point on the table's flux
/// limit is within the motor's wherever the margin was measured; a feature of the map far
/// from a speed's flux limit costs that speed nothing.
fn fill_margins(
    motor: &crate::fluxmap::motor::FluxMapMotor<'_>,
    table: &FluxTable<'_>,
    margins: &mut [f32],
) -> f32 {
    let h = table.header();
    let vmax = motor.vmax(f64::from(h.limits.vdc));
    let n = margins.len();
    let lambda = |k: usize| {
        let eq = f64::from(h.eq_speed_max) * k as f64 / (n - 1) as f64;
        let omega = eq * f64::from(h.limits.rad_s_per_rpm);
        if omega > 0.0 {
            vmax / omega
        } else {
            f64::INFINITY
        }
    };
    let lambda_min = lambda(n - 1);
    let mut worst = 0.0f64;
    for_fine_points(motor, table, |t, e| {
        if t >= lambda_min {
            worst = worst.max(e);
        }
    });
    let shrink = 1.0 - (1.1 * worst).clamp(0.0, f64::from(MAX_FLUX_MARGIN));
    let band = |k: usize| {
        let lo = shrink * lambda((k + 1).min(n - 1)) * (1.0 - 1e-3);
        let hi = if k == 0 {
            f64::INFINITY
        } else {
            lambda(k - 1) * (1.0 + 1e-3)
        };
        (lo, hi)
    };
    margins.fill(0.0);
    for_fine_points(motor, table, |t, e| {
        for (k, m) in margins.iter_mut().enumerate() {
            let (lo, hi) = band(k);
            if (lo..=hi).contains(&t) {
                *m = m.max((1.1 * e) as f32);
            }
        }
    });
    let mut most = 0.0f32;
    for m in margins.iter_mut() {
        *m = m.clamp(0.0, MAX_FLUX_MARGIN);
        most = most.max(*m);
    }
    most
}

/// The largest `id ≤ 0` where the torque curve of `t` crosses the flux limit `|ψ| = λ`
/// inside the current circle (the flux-limited point of least field weakening), 0 where the
/// limit does not bind at `id = 0`, `None` where no point of the curve meets both limits.
fn flux_limit_crossing(
    motor: &crate::fluxmap::motor::FluxMapMotor<'_>,
    t: f64,
    lambda: f64,
) -> Option<f64> {
    use crate::fluxmap::solver::iq_on_torque_curve;
    let i_max = motor.params().drive.i_max;
    let excess = |id: f64| {
        let iq = iq_on_torque_curve(motor, t, id)?;
        let (d, q) = motor.flux_wb(id, iq);
        Some(d * d + q * q - lambda * lambda)
    };
    if excess(0.0).is_some_and(|g| g <= 0.0) {
        // The flux limit does not bind even at id = 0: the crossing has moved to the edge.
        return Some(0.0);
    }
    let n = 96;
    let mut prev = 0.0;
    for k in 1..=n {
        let id = -i_max * k as f64 / n as f64;
        match excess(id) {
            Some(g) if g <= 0.0 => {
                let ok = |x: f64| excess(x).is_some_and(|g| g <= 0.0);
                return Some(crate::numeric::bisect_to_edge(ok, (id, prev), 60));
            }
            // Outside the circle (small |id| at high torque) or above the flux limit.
            _ => prev = id,
        }
    }
    None
}
