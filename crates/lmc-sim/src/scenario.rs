//! The named scenarios of `lmc-sim` (paper Figs. 9–11, Fig. 2, and drive cycles).
use lmc_core::AtTemperature as _;
use lmc_core::MachineModel;
use std::path::Path;

use lmc_io::AnyMotor;

use crate::Error;
use crate::control::StrategyKind;
use crate::data::DataSource;
use crate::dclink::DcLink;
use crate::inverter::Inverter;
use crate::sim::{Config, Mechanics};
use crate::vehicle::{Vehicle, VehicleSim};

/// Current-loop bandwidth of every scenario (Hz).
pub const BANDWIDTH_HZ: f64 = 400.0;

/// A dynamo-bench configuration: `speed_rpm` points (linear), `torque_nm` steps, a DC link.
pub fn dynamo(
    motor: &AnyMotor,
    strategy: StrategyKind,
    speed_rpm: Vec<(f64, f64)>,
    torque_nm: Vec<(f64, f64)>,
    dc_link: DcLink,
    duration_s: f64,
) -> Config {
    Config {
        motor: motor.clone(),
        strategy,
        dc_link,
        inverter: Inverter::of_drive(motor.drive()),
        mechanics: Mechanics::Dynamo {
            speed_rpm,
            torque_nm,
        },
        duration_s,
        bandwidth_hz: BANDWIDTH_HZ,
        log_every: 1,
        faults: Default::default(),
        sensor: Default::default(),
        temperature: Default::default(),
    }
}

/// Paper Fig. 9 (2000 rpm) / Fig. 10 (6000 rpm): torque steps up to 75 % of the envelope and
/// back, 0.2 s each, at constant speed and Vdc; the motor with at least [`SCENARIO_RESERVE`]
/// (as every named scenario but [`headroom`]).
pub fn torque_steps(
    motor: &AnyMotor,
    strategy: StrategyKind,
    speed_rpm: f64,
) -> Result<Config, Error> {
    let motor = &with_scenario_reserve(motor, 0.0)?;
    let vdc = motor.drive().vdc;
    let tmax = motor.max_torque(speed_rpm, vdc)?.torque_nm;
    let steps = [0.0, 0.25, 0.5, 0.75, 0.5, 0.25, 0.0];
    let torque = steps
        .iter()
        .enumerate()
        .map(|(k, f)| {
            (
                0.05 + 0.2 * k as f64 - if k == 0 { 0.05 } else { 0.0 },
                f * tmax,
            )
        })
        .collect();
    Ok(dynamo(
        motor,
        strategy,
        vec![(0.0, speed_rpm)],
        torque,
        DcLink::Constant(vdc),
        1.3,
    ))
}

/// Paper Fig. 11: the maximum torque, then power-limited operation while the dynamo ramps
/// the speed from 0 to rpm_max over 3 s (the request is above the envelope throughout); the
/// motor with at least [`SCENARIO_RESERVE`].
pub fn envelope(motor: &AnyMotor, strategy: StrategyKind) -> Result<Config, Error> {
    let motor = &with_scenario_reserve(motor, 0.0)?;
    Ok(dynamo(
        motor,
        strategy,
        vec![(0.0, 0.0), (0.1, 0.0), (3.1, motor.drive().rpm_max)],
        vec![(0.0, 1e4)],
        DcLink::Constant(motor.drive().vdc),
        3.1,
    ))
}

/// Paper Fig. 2: 80 N·m at 3000 rpm while Vdc drops from 240 V to 210 V in 20 ms. On another
/// motor the same drop relative to its `vdc` (by 12.5 %), at 3000 rpm (at most half its
/// top speed) and 80 N·m (at most 60 % of its maximum torque there); the motor with at least
/// [`SCENARIO_RESERVE`].
pub fn vdc_sag(motor: &AnyMotor, strategy: StrategyKind) -> Result<Config, Error> {
    let motor = &with_scenario_reserve(motor, 0.0)?;
    let v = motor.drive().vdc;
    let speed_rpm = VDC_SAG_RPM.min(0.5 * motor.drive().rpm_max);
    let torque_nm = VDC_SAG_NM.min(0.6 * motor.max_torque(speed_rpm, v)?.torque_nm);
    let profile = vec![
        (0.0, v),
        (0.1, v),
        (0.12, v * 210.0 / 240.0),
        (0.3, v * 210.0 / 240.0),
    ];
    Ok(dynamo(
        motor,
        strategy,
        vec![(0.0, speed_rpm)],
        vec![(0.0, 0.0), (0.02, torque_nm)],
        DcLink::Profile(profile),
        0.3,
    ))
}

/// Why the current controller needs a voltage reserve: the torque steps of [`torque_steps`]
/// at `speed_rpm` (in field weakening) on the motor as given — every other scenario raises
/// its `voltage_reserve` to [`SCENARIO_RESERVE`] — so only the motor's own reserve keeps
/// voltage free. Compare the summary's saturated ticks and RMS tracking error for reserves 0
/// and 0.05 (`lmc-sim headroom --voltage-reserve 0.05`).
pub fn headroom(motor: &AnyMotor, strategy: StrategyKind, speed_rpm: f64) -> Result<Config, Error> {
    let mut cfg = torque_steps(motor, strategy, speed_rpm)?;
    cfg.motor = motor.clone();
    Ok(cfg)
}

/// The voltage reserve the named scenarios give a motor that keeps less (an optimum
/// exactly on the voltage limit leaves the PI controllers no voltage to act with, and they
/// saturate): `Vmax = (1 − 0.05)·m·Vdc/√3`.
pub const SCENARIO_RESERVE: f64 = 0.05;

/// The reserve a drive with dead time `dead_time_s` (s) needs: [`SCENARIO_RESERVE`] plus
/// the largest dead-time compensation, `(4/π)·(t_d·f_sw·Vdc + vce0 + r_on·i_max)` over
/// `m·Vdc/√3` (the compensation is voltage the current controller cannot use).
pub fn scenario_reserve(motor: &AnyMotor, dead_time_s: f64) -> f64 {
    let d = motor.drive();
    if dead_time_s <= 0.0 {
        return SCENARIO_RESERVE;
    }
    let inv = lmc_core::inverter::InverterParams {
        dead_time_s,
        ..d.inverter
    };
    let comp = 4.0 / std::f64::consts::PI * inv.voltage_error_v(d.vdc, d.i_max);
    (SCENARIO_RESERVE + comp / motor.vmax(d.vdc)).min(0.3)
}

/// `motor` with at least [`scenario_reserve`].
pub fn with_scenario_reserve(motor: &AnyMotor, dead_time_s: f64) -> Result<AnyMotor, Error> {
    let want = scenario_reserve(motor, dead_time_s);
    Ok(if motor.drive().voltage_reserve < want {
        motor.with_voltage_reserve(want)?
    } else {
        motor.clone()
    })
}

/// Speed (rpm) and torque (N·m) of the paper's Fig. 2.
const VDC_SAG_RPM: f64 = 3000.0;
const VDC_SAG_NM: f64 = 80.0;

/// The FCEV of `data/vehicle_fcev.toml` (or `o.vehicle_toml`, with `o.gear_ratio`) on a
/// cycle, on the DC link [`DriveLink::of`] picks: stiff at the motor's `vdc` by default (the
/// drive the motor file describes), stiff at `o.vdc`, or with `o.fuel_cell` the paper's
/// fuel-cell stack of `data/fuel_cell_stack.toml`, the table then made at the stack's
/// open-circuit voltage (its largest) and corrected on line, as the paper proposes.
/// Logs at 50 Hz by default ([`DRIVE_CYCLE_LOG_EVERY`]). The motor with at least
/// [`SCENARIO_RESERVE`].
pub fn drive_cycle(
    motor: &AnyMotor,
    strategy: StrategyKind,
    o: &ScenarioOptions<'_>,
) -> Result<Config, Error> {
    let motor = &with_scenario_reserve(motor, 0.0)?;
    let data = o.data;
    let cycle = data.cycle(o.cycle)?.repeated(o.repeat);
    let mut vehicle = match o.vehicle_toml {
        Some(text) => Vehicle::parse(text, Path::new("<vehicle_toml>"))?,
        None => data.vehicle()?,
    };
    if let Some(g) = o.gear_ratio {
        vehicle = vehicle.with_gear_ratio(g)?;
    }
    let (motor, dc_link) = match DriveLink::of(o)? {
        DriveLink::Motor => (motor.clone(), DcLink::Constant(motor.drive().vdc)),
        DriveLink::Stiff(v) => (motor.with_vdc(v)?, DcLink::Constant(v)),
        DriveLink::FuelCell => {
            let fc = data.fuel_cell()?;
            (
                motor.with_vdc(fc.open_circuit_voltage())?,
                DcLink::FuelCell(fc),
            )
        }
    };
    let inverter = Inverter::of_drive(motor.drive());
    let duration_s = cycle.duration_s();
    Ok(Config {
        motor,
        strategy,
        dc_link,
        inverter,
        mechanics: Mechanics::Vehicle(Box::new(VehicleSim::new(vehicle, cycle))),
        duration_s,
        bandwidth_hz: BANDWIDTH_HZ,
        log_every: DRIVE_CYCLE_LOG_EVERY,
        faults: Default::default(),
        sensor: Default::default(),
        temperature: Default::default(),
    })
}

/// Drive cycles log every 160th control tick (50 Hz, a logged instant every 20 ms): the
/// speed trace is 1 Hz data and torque is refreshed at 800 Hz, so 50 Hz draws every
/// manoeuvre; a logged instant takes about 245 bytes in the file (eight CDR messages and their
/// MCAP index entries), a UDDS run (1369 s) 17 MB. Transients of the current loop are the
/// other scenarios' business (they log every tick).
pub const DRIVE_CYCLE_LOG_EVERY: u64 = 160;

lmc_core::vocabulary! {
    /// The scenarios of the CLI and `lmc.simulate`.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum ScenarioKind("scenario") {
        /// Torque steps at constant speed (paper Fig. 9; Fig. 10 at 6000 rpm).
        TorqueSteps = "torque-steps",
        /// Maximum torque and power while the speed ramps to rpm_max (Fig. 11).
        Envelope = "envelope",
        /// Vdc drop 240 -> 210 V at 3000 rpm, 80 N·m (Fig. 2).
        VdcSag = "vdc-sag",
        /// The FCEV on a drive cycle with the fuel-cell DC link.
        DriveCycle = "drive-cycle",
        /// Torque steps in field weakening on the motor's own reserve (the other scenarios
        /// raise it to 5 %): what the motor's voltage reserve does.
        Headroom = "headroom",
        /// The torque steps at magnet temperatures −20, 20, 80, 150 °C with one table and
        /// with the table set (the CLI runs all eight; one run is torque-steps with the
        /// temperatures given).
        Temperature = "temperature",
        /// The magnet-temperature estimators on heated drive cycles against a real
        /// inverter, at the corners of a thermal mismatch (the CLI runs the matrix of
        /// [`crate::estimator_scenario`]; one run is drive-cycle with the options given).
        Estimator = "estimator",
    }
}

/// What a scenario needs besides the motor and the strategy.
#[derive(Clone, Debug)]
pub struct ScenarioOptions<'a> {
    /// Speed of `torque-steps` (rpm).
    pub speed_rpm: f64,
    /// Drive cycle name of `drive-cycle` (wltc3b, udds, hwfet, us06).
    pub cycle: &'a str,
    /// Where the cycle, vehicle and fuel-cell data come from (`drive-cycle`).
    pub data: DataSource<'a>,
    /// A stiff DC link at this voltage (V) instead of the motor's `vdc`; the table is made
    /// at it.
    pub vdc: Option<f64>,
    /// Drive cycles on the fuel-cell stack of the data instead of a stiff link (the paper's
    /// FCEV; `vdc-sag` has its own sagging profile).
    pub fuel_cell: bool,
    /// Vehicle TOML text instead of the data's vehicle file (`drive-cycle`).
    pub vehicle_toml: Option<&'a str>,
    /// Reducer ratio instead of the vehicle file's (`drive-cycle`).
    pub gear_ratio: Option<f64>,
    /// The cycle driven this many times back to back (`drive-cycle`; long enough to heat the
    /// motor, e.g. US06 × 5).
    pub repeat: usize,
    /// The plant's temperatures and the controller's table over temperature.
    pub temperature: crate::sim::TemperatureSetup,
    /// A real inverter's dead time (s; 0: an ideal inverter); `None`: the motor's
    /// `[inverter] dead_time_s` when an estimator runs, else an ideal inverter.
    pub dead_time_s: Option<f64>,
}

impl Default for ScenarioOptions<'_> {
    fn default() -> Self {
        ScenarioOptions {
            speed_rpm: 2000.0,
            cycle: "wltc3b",
            data: DataSource::Builtin,
            vdc: None,
            fuel_cell: false,
            vehicle_toml: None,
            gear_ratio: None,
            repeat: 1,
            temperature: Default::default(),
            dead_time_s: None,
        }
    }
}

/// A drive cycle's DC link, as the options ask for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DriveLink {
    /// Stiff at the motor's `vdc` (the default).
    Motor,
    /// Stiff at this voltage (V): `vdc`.
    Stiff(f64),
    /// The fuel-cell stack of the data: `fuel_cell`.
    FuelCell,
}

impl DriveLink {
    /// The link `o` asks for; `vdc` and `fuel_cell` together are an error.
    pub fn of(o: &ScenarioOptions<'_>) -> Result<Self, Error> {
        match (o.vdc, o.fuel_cell) {
            (Some(_), true) => Err(Error::Input {
                message: "`vdc` (a stiff DC link) and `fuel_cell` (the stack) exclude each other"
                    .into(),
            }),
            (Some(v), false) => Ok(DriveLink::Stiff(v)),
            (None, true) => Ok(DriveLink::FuelCell),
            (None, false) => Ok(DriveLink::Motor),
        }
    }
}

/// The configuration of `kind` for `motor` and `strategy`.
pub fn config(
    kind: ScenarioKind,
    motor: &AnyMotor,
    strategy: StrategyKind,
    o: &ScenarioOptions<'_>,
) -> Result<Config, Error> {
    let stiff = match (kind, o.vdc) {
        (ScenarioKind::DriveCycle, _) | (_, None) => None,
        (_, Some(v)) => Some(motor.with_vdc(v)?),
    };
    let m = stiff.as_ref().unwrap_or(motor);
    let dead_time_s = dead_time_of(motor, o)?;
    let reserved = with_scenario_reserve(m, dead_time_s)?;
    let m = if kind == ScenarioKind::Headroom {
        m
    } else {
        &reserved
    };
    let motor = &with_scenario_reserve(motor, dead_time_s)?;
    let mut cfg = match kind {
        ScenarioKind::TorqueSteps | ScenarioKind::Temperature => {
            torque_steps(m, strategy, o.speed_rpm)?
        }
        ScenarioKind::Envelope => envelope(m, strategy)?,
        ScenarioKind::VdcSag => vdc_sag(m, strategy)?,
        ScenarioKind::Headroom => headroom(m, strategy, o.speed_rpm)?,
        ScenarioKind::DriveCycle | ScenarioKind::Estimator => drive_cycle(motor, strategy, o)?,
    };
    cfg.temperature = o.temperature.clone();
    if dead_time_s > 0.0 {
        let i_max = cfg.motor.drive().i_max;
        cfg.inverter.errors = Some(crate::inverter::VoltageErrors::new(dead_time_s, i_max));
        cfg.sensor = crate::sim::CurrentSensor::real(i_max);
    }
    Ok(cfg)
}

/// The dead time of a real inverter ([`crate::inverter::VoltageErrors`], with
/// [`crate::sim::CurrentSensor::real`]) `o` asks for: its own, else the motor's
/// `[inverter] dead_time_s` when an estimator runs, else 0 (an ideal inverter).
fn dead_time_of(motor: &AnyMotor, o: &ScenarioOptions<'_>) -> Result<f64, Error> {
    let estimating = o.temperature.estimator != crate::estimation::EstimatorKind::Truth;
    Ok(match o.dead_time_s {
        Some(t) if !(t.is_finite() && (0.0..1e-4).contains(&t)) => {
            return Err(Error::Input {
                message: format!(
                    "`dead_time_s` = {t} must be finite and in 0 ..< 1e-4 s (0: an ideal inverter)"
                ),
            });
        }
        Some(t) => t,
        None if estimating => motor.drive().inverter.dead_time_s,
        None => 0.0,
    })
}

/// The magnet temperatures of the temperature scenario (°C).
pub const SCENARIO_TEMPS_C: [f64; 4] = [-20.0, 20.0, 80.0, 150.0];
/// The table set's temperatures of the temperature scenario (°C).
pub const SCHEDULE_TEMPS_C: [f64; 4] = [-40.0, 20.0, 80.0, 150.0];
/// The ψm temperature coefficient the temperature scenario gives a motor without one (1/K).
pub const NDFEB_PSI_M_TEMP_COEFF: f64 = -0.0011;

/// A constant motor without a ψm coefficient with [`NDFEB_PSI_M_TEMP_COEFF`]; any other
/// motor as it is.
pub fn with_ndfeb_coefficient(motor: &AnyMotor) -> Result<AnyMotor, Error> {
    Ok(match motor {
        AnyMotor::Constant(m) if m.motor.params().psi_m_temp_coeff == 0.0 => {
            let mut p = *m.motor.params();
            p.psi_m_temp_coeff = NDFEB_PSI_M_TEMP_COEFF;
            AnyMotor::from(lmc_io::NamedMotor {
                name: m.name.clone(),
                motor: lmc_core::Motor::new(p).map_err(|source| lmc_io::Error::Param {
                    path: "<motor>".into(),
                    source,
                })?,
                thermal: m.thermal,
            })
        }
        m => m.clone(),
    })
}

/// The temperature scenario: the torque steps of `torque-steps` at `speed_rpm` with the plant
/// at each of [`SCENARIO_TEMPS_C`] (magnet and winding), once with one table at the reference
/// temperature and once with the table set over [`SCHEDULE_TEMPS_C`] blended at the (exact)
/// magnet temperature. A constant motor without a ψm coefficient gets
/// [`NDFEB_PSI_M_TEMP_COEFF`]. Returns `(temperature, scheduled, config)` per run.
pub fn temperature_runs(
    motor: &AnyMotor,
    strategy: StrategyKind,
    speed_rpm: f64,
) -> Result<Vec<(f64, bool, Config)>, Error> {
    let motor = with_ndfeb_coefficient(motor)?;
    let (lo, hi) = motor.magnet_range_c();
    let schedule: Vec<f64> = SCHEDULE_TEMPS_C.iter().map(|t| t.clamp(lo, hi)).collect();
    let mut runs = Vec::new();
    for &t in &SCENARIO_TEMPS_C {
        for scheduled in [false, true] {
            let mut cfg = torque_steps(&motor, strategy, speed_rpm)?;
            cfg.temperature = crate::sim::TemperatureSetup {
                plant: crate::sim::PlantTemperature::Fixed(lmc_core::Temperatures::both(
                    t.clamp(lo, hi),
                )),
                scheduled_c: scheduled.then(|| schedule.clone()),
                ..Default::default()
            };
            runs.push((t, scheduled, cfg));
        }
    }
    Ok(runs)
}
