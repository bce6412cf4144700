//! Flux-map motor files: a motor TOML like the constant-parameter one with `flux_map`
//! (a CSV path relative to the TOML file, [`crate::fluxmap_file`]) instead of `ld`, `lq`,
//! `psi_m`:
//!
//! ```toml
//! name = "pm270l8"
//! flux_map = "pm270l8.csv"
//! poles = 8
//! rs = 0.02                  # ohm
//! i_max = 200.0              # A peak
//! vdc = 400.0                # V
//! rpm_max = 12000.0
//! c_str = 0.0                # optional (default 0)
//! loss_ref_rpm = 3000.0      # required when the CSV has loss columns
//! hyst_exponent = 1.0        # optional (default 1)
//! eddy_exponent = 2.0        # optional (default 2)
//! magnet_exponent = 2.0      # optional (default 2)
//! # without loss columns: c_fe and gamma (eq. 7 on the map's flux), required
//! # voltage_model = "with-ohmic-drop"   # optional
//! ```
use std::path::{Path, PathBuf};

use lmc_core::VoltageModel;
use lmc_core::fluxmap::map::{COLUMNS, NodeData};
use lmc_core::fluxmap::motor::FluxMapMotor;
use lmc_core::fluxmap::params::FluxMapParam;
use lmc_core::fluxmap::params::FluxMapParams;
use self_cell::self_cell;
use toml::{Table, Value};

use std::sync::Arc;

use crate::fluxmap_file::{OwnedFluxMap, beside};
use crate::temperature_maps::{TemperatureMap, TemperatureMaps};
use crate::{AnyMotor, Error, parse_motor};

/// The keys of a flux-map motor file besides the parameters of
/// [`lmc_core::fluxmap::params::FluxMapParam`].
const OTHER_KEYS: [&str; 6] = [
    "name",
    "flux_map",
    "flux_maps",
    "voltage_model",
    "thermal",
    crate::inverter_file::INVERTER_TABLE,
];

struct Owner {
    map: OwnedFluxMap,
    params: FluxMapParams,
    /// The interpolant's corner data per column ([`lmc_core::fluxmap::map::FluxMap::node_data`]).
    nodes: Vec<Vec<NodeData>>,
}

self_cell!(
    struct Cell {
        owner: Owner,
        #[covariant]
        dependent: FluxMapMotor,
    }
);

/// A validated flux-map motor with its name, owning its map.
pub struct NamedFluxMapMotor {
    /// Name.
    pub name: String,
    /// The CSV it was read from.
    pub csv_path: PathBuf,
    /// Non-fatal findings (e.g. the FEA torque disagreeing with the fluxes).
    pub warnings: Vec<String>,
    /// Maps at several magnet temperatures (`[[flux_maps]]`), if the file gave them; the
    /// motor's own map is then theirs at `temp_ref_c` (clamped into their range).
    pub temperature_maps: Option<Arc<TemperatureMaps>>,
    /// Its `[thermal]` table, if the file gave one ([`crate::thermal_file`]).
    pub thermal: Option<crate::thermal_file::ThermalSpec>,
    cell: Cell,
}

impl std::fmt::Debug for NamedFluxMapMotor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NamedFluxMapMotor")
            .field("name", &self.name)
            .field("csv_path", &self.csv_path)
            .field("params", &self.params())
            .finish()
    }
}

impl NamedFluxMapMotor {
    /// Validate `map` with `params`.
    pub fn new(
        name: String,
        csv_path: PathBuf,
        map: OwnedFluxMap,
        params: FluxMapParams,
    ) -> Result<Self, Error> {
        let smoothed = map.smoothed.iter().map(|s| s.to_string());
        let regularized = map.regularized.iter().map(|r| r.to_string());
        let mut warnings: Vec<String> = smoothed
            .chain(regularized)
            .map(|w| format!("{}: {w}", csv_path.display()))
            .collect();
        if let Some(r) = crate::map_findings::reciprocity(&map).filter(|r| r.beyond_noise) {
            warnings.push(format!("{}: {r}", csv_path.display()));
        }
        if let Some((id, iq, fea, computed)) = map.torque_mismatch(params.drive.poles) {
            warnings.push(format!(
                "{}: at (id {id}, iq {iq}) the FEA torque {fea} N·m differs from 3/2·(poles/2)·(psi_d·iq − psi_q·id) = {computed:.4} N·m by more than 1 % of the map's largest torque",
                csv_path.display()
            ));
        }
        let nodes = match map.map() {
            Ok(m) => (0..COLUMNS).map(|c| m.node_data(c).collect()).collect(),
            Err(_) => vec![Vec::new(); COLUMNS],
        };
        let owner = Owner { map, params, nodes };
        let cell = Cell::try_new(owner, |o| {
            let nodes: [&[NodeData]; COLUMNS] = std::array::from_fn(|c| o.nodes[c].as_slice());
            let m = o.map.map()?.with_node_data(nodes)?;
            FluxMapMotor::new(m, o.params)
        })
        .map_err(|source| Error::FluxMapMotor {
            path: csv_path.clone(),
            source,
        })?;
        Ok(NamedFluxMapMotor {
            name,
            csv_path,
            warnings,
            temperature_maps: None,
            thermal: None,
            cell,
        })
    }

    /// A motor over maps at several magnet temperatures: its own map is theirs at
    /// `temp_ref_c` clamped into their range.
    pub fn with_temperature_maps(
        name: String,
        maps: TemperatureMaps,
        params: FluxMapParams,
    ) -> Result<Self, Error> {
        let own = maps.at_clamped(params.drive.temp_ref_c);
        let path = maps.maps()[0].path.clone();
        let mut m = NamedFluxMapMotor::new(name, path, own, params)?;
        m.temperature_maps = Some(Arc::new(maps));
        Ok(m)
    }

    /// The magnet temperatures (°C) the maps cover; all finite temperatures for one map
    /// (its temperature is not known: magnet temperature changes nothing).
    pub fn magnet_range_c(&self) -> (f64, f64) {
        match &self.temperature_maps {
            Some(t) => t.range_c(),
            None => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }

    /// The motor at magnet and winding temperatures `t`: the maps interpolated at the magnet
    /// temperature (one map: unchanged), `rs` at the winding temperature
    /// ([`lmc_core::temperature`]).
    pub fn at_temperature(&self, t: lmc_core::Temperatures) -> Result<Self, Error> {
        use lmc_core::temperature::{self as temp, Which};
        let mut p = self.params();
        p.drive = temp::drive_at_winding(&p.drive, t.winding_c)?;
        let magnet = temp::check(Which::Magnet, t.magnet_c, self.magnet_range_c())?;
        let mut hot = match &self.temperature_maps {
            Some(maps) => NamedFluxMapMotor::new(
                self.name.clone(),
                self.csv_path.clone(),
                maps.at(magnet)?,
                p,
            )?,
            None => NamedFluxMapMotor::new(
                self.name.clone(),
                self.csv_path.clone(),
                self.map().clone(),
                p,
            )?,
        };
        hot.temperature_maps = self.temperature_maps.clone();
        hot.thermal = self.thermal;
        Ok(hot)
    }

    /// The CSV names the motor's files give its maps, from `csv_name` (e.g.
    /// `flux_map.csv`): that name for one map, `flux_map_<T>c.csv` per temperature.
    pub fn map_file_names(&self, csv_name: &str) -> Vec<String> {
        match &self.temperature_maps {
            None => vec![csv_name.to_string()],
            Some(t) => {
                let stem = csv_name.strip_suffix(".csv").unwrap_or(csv_name);
                t.maps()
                    .iter()
                    .map(|m| format!("{stem}_{}c.csv", m.magnet_temp_c))
                    .collect()
            }
        }
    }

    /// The maps' CSV texts, in the order of [`Self::map_file_names`].
    pub fn map_csvs(&self) -> Vec<String> {
        match &self.temperature_maps {
            None => vec![self.map().to_csv()],
            Some(t) => t.maps().iter().map(|m| m.map.to_csv()).collect(),
        }
    }

    /// The motor.
    pub fn motor(&self) -> &FluxMapMotor<'_> {
        self.cell.borrow_dependent()
    }

    /// The map's data.
    pub fn map(&self) -> &OwnedFluxMap {
        &self.cell.borrow_owner().map
    }

    /// The constants.
    pub fn params(&self) -> FluxMapParams {
        self.cell.borrow_owner().params
    }

    /// TOML text of this motor, naming `csv_name` as its map: every parameter of the
    /// table that applies to its iron-loss model, with its unit.
    pub fn to_toml(&self, csv_name: &str) -> String {
        let p = self.params();
        let mut s = format!("name = {:?}\n", self.name);
        if self.temperature_maps.is_none() {
            s += &format!("flux_map = {csv_name:?}\n");
        }
        for &param in FluxMapParam::ALL {
            let Some(v) = p.get(param) else { continue };
            let value = if param.is_count() {
                format!("{}", v as u64)
            } else {
                format!("{v:?}")
            };
            match param.unit() {
                "" => s += &format!("{} = {value}\n", param.name()),
                unit => s += &format!("{} = {value}  # {unit}\n", param.name()),
            }
        }
        if p.drive.voltage_model != VoltageModel::default() {
            s += &format!("voltage_model = {:?}\n", p.drive.voltage_model.name());
        }
        let d = &p.drive;
        s += &crate::inverter_file::inverter_toml(&d.inverter, d.i_max, d.vdc);
        s += &self.thermal.map(|t| t.to_toml()).unwrap_or_default();
        if let Some(t) = &self.temperature_maps {
            for (m, file) in t.maps().iter().zip(self.map_file_names(csv_name)) {
                s += &format!(
                    "\n[[flux_maps]]\nmagnet_temp_c = {:?}\nfile = {file:?}\n",
                    m.magnet_temp_c
                );
            }
        }
        s
    }
}

/// The parameters of a flux-map motor file's `table` (TOML types and unknown keys checked
/// here, the rest by [`FluxMapParams::from_values`]).
fn flux_map_params(table: &Table, has_losses: bool) -> Result<FluxMapParams, String> {
    let known = |k: &str| OTHER_KEYS.contains(&k) || k.parse::<FluxMapParam>().is_ok();
    let names: Vec<&str> = FluxMapParam::NAMES
        .iter()
        .chain(&OTHER_KEYS)
        .copied()
        .collect();
    let mut problems: Vec<String> = table
        .keys()
        .filter(|k| !known(k))
        .map(|k| {
            let hint = lmc_core::vocabulary::did_you_mean(k, FluxMapParam::NAMES)
                .map(|n| format!(", did you mean `{n}`?"))
                .unwrap_or_default();
            format!(
                "unknown key `{k}` for a flux-map motor{hint} (known: {})",
                names.join(", ")
            )
        })
        .collect();
    let mut values = [None; FluxMapParam::ALL.len()];
    for (slot, &param) in values.iter_mut().zip(FluxMapParam::ALL) {
        *slot = match (table.get(param.name()), param.is_count()) {
            (None, _) => None,
            (Some(Value::Integer(i)), _) => Some(*i as f64),
            (Some(Value::Float(f)), false) => Some(*f),
            (Some(v), true) => {
                problems.push(format!(
                    "`{}` must be an even whole number >= 2 (got {v})",
                    param.name()
                ));
                None
            }
            (Some(v), false) => {
                problems.push(format!(
                    "`{}` must be a number (got {} {v})",
                    param.name(),
                    v.type_str()
                ));
                None
            }
        };
    }
    if !problems.is_empty() {
        return Err(crate::error::joined(problems));
    }
    let voltage_model = match table.get("voltage_model") {
        None => VoltageModel::default(),
        Some(Value::String(s)) => s
            .parse()
            .map_err(|e| format!("`voltage_model`: {e} (got {s:?})"))?,
        Some(v) => return Err(format!("`voltage_model` must be a string (got {v})")),
    };
    let index = |p: FluxMapParam| FluxMapParam::ALL.iter().position(|&q| q == p);
    let mut params = FluxMapParams::from_values(
        |p| index(p).and_then(|k| values[k]),
        voltage_model,
        has_losses,
    )
    .map_err(|e| e.to_string())?;
    let d = &mut params.drive;
    d.inverter = crate::inverter_file::read_inverter(table, d.i_max, d.vdc)?;
    Ok(params)
}

/// Parse a motor file of either kind; `path` names it and anchors the map's relative path.
pub fn parse_motor_spec(text: &str, path: &Path) -> Result<AnyMotor, Error> {
    parse_motor_spec_with(text, path, OwnedFluxMap::read)
}

/// Parse a motor file of either kind whose flux maps come as CSV texts, `(file name as the
/// TOML gives it, text)`, not from files: how a motor travels as plain text (pickling, remote
/// workers). One map and one text: the text is that map whatever its name. The motor then
/// names its maps `path`'s siblings, as if read from disk.
pub fn parse_motor_spec_texts(
    text: &str,
    csvs: &[(String, String)],
    path: &Path,
) -> Result<AnyMotor, Error> {
    parse_motor_spec_with(text, path, |p| {
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        let csv = match csvs {
            [(_, only)] => Some(only),
            _ => csvs.iter().find(|(n, _)| n == name).map(|(_, t)| t),
        };
        match csv {
            Some(csv) => OwnedFluxMap::parse(csv, p),
            None => Err(Error::FluxMapFile {
                path: p.to_path_buf(),
                message: "no CSV text given for this map".into(),
            }),
        }
    })
}

/// The `[[flux_maps]]` entries of a motor file: `(magnet_temp_c, file)`.
fn temperature_entries(value: &Value) -> Result<Vec<(f64, String)>, String> {
    let Value::Array(items) = value else {
        return Err("`flux_maps` must be an array of tables `[[flux_maps]]` with `magnet_temp_c` and `file`".into());
    };
    items
        .iter()
        .map(|item| {
            let Value::Table(t) = item else {
                return Err(
                    "each `[[flux_maps]]` entry is a table with `magnet_temp_c` and `file`".into(),
                );
            };
            if let Some(k) = t
                .keys()
                .find(|k| !["magnet_temp_c", "file"].contains(&k.as_str()))
            {
                return Err(format!(
                    "unknown key `{k}` in `[[flux_maps]]` (known: magnet_temp_c, file)"
                ));
            }
            let temp = match t.get("magnet_temp_c") {
                Some(Value::Float(f)) => *f,
                Some(Value::Integer(i)) => *i as f64,
                other => {
                    return Err(format!(
                        "`[[flux_maps]]` needs `magnet_temp_c`, a number (°C) (got {other:?})"
                    ));
                }
            };
            match t.get("file") {
                Some(Value::String(f)) => Ok((temp, f.clone())),
                other => Err(format!(
                    "`[[flux_maps]]` needs `file`, a CSV path string (got {other:?})"
                )),
            }
        })
        .collect()
}

/// [`parse_motor_spec`] with the flux maps read by `read_map` from their paths.
fn parse_motor_spec_with(
    text: &str,
    path: &Path,
    mut read_map: impl FnMut(&Path) -> Result<OwnedFluxMap, Error>,
) -> Result<AnyMotor, Error> {
    let bad = |message: String| Error::MotorFile {
        path: path.to_path_buf(),
        message,
    };
    let table: Table = match text.parse() {
        Ok(t) => t,
        Err(_) => return parse_motor(text, path).map(AnyMotor::from),
    };
    let (one, several) = (table.get("flux_map"), table.get("flux_maps"));
    if one.is_none() && several.is_none() {
        return parse_motor(text, path).map(AnyMotor::from);
    }
    if one.is_some() && several.is_some() {
        return Err(bad("give `flux_map` (one map) or `[[flux_maps]]` (maps at several magnet temperatures), not both".into()));
    }
    let name = match table.get("name") {
        Some(Value::String(s)) if !s.trim().is_empty() && !s.contains(['/', '\\']) => s.clone(),
        _ => {
            return Err(bad(
                "`name` must be a non-empty string without path separators".into(),
            ));
        }
    };
    let motor = match (one, several) {
        (Some(Value::String(csv)), _) => {
            let csv_path = beside(path, csv);
            let map = read_map(&csv_path)?;
            let params = flux_map_params(&table, map.has_losses()).map_err(bad)?;
            NamedFluxMapMotor::new(name, csv_path, map, params)
        }
        (Some(v), _) => return Err(bad(format!("`flux_map` must be a path string (got {v})"))),
        (None, several) => {
            let Some(v) = several else {
                return Err(bad("no flux map".into()));
            };
            let mut maps = Vec::new();
            for (magnet_temp_c, file) in temperature_entries(v).map_err(bad)? {
                let map_path = beside(path, &file);
                let map = read_map(&map_path)?;
                maps.push(TemperatureMap {
                    magnet_temp_c,
                    path: map_path,
                    map,
                });
            }
            let maps = TemperatureMaps::new(maps, path)?;
            let params = flux_map_params(&table, maps.maps()[0].map.has_losses()).map_err(bad)?;
            NamedFluxMapMotor::with_temperature_maps(name, maps, params)
        }
    };
    let thermal = crate::thermal_file::read_thermal(&table).map_err(bad)?;
    motor
        .map(|mut m| {
            m.thermal = thermal;
            AnyMotor::FluxMap(std::sync::Arc::new(m))
        })
        .map_err(|e| match e {
            // A parameter out of its rule is the motor file's key, not the map's.
            Error::FluxMapMotor {
                source: source @ lmc_core::FluxMapError::BadParameter { .. },
                ..
            } => Error::FluxMapMotor {
                path: path.to_path_buf(),
                source,
            },
            e => e,
        })
}

/// Read a motor file of either kind.
pub fn load_motor_spec(path: &Path) -> Result<AnyMotor, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_motor_spec(&text, path)
}
