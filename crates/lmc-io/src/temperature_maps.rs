//! Flux maps at two or more magnet temperatures on one current grid (a flux-map motor file's
//! `[[flux_maps]]`), interpolated linearly in temperature between the two that bracket it
//! ([`lmc_core::temperature`]).
use std::path::PathBuf;

use lmc_core::temperature::{self, TemperatureError, Which};

use crate::{Error, OwnedFluxMap};

/// One map and the magnet temperature it holds.
#[derive(Clone, Debug, PartialEq)]
pub struct TemperatureMap {
    /// Magnet temperature (°C).
    pub magnet_temp_c: f64,
    /// The CSV it was read from.
    pub path: PathBuf,
    /// The map.
    pub map: OwnedFluxMap,
}

/// Maps at strictly increasing magnet temperatures, all on one grid.
#[derive(Clone, Debug, PartialEq)]
pub struct TemperatureMaps {
    maps: Vec<TemperatureMap>,
}

impl TemperatureMaps {
    /// Check and wrap `maps` (in the file's order): at least two, temperatures finite and
    /// strictly increasing, every map on the first one's grid with its columns. `file` names
    /// the motor file in errors; a map on another grid is an error naming that map's file.
    pub fn new(maps: Vec<TemperatureMap>, file: &std::path::Path) -> Result<Self, Error> {
        let bad = |message: String| Error::MotorFile {
            path: file.to_path_buf(),
            message,
        };
        if maps.len() < 2 {
            return Err(bad(format!(
                "`[[flux_maps]]` needs maps at two or more magnet temperatures (got {}); one map: `flux_map = \"file.csv\"`",
                maps.len()
            )));
        }
        for pair in maps.windows(2) {
            let (a, b) = (pair[0].magnet_temp_c, pair[1].magnet_temp_c);
            if !(a.is_finite() && b.is_finite() && a < b) {
                return Err(bad(format!(
                    "`[[flux_maps]]` magnet temperatures must be finite and strictly increasing (got {a} then {b} °C)"
                )));
            }
        }
        let first = &maps[0];
        if let Some(other) = maps[1..].iter().find(|m| !m.map.same_grid(&first.map)) {
            return Err(Error::FluxMapFile {
                path: other.path.clone(),
                message: format!(
                    "this map's current grid or columns differ from {}'s: maps at several magnet temperatures need one grid",
                    first.path.display()
                ),
            });
        }
        Ok(TemperatureMaps { maps })
    }

    /// The maps, coldest first.
    pub fn maps(&self) -> &[TemperatureMap] {
        &self.maps
    }

    /// The magnet temperatures the maps cover (°C).
    pub fn range_c(&self) -> (f64, f64) {
        let n = self.maps.len();
        (self.maps[0].magnet_temp_c, self.maps[n - 1].magnet_temp_c)
    }

    /// The map at `magnet_temp_c`: linear in temperature between the two maps that bracket
    /// it; an error outside the maps' range.
    pub fn at(&self, magnet_temp_c: f64) -> Result<OwnedFluxMap, TemperatureError> {
        let t = temperature::check(Which::Magnet, magnet_temp_c, self.range_c())?;
        let k = self.maps[1..]
            .iter()
            .position(|m| t <= m.magnet_temp_c)
            .unwrap_or(self.maps.len() - 2);
        let (a, b) = (&self.maps[k], &self.maps[k + 1]);
        let w = (t - a.magnet_temp_c) / (b.magnet_temp_c - a.magnet_temp_c);
        Ok(a.map.blend(&b.map, w))
    }

    /// The map at `magnet_temp_c` clamped into the maps' range.
    pub fn at_clamped(&self, magnet_temp_c: f64) -> OwnedFluxMap {
        let (lo, hi) = self.range_c();
        let t = if magnet_temp_c.is_finite() {
            magnet_temp_c.clamp(lo, hi)
        } else {
            lo
        };
        match self.at(t) {
            Ok(m) => m,
            Err(_) => self.maps[0].map.clone(),
        }
    }
}

/// Maps at `temps_c` (°C, ≥ 2, increasing) made from one map `map` taken at `temp_ref_c` by
/// scaling its magnet flux `psi_m_wb` (its ψd at zero current):
/// `ψd(id, iq, θ) = ψd(id, iq) + ψm·α_ψ·(θ − θref)`, ψq and the loss columns unchanged (the FEA torque, which no longer
/// matches, is dropped). What a designer does with one FEA map and a magnet's datasheet
/// coefficient `coeff` (1/K); `file` names the motor in errors.
pub fn from_magnet_coefficient(
    map: &OwnedFluxMap,
    psi_m: f64,
    (coeff, temp_ref_c): (f64, f64),
    temps_c: &[f64],
    file: &std::path::Path,
) -> Result<TemperatureMaps, Error> {
    let maps = temps_c
        .iter()
        .map(|&t| {
            let mut m = map.clone();
            m.torque_nm = None;
            let shift = psi_m * coeff * (t - temp_ref_c);
            m.psi_d_wb.iter_mut().for_each(|p| *p += shift);
            TemperatureMap {
                magnet_temp_c: t,
                path: file.with_extension(format!("{t}c.csv")),
                map: m,
            }
        })
        .collect();
    TemperatureMaps::new(maps, file)
}

/// Check the magnet temperatures (°C) of a table set against what the set and the motor
/// take: 2 ..= 16 of them, strictly increasing, within `range_c` (the motor's magnet range) —
/// before any work is done; the message names the first value at fault.
pub fn check_set_temperatures(temps: &[f64], range_c: (f64, f64)) -> Result<(), String> {
    let max = lmc_core::image::set::MAX_SLICES;
    if !(2..=max).contains(&temps.len()) {
        return Err(format!(
            "a table set takes 2 ..= {max} temperatures (got {})",
            temps.len()
        ));
    }
    for (k, &t) in temps.iter().enumerate() {
        if !(range_c.0..=range_c.1).contains(&t) {
            return Err(format!(
                "{t} °C is outside the motor's magnet range {} ..= {} °C",
                range_c.0, range_c.1
            ));
        }
        if k > 0 && t <= temps[k - 1] {
            return Err(format!(
                "{t} °C does not follow {} °C: the temperatures must increase",
                temps[k - 1]
            ));
        }
    }
    Ok(())
}

/// A command line's list of temperatures (°C), comma-separated (`-40,20,80,150`); an error
/// names the entry that is not a number. Order and range: [`check_set_temperatures`].
pub fn parse_temperature_list(list: &str) -> Result<Vec<f64>, String> {
    list.split(',')
        .map(|t| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| format!("`{}` is not a temperature (°C)", t.trim()))
        })
        .collect()
}
