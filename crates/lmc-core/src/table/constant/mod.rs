//! The constant-parameter per-tick table: `layout`, `lookup`, and its ellipse pieces
//! [`conic`], [`ellipse_start`]; its offline fill is [`crate::constant::fill`].
//!
//! The loss-minimizing current table for flash, and the per-tick lookup with the run-time
//! DC-link voltage correction (paper §3.1–3.2, Figs. 2 and 4).
//!
//! # Layout (chosen for accuracy per byte)
//!
//! * Speed axis: `n_speed` points spaced evenly over `0 ..= rpm_max` (mechanical rpm);
//!   negative speeds use `|speed|` (the model is even in ω).
//! * Torque axis **normalised to the envelope**: `τ = |T|/T_max(speed)`, `n_torque` points
//!   spaced evenly over `0 ..= 1`, so every node is a reachable operating point.
//! * Stored: `tmax_nm[n_speed]` (the maximum torque at each speed node at the table's
//!   `vdc`) and `id_a[n_speed × n_torque]` (row-major by speed): the **interior optimum**
//!   `id*` of algorithm A1 (the quartic's root), not yet moved to the limits. It is a smooth
//!   function of torque and speed, so bilinear interpolation of it is accurate, and it does
//!   not depend on the DC-link voltage. The q current is computed from the torque
//!   equation, `iq = T/((3p/4)·u(id))`, so the commanded torque is met exactly.
//!
//! The paper stores the optimum already moved onto the 240 V ellipse and corrects it on
//! line when Vdc drops; here the same on-line step (the exact A2) does both jobs, so the
//! boundary optimum is exact at every Vdc instead of interpolated across the kink where the
//! voltage limit becomes active. With the paper's choice the 64 × 32 table's worst excess
//! loss was several percent (near MTPV at 240 V); this one's accuracy is asserted in
//! `tests/table.rs` (`default_table_meets_the_accuracy_targets`) and in the random-family test of
//! `lmc-tablegen`.
//!
//! The default layout ([`TableLayout::DEFAULT`], 64 × 32) takes 8448 bytes of f32 data.
//!
//! # Per tick ([`Table::lookup`])
//!
//! 1. Sanitise inputs (NaN/∞ torque → 0; NaN/∞ speed → `rpm_max` with zero torque;
//!    `vdc` NaN/∞/≤ 0 → 0 V), each flagged.
//! 2. Bilinear lookup of `id*` over (speed, τ), `iq` from the torque equation.
//! 3. Check the point against the current circle and the voltage ellipse at the *actual*
//!    speed and DC-link voltage. The loss along the torque curve is convex and the
//!    feasible part of the curve is one interval ([`crate::constant::boundary`]), so if the point
//!    is outside, the optimum is the nearest feasible point of the same torque curve:
//!    * torque beyond the actual envelope → the envelope point, flagged `DERATED`;
//!    * outside the ellipse → the exact intersection of the torque curve with the ellipse
//!      (the paper's A2, made exact). Fast path: a start point tabulated over the
//!      normalised problem, from the inputs alone, and usually one Halley step
//!      ([`crate::table::ellipse_start`]); if that does not converge (near MTPV) or lands outside
//!      the circle, the bracketed [`crate::table::conic::TorqueConic::solve`] below;
//!    * outside the circle → the same on the circle.
//!
//! Every output is inside the circle and the ellipse shrunk by [`LIMIT_MARGIN`]
//! (except when no such point exists: `UNREACHABLE`). Work is bounded: the fast path's
//! at most [`FAST_HALLEY_STEPS`] steps, then at most three conic solves of at most
//! [`CONIC_ITERATIONS`] Newton steps each, and a few square roots.
pub mod conic;
pub mod ellipse_start;
mod layout;
mod lookup;

pub use layout::{MAX_SPEED_NODES, MAX_TORQUE_NODES, Stored, TableHeader, TableLayout};
pub(crate) use lookup::check_voltage_factors;
pub use lookup::{
    CONIC_ITERATIONS, CONIC_TOLERANCE, FAST_HALLEY_STEPS, FAST_TOLERANCE, LIMIT_MARGIN, Table,
};
