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
//! | [`owned`] | tables owning their data: [`OwnedAnyTable`] (either kind), [`OwnedTables`] (one table or a set over magnet temperature) |
//! | [`any_motor`] | [`AnyMotor`]: either kind behind one set of solver calls |
//! | [`atomic`] | [`atomic::write_atomic`]: temporary file + rename |
//! | [`fluxmap_file`] | flux-map CSV files: grid, mirroring, validation |
//! | [`map_findings`] | what a user's flux map looks like: noise, regularisation, torque column, halves |
//! | [`smooth`] | measurement noise in a flux map: the Whittaker smoother, λ by cross-validation, and what it changed |
//! | [`monotone`] | measurement noise in a flux map: the least-squares monotone fit and what it changed |
//! | [`fluxmap_motor_file`] | flux-map motor TOML files; either kind's file read into an [`AnyMotor`] |
//! | [`temperature_maps`] | flux maps at several magnet temperatures |
//! | [`thermal_file`] | the `[thermal]` table of a motor file |
//! | [`ratings`] | the S1 and short-time envelopes of a motor with its `[thermal]` table |
//! | [`estimator`] | the magnet-temperature estimator for either kind: its flux model, heat from the loss model, offline runs on logs |
//! | [`inverter_file`] | the `[inverter]` table of a motor file |
//! | [`error`] | [`Error`]: every failure of this layer |
pub mod any_motor;
pub mod atomic;
pub mod error;
pub mod estimator;
pub mod fluxmap_file;
pub mod fluxmap_motor_file;
pub mod inverter_file;
pub mod map_findings;
pub mod monotone;
pub mod motor_file;
pub mod owned;
pub mod ratings;
pub mod smooth;
pub mod temperature_maps;
pub mod thermal_file;

pub use any_motor::AnyMotor;
pub use error::Error;
pub use fluxmap_file::OwnedFluxMap;
pub use fluxmap_motor_file::{
    NamedFluxMapMotor, load_motor_spec, parse_motor_spec, parse_motor_spec_texts,
};
pub use lmc_core::table::PerTickTable;
pub use motor_file::{NamedMotor, load_motor, parse_motor, preset};
pub use owned::{OwnedAnyTable, OwnedTables};
