//! Measurement noise in a flux map is data, not an error: a measured ψd that does not
//! increase along id everywhere (a ridge of a few mWb near the origin, noise on a flat
//! stretch), or ψq along iq, is made monotone by the smallest change and the change is
//! reported; a map that breaks monotonicity by more than noise does is still refused.
//!
//! What needs monotonicity: the plant's inverse map (current from flux) and the solvers'
//! incremental inductances `∂ψd/∂id`, `∂ψq/∂iq`, which must stay positive.
//!
//! **The regularisation**, per iq row for ψd (per id column for ψq): the least-squares
//! closest sequence whose slope is at least `s` — pool adjacent violators on `ψ − s·i`, then
//! `s·i` added back — with `s` = [`MIN_SLOPE_SHARE`] of the map's median incremental
//! inductance along that axis. Rows that already increase by `s` everywhere are unchanged,
//! bit for bit. An odd or even row (a mirrored half) stays odd or even.
//!
//! **Noise or not**: a map is regularised only if the largest change is at most
//! [`NOISE_SHARE_MAX`] of its largest |ψ| and at most [`BAD_PAIRS_MAX`] of the node pairs
//! of the axis fail; otherwise the reader's error names the first failing pair.

use std::fmt;

/// The largest change (share of the map's largest |ψ|) that counts as measurement noise.
pub const NOISE_SHARE_MAX: f64 = 0.05;
/// The largest share of an axis's node pairs that may fail before the map is refused.
pub const BAD_PAIRS_MAX: f64 = 0.25;
/// The least slope the regularised map keeps, as a share of the median slope.
pub const MIN_SLOPE_SHARE: f64 = 0.01;

/// What the regularisation changed along one axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Regularization {
    /// `"psi_d along id"` or `"psi_q along iq"`.
    pub axis: &'static str,
    /// Node pairs whose slope was below the least slope.
    pub pairs: usize,
    /// Node pairs of the axis.
    pub of_pairs: usize,
    /// The largest change of a value (Wb).
    pub max_change_wb: f64,
    /// Where it was: `(id_a, iq_a)`.
    pub at: (f64, f64),
    /// Every node the fit changed: `(id_a, iq_a, |change| in Wb)`.
    pub changed: Vec<(f64, f64, f64)>,
}

impl fmt::Display for Regularization {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} does not increase at {} of {} node pairs (measurement noise): made monotone by the least-squares closest map (pool adjacent violators, slope at least {} % of the median); the largest change is {:.2} mWb, at (id {}, iq {})",
            self.axis,
            self.pairs,
            self.of_pairs,
            100.0 * MIN_SLOPE_SHARE,
            1e3 * self.max_change_wb,
            self.at.0,
            self.at.1
        )
    }
}

/// Pool adjacent violators: `y` replaced by its least-squares closest non-decreasing
/// sequence (equal weights).
fn pool_adjacent_violators(y: &mut [f64]) {
    // Blocks of (sum, count); merge while a block's mean is below the previous one's.
    let mut blocks: Vec<(f64, usize)> = Vec::with_capacity(y.len());
    for &v in y.iter() {
        blocks.push((v, 1));
        while blocks.len() > 1 {
            let (s1, n1) = blocks[blocks.len() - 1];
            let (s0, n0) = blocks[blocks.len() - 2];
            if s0 / n0 as f64 <= s1 / n1 as f64 {
                break;
            }
            blocks.pop();
            let last = blocks.len() - 1;
            blocks[last] = (s0 + s1, n0 + n1);
        }
    }
    let mut k = 0;
    for (s, n) in blocks {
        y[k..k + n].fill(s / n as f64);
        k += n;
    }
}

/// `y` along `x` made to increase with slope at least `s` (unchanged where it does).
fn with_least_slope(x: &[f64], y: &mut [f64], s: f64) {
    if x.windows(2)
        .zip(y.windows(2))
        .all(|(a, b)| b[1] - b[0] >= s * (a[1] - a[0]))
    {
        return;
    }
    let mut shifted: Vec<f64> = y.iter().zip(x).map(|(v, xi)| v - s * xi).collect();
    pool_adjacent_violators(&mut shifted);
    for ((v, w), xi) in y.iter_mut().zip(shifted).zip(x) {
        *v = w + s * xi;
    }
}

/// One axis of a grid: `lines` sequences (rows or columns) of `x.len()` values each, read
/// and written through `index(line, k)` into the flat grid.
pub(crate) struct Axis<'a> {
    /// The axis's name in messages.
    pub name: &'static str,
    /// The coordinate along a line.
    pub x: &'a [f64],
    /// How many lines.
    pub lines: usize,
    /// The flat index of value `k` of line `l`.
    pub index: &'a dyn Fn(usize, usize) -> usize,
    /// `(id, iq)` of a flat index.
    pub at: &'a dyn Fn(usize) -> (f64, f64),
}

/// The regularised values of one axis and what changed, or `None` if its failures are more
/// than noise (too many pairs, or too large a change against `psi_max`).
pub(crate) fn regularize(
    psi: &[f64],
    axis: &Axis<'_>,
    psi_max: f64,
) -> Option<(Vec<f64>, Option<Regularization>)> {
    let n = axis.x.len();
    let mut slopes = Vec::with_capacity(axis.lines * n);
    let mut fails = 0;
    for l in 0..axis.lines {
        for k in 0..n - 1 {
            let slope = (psi[(axis.index)(l, k + 1)] - psi[(axis.index)(l, k)])
                / (axis.x[k + 1] - axis.x[k]);
            fails += usize::from(slope <= 0.0);
            slopes.push(slope);
        }
    }
    if fails == 0 {
        return Some((psi.to_vec(), None));
    }
    slopes.sort_by(f64::total_cmp);
    let median = slopes[slopes.len() / 2];
    let median_ok = median.is_finite() && median > 0.0;
    if !median_ok || fails as f64 > BAD_PAIRS_MAX * slopes.len() as f64 {
        return None;
    }
    let s = MIN_SLOPE_SHARE * median;
    let mut out = psi.to_vec();
    let mut line = vec![0.0; n];
    for l in 0..axis.lines {
        for (k, v) in line.iter_mut().enumerate() {
            *v = psi[(axis.index)(l, k)];
        }
        with_least_slope(axis.x, &mut line, s);
        for (k, v) in line.iter().enumerate() {
            out[(axis.index)(l, k)] = *v;
        }
    }
    let (k, change) = out
        .iter()
        .zip(psi)
        .map(|(a, b)| (a - b).abs())
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, 0.0));
    if change > NOISE_SHARE_MAX * psi_max {
        return None;
    }
    let changed = out
        .iter()
        .zip(psi)
        .enumerate()
        .filter(|(_, (a, b))| a != b)
        .map(|(n, (a, b))| {
            let (id, iq) = (axis.at)(n);
            (id, iq, (a - b).abs())
        })
        .collect();
    let fixed = Regularization {
        axis: axis.name,
        pairs: fails,
        of_pairs: slopes.len(),
        max_change_wb: change,
        at: (axis.at)(k),
        changed,
    };
    Some((out, Some(fixed)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: the closest non-decreasing sequence of a short one, by a fine search
    /// over the sequences of block means PAVA can return, is what PAVA returns.
    #[test]
    fn pava_is_the_least_squares_monotone_fit() {
        let y = [1.0, 3.0, 2.0, 2.5, 5.0, 4.0];
        let mut got = y;
        pool_adjacent_violators(&mut got);
        assert!(got.windows(2).all(|w| w[0] <= w[1]));
        let cost = |z: &[f64]| z.iter().zip(&y).map(|(a, b)| (a - b).powi(2)).sum::<f64>();
        // Any other monotone sequence on a 0.05 lattice near y costs more.
        let best = cost(&got);
        let mut rng = 12345u64;
        for _ in 0..20000 {
            let mut z = [0.0; 6];
            let mut prev = 0.5;
            for v in z.iter_mut() {
                rng = rng
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                prev += ((rng >> 33) % 40) as f64 * 0.05;
                *v = prev;
            }
            assert!(cost(&z) >= best - 1e-12, "{z:?} beats {got:?}");
        }
        assert_eq!(got, [1.0, 2.5, 2.5, 2.5, 4.5, 4.5]);
    }

    /// The least slope holds after the fit, an increasing row is untouched, and an odd row
    /// stays odd.
    #[test]
    fn the_least_slope_holds_and_odd_rows_stay_odd() {
        let x: Vec<f64> = (-5..=5).map(f64::from).collect();
        let mut y: Vec<f64> = x
            .iter()
            .map(|v| 0.01 * v + if v.abs() == 1.0 { -0.02 * v } else { 0.0 })
            .collect();
        with_least_slope(&x, &mut y, 1e-4);
        assert!(y.windows(2).all(|w| w[1] - w[0] >= 1e-4 - 1e-15), "{y:?}");
        for k in 0..x.len() {
            assert!((y[k] + y[x.len() - 1 - k]).abs() < 1e-15, "odd: {y:?}");
        }
        let mut inc: Vec<f64> = x.iter().map(|v| 0.01 * v).collect();
        let before = inc.clone();
        with_least_slope(&x, &mut inc, 1e-4);
        assert_eq!(inc, before);
    }
}
