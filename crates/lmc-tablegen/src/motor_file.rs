//! The motor TOML format: flat keys in SI units, named as the Python keyword arguments.
//!
//! ```toml
//! name = "paper-fcev"
//! ld = 375e-6        # H
//! lq = 835e-6        # H
//! rs = 9.5e-3        # ohm
//! psi_m = 0.074      # Wb
//! poles = 6          # poles, not pole pairs
//! i_max = 400.0      # A, peak
//! vdc = 240.0        # V, the largest DC-link voltage the table is made for
//! c_fe = 2.1e-2      # iron-loss coefficient (eq. 7)
//! c_str = 3.0e-8     # stray-loss coefficient (eq. 8)
//! gamma = 1.5        # iron-loss speed exponent (eq. 7)
//! rpm_max = 11000.0  # rpm
//! # voltage_model = "no-ohmic-drop"   # optional: or "with-ohmic-drop"
//! ```
//!
//! Every key but `voltage_model` is required; unknown keys are errors.
use std::path::{Path, PathBuf};

use lmc_core::{Motor, MotorParams, VoltageModel};
use serde::{Deserialize, Serialize};

use crate::Error;

/// Voltage-limit model as spelled in TOML.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VoltageModelName {
    /// [`VoltageModel::NoOhmicDrop`] (the paper's).
    #[default]
    NoOhmicDrop,
    /// [`VoltageModel::WithOhmicDrop`].
    WithOhmicDrop,
}

/// The contents of a motor TOML file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorFile {
    /// Motor name (used for output folder names).
    pub name: String,
    /// d-axis inductance (H).
    pub ld: f64,
    /// q-axis inductance (H).
    pub lq: f64,
    /// Stator resistance (Ω).
    pub rs: f64,
    /// Magnet flux linkage (Wb).
    pub psi_m: f64,
    /// Number of poles.
    pub poles: u32,
    /// Peak current limit (A).
    pub i_max: f64,
    /// Largest DC-link voltage (V).
    pub vdc: f64,
    /// Iron-loss coefficient.
    pub c_fe: f64,
    /// Stray-loss coefficient.
    pub c_str: f64,
    /// Iron-loss exponent.
    pub gamma: f64,
    /// Maximum speed (rpm).
    pub rpm_max: f64,
    /// Voltage-limit model (optional).
    #[serde(default)]
    pub voltage_model: VoltageModelName,
}

/// A validated motor with its name.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedMotor {
    /// Name, e.g. `paper-fcev`.
    pub name: String,
    /// The motor.
    pub motor: Motor,
}

impl MotorFile {
    /// The file form of a motor.
    pub fn from_motor(name: &str, motor: &Motor) -> Self {
        let p = motor.params();
        MotorFile {
            name: name.to_string(),
            ld: p.ld,
            lq: p.lq,
            rs: p.rs,
            psi_m: p.psi_m,
            poles: p.poles,
            i_max: p.i_max,
            vdc: p.vdc,
            c_fe: p.c_fe,
            c_str: p.c_str,
            gamma: p.gamma,
            rpm_max: p.rpm_max,
            voltage_model: match p.voltage_model {
                VoltageModel::NoOhmicDrop => VoltageModelName::NoOhmicDrop,
                VoltageModel::WithOhmicDrop => VoltageModelName::WithOhmicDrop,
            },
        }
    }

    /// The raw parameters.
    pub fn params(&self) -> MotorParams {
        MotorParams {
            ld: self.ld,
            lq: self.lq,
            rs: self.rs,
            psi_m: self.psi_m,
            poles: self.poles,
            i_max: self.i_max,
            vdc: self.vdc,
            c_fe: self.c_fe,
            c_str: self.c_str,
            gamma: self.gamma,
            rpm_max: self.rpm_max,
            voltage_model: match self.voltage_model {
                VoltageModelName::NoOhmicDrop => VoltageModel::NoOhmicDrop,
                VoltageModelName::WithOhmicDrop => VoltageModel::WithOhmicDrop,
            },
        }
    }

    /// TOML text of this motor, with units as comments.
    pub fn to_toml(&self) -> String {
        let mut s = String::new();
        s.push_str(&format!("name = {:?}\n", self.name));
        let rows: [(&str, f64, &str); 10] = [
            ("ld", self.ld, "H, d-axis inductance"),
            ("lq", self.lq, "H, q-axis inductance"),
            ("rs", self.rs, "ohm, stator phase resistance"),
            ("psi_m", self.psi_m, "Wb, magnet flux linkage (peak)"),
            ("i_max", self.i_max, "A, peak current limit"),
            (
                "vdc",
                self.vdc,
                "V, largest DC-link voltage the table is made for",
            ),
            (
                "c_fe",
                self.c_fe,
                "iron-loss coefficient, P_fe = c_fe w^gamma (ld^2 + lq^2) (eq. 7)",
            ),
            (
                "c_str",
                self.c_str,
                "stray-loss coefficient, P_str = c_str w^2 i^2 (eq. 8)",
            ),
            ("gamma", self.gamma, "iron-loss speed exponent (eq. 7)"),
            ("rpm_max", self.rpm_max, "rpm, maximum mechanical speed"),
        ];
        for (k, v, unit) in rows {
            s.push_str(&format!("{k} = {v:?}  # {unit}\n"));
            if k == "psi_m" {
                s.push_str(&format!(
                    "poles = {}  # number of poles (not pole pairs)\n",
                    self.poles
                ));
            }
        }
        if self.voltage_model != VoltageModelName::NoOhmicDrop {
            s.push_str("voltage_model = \"with-ohmic-drop\"\n");
        }
        s
    }
}

/// Parse a motor from TOML text; `origin` names the source in errors.
pub fn parse_motor(text: &str, origin: &Path) -> Result<NamedMotor, Error> {
    let bad = |message: String| Error::MotorFile {
        path: origin.to_path_buf(),
        message,
    };
    let file: MotorFile = toml::from_str(text).map_err(|e| {
        // Point at the line (which names the key) where toml can.
        let place = e.span().map(|span| {
            let start = span.start.min(text.len());
            let line_no = text[..start].matches('\n').count() + 1;
            let line = text.lines().nth(line_no - 1).unwrap_or("").trim();
            format!("line {line_no} (`{line}`): ")
        });
        bad(format!("{}{}", place.unwrap_or_default(), e.message()))
    })?;
    let motor = Motor::new(file.params()).map_err(|e| bad(e.to_string()))?;
    if file.name.trim().is_empty() || file.name.contains(['/', '\\']) {
        return Err(bad(format!(
            "`name` must be a non-empty name without path separators (got {:?})",
            file.name
        )));
    }
    Ok(NamedMotor {
        name: file.name,
        motor,
    })
}

/// Read and parse a motor TOML file.
pub fn load_motor(path: &Path) -> Result<NamedMotor, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_motor(&text, path)
}

/// The built-in motors: `paper` (Tables 1–2, γ = 1.5) and `strong-iron` (c_fe = 1.5,
/// γ = 1.6).
pub fn preset(name: &str) -> Result<NamedMotor, Error> {
    let (name, params) = match name {
        "paper" | "paper-fcev" => ("paper-fcev", MotorParams::PAPER),
        "strong-iron" => ("strong-iron", MotorParams::STRONG_IRON_LOSS),
        other => return Err(Error::UnknownPreset(other.to_string())),
    };
    let motor = Motor::new(params).map_err(|e| Error::MotorFile {
        path: PathBuf::from("<preset>"),
        message: e.to_string(),
    })?;
    Ok(NamedMotor {
        name: name.to_string(),
        motor,
    })
}
