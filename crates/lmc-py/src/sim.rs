//! `lmc.simulate`: run an lmc-sim scenario from Python.
use std::path::PathBuf;

use lmc_sim::control::StrategyKind;
use lmc_sim::log::McapLog;
use lmc_sim::scenario::{self, ScenarioKind, ScenarioOptions};
use lmc_sim::sim::run;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::motor::{PyMotor, value_error};

/// Run a scenario ("torque-steps", "envelope", "vdc-sag", "drive-cycle") with a strategy
/// ("lmc", "mtpa", "exact") on `motor` (either kind: a flux-map motor runs on the flux-linkage
/// plant) and return its summary (energies in J). With `out`, the run is
/// logged to that MCAP file (read it with `lmc.read_mcap`). Releases the GIL.
#[pyfunction]
#[pyo3(signature = (scenario_name, *, strategy = "lmc", motor = None, speed_rpm = 2000.0, cycle = "wltc3b", data_dir = None, out = None, log_every = None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario_name: &str,
    strategy: &str,
    motor: Option<PyRef<'_, PyMotor>>,
    speed_rpm: f64,
    cycle: &str,
    data_dir: Option<PathBuf>,
    out: Option<PathBuf>,
    log_every: Option<i64>,
) -> PyResult<Bound<'py, PyDict>> {
    let kind: StrategyKind = strategy
        .parse()
        .map_err(|e| value_error(format!("`strategy`: {e} (got {strategy:?})")))?;
    let scenario_kind: ScenarioKind = scenario_name
        .parse()
        .map_err(|e| value_error(format!("{e} (got {scenario_name:?})")))?;
    let m = match motor {
        Some(m) => m.kind.clone(),
        None => lmc_io::AnyMotor::Constant(lmc_core::Motor::paper()),
    };
    let options = ScenarioOptions {
        speed_rpm,
        cycle,
        data_dir: data_dir.as_deref(),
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
    for (k, v) in [
        ("simulated_s", summary.simulated_s),
        ("wall_s", summary.wall_s),
        ("dc_j", summary.dc_j),
        ("shaft_j", summary.shaft_j),
        ("copper_j", summary.copper_j),
        ("iron_j", summary.iron_j),
        ("stray_j", summary.stray_j),
        ("motor_loss_j", summary.motor_loss_j()),
        ("inverter_j", summary.inverter_j),
        ("measured_loss_j", summary.measured_loss_j),
        ("clipped_j", summary.clipped_j),
        ("brake_j", summary.brake_j),
        ("rms_tracking_a", summary.rms_tracking_a),
        ("energy_balance_error", summary.energy_balance_error()),
    ] {
        d.set_item(k, v)?;
    }
    d.set_item("messages", summary.messages)?;
    Ok(d)
}
