//! # lmc-io
//!
//! The std layer below every lmc tool: motor TOML files read and written from the core's
//! one parameter table ([`lmc_core::params`]), tables that own their data, and
//! whole-or-nothing file writes. `lmc-tablegen`, `lmc-sim`, `lmc-py` and the fuzz targets
//! stand on `lmc-core` and this crate.
//!
//! | module | content |
//! |---|---|
//! | [`motor_file`] | the motor TOML format, presets, [`NamedMotor`] |
//! | [`owned`] | [`owned::OwnedTable`]: a validated table owning its data |
//! | [`atomic`] | [`atomic::write_atomic`]: temporary file + rename |
pub mod atomic;
pub mod error;
pub mod motor_file;
pub mod owned;

pub use error::Error;
pub use motor_file::{NamedMotor, load_motor, parse_motor, preset};
