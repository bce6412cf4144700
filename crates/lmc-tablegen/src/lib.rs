//! # lmc-tablegen
//!
//! The PC side of lmc: generate a loss-minimizing current table for a motor with the
//! core's exact method (quartic of eq. 17 + exact boundary), cross-check it against an
//! independent convex (SOCP) solve with all inequality constraints (clarabel) and against
//! the paper's scanning method, export it for firmware (Rust, C, binary) and plotting
//! (CSV), and fit the loss coefficients to measurements (least squares with faer).
//!
//! | module | content |
//! |---|---|
//! | [`generate`] | the grid of exact operating points and the per-tick table, either kind (rayon) |
//! | [`job`] | the main job as stages: make → check → files → write |
//! | [`kkt`] | one operating point as a scaled SOCP (clarabel) with a dual lower bound (constant parameters) |
//! | [`certificate`] | the KKT check: feasibility + certified loss gap per point (constant parameters) |
//! | [`scan`] | the paper's scanning check (constant parameters) |
//! | [`dense_scan`] | the dense two-level scan of any kind through the machine seam |
//! | [`check`] | both checks over a table, and their summaries |
//! | [`family`] | a documented random family of plausible motors, for tests |
//! | [`efficiency`] | the efficiency map (Fig. 12), either kind |
//! | [`ratings`] | the electro-thermal ratings: S1 per efficiency-map speed, the report's S1/60/30/10 s curves |
//! | [`loss_split`] | copper / iron / stray / inverter loss at the corner and top speed, and the loss-model sanity rules |
//! | [`export`] | CSV, Rust, C and binary exports |
//! | [`report`] | `report.html`: plots of the table, the map and the checks (plotters SVG) |
//! | [`fit`] | loss-coefficient fitting (faer) |
//! | [`synth`] | `tablegen synth`: the test kit's analytic saturated machine as motor files |
//! | [`tick_check`] | the per-tick table judged on the motor's own model (random requests, limits, torque, excess loss) |
//! | [`temperature_check`] | a table set judged at and between its slices' temperatures |
//! | [`error`] | [`Error`]: every failure of the tool |
pub mod certificate;
pub mod check;
pub mod dense_scan;
pub mod efficiency;
pub mod error;
pub mod export;
pub mod family;
pub mod fit;
pub mod generate;
pub mod job;
pub mod kkt;
pub mod loss_split;
pub mod ratings;
pub mod report;
pub mod scan;
pub mod synth;
pub mod temperature_check;
pub mod tick_check;

pub use error::Error;
pub use lmc_core;
pub use lmc_io::{self, NamedMotor};
