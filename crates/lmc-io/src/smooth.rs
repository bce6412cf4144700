//! Measurement noise in a flux map is smoothed before anything is computed from it: the
//! per-tick table's flux grid cannot follow noise between a map's nodes (on a seeded family
//! with 0.5 % of ψm of noise its torque on the map itself was up to 4.6 % off), and the
//! noise of ψq times a large `|id|` is a large share of a small torque deep in field
//! weakening.
//!
//! **The smoother** (Whittaker 1923; Eilers, "A perfect smoother", Anal. Chem. 2003), on the
//! grid, for ψd and ψq apart: the values `z` closest to the measured `y` with rough second
//! differences penalised along both axes,
//!
//! ```text
//! min ‖z − y‖² + λ·(‖D_id z‖² + ‖D_iq z‖²)
//! ```
//!
//! `D` the second divided differences of each axis scaled by its mean step squared (`1, −2,
//! 1` on an even axis; a linear trend costs nothing on an uneven one too). With `DᵀD = U E
//! Uᵀ` per axis the solution is `Z = U_q [(U_qᵀ Y U_d) ⊘ (1 + λ·(e_q,j + e_d,i))] U_dᵀ`
//! (`Y` the grid, iq rows by id columns). λ minimises the generalised cross-validation
//! score `N·RSS/(N − tr H)²` (Craven & Wahba 1979) over [`LAMBDAS`] values from 1e-4 to
//! 1e6; `σ̂ = √(RSS/(N − tr H))` is then the noise it found.
//!
//! **Only noise**: a map is smoothed only where the score finds noise — every axis of at
//! least [`MIN_NODES`] nodes, the chosen λ above the least one tried, `σ̂` at least
//! [`NOISE_FLOOR`] of the map's largest |ψ|. A smooth map (an FEA map, an analytic one) is
//! left bit for bit. A real local feature (a ridge a few nodes wide) is kept in part: the
//! score weighs it against the noise. What was changed is reported ([`Smoothing`]).
use std::fmt;

use nalgebra::{DMatrix, SymmetricEigen};

/// Fewest nodes an axis needs for the noise to be told from the map's own shape.
pub const MIN_NODES: usize = 8;
/// The least noise (share of the map's largest |ψ|) worth smoothing.
pub const NOISE_FLOOR: f64 = 2e-4;
/// λ values tried on each axis, evenly in log from 1e-4 to 1e6.
pub const LAMBDAS: usize = 31;

/// What smoothing one flux changed.
#[derive(Clone, Debug, PartialEq)]
pub struct Smoothing {
    /// `"psi_d"` or `"psi_q"`.
    pub flux: &'static str,
    /// The noise the cross-validation found, `σ̂` (Wb).
    pub noise_wb: f64,
    /// The chosen `(λ_d, λ_q)`: along id, along iq.
    pub lambda: (f64, f64),
    /// Effective degrees of freedom of the smoothed map, `tr H`, of `nodes`.
    pub dof: f64,
    /// Nodes of the grid.
    pub nodes: usize,
    /// The largest change of a value (Wb).
    pub max_change_wb: f64,
    /// Where it was: `(id_a, iq_a)`.
    pub at: (f64, f64),
}

impl fmt::Display for Smoothing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} has measurement noise of about {:.3} mWb (generalised cross-validation): smoothed (Whittaker, second differences, lambda {:.2e} along id, {:.2e} along iq, {:.0} effective nodes of {}); the largest change is {:.3} mWb, at (id {}, iq {})",
            self.flux,
            1e3 * self.noise_wb,
            self.lambda.0,
            self.lambda.1,
            self.dof,
            self.nodes,
            1e3 * self.max_change_wb,
            self.at.0,
            self.at.1
        )
    }
}

/// `DᵀD` of the second divided differences along `x`, scaled by the mean step squared.
fn penalty(x: &[f64]) -> DMatrix<f64> {
    let n = x.len();
    let mean_step = (x[n - 1] - x[0]) / (n - 1) as f64;
    let mut d = DMatrix::<f64>::zeros(n.saturating_sub(2), n);
    for k in 1..n - 1 {
        let (h1, h2) = (x[k] - x[k - 1], x[k + 1] - x[k]);
        let s = 2.0 * mean_step * mean_step;
        d[(k - 1, k - 1)] = s / (h1 * (h1 + h2));
        d[(k - 1, k)] = -s / (h1 * h2);
        d[(k - 1, k + 1)] = s / (h2 * (h1 + h2));
    }
    d.transpose() * d
}

/// The chosen `(λ_d, λ_q)` (indices into [`lambda_at`]), its residual sum of squares and
/// `tr H`, from the transformed grid `yt` and the eigenvalues `e_q` (rows), `e_d` (columns).
fn cross_validate(yt: &DMatrix<f64>, e_q: &[f64], e_d: &[f64]) -> ((usize, usize), f64, f64) {
    let n = yt.len() as f64;
    let mut best = ((0, 0), f64::INFINITY, 0.0, 0.0);
    for kd in 0..LAMBDAS {
        for kq in 0..LAMBDAS {
            let (ld, lq) = (lambda_at(kd), lambda_at(kq));
            let (mut rss, mut tr) = (0.0, 0.0);
            for (j, eq) in e_q.iter().enumerate() {
                for (i, ed) in e_d.iter().enumerate() {
                    let g = 1.0 / (1.0 + lq * eq + ld * ed);
                    rss += (yt[(j, i)] * (1.0 - g)).powi(2);
                    tr += g;
                }
            }
            if n - tr < 0.5 {
                continue;
            }
            let score = n * rss / (n - tr).powi(2);
            if score < best.1 {
                best = ((kd, kq), score, rss, tr);
            }
        }
    }
    (best.0, best.2, best.3)
}

/// The `k`-th λ tried.
fn lambda_at(k: usize) -> f64 {
    10f64.powf(-4.0 + 10.0 * k as f64 / (LAMBDAS - 1) as f64)
}

/// `values` (iq-major on axes `id`, `iq`) smoothed and what changed, or `None` where the
/// cross-validation finds no noise worth it (see the module docs).
pub(crate) fn smooth(
    values: &[f64],
    (id, iq): (&[f64], &[f64]),
    psi_max: f64,
    flux: &'static str,
) -> Option<(Vec<f64>, Smoothing)> {
    let (n_id, n_iq) = (id.len(), iq.len());
    if n_id < MIN_NODES || n_iq < MIN_NODES || values.len() != n_id * n_iq {
        return None;
    }
    let ed = SymmetricEigen::new(penalty(id));
    let eq = SymmetricEigen::new(penalty(iq));
    let y = DMatrix::from_row_slice(n_iq, n_id, values);
    let yt = eq.eigenvectors.transpose() * &y * &ed.eigenvectors;
    let (e_q, e_d): (Vec<f64>, Vec<f64>) = (
        eq.eigenvalues.iter().map(|e| e.max(0.0)).collect(),
        ed.eigenvalues.iter().map(|e| e.max(0.0)).collect(),
    );
    let ((kd, kq), rss, tr) = cross_validate(&yt, &e_q, &e_d);
    let nodes = values.len();
    let noise = (rss / (nodes as f64 - tr)).sqrt();
    let noise_found = noise >= NOISE_FLOOR * psi_max; // false for NaN
    if (kd, kq) == (0, 0) || !noise_found {
        return None;
    }
    let (ld, lq) = (lambda_at(kd), lambda_at(kq));
    let zt = DMatrix::from_fn(n_iq, n_id, |j, i| {
        yt[(j, i)] / (1.0 + lq * e_q[j] + ld * e_d[i])
    });
    let z = &eq.eigenvectors * zt * ed.eigenvectors.transpose();
    let smoothed: Vec<f64> = (0..nodes).map(|n| z[(n / n_id, n % n_id)]).collect();
    let (worst, change) = smoothed
        .iter()
        .zip(values)
        .map(|(a, b)| (a - b).abs())
        .enumerate()
        .fold((0, 0.0), |w, (n, c)| if c > w.1 { (n, c) } else { w });
    let report = Smoothing {
        flux,
        noise_wb: noise,
        lambda: (ld, lq),
        dof: tr,
        nodes,
        max_change_wb: change,
        at: (id[worst % n_id], iq[worst / n_id]),
    };
    Some((smoothed, report))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A saturating surface on an uneven 25 × 41 grid (iq-major), plus `noise(k)` at node k.
    fn surface(noise: impl Fn(usize) -> f64) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let id: Vec<f64> = (0..25)
            .map(|k| -300.0 * (1.0 - (k as f64 / 24.0).powf(1.2)))
            .collect();
        let iq: Vec<f64> = (0..41).map(|k| -300.0 + 15.0 * k as f64).collect();
        let truth: Vec<f64> = iq
            .iter()
            .flat_map(|&q| {
                id.iter()
                    .map(move |&d| 0.07 + 3e-4 * d - 1e-7 * d * d - 2e-7 * q * q)
            })
            .collect();
        let noisy = truth
            .iter()
            .enumerate()
            .map(|(k, v)| v + noise(k))
            .collect();
        (id, iq, truth, noisy)
    }

    fn rms(a: &[f64], b: &[f64]) -> f64 {
        (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / a.len() as f64).sqrt()
    }

    /// White noise of σ = 0.2 mWb: found within 25 %, and the smoothed map at least three
    /// times closer to the truth than the measured one.
    #[test]
    fn white_noise_is_found_and_smoothed_towards_the_truth() {
        let sigma = 2e-4;
        let mut g = lmc_testkit::noise::gauss(3);
        let draws: Vec<f64> = (0..25 * 41).map(|_| sigma * g()).collect();
        let (id, iq, truth, noisy) = surface(|k| draws[k]);
        let (z, report) = smooth(&noisy, (&id, &iq), 0.2, "psi_d").expect("noise found");
        assert!((report.noise_wb / sigma - 1.0).abs() < 0.25, "{report}");
        let (before, after) = (rms(&noisy, &truth), rms(&z, &truth));
        assert!(after < before / 3.0, "rms {before:e} -> {after:e}");
        assert!(report.to_string().contains("smoothed"));
    }

    /// A smooth map, a grid too small to tell noise from shape, and noise below the floor are
    /// left alone (the caller keeps the map bit for bit).
    #[test]
    fn smooth_maps_small_grids_and_faint_noise_are_left_alone() {
        let (id, iq, truth, _) = surface(|_| 0.0);
        assert!(smooth(&truth, (&id, &iq), 0.2, "psi_d").is_none());
        let small: Vec<f64> = truth[..7 * 25].to_vec();
        assert!(smooth(&small, (&id, &iq[..7]), 0.2, "psi_d").is_none());
        let mut g = lmc_testkit::noise::gauss(5);
        let faint: Vec<f64> = (0..25 * 41).map(|_| 5e-6 * g()).collect();
        let (_, _, _, noisy) = surface(|k| faint[k]);
        assert!(smooth(&noisy, (&id, &iq), 0.2, "psi_d").is_none());
    }
}
