//! `lmc.simulate`: run an lmc-sim scenario from Python.
use std::path::PathBuf;

use lmc_sim::control::StrategyKind;
use lmc_sim::data::DataSource;
use lmc_sim::scenario::{ScenarioKind, ScenarioOptions};
use lmc_sim::sim::Summary;
use lmc_sim::simulation::Simulation;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::value_error;
use crate::motor::PyMotor;

/// Run a scenario ("torque-steps", "envelope", "vdc-sag", "drive-cycle", "headroom",
/// "temperature", "estimator": one drive-cycle run; the CLI runs its matrix) with a strategy ("lmc", "lmc-motor", "lmc-drive", "mtpa", "exact") on
/// `motor` (an `lmc.Motor` of either kind, or the path of a motor file, as `lmc.sweep`
/// takes; default the paper's motor; a flux-map motor runs on the flux-linkage plant) and
/// return its summary (energies in J). The DC link is stiff at the motor's `vdc`, or at
/// `vdc` (V) when given (the table is made there); `fuel_cell=True` runs drive cycles on the
/// paper's fuel-cell stack instead (about 240–313 V; the summary's `min_vdc_v`/`max_vdc_v`
/// say what the link did); `vehicle_toml` (text) and `gear_ratio` change the FCEV of drive
/// cycles; the cycle, vehicle and stack data are built in unless `data_dir` names a folder
/// laid out like the repository's `data/`. With `out`, the run is logged to that MCAP file
/// (read it with `lmc.read_mcap`; `log_every`: every n-th 125 µs tick, default 1, drive
/// cycles 160 = 50 Hz, about 245 bytes per logged instant). `estimator`: where the
/// controller's magnet temperature comes from — "truth" (the plant's plus `temp_bias_c`),
/// or "fused", "thermal", "flux" (all three run on what the drive sees and are judged in the
/// result's `*_magnet_worst_k`/`*_magnet_rms_k` after the first 60 s; the controller follows
/// the one named); `controller_thermal`: the controller's belief of the network (a
/// `thermal`-style dict; None: the plant's); `dead_time_s`: a real inverter's dead time (0:
/// ideal; None: the motor's `[inverter] dead_time_s` when an estimator runs, else ideal).
/// `winding_temps_c`: the winding axis of the controller's table set (°C; with or without
/// `magnet_temps_c`), blended at the controller's winding temperature (the estimator's, or
/// the plant's). Releases the GIL.
#[pyfunction]
#[pyo3(signature = (scenario_name, *, strategy = "lmc", motor = None, speed_rpm = 2000.0, cycle = "wltc3b", vdc = None, fuel_cell = false, vehicle_toml = None, gear_ratio = None, data_dir = None, out = None, log_every = None, magnet_temp_c = None, winding_temp_c = None, thermal = None, initial_temp_c = None, temp_bias_c = 0.0, magnet_temps_c = None, repeat = 1, estimator = "truth", controller_thermal = None, dead_time_s = None, winding_temps_c = None, derate = true, derate_band_k = 10.0))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario_name: &str,
    strategy: &str,
    motor: Option<&Bound<'py, PyAny>>,
    speed_rpm: f64,
    cycle: &str,
    vdc: Option<f64>,
    fuel_cell: bool,
    vehicle_toml: Option<&str>,
    gear_ratio: Option<f64>,
    data_dir: Option<PathBuf>,
    out: Option<PathBuf>,
    log_every: Option<i64>,
    magnet_temp_c: Option<f64>,
    winding_temp_c: Option<f64>,
    thermal: Option<&Bound<'py, PyAny>>,
    initial_temp_c: Option<f64>,
    temp_bias_c: f64,
    magnet_temps_c: Option<Vec<f64>>,
    repeat: i64,
    estimator: &str,
    controller_thermal: Option<&Bound<'py, PyAny>>,
    dead_time_s: Option<f64>,
    winding_temps_c: Option<Vec<f64>>,
    derate: bool,
    derate_band_k: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let repeat = usize::try_from(repeat)
        .ok()
        .filter(|&n| n >= 1)
        .ok_or_else(|| {
            value_error(format!(
                "`repeat` must be a whole number >= 1 (got {repeat})"
            ))
        })?;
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
        Some(m) => motor_of(m)?,
        None => lmc_io::AnyMotor::from(lmc_core::Motor::paper()),
    };
    let log_every = log_every
        .map(|n| {
            u64::try_from(n).map_err(|_| {
                value_error(format!(
                    "`log_every` must be 0 (no log) or a positive tick count (got {n})"
                ))
            })
        })
        .transpose()?;
    let mut temperature = temperature_setup(
        &m,
        (magnet_temp_c, winding_temp_c),
        thermal,
        initial_temp_c,
        temp_bias_c,
        magnet_temps_c,
    )?;
    temperature.scheduled_winding_c = winding_temps_c.unwrap_or_default();
    // With the thermal plant, the torque command is derated near the `[thermal]` limits.
    if let (true, lmc_sim::sim::PlantTemperature::Thermal { spec, .. }) =
        (derate, &temperature.plant)
    {
        temperature.derating = Some(
            lmc_core::derating::ThermalDerating::new(spec.limits, derate_band_k)
                .map_err(value_error)?,
        );
    }
    temperature.estimator = estimator
        .parse()
        .map_err(|e| value_error(format!("`estimator`: {e} (got {estimator:?})")))?;
    temperature.controller_thermal = controller_thermal
        .map(|t| crate::ratings::spec_over(Default::default(), t).map(|s| s.params))
        .transpose()?;
    let sim = Simulation {
        scenario: scenario_kind,
        strategy: kind,
        motor: m,
        options: ScenarioOptions {
            speed_rpm,
            cycle,
            data: data_dir
                .as_deref()
                .map_or(DataSource::Builtin, DataSource::Dir),
            vdc,
            fuel_cell,
            vehicle_toml,
            gear_ratio,
            repeat,
            temperature,
            dead_time_s,
        },
        log_every,
        log: out,
    };
    let summary = py.detach(|| sim.run()).map_err(value_error)?;
    let d = PyDict::new(py);
    for (k, f) in SUMMARY {
        d.set_item(k, f(&summary))?;
    }
    d.set_item("messages", summary.messages)?;
    Ok(d)
}

/// The motor of `simulate(motor=...)`: an `lmc.Motor`, or a motor file's path (`str` or
/// `os.PathLike`).
fn motor_of(m: &Bound<'_, PyAny>) -> PyResult<lmc_io::AnyMotor> {
    if let Ok(motor) = m.cast::<PyMotor>() {
        return Ok(motor.get().kind.clone());
    }
    let path: PathBuf = m.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "`motor` must be an lmc.Motor or the path of a motor file (got {})",
            m.get_type()
        ))
    })?;
    lmc_io::load_motor_spec(&path).map_err(crate::errors::io_error)
}

/// A real-valued entry of `simulate`'s result: its key and how it is read from the summary.
type Entry = (&'static str, fn(&Summary) -> f64);

/// The real-valued entries of `simulate`'s result, in order (energies J, times s, currents A);
/// with `messages` (an int) these are `lmc.SIMULATE_KEYS`.
const SUMMARY: [Entry; 33] = [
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
    ("min_vdc_v", |s| s.min_vdc_v),
    ("max_vdc_v", |s| s.max_vdc_v),
    ("max_magnet_c", |s| s.max_magnet_c),
    ("max_winding_c", |s| s.max_winding_c),
    ("derated_s", |s| s.derated_s),
    ("end_magnet_c", |s| s.end_magnet_c),
    ("mean_torque_error_nm", |s| s.mean_torque_error_nm),
    ("reference_torque_error", |s| {
        s.reference_torque.mean_relative()
    }),
    ("reference_torque_error_max", |s| {
        s.reference_torque.max_relative
    }),
    ("fused_magnet_worst_k", |s| s.estimates[0].magnet_worst_k),
    ("fused_magnet_rms_k", |s| s.estimates[0].magnet_rms_k),
    ("fused_winding_worst_k", |s| s.estimates[0].winding_worst_k),
    ("thermal_magnet_worst_k", |s| s.estimates[1].magnet_worst_k),
    ("thermal_magnet_rms_k", |s| s.estimates[1].magnet_rms_k),
    ("flux_magnet_worst_k", |s| s.estimates[2].magnet_worst_k),
    ("flux_magnet_rms_k", |s| s.estimates[2].magnet_rms_k),
];

/// The temperature keywords of `simulate`: fixed plant temperatures, or `thermal` (`True`:
/// the traction default network, or a dict of `lmc_core::thermal::THERMAL_KEYS` and
/// `coolant_temp_c`), the controller's estimate bias and its table set.
fn temperature_setup(
    motor: &lmc_io::AnyMotor,
    (magnet, winding): (Option<f64>, Option<f64>),
    thermal: Option<&Bound<'_, PyAny>>,
    initial_temp_c: Option<f64>,
    bias_c: f64,
    scheduled_c: Option<Vec<f64>>,
) -> PyResult<lmc_sim::sim::TemperatureSetup> {
    use lmc_sim::sim::{PlantTemperature, TemperatureSetup};
    for (name, v) in [
        ("magnet_temp_c", magnet),
        ("winding_temp_c", winding),
        ("initial_temp_c", initial_temp_c),
        ("temp_bias_c", Some(bias_c)),
    ] {
        if let Some(v) = v.filter(|v| !v.is_finite()) {
            return Err(value_error(format!(
                "`{name}` must be a finite temperature (°C), got {v}"
            )));
        }
    }
    // The motor's own `[thermal]` table, or the traction default.
    let own = motor.thermal().copied().unwrap_or_default();
    let spec = match thermal {
        None => None,
        Some(t) if t.extract::<bool>().is_ok() => t.extract::<bool>()?.then_some(own),
        Some(t) => Some(crate::ratings::spec_over(own, t)?),
    };
    let plant = match (spec, magnet.or(winding)) {
        (Some(_), Some(_)) => {
            return Err(value_error(
                "give fixed temperatures or `thermal`, not both",
            ));
        }
        (Some(spec), None) => PlantTemperature::Thermal {
            initial_c: initial_temp_c.unwrap_or(spec.coolant_temp_c),
            spec,
        },
        (None, Some(_)) => PlantTemperature::Fixed(lmc_core::Temperatures {
            magnet_c: magnet.unwrap_or(motor.reference_magnet_temp_c()),
            winding_c: winding.unwrap_or(lmc_core::MachineModel::drive(motor).temp_ref_c),
        }),
        (None, None) => PlantTemperature::Reference,
    };
    Ok(TemperatureSetup {
        plant,
        scheduled_c,
        estimate_bias_c: bias_c,
        ..Default::default()
    })
}

/// Every key of `simulate`'s result, in order (`lmc.SIMULATE_KEYS`).
pub fn summary_keys() -> Vec<&'static str> {
    SUMMARY.iter().map(|e| e.0).chain(["messages"]).collect()
}
