//! A motor file's optional `[thermal]` table (either kind): the lumped thermal network of
//! [`lmc_core::thermal`] and the coolant temperature.
//!
//! ```toml
//! [thermal]
//! c_winding_j_per_k = 4000.0
//! c_magnet_j_per_k = 6000.0
//! c_housing_j_per_k = 20000.0
//! r_winding_housing_k_per_w = 0.03
//! r_magnet_housing_k_per_w = 0.12
//! r_housing_coolant_k_per_w = 0.01
//! coolant_temp_c = 65.0          # optional (default 65)
//! winding_max_c = 180.0          # optional (default 180): the ratings' winding limit
//! magnet_max_c = 150.0           # optional (default 150): the ratings' magnet limit
//! ```
//!
//! Read with the motor file of either kind (an unknown key or a non-positive value is an
//! error naming it), carried by the motor and written back by its `to_toml`.
use std::path::Path;

use lmc_core::rating::ThermalLimits;
use lmc_core::thermal::{THERMAL_KEYS, ThermalParams};
use toml::{Table, Value};

use crate::Error;

/// The key of the table in a motor file.
pub const THERMAL_TABLE: &str = "thermal";
/// Coolant temperature (°C) when `[thermal]` gives none.
pub const DEFAULT_COOLANT_TEMP_C: f64 = 65.0;

/// The keys of `[thermal]` besides the network's [`THERMAL_KEYS`].
pub const OTHER_THERMAL_KEYS: [&str; 3] = ["coolant_temp_c", "winding_max_c", "magnet_max_c"];

/// A motor's thermal network, coolant and the limits its ratings keep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalSpec {
    /// The network.
    pub params: ThermalParams<f64>,
    /// Coolant temperature (°C).
    pub coolant_temp_c: f64,
    /// The winding and magnet limits of the ratings ([`lmc_core::rating`]).
    pub limits: ThermalLimits,
}

impl Default for ThermalSpec {
    fn default() -> Self {
        ThermalSpec {
            params: ThermalParams::TRACTION_DEFAULT,
            coolant_temp_c: DEFAULT_COOLANT_TEMP_C,
            limits: ThermalLimits::DEFAULT,
        }
    }
}

impl ThermalSpec {
    /// The spec as a `[thermal]` table (every key, so the file says what the motor uses).
    pub fn to_toml(&self) -> String {
        let mut s = format!("\n[{THERMAL_TABLE}]\n");
        for (k, v) in self.keyed() {
            s += &format!("{k} = {v:?}\n");
        }
        s
    }

    /// Every key of the table with its value: [`THERMAL_KEYS`], then
    /// [`OTHER_THERMAL_KEYS`] (what `to_toml` writes and Python's `Motor.thermal` holds).
    pub fn keyed(&self) -> impl Iterator<Item = (&'static str, f64)> {
        let [(w, wv), (m, mv)] = self.limits.keyed();
        let others = [("coolant_temp_c", self.coolant_temp_c), (w, wv), (m, mv)];
        debug_assert!(others.iter().map(|o| o.0).eq(OTHER_THERMAL_KEYS));
        THERMAL_KEYS
            .into_iter()
            .zip(self.params.values())
            .chain(others)
    }
}

/// The `[thermal]` table of motor-file text, if it has one; an error names a missing,
/// unknown or non-physical key.
pub fn parse_thermal(text: &str, path: &Path) -> Result<Option<ThermalSpec>, Error> {
    let Ok(table) = text.parse::<Table>() else {
        return Ok(None);
    };
    read_thermal(&table).map_err(|message| Error::MotorFile {
        path: path.to_path_buf(),
        message,
    })
}

/// The `[thermal]` table of a parsed motor file, if it has one; an error names a missing,
/// unknown or non-physical key.
pub fn read_thermal(table: &Table) -> Result<Option<ThermalSpec>, String> {
    let Some(value) = table.get(THERMAL_TABLE) else {
        return Ok(None);
    };
    let Value::Table(t) = value else {
        return Err("`thermal` must be a table `[thermal]`".into());
    };
    let mut pairs = Vec::new();
    for (k, v) in t {
        match v {
            Value::Float(f) => pairs.push((k.as_str(), *f)),
            Value::Integer(i) => pairs.push((k.as_str(), *i as f64)),
            v => return Err(format!("`[thermal] {k}` must be a number (got {v})")),
        }
    }
    let spec = spec_with(ThermalSpec::default(), pairs)?;
    match THERMAL_KEYS.iter().find(|k| !t.contains_key(**k)) {
        Some(k) => Err(format!("`[thermal]` needs `{k}`")),
        None => Ok(Some(spec)),
    }
}

/// `base` with the `(key, value)` pairs given — [`THERMAL_KEYS`] and
/// [`OTHER_THERMAL_KEYS`], as a `[thermal]` table (or Python's `thermal={...}`) has them; an
/// error names an unknown key or a value out of range (a limit not above the coolant).
pub fn spec_with<'a>(
    base: ThermalSpec,
    pairs: impl IntoIterator<Item = (&'a str, f64)>,
) -> Result<ThermalSpec, String> {
    let mut values = base.params.values();
    let mut spec = base;
    for (k, v) in pairs {
        match k {
            "coolant_temp_c" => spec.coolant_temp_c = v,
            "winding_max_c" => spec.limits.winding_max_c = v,
            "magnet_max_c" => spec.limits.magnet_max_c = v,
            _ => {
                let slot = THERMAL_KEYS.iter().position(|x| *x == k).ok_or_else(|| {
                    let hint = lmc_core::vocabulary::did_you_mean(k, &THERMAL_KEYS)
                        .map(|n| format!("did you mean `{n}`? "))
                        .unwrap_or_default();
                    format!(
                        "unknown key `{k}` in `[thermal]`, {hint}(known: {}, {})",
                        THERMAL_KEYS.join(", "),
                        OTHER_THERMAL_KEYS.join(", ")
                    )
                })?;
                values[slot] = v;
            }
        }
    }
    spec.params = ThermalParams::from_values(values).map_err(|e| e.to_string())?;
    let (lo, hi) = lmc_core::temperature::PHYSICAL_RANGE_C;
    let coolant = spec.coolant_temp_c;
    if !(coolant.is_finite() && (lo..=hi).contains(&coolant)) {
        return Err(format!(
            "`coolant_temp_c` = {coolant} must be a finite temperature in {lo}..={hi} °C"
        ));
    }
    spec.limits.check(coolant).map_err(|e| e.to_string())?;
    Ok(spec)
}

/// The `[thermal]` table of the motor file at `path`.
pub fn load_thermal(path: &Path) -> Result<Option<ThermalSpec>, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_thermal(&text, path)
}
