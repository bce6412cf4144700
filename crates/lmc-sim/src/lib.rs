//! lmc-sim: drive simulation of the paper's experiments (issue 4 fills this in).
pub use lmc_core;
