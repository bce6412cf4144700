//! lmc-py: Python bindings (issue 5 fills this in).
pub use lmc_core;
