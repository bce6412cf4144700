//! `lmc.simulate`: run an lmc-sim scenario from Python.
use std::path::PathBuf;

use lmc_sim::control::StrategyKind;
use lmc_sim::data::DataSource;
use lmc_sim::log::McapLog;
use lmc_sim::scenario::{self, ScenarioKind, ScenarioOptions};
use lmc_sim::sim::{Summary, run};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::value_error;
use crate::motor::PyMotor;

/// Run a scenario ("torque-steps", "envelope", "vdc-sag", "drive-cycle") with a strategy
/// ("lmc", "mtpa", "exact") on `motor` (either kind: a flux-map motor runs on the flux-linkage
/// plant) and return its summary (energies in J). `vdc` (V) makes the DC link stiff at that
/// voltage (drive cycles otherwise run on the fuel-cell stack, other scenarios at the motor's
/// `vdc`); `vehicle_toml` (text) and `gear_ratio` change the FCEV of drive cycles; the cycle,
/// vehicle and stack data are built in unless `data_dir` names a folder laid out like the
/// repository's `data/`. With `out`, the run is logged to that MCAP file (read it with
/// `lmc.read_mcap`). Releases the GIL.
#[pyfunction]
#[pyo3(signature = (scenario_name, *, strategy = "lmc", motor = None, speed_rpm = 2000.0, cycle = "wltc3b", vdc = None, vehicle_toml = None, gear_ratio = None, data_dir = None, out = None, log_every = None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario_name: &str,
    strategy: &str,
    motor: Option<PyRef<'_, PyMotor>>,
    speed_rpm: f64,
    cycle: &str,
    vdc: Option<f64>,
    vehicle_toml: Option<&str>,
    gear_ratio: Option<f64>,
    data_dir: Option<PathBuf>,
    out: Option<PathBuf>,
    log_every: Option<i64>,
) -> PyResult<Bound<'py, PyDict>> {
    if let Some(v) = vdc.filter(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(value_error(format!(
            "`vdc` must be finite and > 0 (got {v})"
        )));
    }
    let kind: StrategyKind = strategy
        .parse()
        .map_err(|e| value_error(format!("`strategy`: {e} (got {strategy:?})")))?;
    let scenario_kind: ScenarioKind = scenario_name
        .parse()
        .map_err(|e| value_error(format!("{e} (got {scenario_name:?})")))?;
    let m = match motor {
        Some(m) => m.kind.clone(),
        None => lmc_io::AnyMotor::from(lmc_core::Motor::paper()),
    };
    let options = ScenarioOptions {
        speed_rpm,
        cycle,
        data: data_dir
            .as_deref()
            .map_or(DataSource::Builtin, DataSource::Dir),
        vdc,
        vehicle_toml,
        gear_ratio,
    };
    let mut cfg = scenario::config(scenario_kind, &m, kind, &options).map_err(value_error)?;
    if let Some(n) = log_every {
        cfg.log_every = u64::try_from(n).map_err(|_| {
            value_error(format!(
                "`log_every` must be 0 (no log) or a positive tick count (got {n})"
            ))
        })?;
    }
    let summary = py
        .detach(|| -> Result<_, lmc_sim::Error> {
            let mut log = out.as_deref().map(McapLog::create).transpose()?;
            let s = run(&cfg, log.as_mut())?;
            if let Some(log) = log {
                log.finish()?;
            }
            Ok(s)
        })
        .map_err(value_error)?;
    let d = PyDict::new(py);
    for (k, f) in SUMMARY {
        d.set_item(k, f(&summary))?;
    }
    d.set_item("messages", summary.messages)?;
    Ok(d)
}

/// A real-valued entry of `simulate`'s result: its key and how it is read from the summary.
type Entry = (&'static str, fn(&Summary) -> f64);

/// The real-valued entries of `simulate`'s result, in order (energies J, times s, currents A);
/// with `messages` (an int) these are `lmc.SIMULATE_KEYS`.
const SUMMARY: [Entry; 17] = [
    ("simulated_s", |s| s.simulated_s),
    ("wall_s", |s| s.wall_s),
    ("dc_j", |s| s.dc_j),
    ("shaft_j", |s| s.shaft_j),
    ("copper_j", |s| s.copper_j),
    ("iron_j", |s| s.iron_j),
    ("stray_j", |s| s.stray_j),
    ("motor_loss_j", Summary::motor_loss_j),
    ("inverter_j", |s| s.inverter_j),
    ("measured_loss_j", |s| s.measured_loss_j),
    ("clipped_j", |s| s.clipped_j),
    ("brake_j", |s| s.brake_j),
    ("rms_tracking_a", |s| s.rms_tracking_a),
    ("energy_balance_error", Summary::energy_balance_error),
    ("clipped_s", |s| s.clipped_s),
    ("voltage_limited_share", Summary::voltage_limited_share),
    ("max_current_a", |s| s.max_current_a),
];

/// Every key of `simulate`'s result, in order (`lmc.SIMULATE_KEYS`).
pub fn summary_keys() -> Vec<&'static str> {
    SUMMARY.iter().map(|e| e.0).chain(["messages"]).collect()
}
