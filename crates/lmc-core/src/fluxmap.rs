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
}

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
        })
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
        (
            self.sample(self.psi_d_wb, id_a, iq_a),
            self.sample(self.psi_q_wb, id_a, iq_a),
        )
    }

    /// The hysteresis, eddy and magnet losses (W) at the reference speed; zeros without
    /// loss columns.
    pub fn losses_w(&self, id_a: f64, iq_a: f64) -> [f64; 3] {
        if !self.has_losses() {
            return [0.0; 3];
        }
        self.losses_w.map(|z| self.sample(z, id_a, iq_a).value)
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
