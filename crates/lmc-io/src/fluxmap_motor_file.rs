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

use lmc_core::DriveParams;
use lmc_core::VoltageModel;
use lmc_core::fluxmap::{COLUMNS, NodeData};
use lmc_core::fluxmap_motor::{FluxMapMotor, FluxMapParams, IronLoss};
use self_cell::self_cell;
use toml::{Table, Value};

use crate::fluxmap_file::{OwnedFluxMap, beside};
use crate::{Error, NamedMotor, parse_motor};

/// The keys of a flux-map motor file: (key, required, default).
pub const KEYS: [(&str, Option<f64>); 14] = [
    ("name", None),
    ("flux_map", None),
    ("poles", None),
    ("rs", None),
    ("i_max", None),
    ("vdc", None),
    ("rpm_max", None),
    ("c_str", Some(0.0)),
    ("loss_ref_rpm", None),
    ("hyst_exponent", Some(1.0)),
    ("eddy_exponent", Some(2.0)),
    ("magnet_exponent", Some(2.0)),
    ("c_fe", None),
    ("gamma", None),
];

struct Owner {
    map: OwnedFluxMap,
    params: FluxMapParams,
    /// The interpolant's corner data per column ([`lmc_core::fluxmap::FluxMap::node_data`]).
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
        let mut warnings = Vec::new();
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
            cell,
        })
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

    /// TOML text of this motor, naming `csv_name` as its map.
    pub fn to_toml(&self, csv_name: &str) -> String {
        let p = self.params();
        let mut s = format!("name = {:?}\nflux_map = {:?}\n", self.name, csv_name);
        s += &format!(
            "poles = {}\nrs = {:?}  # ohm\ni_max = {:?}  # A peak\nvdc = {:?}  # V\nrpm_max = {:?}  # rpm\nc_str = {:?}\n",
            p.drive.poles, p.drive.rs, p.drive.i_max, p.drive.vdc, p.drive.rpm_max, p.drive.c_str
        );
        match p.iron {
            IronLoss::Maps { ref_rpm, exponents } => {
                s += &format!(
                    "loss_ref_rpm = {ref_rpm:?}\nhyst_exponent = {:?}\neddy_exponent = {:?}\nmagnet_exponent = {:?}\n",
                    exponents[0], exponents[1], exponents[2]
                )
            }
            IronLoss::Steinmetz { c_fe, gamma } => {
                s += &format!("c_fe = {c_fe:?}\ngamma = {gamma:?}\n")
            }
        }
        if p.drive.voltage_model != VoltageModel::default() {
            s += &format!("voltage_model = {:?}\n", p.drive.voltage_model.name());
        }
        s
    }
}

/// Either kind of motor file.
#[derive(Debug)]
pub enum MotorSpec {
    /// Constant parameters (the paper's model).
    Constant(NamedMotor),
    /// A flux map.
    FluxMap(NamedFluxMapMotor),
}

impl MotorSpec {
    /// The motor's name.
    pub fn name(&self) -> &str {
        match self {
            MotorSpec::Constant(m) => &m.name,
            MotorSpec::FluxMap(m) => &m.name,
        }
    }
}

fn number(table: &Table, key: &str, default: Option<f64>) -> Result<Option<f64>, String> {
    match table.get(key) {
        None => Ok(default),
        Some(Value::Integer(i)) => Ok(Some(*i as f64)),
        Some(Value::Float(f)) => Ok(Some(*f)),
        Some(v) => Err(format!(
            "`{key}` must be a number (got {} {v})",
            v.type_str()
        )),
    }
}

fn required(table: &Table, key: &str) -> Result<f64, String> {
    number(table, key, None)?.ok_or_else(|| format!("missing key `{key}`"))
}

fn flux_map_params(table: &Table, has_losses: bool) -> Result<FluxMapParams, String> {
    if let Some(k) = table
        .keys()
        .find(|k| *k != "voltage_model" && !KEYS.iter().any(|(n, _)| n == k))
    {
        let known: Vec<&str> = KEYS.iter().map(|k| k.0).collect();
        return Err(format!(
            "unknown key `{k}` for a flux-map motor (known: {}, voltage_model)",
            known.join(", ")
        ));
    }
    let poles = match table.get("poles") {
        Some(Value::Integer(i)) if *i >= 2 && *i % 2 == 0 && *i <= i64::from(u32::MAX) => *i as u32,
        Some(v) => {
            return Err(format!(
                "`poles` must be an even whole number >= 2 (got {v})"
            ));
        }
        None => return Err("missing key `poles`".into()),
    };
    let iron = if has_losses {
        for k in ["c_fe", "gamma"] {
            if table.contains_key(k) {
                return Err(format!(
                    "`{k}` is for maps without loss columns; this map has p_hyst_w, p_eddy_w, p_magnet_w"
                ));
            }
        }
        let ref_rpm = number(table, "loss_ref_rpm", None)?
            .ok_or("missing key `loss_ref_rpm`: the map has loss columns, at which speed (rpm)?")?;
        let e = |k: &str, d: f64| number(table, k, Some(d)).map(|v| v.unwrap_or(d));
        IronLoss::Maps {
            ref_rpm,
            exponents: [
                e("hyst_exponent", 1.0)?,
                e("eddy_exponent", 2.0)?,
                e("magnet_exponent", 2.0)?,
            ],
        }
    } else {
        if table.contains_key("loss_ref_rpm") {
            return Err(
                "`loss_ref_rpm` needs loss columns (p_hyst_w, p_eddy_w, p_magnet_w) in the map"
                    .into(),
            );
        }
        IronLoss::Steinmetz {
            c_fe: required(table, "c_fe")?,
            gamma: required(table, "gamma")?,
        }
    };
    let voltage_model = match table.get("voltage_model") {
        None => VoltageModel::default(),
        Some(Value::String(s)) => s
            .parse()
            .map_err(|e| format!("`voltage_model`: {e} (got {s:?})"))?,
        Some(v) => return Err(format!("`voltage_model` must be a string (got {v})")),
    };
    Ok(FluxMapParams {
        iron,
        drive: DriveParams {
            poles,
            rs: required(table, "rs")?,
            i_max: required(table, "i_max")?,
            vdc: required(table, "vdc")?,
            rpm_max: required(table, "rpm_max")?,
            c_str: number(table, "c_str", Some(0.0))?.unwrap_or(0.0),
            voltage_model,
        },
    })
}

/// Parse a motor file of either kind; `path` names it and anchors the map's relative path.
pub fn parse_motor_spec(text: &str, path: &Path) -> Result<MotorSpec, Error> {
    parse_motor_spec_with(text, path, OwnedFluxMap::read)
}

/// Parse a motor file of either kind whose flux map (if it names one) comes as CSV text
/// `csv`, not from a file: how a motor travels as plain text (pickling, remote workers). The
/// motor then names the map `path`'s sibling as given in the file, as if read from disk.
pub fn parse_motor_spec_texts(text: &str, csv: &str, path: &Path) -> Result<MotorSpec, Error> {
    parse_motor_spec_with(text, path, |p| OwnedFluxMap::parse(csv, p))
}

/// [`parse_motor_spec`] with the flux map read by `read_map` from its path.
fn parse_motor_spec_with(
    text: &str,
    path: &Path,
    read_map: impl FnOnce(&Path) -> Result<OwnedFluxMap, Error>,
) -> Result<MotorSpec, Error> {
    let bad = |message: String| Error::MotorFile {
        path: path.to_path_buf(),
        message,
    };
    let table: Table = match text.parse() {
        Ok(t) => t,
        Err(_) => return parse_motor(text, path).map(MotorSpec::Constant),
    };
    let Some(map_value) = table.get("flux_map") else {
        return parse_motor(text, path).map(MotorSpec::Constant);
    };
    let Value::String(csv) = map_value else {
        return Err(bad(format!(
            "`flux_map` must be a path string (got {map_value})"
        )));
    };
    let name = match table.get("name") {
        Some(Value::String(s)) if !s.trim().is_empty() && !s.contains(['/', '\\']) => s.clone(),
        _ => {
            return Err(bad(
                "`name` must be a non-empty string without path separators".into(),
            ));
        }
    };
    let csv_path = beside(path, csv);
    let map = read_map(&csv_path)?;
    let params = flux_map_params(&table, map.has_losses()).map_err(bad)?;
    NamedFluxMapMotor::new(name, csv_path, map, params).map(MotorSpec::FluxMap)
}

/// Read a motor file of either kind.
pub fn load_motor_spec(path: &Path) -> Result<MotorSpec, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_motor_spec(&text, path)
}
