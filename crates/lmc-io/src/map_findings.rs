//! What a flux map a user brings looks like, printed by `tablegen` before the table: its
//! noise level, what making it monotone changed ([`crate::monotone`]), how its torque column
//! agrees with the torque its fluxes imply, and how its two halves (iq < 0 and iq > 0) differ
//! where both were measured.
//!
//! - **Noise** (per flux): from the k-th differences along each axis on the grid (k = 2, 3,
//!   4), robustly — `σ ≈ 1.4826·MAD(Δᵏψ)/√C(2k, k)`, since white noise of σ gives k-th
//!   differences of variance `C(2k, k)·σ²` (uniform steps) — the least of the three. Smooth
//!   curvature adds to each, so on a coarse, curved map it is an upper bound.
//! - **Smoothing**: where [`crate::smooth`] found measurement noise and smoothed it, the
//!   noise it found and the largest change (the noise estimate above is then the smoothed
//!   map's).
//! - **Torque column**: `100·(T_ψ − T)/T` with `T_ψ = 3/2·(poles/2)·(ψd·iq − ψq·id)`, over
//!   the nodes where `|T|` is at least 5 % of its largest value (positive: the fluxes give
//!   more torque than the column).
//! - **Reciprocity**: a map from a co-energy is conservative, `∂ψd/∂iq = ∂ψq/∂id`. By
//!   central differences at the inner nodes, the largest `|∂ψd/∂iq − ∂ψq/∂id|`, where, and
//!   its share of the median `∂ψq/∂iq`; beyond noise ([`Reciprocity::beyond_noise`]) it is
//!   a warning. Nothing in lmc needs the map conservative (the torque comes from the fluxes);
//!   the simulator's energy balance is then off by what the map itself does not conserve.
//! - **Hull coverage**: for a map with an `extrapolated` column (a resampled cloud of
//!   measured points), the share of the nodes in the control's half disc that were extended
//!   from the measured hull rather than measured.
//! - **Halves**: where the map holds both `iq` and `−iq`, the largest `|ψd(id, iq) −
//!   ψd(id, −iq)|` and `|ψq(id, iq) + ψq(id, −iq)|` — zero for a mirrored map. The exact
//!   solver solves a negative torque on the measured `iq < 0` half, and the per-tick table of
//!   such a map has that half too ([`lmc_core::table::fluxmap::FluxTable::with_lower_half`]).
use std::fmt;

use crate::fluxmap_file::OwnedFluxMap;
use crate::monotone::Regularization;

/// Robust standard deviation: 1.4826 × the median absolute deviation.
fn robust_sigma(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let m = median(&mut v);
    let mut dev: Vec<f64> = v.iter().map(|x| (x - m).abs()).collect();
    1.4826 * median(&mut dev)
}

/// The `k`-th differences of `psi` along both grid axes, each divided by `√C(2k, k)`: for
/// white noise of σ every one has standard deviation σ.
fn differences(m: &OwnedFluxMap, psi: &[f64], k: usize) -> Vec<f64> {
    let (n_id, n_iq) = (m.id_a.len(), m.iq_a.len());
    // Binomial weights (−1)^(k−r)·C(k, r) and the normalisation √C(2k, k).
    let binom = |n: usize, r: usize| (0..r).fold(1.0, |c, t| c * (n - t) as f64 / (t + 1) as f64);
    let w: Vec<f64> = (0..=k)
        .map(|r| {
            if (k - r).is_multiple_of(2) {
                binom(k, r)
            } else {
                -binom(k, r)
            }
        })
        .collect();
    let norm = binom(2 * k, k).sqrt();
    let mut out = Vec::new();
    let mut line = |values: Vec<f64>| {
        for win in values.windows(k + 1) {
            out.push(win.iter().zip(&w).map(|(v, c)| v * c).sum::<f64>() / norm);
        }
    };
    for j in 0..n_iq {
        line((0..n_id).map(|i| psi[j * n_id + i]).collect());
    }
    for i in 0..n_id {
        line((0..n_iq).map(|j| psi[j * n_id + i]).collect());
    }
    out
}

/// The noise estimate of `psi` (Wb): the least of the robust σ of its 2nd, 3rd and 4th
/// differences (smooth curvature inflates the low orders, noise shows in all).
fn noise(m: &OwnedFluxMap, psi: &[f64]) -> f64 {
    (2..=4)
        .map(|k| differences(m, psi, k))
        .filter(|d| d.len() >= 8)
        .map(robust_sigma)
        .fold(f64::INFINITY, f64::min)
        .min(f64::MAX)
}

/// The noise `flux` (`"psi_d"`, `"psi_q"`, values `psi`) was read with: the smoothing's
/// where it was smoothed, else [`noise`].
fn read_noise(m: &OwnedFluxMap, psi: &[f64], flux: &str) -> f64 {
    m.smoothed
        .iter()
        .find(|s| s.flux == flux)
        .map_or_else(|| noise(m, psi), |s| s.noise_wb)
}

/// The torque column against the fluxes' torque: `(median, p95 of |·|, max |·|, nodes)` (%).
fn torque_agreement(m: &OwnedFluxMap, poles: u32) -> Option<(f64, f64, f64, usize)> {
    let t = m.torque_nm.as_ref()?;
    let k = lmc_core::conventions::torque_const(poles);
    let peak = t.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let n_id = m.id_a.len();
    let mut rel: Vec<f64> = (0..t.len())
        .filter(|&n| t[n].abs() >= 0.05 * peak && t[n] != 0.0)
        .map(|n| {
            let (id, iq) = (m.id_a[n % n_id], m.iq_a[n / n_id]);
            let implied = k * (m.psi_d_wb[n] * iq - m.psi_q_wb[n] * id);
            100.0 * (implied - t[n]) / t[n]
        })
        .collect();
    if rel.is_empty() {
        return None;
    }
    rel.sort_by(f64::total_cmp);
    let median = rel[rel.len() / 2];
    let mut abs: Vec<f64> = rel.iter().map(|r| r.abs()).collect();
    abs.sort_by(f64::total_cmp);
    let p95 = abs[((abs.len() - 1) as f64 * 0.95).round() as usize];
    Some((median, p95, abs[abs.len() - 1], rel.len()))
}

/// The largest differences between the halves where both were measured: `(ψd even part
/// broken, ψq odd part broken)` (Wb); `None` for a map without both halves.
fn half_asymmetry(m: &OwnedFluxMap) -> Option<(f64, f64)> {
    if m.mirrored {
        return None;
    }
    let n_id = m.id_a.len();
    let mut worst = None::<(f64, f64)>;
    for (j, &iq) in m.iq_a.iter().enumerate().filter(|(_, q)| **q > 0.0) {
        let Some(jn) = m.iq_a.iter().position(|&q| q == -iq) else {
            continue;
        };
        for i in 0..n_id {
            let (p, n) = (j * n_id + i, jn * n_id + i);
            let d = (m.psi_d_wb[p] - m.psi_d_wb[n]).abs();
            let q = (m.psi_q_wb[p] + m.psi_q_wb[n]).abs();
            let w = worst.get_or_insert((0.0, 0.0));
            *w = (w.0.max(d), w.1.max(q));
        }
    }
    worst
}

/// How far a map is from conservative (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reciprocity {
    /// The largest `|∂ψd/∂iq − ∂ψq/∂id|` (H).
    pub worst_h: f64,
    /// Where: `(id_a, iq_a)`.
    pub at: (f64, f64),
    /// `worst_h` as a share of the median `|∂ψq/∂iq|`.
    pub share: f64,
    /// Whether it is beyond [`RECIPROCITY_NOISE_SIGMAS`] times what the map's noise gives there
    /// and beyond [`RECIPROCITY_SHARE`] of the median `|∂ψq/∂iq|` (the central differences'
    /// own error on a coarse curved map).
    pub beyond_noise: bool,
}

/// Standard deviations of the noise a difference of cross-derivatives may reach.
pub const RECIPROCITY_NOISE_SIGMAS: f64 = 5.0;
/// The share of the median `|∂ψq/∂iq|` below which a difference counts as reciprocal.
pub const RECIPROCITY_SHARE: f64 = 0.05;

impl fmt::Display for Reciprocity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (what, tail) = if self.beyond_noise {
            (
                "not conservative beyond its noise",
                ": read as it is (the torque comes from the fluxes), but a simulation's energy balance is off by what the map does not conserve",
            )
        } else {
            ("conservative within its noise", "")
        };
        write!(
            f,
            "{what}: dpsi_d/diq - dpsi_q/did up to {:.4} mH at (id {}, iq {}), {:.1} % of the median dpsi_q/diq{tail}",
            1e3 * self.worst_h,
            self.at.0,
            self.at.1,
            100.0 * self.share
        )
    }
}

/// `|∂ψd/∂iq − ∂ψq/∂id|` at one inner node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeGap {
    /// Where: `(id_a, iq_a)`.
    pub at: (f64, f64),
    /// The difference (H).
    pub gap_h: f64,
    /// It in standard deviations of what the map's noise gives there.
    pub sigmas: f64,
}

/// [`NodeGap`] at every inner node of `m` by central differences, and each node's
/// `|∂ψq/∂iq|`.
pub fn reciprocity_gaps(m: &OwnedFluxMap) -> (Vec<NodeGap>, Vec<f64>) {
    let (ids, iqs) = (&m.id_a, &m.iq_a);
    let (n_id, n_iq) = (ids.len(), iqs.len());
    let (pd, pq) = (&m.psi_d_wb, &m.psi_q_wb);
    let (sd, sq) = (noise(m, pd), noise(m, pq));
    let at = |i: usize, j: usize| j * n_id + i;
    let (mut gaps, mut lq) = (Vec::new(), Vec::new());
    for j in 1..n_iq.saturating_sub(1) {
        for i in 1..n_id.saturating_sub(1) {
            let (hd, hq) = (ids[i + 1] - ids[i - 1], iqs[j + 1] - iqs[j - 1]);
            let dpd_dq = (pd[at(i, j + 1)] - pd[at(i, j - 1)]) / hq;
            let dpq_dd = (pq[at(i + 1, j)] - pq[at(i - 1, j)]) / hd;
            lq.push(((pq[at(i, j + 1)] - pq[at(i, j - 1)]) / hq).abs());
            let gap = (dpd_dq - dpq_dd).abs();
            // Noise σ on every value: each central difference has σ·√2 / (its span).
            let sigma = (2.0 * (sd / hq).powi(2) + 2.0 * (sq / hd).powi(2)).sqrt();
            let sigmas = if sigma > 0.0 {
                gap / sigma
            } else {
                f64::INFINITY
            };
            gaps.push(NodeGap {
                at: (ids[i], iqs[j]),
                gap_h: gap,
                sigmas,
            });
        }
    }
    (gaps, lq)
}

/// The reciprocity of `m` (`None` for a grid without inner nodes or with a flat ψq).
pub fn reciprocity(m: &OwnedFluxMap) -> Option<Reciprocity> {
    let (gaps, mut lq) = reciprocity_gaps(m);
    if lq.is_empty() {
        return None;
    }
    lq.sort_by(f64::total_cmp);
    let median = lq[lq.len() / 2];
    let worst = gaps
        .iter()
        .copied()
        .max_by(|a, b| a.gap_h.total_cmp(&b.gap_h))?;
    (median > 0.0).then(|| {
        let share = worst.gap_h / median;
        Reciprocity {
            worst_h: worst.gap_h,
            at: worst.at,
            share,
            beyond_noise: worst.sigmas > RECIPROCITY_NOISE_SIGMAS && share > RECIPROCITY_SHARE,
        }
    })
}

/// What a map looks like.
#[derive(Clone, Debug, PartialEq)]
pub struct MapFindings {
    /// Grid nodes `(id, iq)`.
    pub nodes: (usize, usize),
    /// Noise estimate of ψd and ψq (Wb) of the map as read: the cross-validation's where the
    /// flux was smoothed, else the robust one from the grid differences (an upper bound on a
    /// coarse curved map).
    pub noise_wb: (f64, f64),
    /// What smoothing the measurement noise changed ([`crate::smooth`]).
    pub smoothed: Vec<crate::smooth::Smoothing>,
    /// What making the map monotone changed.
    pub regularized: Vec<Regularization>,
    /// Torque column against the fluxes: `(median, p95, max, nodes)` (%).
    pub torque_pct: Option<(f64, f64, f64, usize)>,
    /// The halves' largest differences `(ψd, ψq)` (Wb), where both were measured.
    pub halves_wb: Option<(f64, f64)>,
    /// How far from conservative the map is.
    pub reciprocity: Option<Reciprocity>,
    /// Of the grid nodes in the control's half disc (`id ≤ 0`, `|i| ≤ Imax`): `(share
    /// extrapolated outside the measured hull, nodes)`, for a map with an `extrapolated`
    /// column.
    pub extrapolated: Option<(f64, usize)>,
}

impl MapFindings {
    /// The findings of `m` for a motor of `poles` poles and current limit `i_max` (A).
    pub fn of(m: &OwnedFluxMap, poles: u32, i_max: f64) -> Self {
        MapFindings {
            nodes: (m.id_a.len(), m.iq_a.len()),
            noise_wb: (
                read_noise(m, &m.psi_d_wb, "psi_d"),
                read_noise(m, &m.psi_q_wb, "psi_q"),
            ),
            smoothed: m.smoothed.clone(),
            regularized: m.regularized.clone(),
            torque_pct: torque_agreement(m, poles),
            halves_wb: half_asymmetry(m),
            reciprocity: reciprocity(m),
            extrapolated: coverage(m, i_max),
        }
    }
}

/// `(share extrapolated, nodes)` of the nodes of `m` in the half disc of `i_max`, where `m`
/// says which nodes were extrapolated.
fn coverage(m: &OwnedFluxMap, i_max: f64) -> Option<(f64, usize)> {
    let e = m.extrapolated.as_ref()?;
    let n_id = m.id_a.len();
    let inside: Vec<bool> = (0..e.len())
        .filter(|&k| {
            let (id, iq) = (m.id_a[k % n_id], m.iq_a[k / n_id]);
            id <= 0.0 && id.hypot(iq) <= i_max
        })
        .map(|k| e[k])
        .collect();
    let n = inside.len();
    let out = inside.iter().filter(|&&x| x).count();
    (n > 0).then(|| (out as f64 / n as f64, n))
}

impl fmt::Display for MapFindings {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "flux map {} x {} nodes; noise at most psi_d {:.3} mWb, psi_q {:.3} mWb (robust, from the grid differences; by cross-validation where smoothed); ",
            self.nodes.0,
            self.nodes.1,
            1e3 * self.noise_wb.0,
            1e3 * self.noise_wb.1
        )?;
        for s in &self.smoothed {
            write!(f, "{s}; ")?;
        }
        match self.regularized.len() {
            0 => write!(f, "monotone as read")?,
            _ => {
                let parts: Vec<String> = self.regularized.iter().map(|r| r.to_string()).collect();
                write!(f, "{}", parts.join("; "))?
            }
        }
        match self.torque_pct {
            Some((med, p95, max, n)) => write!(
                f,
                "; torque column: the fluxes give {med:+.2} % (median; |.| p95 {p95:.2} %, max {max:.2} %) over {n} nodes"
            )?,
            None => write!(f, "; no torque column")?,
        }
        match self.halves_wb {
            Some((d, q)) => write!(
                f,
                "; measured halves differ by up to {:.3} mWb (psi_d even part) and {:.3} mWb (psi_q odd part): the exact solver and the per-tick table use each half as measured",
                1e3 * d,
                1e3 * q
            ),
            None => write!(f, "; one half measured (mirrored)"),
        }?;
        if let Some(r) = &self.reciprocity {
            write!(f, "; {r}")?;
        }
        match self.extrapolated {
            Some((share, n)) => write!(
                f,
                "; hull coverage: {:.1} % of the {n} nodes in the current half disc measured, {:.1} % extended from the measured hull",
                100.0 * (1.0 - share),
                100.0 * share
            ),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// White noise of a known σ on a plane: the estimate finds σ within 10 %.
    #[test]
    fn the_noise_estimate_finds_white_noise_on_a_plane() {
        let ax: Vec<f64> = (-20..=20).map(|k| 5.0 * f64::from(k)).collect();
        let n = ax.len();
        let mut gauss = lmc_testkit::noise::gauss(7);
        let sigma = 2e-4;
        let mut psi_d = Vec::new();
        let mut psi_q = Vec::new();
        for &q in &ax {
            for &d in &ax {
                psi_d.push(0.04 + 2.5e-4 * d + sigma * gauss());
                psi_q.push(6e-4 * q);
            }
        }
        let m = OwnedFluxMap {
            id_a: ax.clone(),
            iq_a: ax.clone(),
            psi_d_wb: psi_d,
            psi_q_wb: psi_q,
            torque_nm: None,
            losses_w: Default::default(),
            mirrored: false,
            regularized: Vec::new(),
            smoothed: Vec::new(),
            extrapolated: None,
        };
        let f = MapFindings::of(&m, 8, 100.0);
        assert!((f.noise_wb.0 / sigma - 1.0).abs() < 0.1, "{:?}", f.noise_wb);
        assert!(f.noise_wb.1 < 1e-9);
        assert_eq!(f.halves_wb, Some((f.halves_wb.unwrap().0, 0.0)));
        assert!(f.halves_wb.unwrap().0 > sigma && n > 0);
    }
}
