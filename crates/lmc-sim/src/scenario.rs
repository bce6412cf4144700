//! The named scenarios of `lmc-sim` (paper Figs. 9–11, Fig. 2, and drive cycles).
use std::path::Path;

use lmc_io::AnyMotor;

use crate::Error;
use crate::control::StrategyKind;
use crate::dclink::{DcLink, FuelCell};
use crate::inverter::Inverter;
use crate::sim::{Config, Mechanics};
use crate::vehicle::{Cycle, Vehicle, VehicleSim};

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
        inverter: Inverter::default(),
        mechanics: Mechanics::Dynamo {
            speed_rpm,
            torque_nm,
        },
        duration_s,
        bandwidth_hz: BANDWIDTH_HZ,
        log_every: 1,
        faults: Default::default(),
    }
}

/// Paper Fig. 9 (2000 rpm) / Fig. 10 (6000 rpm): torque steps up to 75 % of the envelope and
/// back, 0.2 s each, at constant speed and Vdc.
pub fn torque_steps(
    motor: &AnyMotor,
    strategy: StrategyKind,
    speed_rpm: f64,
) -> Result<Config, Error> {
    let vdc = motor.vdc();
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
/// the speed from 0 to rpm_max over 3 s (the request is above the envelope throughout).
pub fn envelope(motor: &AnyMotor, strategy: StrategyKind) -> Config {
    dynamo(
        motor,
        strategy,
        vec![(0.0, 0.0), (0.1, 0.0), (3.1, motor.rpm_max())],
        vec![(0.0, 1e4)],
        DcLink::Constant(motor.vdc()),
        3.1,
    )
}

/// Paper Fig. 2: 80 N·m at 3000 rpm while Vdc drops from 240 V to 210 V in 20 ms. On another
/// motor the same drop relative to its `vdc` (by 12.5 %), at 3000 rpm (at most half its
/// top speed) and 80 N·m (at most 60 % of its maximum torque there).
pub fn vdc_sag(motor: &AnyMotor, strategy: StrategyKind) -> Result<Config, Error> {
    let v = motor.vdc();
    let speed_rpm = VDC_SAG_RPM.min(0.5 * motor.rpm_max());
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

/// Speed (rpm) and torque (N·m) of the paper's Fig. 2.
const VDC_SAG_RPM: f64 = 3000.0;
const VDC_SAG_NM: f64 = 80.0;

/// The cycles shipped in `data/cycles`.
pub const CYCLES: [(&str, &str); 4] = [
    ("wltc3b", "wltc_class3b.csv"),
    ("udds", "udds.csv"),
    ("hwfet", "hwfet.csv"),
    ("us06", "us06.csv"),
];

/// The FCEV of `data/vehicle_fcev.toml` on a cycle with the fuel-cell DC link of
/// `data/fuel_cell_stack.toml`; the table is made at the stack's open-circuit voltage (its
/// largest) and corrected on line, as the paper proposes. Logs at 100 Hz by default.
pub fn drive_cycle(
    motor: &AnyMotor,
    strategy: StrategyKind,
    cycle: &str,
    data_dir: &Path,
) -> Result<Config, Error> {
    let file = CYCLES
        .iter()
        .find(|c| c.0 == cycle)
        .map(|c| c.1)
        .ok_or_else(|| Error::Data {
            path: data_dir.join("cycles"),
            message: format!("unknown cycle `{cycle}` (known: wltc3b, udds, hwfet, us06)"),
        })?;
    let cycle = Cycle::load(cycle, &data_dir.join("cycles").join(file))?;
    let vehicle = Vehicle::load(&data_dir.join("vehicle_fcev.toml"))?;
    let fc = FuelCell::load(&data_dir.join("fuel_cell_stack.toml"))?;
    let motor = motor.with_vdc(fc.open_circuit_voltage())?;
    let duration_s = cycle.duration_s();
    Ok(Config {
        motor,
        strategy,
        dc_link: DcLink::FuelCell(fc),
        inverter: Inverter::default(),
        mechanics: Mechanics::Vehicle(Box::new(VehicleSim::new(vehicle, cycle))),
        duration_s,
        bandwidth_hz: BANDWIDTH_HZ,
        log_every: 80,
        faults: Default::default(),
    })
}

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
    }
}

/// What a scenario needs besides the motor and the strategy.
#[derive(Clone, Debug)]
pub struct ScenarioOptions<'a> {
    /// Speed of `torque-steps` (rpm).
    pub speed_rpm: f64,
    /// Drive cycle name of `drive-cycle` (wltc3b, udds, hwfet, us06).
    pub cycle: &'a str,
    /// Folder with cycles/, vehicle_fcev.toml and fuel_cell_stack.toml (`drive-cycle`).
    pub data_dir: Option<&'a Path>,
}

/// The configuration of `kind` for `motor` and `strategy`.
pub fn config(
    kind: ScenarioKind,
    motor: &AnyMotor,
    strategy: StrategyKind,
    o: &ScenarioOptions<'_>,
) -> Result<Config, Error> {
    Ok(match kind {
        ScenarioKind::TorqueSteps => torque_steps(motor, strategy, o.speed_rpm)?,
        ScenarioKind::Envelope => envelope(motor, strategy),
        ScenarioKind::VdcSag => vdc_sag(motor, strategy)?,
        ScenarioKind::DriveCycle => {
            let dir = o.data_dir.ok_or_else(|| Error::Input {
                message: "drive-cycle needs the data folder (the repository's data/)".into(),
            })?;
            drive_cycle(motor, strategy, o.cycle, dir)?
        }
    })
}
