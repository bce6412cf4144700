//! **lmc** — loss-minimizing current control for IPMSM traction drives.
//!
//! This umbrella crate re-exports the workspace's crates and owns the top-level
//! `benches/` and cross-crate `tests/`.
pub use lmc_core as core;
