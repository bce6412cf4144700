//! The motor TOML format: flat keys in SI units, named as the Python keyword arguments,
//! read and written from the core's one parameter table ([`Param::ALL`]: name, unit,
//! meaning, rule).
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
//! c_str = 3.0e-8     # stray-loss coefficient (eq. 8), optional (default 0)
//! gamma = 1.5        # iron-loss speed exponent (eq. 7)
//! rpm_max = 11000.0  # rpm
//! # voltage_model = "no-ohmic-drop"   # optional: or "with-ohmic-drop"
//! ```
//!
//! Keys with a default in the parameter table (`c_str`, `modulation_limit`, `voltage_reserve`,
//! the temperature keys) and `voltage_model` are optional; the rest are required; unknown keys
//! are errors.
use std::path::{Path, PathBuf};

use lmc_core::{Motor, MotorParams, Param, VoltageModel};
use toml::{Table, Value};

use crate::Error;
use crate::thermal_file::ThermalSpec;

/// The key of the motor's name.
pub const NAME_KEY: &str = "name";
/// The key of the (optional) voltage model.
pub const VOLTAGE_MODEL_KEY: &str = "voltage_model";

/// A validated motor with its name.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedMotor {
    /// Name, e.g. `paper-fcev`.
    pub name: String,
    /// The motor.
    pub motor: Motor,
    /// Its `[thermal]` table, if the file gave one ([`crate::thermal_file`]).
    pub thermal: Option<ThermalSpec>,
}

impl NamedMotor {
    /// TOML text of this motor, each parameter with its unit and meaning as a comment.
    pub fn to_toml(&self) -> String {
        let p = self.motor.params();
        let mut s = format!("{NAME_KEY} = {:?}\n", self.name);
        for &param in Param::ALL {
            let v = p.get(param);
            if param.default() == Some(v) {
                continue; // an optional parameter at its default stays out of the file
            }
            let value = if param.is_count() {
                format!("{}", v as u64)
            } else {
                format!("{v:?}")
            };
            let unit = match param.unit() {
                "" => String::new(),
                u => format!("{u}, "),
            };
            s.push_str(&format!(
                "{} = {value}  # {unit}{}\n",
                param.name(),
                param.doc()
            ));
        }
        if p.drive.voltage_model != VoltageModel::default() {
            s.push_str(&format!(
                "{VOLTAGE_MODEL_KEY} = {:?}\n",
                p.drive.voltage_model.name()
            ));
        }
        let d = &p.drive;
        s + &crate::inverter_file::inverter_toml(&d.inverter, d.i_max, d.vdc)
            + &self.thermal.map(|t| t.to_toml()).unwrap_or_default()
    }
}

/// Where `key = …` stands in `text`, as `line N (`…`): ` for messages.
fn place_of(text: &str, key: &str) -> String {
    text.lines()
        .enumerate()
        .find(|(_, l)| {
            let l = l.trim_start();
            l.strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with('='))
        })
        .map(|(n, l)| format!("line {} (`{}`): ", n + 1, l.trim()))
        .unwrap_or_default()
}

/// The value of `param` in `table`: a number (a whole number for counts).
fn read_param(table: &Table, text: &str, param: Param) -> Result<f64, String> {
    let key = param.name();
    let what = || match param.unit() {
        "" => format!("{key} ({})", param.doc()),
        unit => format!("{key} ({unit}, {})", param.doc()),
    };
    match table.get(key) {
        None => param
            .default()
            .ok_or_else(|| format!("missing key `{key}`: {}", what())),
        Some(Value::Integer(i)) => Ok(*i as f64),
        Some(Value::Float(f)) if !param.is_count() => Ok(*f),
        Some(other) => Err(format!(
            "{}`{key}` must be {} (got {} {other})",
            place_of(text, key),
            if param.is_count() {
                "a whole number"
            } else {
                "a number"
            },
            other.type_str()
        )),
    }
}

/// The parameters (and name) of a parsed TOML table, unvalidated; every problem found (an
/// unknown key, a missing one, a wrong type), one message each.
fn read_table(table: &Table, text: &str) -> Result<(String, MotorParams), Vec<String>> {
    let mut problems: Vec<String> = unknown_keys(table, text).collect();
    let name = match table.get(NAME_KEY) {
        Some(Value::String(s)) => s.clone(),
        None => {
            problems.push(format!("missing key `{NAME_KEY}`"));
            String::new()
        }
        Some(v) => {
            problems.push(format!("`{NAME_KEY}` must be a string (got {v})"));
            String::new()
        }
    };
    let mut p = MotorParams::PAPER;
    for &param in Param::ALL {
        match read_param(table, text, param) {
            Ok(v) if !p.set(param, v) => problems.push(format!(
                "motor parameter `{}` must be an even number >= 2 (got {v})",
                param.name()
            )),
            Ok(_) => {}
            Err(e) => problems.push(e),
        }
    }
    match read_voltage_model(table) {
        Ok(m) => p.drive.voltage_model = m,
        Err(e) => problems.push(e),
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    p.drive.inverter = crate::inverter_file::read_inverter(table, p.drive.i_max, p.drive.vdc)
        .map_err(|e| vec![e])?;
    Ok((name, p))
}

/// A message per key of `table` that no motor file has, with the nearest known name.
fn unknown_keys<'a>(table: &'a Table, text: &'a str) -> impl Iterator<Item = String> + 'a {
    let known = |k: &str| {
        k == NAME_KEY
            || k == VOLTAGE_MODEL_KEY
            || k == crate::thermal_file::THERMAL_TABLE
            || k == crate::inverter_file::INVERTER_TABLE
            || k.parse::<Param>().is_ok()
    };
    table.keys().filter(move |k| !known(k)).map(move |k| {
        let hint = lmc_core::vocabulary::did_you_mean(k, Param::NAMES)
            .map(|n| format!("did you mean `{n}`? "))
            .unwrap_or_default();
        format!(
            "{}unknown key `{k}`, {hint}expected one of `{NAME_KEY}`, {}, `{VOLTAGE_MODEL_KEY}`",
            place_of(text, k),
            Param::NAMES
                .iter()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    })
}

/// The file's `voltage_model` (default: the paper's).
fn read_voltage_model(table: &Table) -> Result<VoltageModel, String> {
    match table.get(VOLTAGE_MODEL_KEY) {
        None => Ok(VoltageModel::default()),
        Some(Value::String(s)) => s
            .parse()
            .map_err(|e| format!("`{VOLTAGE_MODEL_KEY}`: {e} (got {s:?})")),
        Some(v) => Err(format!("`{VOLTAGE_MODEL_KEY}` must be a string (got {v})")),
    }
}

/// Parse a motor from TOML text; `origin` names the source in errors.
pub fn parse_motor(text: &str, origin: &Path) -> Result<NamedMotor, Error> {
    let bad = |message: String| Error::MotorFile {
        path: origin.to_path_buf(),
        message,
    };
    let table: Table = text.parse().map_err(|e: toml::de::Error| {
        // Point at the line where toml can.
        let place = e.span().map(|span| {
            let start = span.start.min(text.len());
            let line_no = text[..start].matches('\n').count() + 1;
            let line = text.lines().nth(line_no - 1).unwrap_or("").trim();
            format!("line {line_no} (`{line}`): ")
        });
        bad(format!("{}{}", place.unwrap_or_default(), e.message()))
    })?;
    let (name, params) = read_table(&table, text).map_err(|p| bad(crate::error::joined(p)))?;
    let thermal = crate::thermal_file::read_thermal(&table).map_err(bad)?;
    let mut problems: Vec<_> = Motor::problems(&params).collect();
    if problems.len() > 1 {
        return Err(bad(crate::error::joined(
            problems.iter().map(|e| e.to_string()).collect(),
        )));
    }
    if let Some(source) = problems.pop() {
        return Err(Error::Param {
            path: origin.to_path_buf(),
            source,
        });
    }
    let motor = Motor::new(params).map_err(|source| Error::Param {
        path: origin.to_path_buf(),
        source,
    })?;
    if name.trim().is_empty() || name.contains(['/', '\\']) {
        return Err(bad(format!(
            "`{NAME_KEY}` must be a non-empty name without path separators (got {name:?})"
        )));
    }
    Ok(NamedMotor {
        name,
        motor,
        thermal,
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
    let motor = Motor::new(params).map_err(|source| Error::Param {
        path: PathBuf::from("<preset>"),
        source,
    })?;
    Ok(NamedMotor {
        name: name.to_string(),
        motor,
        thermal: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_motor_round_trips_through_its_toml() {
        for params in [MotorParams::PAPER, MotorParams::STRONG_IRON_LOSS] {
            let motor = Motor::new(params)
                .unwrap()
                .with_voltage_model(VoltageModel::WithOhmicDrop);
            let named = NamedMotor {
                name: "m".into(),
                motor,
                thermal: Some(crate::thermal_file::ThermalSpec::default()),
            };
            let text = named.to_toml();
            for &p in Param::ALL.iter().filter(|p| p.default().is_none()) {
                assert!(text.contains(&format!("\n{} = ", p.name())), "{text}");
            }
            assert_eq!(parse_motor(&text, Path::new("t")).unwrap(), named);
        }
    }

    #[test]
    fn a_fractional_pole_count_is_a_type_error_naming_the_line() {
        let text = NamedMotor {
            name: "m".into(),
            motor: Motor::paper(),
            thermal: None,
        }
        .to_toml()
        .replace("poles = 6", "poles = 6.5");
        let e = parse_motor(&text, Path::new("m.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`poles` must be a whole number") && e.contains("line "),
            "{e}"
        );
    }
}
