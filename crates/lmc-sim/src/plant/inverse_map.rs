//! The inverted flux map of a saturated machine, `(ψd, ψq) → (id, iq)`, made once from the
//! forward map so that the flux-map plant can carry the flux linkages as its state.
//!
//! **Grid.** A uniform grid over the rectangle of fluxes that the forward map's nodes reach
//! (widened by [`MARGIN`] of its size on each side). At each node the current is the root of
//! `ψ(i) = ψ*` of the forward interpolant (including its linear continuation up to
//! [`CURRENT_MARGIN`] beyond the grid) by damped Newton steps from the forward node nearest
//! in flux. Corners of the flux rectangle that no current in that box reaches get the
//! current of the box whose flux is nearest (the projected Newton iteration stops on the
//! box): a plant driven there has left the map's data, and its summary's largest current
//! shows it. Between the nodes the
//! inverse is interpolated by the same C¹ Hermite scheme as the forward map
//! ([`lmc_core::fluxmap::map`]), so the plant also gets `∂i/∂ψ`, the inverse of the incremental
//! inductance matrix, for its exponential integrator.
//!
//! The inverse is unique where the incremental inductance matrix `∂ψ/∂i` is non-singular
//! (any physical map: it is positive definite); a map whose slopes are not finite is an
//! error that names the flux.
use lmc_core::fluxmap::map::{COLUMNS, FluxMap, NodeData, Sample};
use lmc_core::fluxmap::motor::FluxMapMotor;
use self_cell::self_cell;

use crate::Error;

/// Nodes per flux axis.
pub const NODES: usize = 64;
/// Widening of the reached flux rectangle on each side, relative to its size.
pub const MARGIN: f64 = 0.1;
/// Widening of the forward grid, relative to its span on each side, within which currents
/// are sought (the map's linear continuation is trusted that far).
pub const CURRENT_MARGIN: f64 = 0.25;
/// Newton tolerance on the flux (Wb).
const TOL_WB: f64 = 1e-12;
const NEWTON_STEPS: usize = 60;

/// The grid data of the inverse.
struct Grid {
    psi_d_wb: Vec<f64>,
    psi_q_wb: Vec<f64>,
    id_a: Vec<f64>,
    iq_a: Vec<f64>,
    /// Corner data of the id and iq columns.
    nodes: [Vec<NodeData>; 2],
}

self_cell!(
    /// The inverse's data and its interpolant over `(ψd, ψq)`, whose "ψd, ψq" columns hold
    /// id and iq.
    struct Cell {
        owner: Grid,
        #[covariant]
        dependent: FluxMap,
    }
);

/// `(ψd, ψq) → (id, iq)` on a grid, owning its data.
pub struct InverseFluxMap {
    cell: Cell,
}

impl std::fmt::Debug for InverseFluxMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let g = self.cell.borrow_owner();
        f.debug_struct("InverseFluxMap")
            .field(
                "psi_d_wb",
                &(g.psi_d_wb[0], g.psi_d_wb[g.psi_d_wb.len() - 1]),
            )
            .field(
                "psi_q_wb",
                &(g.psi_q_wb[0], g.psi_q_wb[g.psi_q_wb.len() - 1]),
            )
            .finish()
    }
}

impl InverseFluxMap {
    /// Invert `motor`'s map on a [`NODES`]² grid.
    pub fn new(motor: &FluxMapMotor<'_>) -> Result<Self, Error> {
        let map = motor.map();
        let nodes = forward_nodes(map);
        let axis = |k: usize| {
            let (lo, hi) = nodes.iter().fold((f64::MAX, f64::MIN), |(lo, hi), n| {
                (lo.min(n.psi[k]), hi.max(n.psi[k]))
            });
            let pad = MARGIN * (hi - lo);
            linspace(lo - pad, hi + pad, NODES)
        };
        let (psi_d_wb, psi_q_wb) = (axis(0), axis(1));
        let bounds = current_box(map);
        let mut id_a = Vec::with_capacity(NODES * NODES);
        let mut iq_a = Vec::with_capacity(NODES * NODES);
        for &q in &psi_q_wb {
            for &d in &psi_d_wb {
                let i = invert(map, &nodes, bounds, [d, q]).ok_or_else(|| Error::Input {
                    message: format!(
                        "the flux map cannot be inverted at psi_d = {d:.5} Wb, psi_q = {q:.5} Wb (incremental inductance singular?)"
                    ),
                })?;
                id_a.push(i[0]);
                iq_a.push(i[1]);
            }
        }
        let nodes = {
            let m = FluxMap::new(&psi_d_wb, &psi_q_wb, &id_a, &iq_a, [&[], &[], &[]]);
            let m = m.map_err(|e| Error::Input {
                message: format!("inverted flux map: {e}"),
            })?;
            [m.node_data(0).collect(), m.node_data(1).collect()]
        };
        let grid = Grid {
            psi_d_wb,
            psi_q_wb,
            id_a,
            iq_a,
            nodes,
        };
        let cell = Cell::try_new(grid, |g| {
            let mut nodes: [&[NodeData]; COLUMNS] = [&[]; COLUMNS];
            nodes[0] = &g.nodes[0];
            nodes[1] = &g.nodes[1];
            FluxMap::new(&g.psi_d_wb, &g.psi_q_wb, &g.id_a, &g.iq_a, [&[], &[], &[]])?
                .with_node_data(nodes)
        })
        .map_err(|e| Error::Input {
            message: format!("inverted flux map: {e}"),
        })?;
        Ok(InverseFluxMap { cell })
    }

    /// `(id, iq)` (A) at `(ψd, ψq)` (Wb) with their partial derivatives (`d_id` is ∂/∂ψd,
    /// `d_iq` is ∂/∂ψq; 1/H).
    pub fn current(&self, psi_d_wb: f64, psi_q_wb: f64) -> (Sample, Sample) {
        self.cell.borrow_dependent().flux(psi_d_wb, psi_q_wb)
    }
}

struct Node {
    i: [f64; 2],
    psi: [f64; 2],
}

fn forward_nodes(map: &FluxMap<'_>) -> Vec<Node> {
    let mut out = Vec::new();
    for &iq in map.iq_axis() {
        for &id in map.id_axis() {
            let (d, q) = map.flux(id, iq);
            out.push(Node {
                i: [id, iq],
                psi: [d.value, q.value],
            });
        }
    }
    out
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
        .collect()
}

/// The current box the inverse searches: the forward grid widened by [`CURRENT_MARGIN`] of
/// its span on each side.
fn current_box(map: &FluxMap<'_>) -> [[f64; 2]; 2] {
    let widen = |axis: &[f64]| {
        let (lo, hi) = (axis[0], axis[axis.len() - 1]);
        let pad = CURRENT_MARGIN * (hi - lo);
        [lo - pad, hi + pad]
    };
    [widen(map.id_axis()), widen(map.iq_axis())]
}

/// The current in `bounds` whose flux is nearest `target` (the root of `ψ(i) = target`
/// where there is one): damped Newton steps projected onto the box, from the nearest
/// forward node. `None` only if the map's slopes are not finite.
fn invert(
    map: &FluxMap<'_>,
    nodes: &[Node],
    bounds: [[f64; 2]; 2],
    target: [f64; 2],
) -> Option<[f64; 2]> {
    let dist = |n: &Node| (n.psi[0] - target[0]).powi(2) + (n.psi[1] - target[1]).powi(2);
    let start = nodes.iter().min_by(|a, b| dist(a).total_cmp(&dist(b)))?;
    let clamp = |i: [f64; 2]| {
        [
            i[0].clamp(bounds[0][0], bounds[0][1]),
            i[1].clamp(bounds[1][0], bounds[1][1]),
        ]
    };
    let residual = |i: [f64; 2]| {
        let (d, q) = map.flux(i[0], i[1]);
        ([d.value - target[0], q.value - target[1]], d, q)
    };
    let mut i = start.i;
    let (mut r, mut d, mut q) = residual(i);
    for _ in 0..NEWTON_STEPS {
        let norm = r[0].hypot(r[1]);
        let det = d.d_id * q.d_iq - d.d_iq * q.d_id;
        if !det.is_finite() {
            return None;
        }
        if norm < TOL_WB || det.abs() < 1e-18 {
            break;
        }
        let step = [
            (q.d_iq * r[0] - d.d_iq * r[1]) / det,
            (-q.d_id * r[0] + d.d_id * r[1]) / det,
        ];
        let mut scale = 1.0;
        let accepted = loop {
            let trial = clamp([i[0] - scale * step[0], i[1] - scale * step[1]]);
            let (rt, dt, qt) = residual(trial);
            if rt[0].hypot(rt[1]) < norm {
                break Some((trial, rt, dt, qt));
            }
            if scale < 1e-6 {
                break None;
            }
            scale *= 0.5;
        };
        match accepted {
            Some(next) => (i, r, d, q) = next,
            None => break,
        }
    }
    Some(i)
}
