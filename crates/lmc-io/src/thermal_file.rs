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
//! ```
use std::path::Path;

use lmc_core::thermal::{THERMAL_KEYS, ThermalParams};
use toml::{Table, Value};

use crate::Error;

/// The key of the table in a motor file.
pub const THERMAL_TABLE: &str = "thermal";
/// Coolant temperature (°C) when `[thermal]` gives none.
pub const DEFAULT_COOLANT_TEMP_C: f64 = 65.0;

/// A motor's thermal network and coolant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalSpec {
    /// The network.
    pub params: ThermalParams<f64>,
    /// Coolant temperature (°C).
    pub coolant_temp_c: f64,
}

impl Default for ThermalSpec {
    fn default() -> Self {
        ThermalSpec {
            params: ThermalParams::TRACTION_DEFAULT,
            coolant_temp_c: DEFAULT_COOLANT_TEMP_C,
        }
    }
}

/// The `[thermal]` table of motor-file text, if it has one; an error names a missing,
/// unknown or non-physical key.
pub fn parse_thermal(text: &str, path: &Path) -> Result<Option<ThermalSpec>, Error> {
    let bad = |message: String| Error::MotorFile {
        path: path.to_path_buf(),
        message,
    };
    let Ok(table) = text.parse::<Table>() else {
        return Ok(None);
    };
    let Some(value) = table.get(THERMAL_TABLE) else {
        return Ok(None);
    };
    let Value::Table(t) = value else {
        return Err(bad("`thermal` must be a table `[thermal]`".into()));
    };
    if let Some(k) = t
        .keys()
        .find(|k| !THERMAL_KEYS.contains(&k.as_str()) && *k != "coolant_temp_c")
    {
        return Err(bad(format!(
            "unknown key `{k}` in `[thermal]` (known: {}, coolant_temp_c)",
            THERMAL_KEYS.join(", ")
        )));
    }
    let number = |k: &str| match t.get(k) {
        Some(Value::Float(f)) => Ok(Some(*f)),
        Some(Value::Integer(i)) => Ok(Some(*i as f64)),
        None => Ok(None),
        Some(v) => Err(bad(format!("`[thermal] {k}` must be a number (got {v})"))),
    };
    let mut values = [0.0; 6];
    for (slot, k) in values.iter_mut().zip(THERMAL_KEYS) {
        *slot = number(k)?.ok_or_else(|| bad(format!("`[thermal]` needs `{k}`")))?;
    }
    let params = ThermalParams::from_values(values).map_err(|e| bad(e.to_string()))?;
    let coolant_temp_c = number("coolant_temp_c")?.unwrap_or(DEFAULT_COOLANT_TEMP_C);
    lmc_core::temperature::check(lmc_core::temperature::Which::Winding, coolant_temp_c, lmc_core::temperature::PHYSICAL_RANGE_C)
        .map_err(|_| bad(format!("`[thermal] coolant_temp_c` = {coolant_temp_c} must be a finite temperature in -60..=250 °C")))?;
    Ok(Some(ThermalSpec {
        params,
        coolant_temp_c,
    }))
}

/// `base` with the `(key, value)` pairs given — [`THERMAL_KEYS`] and `coolant_temp_c`, as a
/// `[thermal]` table (or Python's `thermal={...}`) has them; an error names an unknown key or
/// a value out of range.
pub fn spec_with<'a>(
    base: ThermalSpec,
    pairs: impl IntoIterator<Item = (&'a str, f64)>,
) -> Result<ThermalSpec, String> {
    let mut values = base.params.values();
    let mut coolant = base.coolant_temp_c;
    for (k, v) in pairs {
        if k == "coolant_temp_c" {
            coolant = v;
            continue;
        }
        let slot = THERMAL_KEYS.iter().position(|x| *x == k).ok_or_else(|| {
            format!(
                "unknown thermal key `{k}` (known: {}, coolant_temp_c)",
                THERMAL_KEYS.join(", ")
            )
        })?;
        values[slot] = v;
    }
    let params = ThermalParams::from_values(values).map_err(|e| e.to_string())?;
    let (lo, hi) = lmc_core::temperature::PHYSICAL_RANGE_C;
    if !(coolant.is_finite() && (lo..=hi).contains(&coolant)) {
        return Err(format!(
            "`coolant_temp_c` = {coolant} must be a finite temperature in {lo}..={hi} °C"
        ));
    }
    Ok(ThermalSpec {
        params,
        coolant_temp_c: coolant,
    })
}

/// The `[thermal]` table of the motor file at `path`.
pub fn load_thermal(path: &Path) -> Result<Option<ThermalSpec>, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_thermal(&text, path)
}
