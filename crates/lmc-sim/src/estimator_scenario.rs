//! The `estimator` scenario: the magnet-temperature estimators against the plant on long
//! heated drives — WLTC 3b × 3 from a cold start, US06 × 3, and a hot restart (the plant
//! soaked at [`HOT_SOAK_C`], the estimators starting at the coolant) — each with the
//! controller's thermal network as the plant's and at the two corners of a mismatch
//! ([`CORNERS`]), on a real inverter (dead time compensated 20 % off, device drop, current
//! sensor noise and gain error), the table set blended at the fused estimate; and the same
//! drive with the truth, for the torque error the estimate leaves.
use lmc_core::AtTemperature as _;
use lmc_core::MachineModel as _;
use lmc_core::thermal::ThermalParams;
use lmc_io::AnyMotor;

use crate::Error;
use crate::control::StrategyKind;
use crate::estimation::EstimatorKind;
use crate::scenario::{self, ScenarioKind, ScenarioOptions};
use crate::sim::{Config, PlantTemperature, TemperatureSetup};
use lmc_io::thermal_file::ThermalSpec;

/// The controller's belief of the network: `(name, resistance factor, capacitance factor)`.
pub const CORNERS: [(&str, f64, f64); 3] = [
    ("as plant", 1.0, 1.0),
    ("R x0.75 C x1.2", 0.75, 1.2),
    ("R x1.3 C x0.8", 1.3, 0.8),
];
/// The drives: `(name, cycle, repeats, plant soak °C or None for the coolant's)`.
pub const DRIVES: [(&str, &str, usize, Option<f64>); 3] = [
    ("wltc3b x3 cold", "wltc3b", 3, None),
    ("us06 x3", "us06", 3, None),
    ("wltc3b hot restart", "wltc3b", 1, Some(HOT_SOAK_C)),
];
/// The hot restart's soak temperature (°C).
pub const HOT_SOAK_C: f64 = 90.0;
/// The table set's magnet temperatures (°C), clamped into the motor's range (US06 × 3 heats
/// the paper motor's magnets past 200 °C on the default network).
pub const SET_TEMPS_C: [f64; 5] = [-40.0, 20.0, 80.0, 150.0, 220.0];
/// The magnet temperatures (°C) of the two maps a flux-map motor with one map is given.
pub const MAP_TEMPS_C: [f64; 2] = [-40.0, 220.0];

/// `p` with its resistances times `r` and its capacitances times `c`.
pub fn mismatched(p: &ThermalParams<f64>, r: f64, c: f64) -> ThermalParams<f64> {
    ThermalParams {
        c_winding_j_per_k: p.c_winding_j_per_k * c,
        c_magnet_j_per_k: p.c_magnet_j_per_k * c,
        c_housing_j_per_k: p.c_housing_j_per_k * c,
        r_winding_housing_k_per_w: p.r_winding_housing_k_per_w * r,
        r_magnet_housing_k_per_w: p.r_magnet_housing_k_per_w * r,
        r_housing_coolant_k_per_w: p.r_housing_coolant_k_per_w * r,
    }
}

/// `motor` with a magnet temperature to estimate: a constant motor without a ψm coefficient
/// gets [`scenario::NDFEB_PSI_M_TEMP_COEFF`]; a flux-map motor with one map gets maps at
/// [`MAP_TEMPS_C`] scaled by it
/// ([`lmc_io::temperature_maps::from_magnet_coefficient`]).
pub fn with_magnet_temperature(motor: &AnyMotor) -> Result<AnyMotor, Error> {
    if motor.depends_on_magnet_temperature() {
        return Ok(motor.clone());
    }
    match motor {
        AnyMotor::Constant(_) => scenario::with_ndfeb_coefficient(motor),
        AnyMotor::FluxMap(m) => {
            let psi_m = motor.flux_wb(0.0, 0.0).0;
            let p = m.params();
            let maps = lmc_io::temperature_maps::from_magnet_coefficient(
                m.map(),
                psi_m,
                (scenario::NDFEB_PSI_M_TEMP_COEFF, p.drive.temp_ref_c),
                &MAP_TEMPS_C,
                &m.csv_path,
            )?;
            let hot = lmc_io::NamedFluxMapMotor::with_temperature_maps(m.name.clone(), maps, p)?;
            Ok(AnyMotor::FluxMap(std::sync::Arc::new(hot)))
        }
    }
}

/// One run of the matrix.
#[derive(Clone, Debug)]
pub struct EstimatorRun {
    /// The drive's name ([`DRIVES`]).
    pub drive: &'static str,
    /// The controller's belief ([`CORNERS`]).
    pub corner: &'static str,
    /// Whether the controller follows the truth (the reference run of the drive).
    pub truth: bool,
    /// The run.
    pub config: Config,
}

/// The matrix for `motor` ([`with_magnet_temperature`] applied) with `strategy`: per drive
/// one run with the truth, then one per corner with the fused estimate (every run judges all
/// three estimators). `o` gives the data and the DC link.
pub fn estimator_runs(
    motor: &AnyMotor,
    strategy: StrategyKind,
    o: &ScenarioOptions<'_>,
) -> Result<Vec<EstimatorRun>, Error> {
    let motor = with_magnet_temperature(motor)?;
    let (lo, hi) = motor.magnet_range_c();
    let mut set: Vec<f64> = SET_TEMPS_C.iter().map(|t| t.clamp(lo, hi)).collect();
    set.dedup();
    let spec = ThermalSpec::default();
    let dead = motor.drive().inverter.dead_time_s;
    let mut runs = Vec::new();
    for (drive, cycle, repeat, soak) in DRIVES {
        let rows = std::iter::once((CORNERS[0], true)).chain(CORNERS.iter().map(|c| (*c, false)));
        for ((corner, r, c), truth) in rows {
            let temperature = TemperatureSetup {
                plant: PlantTemperature::Thermal {
                    spec,
                    initial_c: soak.unwrap_or(spec.coolant_temp_c),
                },
                scheduled_c: Some(set.clone()),
                estimator: if truth {
                    EstimatorKind::Truth
                } else {
                    EstimatorKind::Fused
                },
                controller_thermal: Some(mismatched(&spec.params, r, c)),
                ..Default::default()
            };
            let opts = ScenarioOptions {
                cycle,
                repeat,
                temperature,
                dead_time_s: Some(dead),
                ..o.clone()
            };
            let mut config = scenario::config(ScenarioKind::DriveCycle, &motor, strategy, &opts)?;
            config.log_every = 0;
            runs.push(EstimatorRun {
                drive,
                corner,
                truth,
                config,
            });
        }
    }
    Ok(runs)
}
