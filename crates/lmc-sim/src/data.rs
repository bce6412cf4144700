//! The drive data the simulator needs, built in: the four drive cycles of `data/cycles`, the
//! FCEV of `data/vehicle_fcev.toml` and the fuel-cell stack of `data/fuel_cell_stack.toml`
//! (provenance in `data/README.md`). Built into the binary so that `lmc-sim`, the Python
//! package and a sweep's remote workers need no data folder; a folder given instead is read
//! file by file with the same parsers.
use std::path::{Path, PathBuf};

use crate::Error;
use crate::dclink::FuelCell;
use crate::vehicle::{Cycle, Vehicle};

/// The cycles: name, file in `cycles/`, built-in text.
pub const CYCLES: [(&str, &str, &str); 4] = [
    (
        "wltc3b",
        "wltc_class3b.csv",
        include_str!("../../../data/cycles/wltc_class3b.csv"),
    ),
    (
        "udds",
        "udds.csv",
        include_str!("../../../data/cycles/udds.csv"),
    ),
    (
        "hwfet",
        "hwfet.csv",
        include_str!("../../../data/cycles/hwfet.csv"),
    ),
    (
        "us06",
        "us06.csv",
        include_str!("../../../data/cycles/us06.csv"),
    ),
];

/// The built-in vehicle file's text.
pub const VEHICLE_TOML: &str = include_str!("../../../data/vehicle_fcev.toml");

/// The built-in fuel-cell stack file's text.
pub const FUEL_CELL_TOML: &str = include_str!("../../../data/fuel_cell_stack.toml");

/// Where drive data come from.
#[derive(Clone, Copy, Debug, Default)]
pub enum DataSource<'a> {
    /// The built-in copies of `data/`.
    #[default]
    Builtin,
    /// A folder laid out like `data/` (`cycles/*.csv`, `vehicle_fcev.toml`, `fuel_cell_stack.toml`).
    Dir(&'a Path),
}

impl DataSource<'_> {
    /// The cycle `name` (wltc3b, udds, hwfet, us06).
    pub fn cycle(&self, name: &str) -> Result<Cycle, Error> {
        let &(_, file, text) = CYCLES
            .iter()
            .find(|c| c.0 == name)
            .ok_or_else(|| Error::Input {
                message: format!("unknown cycle `{name}` (known: wltc3b, udds, hwfet, us06)"),
            })?;
        match self {
            DataSource::Builtin => Cycle::parse(name, text, &builtin(&format!("cycles/{file}"))),
            DataSource::Dir(d) => Cycle::load(name, &d.join("cycles").join(file)),
        }
    }

    /// The vehicle.
    pub fn vehicle(&self) -> Result<Vehicle, Error> {
        match self {
            DataSource::Builtin => Vehicle::parse(VEHICLE_TOML, &builtin("vehicle_fcev.toml")),
            DataSource::Dir(d) => Vehicle::load(&d.join("vehicle_fcev.toml")),
        }
    }

    /// The fuel-cell stack.
    pub fn fuel_cell(&self) -> Result<FuelCell, Error> {
        match self {
            DataSource::Builtin => {
                FuelCell::parse(FUEL_CELL_TOML, &builtin("fuel_cell_stack.toml"))
            }
            DataSource::Dir(d) => FuelCell::load(&d.join("fuel_cell_stack.toml")),
        }
    }
}

/// How errors name a built-in file.
fn builtin(file: &str) -> PathBuf {
    PathBuf::from(format!("<built-in data>/{file}"))
}
