//! The per-tick intersection of a torque curve with the voltage ellipse (the run-time Vdc
//! correction, paper §3.2 and algorithm A2), in normalised form: a tabulated start point
//! computed from the inputs alone, then Halley steps.
//!
//! # The normalised intersection
//!
//! In the flux plane the voltage ellipse is the circle `λd² + λq² = ρ²`. Write
//! `λd = ρ·c`, `λq = ρ·√(1 − c²)`. The torque curve of `T` is `λq·(a + b·λd) = t` with
//! `a = ψm·Lq`, `b = Ld − Lq`, `t = T·Ld·Lq/(3p/4)` ([`crate::table::conic::TorqueConic`]), so
//! on the circle it reads
//!
//! ```text
//! g(c) = (1 − c²)·(1 + k·c)² − τ² = 0,    k = b·ρ/a ≤ 0,    τ = t/(a·ρ) ≥ 0.
//! ```
//!
//! The intersection depends on two numbers only, both from the inputs (ρ = Vmax/ω and the
//! torque): not on the table value, so its computation overlaps the table lookup. Along the
//! circle the torque is largest at MTPV, `c_m(k) = 2k/(1 + √(1 + 8k²))` (the normalised
//! [`crate::constant::envelope::mtpv_flux_d`]), where `τ = τ_m(k) = √(1 − c_m²)·(1 + k·c_m)`; the
//! intersection the correction needs is the one right of MTPV, `c*(k, τ) ∈ [c_m, 1]`.
//!
//! # The grid and the steps
//!
//! [`EllipseStartGrid`] tabulates `c*` over `k ∈ [k_min, 0]` ([`K_NODES`] nodes) and
//! `τ ∈ [0, τ_m(k_min)]` ([`TAU_NODES`] nodes; beyond MTPV a node holds `c_m`): 2 KiB, and
//! `τ_m` at each `k` node, which tells a derated request from the inputs alone.
//! `k_min = b·ρ_max/a` with `ρ_max = √((ψm + Ld·Imax)² + (Lq·Imax)²)`, the largest flux
//! of any current in the circle: for larger ρ no correction is needed (`k` is clamped).
//! Indexing needs two multiplications, no division or square root, so the start is ready
//! a few nanoseconds after ρ and 1/ρ.
//!
//! From the start, [`NormalisedIntersection::solve`] takes Halley steps (cubic
//! convergence; `tests/ellipse_start.rs` counts how often one step suffices)
//! until the predicted error is below a tolerance. Near the tangency with MTPV the root is
//! double and convergence slows: there it gives up and the caller takes the bracketed
//! [`crate::table::conic::TorqueConic::solve`].
use crate::sqrt::Sqrt;

use super::conic::TorqueConic;
use crate::constant::machine::Machine;
use crate::interp::{at_least_zero, cell, lerp};

/// Nodes on the `k = (Ld − Lq)·ρ/(ψm·Lq)` axis.
pub const K_NODES: usize = 16;
/// Nodes on the normalised torque axis `τ`.
pub const TAU_NODES: usize = 32;

/// `c_m(k) = λd/ρ` of the MTPV point on the normalised circle: the root of
/// `2k·c² + c − k = 0` in `[−1, 0]`, written to stay exact at `k = 0`.
pub fn mtpv_cosine<F: Sqrt>(k: F) -> F {
    let two = F::one() + F::one();
    let eight = two * two * two;
    two * k / (F::one() + (F::one() + eight * k * k).square_root())
}

/// `τ_m(k)`: the largest normalised torque `√(1 − c²)·(1 + k·c)` on the circle (at MTPV).
pub fn mtpv_torque<F: Sqrt>(k: F) -> F {
    let c = mtpv_cosine(k);
    (F::one() - c * c).max(F::zero()).square_root() * (F::one() + k * c)
}

/// Tabulated start points `c*(k, τ)` for the per-tick ellipse intersection (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EllipseStartGrid {
    /// `c*` at node `(i, j)`, row-major by `k` (row 0 is `k = 0`, the last `k = k_min`).
    cosine: [f32; K_NODES * TAU_NODES],
    /// `τ_m` ([`mtpv_torque`]) at each `k` node.
    tau_m: [f32; K_NODES],
    /// `b/a = (Ld − Lq)/(ψm·Lq)` (1/Wb): ρ (Wb) to `k`.
    k_per_rho: f32,
    /// `(K_NODES − 1)/k_min`: `k` to the position on the `k` axis.
    kpos_per_k: f32,
    /// `Ld·Lq/((3p/4)·a)` (Wb/(N·m)): torque (N·m) times 1/ρ (1/Wb) to `τ` (dimensionless).
    tau_per_nm_inv_rho: f32,
    /// `(TAU_NODES − 1)/τ_m(k_min)`: `τ` to the position on the `τ` axis.
    taupos_per_tau: f32,
}

impl EllipseStartGrid {
    /// The grid for machine `m` (its current limit only sets `k_min`); `m` should be one
    /// that [`crate::table::Table::new`] accepts (finite, positive constants, `Ld ≤ Lq`).
    /// Others never panic: zero or non-finite constants leave NaN in the grid, so `solve`
    /// returns `None`; `Ld > Lq` only gives poor starts (`solve` still returns only a
    /// converged root). Built once per
    /// table in f32 (the FPU's precision; the start needs far less) with the bracketed
    /// [`TorqueConic::solve`]: 512 solves, about 60 µs on a PC and 0.25 M instructions on
    /// the Cortex-M4F (`scripts/firmware.sh`).
    pub fn new(m: &Machine<f32>) -> EllipseStartGrid {
        let a = m.psi_m * m.lq;
        let b = m.saliency();
        let rho_max = Sqrt::square_root(
            (m.psi_m + m.ld * m.i_max) * (m.psi_m + m.ld * m.i_max)
                + (m.lq * m.i_max) * (m.lq * m.i_max),
        );
        // k_min < 0 for an IPMSM; a surface PM (b = 0) has k ≡ 0 and uses row 0 only.
        let k_min = (b * rho_max / a).min(-f32::EPSILON);
        let last_k = (K_NODES - 1) as f32;
        let last_tau = (TAU_NODES - 1) as f32;
        let tau_cap = mtpv_torque(k_min);
        let mut cosine = [0.0; K_NODES * TAU_NODES];
        let mut tau_m_nodes = [0.0; K_NODES];
        for (i, row) in cosine.chunks_exact_mut(TAU_NODES).enumerate() {
            let k = k_min * i as f32 / last_k;
            let (c_m, tau_m) = (mtpv_cosine(k), mtpv_torque(k));
            tau_m_nodes[i] = tau_m;
            let conic = TorqueConic {
                r2: 1.0,
                a: 1.0,
                b: k,
            };
            // Along a row the root moves from 1 (τ = 0) towards c_m: start each solve at the
            // previous node's root; stop once a Newton step is below 1e-7 (f32 precision).
            let mut previous = 1.0;
            for (j, c) in row.iter_mut().enumerate() {
                let tau = (tau_cap * j as f32 / last_tau).min(tau_m);
                *c = conic.solve(tau * tau, c_m, 1.0, previous, 64, 1e-7);
                previous = *c;
            }
        }
        EllipseStartGrid {
            cosine,
            tau_m: tau_m_nodes,
            k_per_rho: b / a,
            kpos_per_k: last_k / k_min,
            tau_per_nm_inv_rho: m.ld * m.lq / (m.torque_const * a),
            taupos_per_tau: last_tau / tau_cap,
        }
    }

    /// The normalised problem for the torque curve of `torque_abs_nm` (N·m, ≥ 0) and the
    /// flux circle `rho` (Wb), given `inv_rho = 1/ρ`: `(k, τ)` and the bilinearly
    /// interpolated start `c₀`. Never panics; finite inputs give finite outputs.
    #[inline]
    pub fn start(&self, torque_abs_nm: f32, rho: f32, inv_rho: f32) -> NormalisedIntersection {
        let k = rho * self.k_per_rho;
        let tau = torque_abs_nm * self.tau_per_nm_inv_rho * inv_rho;
        let (i, fk) = cell(at_least_zero(k * self.kpos_per_k), K_NODES as i32 - 2);
        let (j, ft) = cell(
            at_least_zero(tau * self.taupos_per_tau),
            TAU_NODES as i32 - 2,
        );
        // The cells are in range by construction; clamping to the last cell against the
        // arrays' constant sizes lets the compiler drop every bounds check.
        let i = i.min(K_NODES - 2);
        let at = (i * TAU_NODES + j).min(K_NODES * TAU_NODES - TAU_NODES - 2);
        let row = |at: usize| lerp(self.cosine[at], self.cosine[at + 1], ft);
        NormalisedIntersection {
            k,
            tau,
            c0: lerp(row(at), row(at + TAU_NODES), fk),
            tau_max: lerp(self.tau_m[i], self.tau_m[i + 1], fk),
        }
    }
}

/// The intersection problem in normalised form (module docs): solve
/// `g(c) = (1 − c²)(1 + k·c)² − τ² = 0` for `c = λd/ρ` right of MTPV.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalisedIntersection {
    /// `k = (Ld − Lq)·ρ/(ψm·Lq)`.
    pub k: f32,
    /// `τ = T·Ld·Lq/((3p/4)·ψm·Lq·ρ)`.
    pub tau: f32,
    /// Start point `c₀`.
    pub c0: f32,
    /// `τ_m(k)`, interpolated between the grid's `k` nodes: the largest `τ` with a root.
    pub tau_max: f32,
}

impl NormalisedIntersection {
    /// Whether the torque is at or beyond the largest on the circle, `τ ≥ τ_m(k)` (as
    /// interpolated, [`Self::tau_max`]): then there is no intersection right of MTPV, the
    /// request is derated, and [`Self::solve`] need not try. Either side of the interpolation
    /// error is safe: a `τ` just beyond the true `τ_m` fails in `solve`, one just below it
    /// takes the bracketed solve.
    #[inline]
    pub fn beyond_mtpv(&self) -> bool {
        self.tau >= self.tau_max
    }

    /// Halley steps `c ← c − 2g·g′/(2g′² − g·g″)` from `c₀`, at most `max_steps`:
    /// `Some(c)` once the predicted error after a step, `|2g′g‴ − 3g″²|·|h|³/(12g′²)`
    /// (the cubic-convergence constant times the step `h` cubed), is at most `tol`, the
    /// point is right of MTPV on the physical branch (`g′ < 0`, `1 + k·c > 0`) and the
    /// Newton step `g/g′` agrees with `h` within a factor 2 (a root, not a near-tangency
    /// without one); `None` otherwise (near the tangency, beyond MTPV, non-finite input).
    #[inline]
    pub fn solve(&self, max_steps: usize, tol: f32) -> Option<f32> {
        // The unit circle: r = 1, torque factor 1 + k·c.
        let conic = TorqueConic {
            r2: 1.0,
            a: 1.0,
            b: self.k,
        };
        let t2 = self.tau * self.tau;
        let mut c = self.c0;
        for _ in 0..max_steps {
            let (g, g1) = conic.residual(c, t2);
            let (g2, g3) = conic.higher_derivatives(c);
            let h = 2.0 * g * g1 / (2.0 * g1 * g1 - g * g2);
            // Right of MTPV on the physical branch the torque falls along the circle.
            let right_branch = g1 < 0.0 && 1.0 + self.k * c > 0.0;
            // Near a root the Newton step g/g′ and the Halley step agree; near a tangency
            // with no root (τ > τ_m) the Halley step is small but the Newton step is not.
            let at_root = g.abs() <= 2.0 * (g1 * h).abs();
            c -= h;
            let h_abs = h.abs();
            let error_bound = (2.0 * g1 * g3 - 3.0 * g2 * g2).abs() * h_abs * h_abs * h_abs;
            if error_bound <= 12.0 * g1 * g1 * tol {
                return (right_branch && at_root).then_some(c);
            }
        }
        None
    }
}
