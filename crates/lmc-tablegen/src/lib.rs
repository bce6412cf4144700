//! lmc-tablegen: generates loss-minimizing current tables on a PC (issue 3 fills this in).
pub use lmc_core;
