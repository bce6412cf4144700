//! A saturated machine described by flux maps (FEA or measured): ψd(id, iq), ψq(id, iq) and
//! optionally the iron-loss maps on a rectangular grid, interpolated C¹ so that the optimum
//! moves smoothly with torque and speed and Newton steps work.
//!
//! **Interpolant.** Along each axis a cubic Hermite spline whose node slopes are those of
//! the parabola through the node and its two neighbours (one-sided three-point parabolas at
//! the ends): C¹, exact for quadratics, unequal spacing allowed. In two dimensions the
//! tensor product of the two: along id on the four iq rows around the point, then along
//! iq. Outside the grid the end cubic continues linearly with its end slope. Its error on a
//! smooth saturated machine is measured in `tests/fluxmap.rs` (every other node of a fine map
//! held out).
//!
//! The tensor product is a bicubic Hermite patch per cell whose corner data are the node
//! value, the two node slopes and the slope of the slopes ([`NodeData`], linear in the
//! values). An owner that can store them ([`FluxMap::node_data`], then
//! [`FluxMap::with_node_data`]) gets the same interpolant about six times faster (the
//! simulator's plant, which evaluates the map every 125 µs); without them every sample
//! recomputes the slopes it needs. The unit tests check that both agree to rounding.
//!
//! Grid layout: `values[j·n_id + i]` is the value at `(id_a[i], iq_a[j])` (iq-major, as
//! femagtools writes them); both axes strictly ascending. The map borrows its data, so it
//! lives in flash or in an owner elsewhere (`lmc_io`).
use crate::error::FluxMapError;

/// Flux-linkage (and loss) maps on a rectangular grid, borrowed.
#[derive(Clone, Copy, Debug)]
pub struct FluxMap<'a> {
    id_a: &'a [f64],
    iq_a: &'a [f64],
    psi_d_wb: &'a [f64],
    psi_q_wb: &'a [f64],
    /// Hysteresis, eddy-current and magnet loss (W) at the reference speed, or empty.
    losses_w: [&'a [f64]; 3],
    /// Precomputed corner data of the columns ψd, ψq, losses (empty: computed per sample).
    nodes: [&'a [NodeData]; COLUMNS],
}

/// How closely the two halves of a map must mirror each other to count as mirror images
/// ([`FluxMap::halves_mirror_images`]), as a share of each column's largest magnitude.
pub const MIRROR_TOLERANCE: f64 = 1e-9;

/// Number of value columns: ψd, ψq and the three losses.
pub const COLUMNS: usize = 5;

/// A node's corner data of the bicubic Hermite form of one column:
/// `[value, ∂/∂id, ∂/∂iq, ∂²/∂id∂iq]` (the node slopes of the module docs).
pub type NodeData = [f64; 4];

/// Value and its two partial derivatives of an interpolated map at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The value.
    pub value: f64,
    /// ∂/∂id.
    pub d_id: f64,
    /// ∂/∂iq.
    pub d_iq: f64,
}

impl<'a> FluxMap<'a> {
    /// Wrap grid data: `id_a` (n_id ≥ 2) and `iq_a` (n_iq ≥ 2) strictly ascending and finite,
    /// each value slice `n_id·n_iq` long and finite; `losses_w` all empty or all full.
    pub fn new(
        id_a: &'a [f64],
        iq_a: &'a [f64],
        psi_d_wb: &'a [f64],
        psi_q_wb: &'a [f64],
        losses_w: [&'a [f64]; 3],
    ) -> Result<Self, FluxMapError> {
        for (axis, name) in [(id_a, "id_a"), (iq_a, "iq_a")] {
            let ascending = axis.windows(2).all(|w| w[0] < w[1]);
            if axis.len() < 2 || !ascending || axis.iter().any(|v| !v.is_finite()) {
                return Err(FluxMapError::BadAxis { axis: name });
            }
        }
        let n = id_a.len() * iq_a.len();
        let with_losses = !losses_w[0].is_empty();
        let columns = [
            ("psi_d_wb", psi_d_wb, true),
            ("psi_q_wb", psi_q_wb, true),
            ("p_hyst_w", losses_w[0], with_losses),
            ("p_eddy_w", losses_w[1], with_losses),
            ("p_magnet_w", losses_w[2], with_losses),
        ];
        for (column, values, needed) in columns {
            let expected = if needed { n } else { 0 };
            if values.len() != expected {
                return Err(FluxMapError::LengthMismatch {
                    column,
                    expected,
                    got: values.len(),
                });
            }
            if let Some(index) = values.iter().position(|v| !v.is_finite()) {
                return Err(FluxMapError::NotFinite { column, index });
            }
        }
        Ok(FluxMap {
            id_a,
            iq_a,
            psi_d_wb,
            psi_q_wb,
            losses_w,
            nodes: [&[]; COLUMNS],
        })
    }

    /// Whether the `iq < 0` half is the mirror image of the `iq > 0` half: the iq axis
    /// symmetric about 0, ψd and the losses even in iq, ψq odd — to [`MIRROR_TOLERANCE`] of
    /// each column's (and the axis's) largest magnitude, so a grid computed in floating point
    /// from a symmetric formula counts (a map mirrored from one measured half always does, a
    /// map with both halves measured rarely).
    pub fn halves_mirror_images(&self) -> bool {
        let (n_id, n_iq) = (self.id_a.len(), self.iq_a.len());
        let flip = |j: usize| n_iq - 1 - j;
        let tol = |v: &[f64]| MIRROR_TOLERANCE * v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let axis_tol = tol(self.iq_a);
        let axis = (0..n_iq).all(|j| (self.iq_a[j] + self.iq_a[flip(j)]).abs() <= axis_tol);
        let mirrored = |v: &[f64], parity: f64| {
            let t = tol(v);
            v.is_empty()
                || (0..n_iq).all(|j| {
                    (0..n_id).all(|i| (v[j * n_id + i] - parity * v[flip(j) * n_id + i]).abs() <= t)
                })
        };
        axis && mirrored(self.psi_q_wb, -1.0)
            && mirrored(self.psi_d_wb, 1.0)
            && self.losses_w.iter().all(|l| mirrored(l, 1.0))
    }

    /// The value columns in the order of [`COLUMNS`] (loss columns empty without losses).
    pub fn columns(&self) -> [&'a [f64]; COLUMNS] {
        let l = self.losses_w;
        [self.psi_d_wb, self.psi_q_wb, l[0], l[1], l[2]]
    }

    /// The corner data of column `c` (see [`FluxMap::columns`]) at every node, in grid order;
    /// empty for an empty column.
    pub fn node_data(&self, c: usize) -> impl Iterator<Item = NodeData> + '_ {
        let z = self.columns().get(c).copied().unwrap_or(&[]);
        let n_id = self.id_a.len();
        let count = if z.is_empty() { 0 } else { z.len() };
        (0..count).map(move |k| {
            let (i, j) = (k % n_id, k / n_id);
            let row = |r: usize| move |m: usize| z[r * n_id + m];
            let along_id = |r: usize| node_slope(self.id_a, &row(r), i);
            [
                z[k],
                along_id(j),
                node_slope(self.iq_a, &|r: usize| z[r * n_id + i], j),
                node_slope(self.iq_a, &along_id, j),
            ]
        })
    }

    /// The same map with precomputed corner data (from [`FluxMap::node_data`]) for each
    /// column: `n_id·n_iq` entries for every non-empty column, none for an empty one.
    pub fn with_node_data(
        mut self,
        nodes: [&'a [NodeData]; COLUMNS],
    ) -> Result<Self, FluxMapError> {
        const NAMES: [&str; COLUMNS] =
            ["psi_d_wb", "psi_q_wb", "p_hyst_w", "p_eddy_w", "p_magnet_w"];
        for ((z, n), column) in self.columns().iter().zip(nodes).zip(NAMES) {
            if n.len() != z.len() {
                return Err(FluxMapError::LengthMismatch {
                    column,
                    expected: z.len(),
                    got: n.len(),
                });
            }
        }
        self.nodes = nodes;
        Ok(self)
    }

    /// The d-current axis (A).
    pub fn id_axis(&self) -> &'a [f64] {
        self.id_a
    }

    /// The q-current axis (A).
    pub fn iq_axis(&self) -> &'a [f64] {
        self.iq_a
    }

    /// Whether the map has loss columns.
    pub fn has_losses(&self) -> bool {
        !self.losses_w[0].is_empty()
    }

    /// `(ψd, ψq)` (Wb) with their partial derivatives (the incremental inductances, H).
    pub fn flux(&self, id_a: f64, iq_a: f64) -> (Sample, Sample) {
        if self.nodes[0].is_empty() {
            return (
                self.sample(self.psi_d_wb, id_a, iq_a),
                self.sample(self.psi_q_wb, id_a, iq_a),
            );
        }
        let w = PatchWeights::new(self.id_a, self.iq_a, id_a, iq_a);
        (w.apply(self.nodes[0]), w.apply(self.nodes[1]))
    }

    /// The hysteresis, eddy and magnet losses (W) at the reference speed; zeros without
    /// loss columns.
    pub fn losses_w(&self, id_a: f64, iq_a: f64) -> [f64; 3] {
        if !self.has_losses() {
            return [0.0; 3];
        }
        if self.nodes[2].is_empty() {
            return self.losses_w.map(|z| self.sample(z, id_a, iq_a).value);
        }
        let w = PatchWeights::new(self.id_a, self.iq_a, id_a, iq_a);
        [2, 3, 4].map(|c| w.apply(self.nodes[c]).value)
    }

    /// The interpolated value of `z` (grid layout as in the module docs) at `(id, iq)`.
    pub fn sample(&self, z: &[f64], id_a: f64, iq_a: f64) -> Sample {
        let n_id = self.id_a.len();
        let (row_lo, row_hi) = window(self.iq_a, iq_a);
        let mut rows = [(0.0, 0.0); 4];
        for (slot, j) in (row_lo..row_hi).enumerate() {
            rows[slot] = hermite(self.id_a, |i| z[j * n_id + i], id_a);
        }
        let axis = &self.iq_a[row_lo..row_hi];
        let (value, d_iq) = hermite(axis, |r| rows[r].0, iq_a);
        let (d_id, _) = hermite(axis, |r| rows[r].1, iq_a);
        Sample { value, d_id, d_iq }
    }
}

/// The weights of the bicubic Hermite patch at a point, shared by every column: the cell,
/// the 1-D basis values and derivatives along each axis, and the distance beyond the grid
/// (linear continuation, as [`hermite`]).
struct PatchWeights {
    n_id: usize,
    cell: (usize, usize),
    /// `[value weights (k, k+1), slope weights (k, k+1)]` along id, and their d/did.
    id: ([f64; 4], [f64; 4]),
    /// The same along iq.
    iq: ([f64; 4], [f64; 4]),
    /// Distance beyond the grid along id and iq (0 inside).
    beyond: (f64, f64),
}

/// Basis weights `[h00, h01, h10·h, h11·h]` and their derivatives d/dx at `x` in the cell of
/// `axis` holding `x` (clamped to the grid), the cell and the distance beyond the grid.
fn axis_weights(axis: &[f64], x: f64) -> (usize, [f64; 4], [f64; 4], f64) {
    let (lo, hi) = (axis[0], axis[axis.len() - 1]);
    let xc = x.clamp(lo, hi);
    let k = cell(axis, xc);
    let h = axis[k + 1] - axis[k];
    let t = (xc - axis[k]) / h;
    let (t2, t3) = (t * t, t * t * t);
    let value = [
        2.0 * t3 - 3.0 * t2 + 1.0,
        -2.0 * t3 + 3.0 * t2,
        (t3 - 2.0 * t2 + t) * h,
        (t3 - t2) * h,
    ];
    let slope = [
        (6.0 * t2 - 6.0 * t) / h,
        (-6.0 * t2 + 6.0 * t) / h,
        3.0 * t2 - 4.0 * t + 1.0,
        3.0 * t2 - 2.0 * t,
    ];
    (k, value, slope, x - xc)
}

impl PatchWeights {
    fn new(id_axis: &[f64], iq_axis: &[f64], id_a: f64, iq_a: f64) -> Self {
        let (k, vx, sx, bx) = axis_weights(id_axis, id_a);
        let (l, vy, sy, by) = axis_weights(iq_axis, iq_a);
        PatchWeights {
            n_id: id_axis.len(),
            cell: (k, l),
            id: (vx, sx),
            iq: (vy, sy),
            beyond: (bx, by),
        }
    }

    /// `Σ wx·wy·corner` over the cell's four corners for x-weights `wx` and y-weights `wy`.
    fn combine(&self, nodes: &[NodeData], wx: &[f64; 4], wy: &[f64; 4]) -> f64 {
        let (k, l) = self.cell;
        let mut sum = 0.0;
        for (a, b) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            let n = nodes[(l + b) * self.n_id + k + a];
            sum += wx[a] * wy[b] * n[0]
                + wx[a + 2] * wy[b] * n[1]
                + wx[a] * wy[b + 2] * n[2]
                + wx[a + 2] * wy[b + 2] * n[3];
        }
        sum
    }

    /// Value and slopes of one column, continued linearly beyond the grid.
    fn apply(&self, nodes: &[NodeData]) -> Sample {
        let ((vx, sx), (vy, sy)) = (&self.id, &self.iq);
        let p = self.combine(nodes, vx, vy);
        let px = self.combine(nodes, sx, vy);
        let py = self.combine(nodes, vx, sy);
        let (bx, by) = self.beyond;
        if bx == 0.0 && by == 0.0 {
            return Sample {
                value: p,
                d_id: px,
                d_iq: py,
            };
        }
        let pxy = self.combine(nodes, sx, sy);
        Sample {
            value: p + bx * px + by * py + bx * by * pxy,
            d_id: px + by * pxy,
            d_iq: py + bx * pxy,
        }
    }
}

/// The nodes `[lo, hi)` (at most four) that the cubic of the cell holding `x` uses.
fn window(axis: &[f64], x: f64) -> (usize, usize) {
    let k = cell(axis, x);
    (k.saturating_sub(1), (k + 3).min(axis.len()))
}

/// The cell `k` with `axis[k] ≤ x < axis[k+1]`, clamped to the first and last cell.
fn cell(axis: &[f64], x: f64) -> usize {
    let p = axis.partition_point(|&a| a <= x);
    p.saturating_sub(1).min(axis.len() - 2)
}

/// Slope at node `k` of the parabola through it and its neighbours (one-sided at the ends).
fn node_slope(xs: &[f64], y: &impl Fn(usize) -> f64, k: usize) -> f64 {
    let n = xs.len();
    if n == 2 {
        return (y(1) - y(0)) / (xs[1] - xs[0]);
    }
    let secant = |a: usize| (y(a + 1) - y(a)) / (xs[a + 1] - xs[a]);
    let h = |a: usize| xs[a + 1] - xs[a];
    if k == 0 {
        ((2.0 * h(0) + h(1)) * secant(0) - h(0) * secant(1)) / (h(0) + h(1))
    } else if k == n - 1 {
        let (a, b) = (n - 3, n - 2);
        ((2.0 * h(b) + h(a)) * secant(b) - h(b) * secant(a)) / (h(a) + h(b))
    } else {
        (h(k - 1) * secant(k) + h(k) * secant(k - 1)) / (h(k - 1) + h(k))
    }
}

/// The C¹ cubic Hermite interpolant of `y` over the nodes `xs` at `x`: `(value, d/dx)`.
/// Beyond the ends it continues linearly with the end slope.
fn hermite(xs: &[f64], y: impl Fn(usize) -> f64, x: f64) -> (f64, f64) {
    let last = xs.len() - 1;
    if x <= xs[0] || x >= xs[last] {
        let k = if x <= xs[0] { 0 } else { last };
        let m = node_slope(xs, &y, k);
        return (y(k) + m * (x - xs[k]), m);
    }
    let k = cell(xs, x);
    let h = xs[k + 1] - xs[k];
    let t = (x - xs[k]) / h;
    let (y0, y1) = (y(k), y(k + 1));
    let (m0, m1) = (node_slope(xs, &y, k) * h, node_slope(xs, &y, k + 1) * h);
    let (t2, t3) = (t * t, t * t * t);
    let value = (2.0 * t3 - 3.0 * t2 + 1.0) * y0
        + (t3 - 2.0 * t2 + t) * m0
        + (-2.0 * t3 + 3.0 * t2) * y1
        + (t3 - t2) * m1;
    let slope = (6.0 * t2 - 6.0 * t) * y0
        + (3.0 * t2 - 4.0 * t + 1.0) * m0
        + (-6.0 * t2 + 6.0 * t) * y1
        + (3.0 * t2 - 2.0 * t) * m1;
    (value, slope / h)
}

#[cfg(test)]
mod tests {
    extern crate std;

    use super::*;
    use std::vec::Vec;

    #[test]
    fn the_interpolant_is_exact_for_quadratics_on_uneven_grids() {
        let id = [-200.0, -150.0, -90.0, -60.0, 0.0];
        let iq = [-100.0, -20.0, 0.0, 50.0, 130.0, 200.0];
        let f =
            |x: f64, y: f64| 0.3 + 1e-3 * x - 2e-3 * y + 4e-6 * x * x + 3e-6 * x * y - 5e-6 * y * y;
        let z: Vec<f64> = iq
            .iter()
            .flat_map(|&y| id.iter().map(move |&x| f(x, y)))
            .collect();
        let m = FluxMap::new(&id, &iq, &z, &z, [&[], &[], &[]]).unwrap();
        for (x, y) in [
            (-170.0, -60.0),
            (-75.0, 10.0),
            (-1.0, 199.0),
            (-133.3, 77.7),
        ] {
            let s = m.sample(&z, x, y);
            assert!((s.value - f(x, y)).abs() < 1e-12, "{x} {y}");
            assert!((s.d_id - (1e-3 + 8e-6 * x + 3e-6 * y)).abs() < 1e-12);
            assert!((s.d_iq - (-2e-3 + 3e-6 * x - 1e-5 * y)).abs() < 1e-12);
        }
    }

    /// The precomputed bicubic patches and the per-sample tensor product are one interpolant:
    /// equal to rounding inside the grid and beyond it (linear continuation), for every
    /// column, on an uneven grid of a non-polynomial function.
    #[test]
    fn precomputed_node_data_gives_the_same_interpolant() {
        let id = [-210.0, -180.0, -150.0, -90.0, -60.0, -20.0, 0.0, 15.0];
        let iq = [-200.0, -120.0, -70.0, 0.0, 50.0, 130.0, 170.0, 200.0];
        let f = |x: f64, y: f64, c: f64| (c + 1e-3 * x + 2e-5 * x * y).tanh() + (2e-3 * y).sin();
        let col = |c: f64| -> Vec<f64> {
            iq.iter()
                .flat_map(|&y| id.iter().map(move |&x| f(x, y, c)))
                .collect()
        };
        let cols: Vec<Vec<f64>> = (0..COLUMNS).map(|c| col(0.1 * c as f64)).collect();
        let plain =
            FluxMap::new(&id, &iq, &cols[0], &cols[1], [&cols[2], &cols[3], &cols[4]]).unwrap();
        let nodes: Vec<Vec<NodeData>> =
            (0..COLUMNS).map(|c| plain.node_data(c).collect()).collect();
        let fast = plain
            .with_node_data(core::array::from_fn(|c| nodes[c].as_slice()))
            .unwrap();
        let mut worst: f64 = 0.0;
        for a in 0..=40 {
            for b in 0..=40 {
                let x = -260.0 + 300.0 * f64::from(a) / 40.0;
                let y = -260.0 + 520.0 * f64::from(b) / 40.0;
                let (d0, q0) = plain.flux(x, y);
                let (d1, q1) = fast.flux(x, y);
                for (u, v) in [(d0, d1), (q0, q1)] {
                    worst = worst
                        .max((u.value - v.value).abs())
                        .max((u.d_id - v.d_id).abs() * 100.0)
                        .max((u.d_iq - v.d_iq).abs() * 100.0);
                }
                let (l0, l1) = (plain.losses_w(x, y), fast.losses_w(x, y));
                for k in 0..3 {
                    worst = worst.max((l0[k] - l1[k]).abs());
                }
            }
        }
        assert!(worst < 1e-12, "paths differ by {worst}");
        let short: [&[NodeData]; COLUMNS] =
            [&nodes[0][1..], &nodes[1], &nodes[2], &nodes[3], &nodes[4]];
        assert!(matches!(
            plain.with_node_data(short),
            Err(FluxMapError::LengthMismatch {
                column: "psi_d_wb",
                ..
            })
        ));
    }

    #[test]
    fn bad_grids_are_typed_errors() {
        let (a, z) = ([0.0, 1.0], [0.0; 4]);
        assert!(matches!(
            FluxMap::new(&[1.0, 0.0], &a, &z, &z, [&[], &[], &[]]),
            Err(FluxMapError::BadAxis { axis: "id_a" })
        ));
        assert!(matches!(
            FluxMap::new(&a, &a, &z[..3], &z, [&[], &[], &[]]),
            Err(FluxMapError::LengthMismatch {
                column: "psi_d_wb",
                ..
            })
        ));
        let nan = [0.0, f64::NAN, 0.0, 0.0];
        assert!(matches!(
            FluxMap::new(&a, &a, &z, &nan, [&[], &[], &[]]),
            Err(FluxMapError::NotFinite {
                column: "psi_q_wb",
                index: 1
            })
        ));
    }
}
