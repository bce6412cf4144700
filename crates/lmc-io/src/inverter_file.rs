//! A motor file's optional `[inverter]` table (either kind): the inverter whose loss the drive
//! objective adds to the motor's ([`lmc_core::inverter`]). Every key is optional; the
//! defaults are the simulator's constants of before, with the pulse energy given at the
//! motor's own current limit and DC link.
//!
//! ```toml
//! [inverter]
//! vce0_v = 1.5        # V, threshold of switch and diode (a MOSFET inverter: 0)
//! r_on_ohm = 0.0      # ohm, their slope resistance
//! e_sw_j = 4e-3       # J per pulse, turn-on + turn-off + diode recovery ...
//! e_sw_ref_a = 400.0  # ... at this current (default: the motor's i_max)
//! e_sw_ref_v = 240.0  # ... and this DC voltage (default: the motor's vdc)
//! f_sw_hz = 8000.0    # Hz
//! dead_time_s = 2e-6  # s, dead time of each leg: a voltage error, no loss
//! model = "averaged"  # or "paper" (§4: 6·(2/π)·vce0_v·Î + e_sw_j·f_sw_hz)
//! ```
use lmc_core::inverter::{InverterModel, InverterParam, InverterParams};
use toml::{Table, Value};

/// The key of the table in a motor file.
pub const INVERTER_TABLE: &str = "inverter";
/// The key of the loss model in the table.
pub const MODEL_KEY: &str = "model";

/// The inverter of a drive with current limit `i_max_a` and DC link `vdc_v` from the
/// motor file's top-level `table`: its `[inverter]` table over the defaults
/// ([`InverterParams::for_rating`]). An error (a message for the caller's file error) names an
/// unknown key, a value that is not a number or one its rule refuses.
pub fn read_inverter(table: &Table, i_max_a: f64, vdc_v: f64) -> Result<InverterParams, String> {
    let mut inv = InverterParams::for_rating(i_max_a, vdc_v);
    let Some(value) = table.get(INVERTER_TABLE) else {
        return Ok(inv);
    };
    let Value::Table(t) = value else {
        return Err("`inverter` must be a table `[inverter]`".into());
    };
    for (key, v) in t {
        if key == MODEL_KEY {
            inv.model = match v {
                Value::String(s) => s
                    .parse::<InverterModel>()
                    .map_err(|e| format!("`[inverter] model`: {e} (got {s:?})"))?,
                _ => return Err(format!("`[inverter] model` must be a string (got {v})")),
            };
            continue;
        }
        let param: InverterParam = key.parse().map_err(|_| {
            format!(
                "unknown key `{key}` in `[inverter]` (known: {}, {MODEL_KEY})",
                InverterParam::NAMES.join(", ")
            )
        })?;
        let x = match v {
            Value::Float(f) => *f,
            Value::Integer(i) => *i as f64,
            _ => return Err(format!("`[inverter] {key}` must be a number (got {v})")),
        };
        inv.set(param, x);
    }
    check(&inv)?;
    Ok(inv)
}

/// An error naming the first value of `inv` its rule refuses.
pub fn check(inv: &InverterParams) -> Result<(), String> {
    match inv.first_rejected() {
        None => Ok(()),
        Some((p, v)) => Err(format!(
            "`[inverter] {}` = {v} must be {} ({} {}, {})",
            p.name(),
            lmc_core::rule::Rule::describe(p.rule()),
            p.name(),
            p.unit(),
            p.doc()
        )),
    }
}

/// The `[inverter]` table of a motor file for `inv` (a drive of `i_max_a`, `vdc_v`): the keys
/// that differ from the defaults, empty when all are the defaults.
pub fn inverter_toml(inv: &InverterParams, i_max_a: f64, vdc_v: f64) -> String {
    let default = InverterParams::for_rating(i_max_a, vdc_v);
    let mut s = String::new();
    for &p in InverterParam::ALL {
        let v = inv.get(p);
        if v != default.get(p) {
            s += &format!("{} = {v:?}  # {}, {}\n", p.name(), p.unit(), p.doc());
        }
    }
    if inv.model != default.model {
        s += &format!("{MODEL_KEY} = {:?}\n", inv.model.name());
    }
    if s.is_empty() {
        s
    } else {
        format!("\n[{INVERTER_TABLE}]\n{s}")
    }
}
