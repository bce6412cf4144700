//! `lmc-sim`: run a scenario, print its summary, log it to MCAP.
//!
//! `lmc-sim SCENARIO [--motor FILE] [--strategy lmc|mtpa|exact] [--compare [--no-exact]] [--voltage-reserve R] --out run.mcap`
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use clap::builder::TypedValueParser as _;
use lmc_core::MachineModel as _;
use lmc_sim::control::StrategyKind;
use lmc_sim::data::DataSource;
use lmc_sim::scenario::{ScenarioKind, ScenarioOptions};
use lmc_sim::sim::{Summary, motor_of, print_summary, run};
use lmc_sim::simulation::Simulation;
use lmc_sim::{Error, scenario};

/// Drive simulation of loss-minimizing current control.
#[derive(Parser, Debug)]
#[command(name = "lmc-sim", version)]
struct Cli {
    /// The scenario.
    #[arg(value_parser = vocabulary_parser::<ScenarioKind>(ScenarioKind::NAMES))]
    scenario: ScenarioKind,
    /// Motor TOML file [default: the paper's motor].
    #[arg(long, value_name = "FILE")]
    motor: Option<PathBuf>,
    /// Reference strategy.
    #[arg(long, default_value = "lmc", value_parser = vocabulary_parser::<StrategyKind>(StrategyKind::NAMES))]
    strategy: StrategyKind,
    /// Run every strategy and print them side by side (logs only the selected one).
    #[arg(long)]
    compare: bool,
    /// With --compare, leave out the exact solver (minutes on a drive cycle).
    #[arg(long, requires = "compare")]
    no_exact: bool,
    /// MCAP log to write.
    #[arg(long, value_name = "FILE.mcap")]
    out: Option<PathBuf>,
    /// Speed of torque-steps (rpm).
    #[arg(long, default_value_t = 2000.0)]
    speed_rpm: f64,
    /// Drive cycle: wltc3b, udds, hwfet or us06.
    #[arg(long, default_value = "wltc3b")]
    cycle: String,
    /// Log every n-th 125 us control tick (0: no log) [default: 1, drive cycles 160 = 50 Hz]; a
    /// logged instant is about 245 bytes: a UDDS run 17 MB at 160, 2.1 GB at 1.
    #[arg(long)]
    log_every: Option<u64>,
    /// Folder with cycles/, vehicle_fcev.toml and fuel_cell_stack.toml [default: the
    /// built-in copies of the repository's data/].
    #[arg(long, value_name = "DIR")]
    data: Option<PathBuf>,
    /// A stiff DC link at this voltage (V) instead of the motor's vdc; the table is made at
    /// it.
    #[arg(long, value_name = "V", conflicts_with = "fuel_cell")]
    vdc: Option<f64>,
    /// Drive cycles on the fuel-cell stack of the data (the paper's FCEV, about 240-313 V)
    /// instead of a stiff link at the motor's vdc; the table is made at its open-circuit
    /// voltage.
    #[arg(long)]
    fuel_cell: bool,
    /// Vehicle TOML file of drive-cycle [default: the FCEV of data/].
    #[arg(long, value_name = "FILE")]
    vehicle: Option<PathBuf>,
    /// Reducer ratio of drive-cycle [default: the vehicle file's].
    #[arg(long)]
    gear_ratio: Option<f64>,
    /// The motor's voltage reserve for the current controller (0 <= r < 0.5) instead of its
    /// file's [default: the file's, 0].
    #[arg(long, value_name = "R")]
    voltage_reserve: Option<f64>,
    /// The plant's magnet temperature (°C) [default: the motor's reference temperature].
    #[arg(
        long,
        value_name = "C",
        allow_hyphen_values = true,
        conflicts_with = "thermal"
    )]
    magnet_temp_c: Option<f64>,
    /// The plant's winding temperature (°C) [default: the motor's reference temperature].
    #[arg(
        long,
        value_name = "C",
        allow_hyphen_values = true,
        conflicts_with = "thermal"
    )]
    winding_temp_c: Option<f64>,
    /// The plant's temperatures from the lumped thermal network (the motor file's
    /// `[thermal]` table, else a traction default), heated by the loss.
    #[arg(long)]
    thermal: bool,
    /// Initial temperature of every thermal node (°C) [default: the coolant's].
    #[arg(
        long,
        value_name = "C",
        allow_hyphen_values = true,
        requires = "thermal"
    )]
    initial_temp_c: Option<f64>,
    /// The controller's magnet-temperature estimate minus the plant's (°C).
    #[arg(
        long,
        value_name = "C",
        allow_hyphen_values = true,
        default_value_t = 0.0
    )]
    temp_bias_c: f64,
    /// Magnet temperatures (°C, comma-separated) of the controller's table set, blended at
    /// its estimate [default: one table at the reference temperature].
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    magnet_temps: Option<String>,
    /// Drive the cycle this many times back to back (drive-cycle).
    #[arg(long, default_value_t = 1)]
    repeat: usize,
}

/// The temperature setup of the command line.
fn temperature(
    cli: &Cli,
    motor: &lmc_io::AnyMotor,
) -> Result<lmc_sim::sim::TemperatureSetup, Error> {
    use lmc_sim::sim::{PlantTemperature, TemperatureSetup};
    let reference = (motor.reference_magnet_temp_c(), motor.drive().temp_ref_c);
    let plant = if cli.thermal {
        let spec = match &cli.motor {
            Some(path) => lmc_io::thermal_file::load_thermal(path)?.unwrap_or_default(),
            None => lmc_io::thermal_file::ThermalSpec::default(),
        };
        let initial_c = cli.initial_temp_c.unwrap_or(spec.coolant_temp_c);
        PlantTemperature::Thermal { spec, initial_c }
    } else if cli.magnet_temp_c.is_some() || cli.winding_temp_c.is_some() {
        PlantTemperature::Fixed(lmc_core::Temperatures {
            magnet_c: cli.magnet_temp_c.unwrap_or(reference.0),
            winding_c: cli.winding_temp_c.unwrap_or(reference.1),
        })
    } else {
        PlantTemperature::Reference
    };
    let scheduled_c = cli
        .magnet_temps
        .as_deref()
        .map(|list| {
            lmc_io::temperature_maps::parse_temperature_list(list).map_err(|e| Error::Input {
                message: format!("--magnet-temps: {e}"),
            })
        })
        .transpose()?;
    Ok(TemperatureSetup {
        plant,
        scheduled_c,
        estimate_bias_c: cli.temp_bias_c,
    })
}

/// The temperature scenario: eight runs, then the table of torque error and energy.
fn temperature_scenario(cli: &Cli) -> Result<(), Error> {
    let motor = motor_of(cli.motor.as_deref())?;
    println!(
        "{:>8} {:<10} {:>16} {:>10} {:>16} {:>16}",
        "magnet_C", "table", "torque_error_Nm", "dc_Wh", "max_voltage_ratio", "voltage_limited"
    );
    for (t, scheduled, cfg) in scenario::temperature_runs(&motor, cli.strategy, cli.speed_rpm)? {
        let s = run(&cfg, None)?;
        println!(
            "{:>8.0} {:<10} {:>16.3} {:>10.4} {:>16.4} {:>16.3}",
            t,
            if scheduled { "scheduled" } else { "one-temp" },
            s.mean_torque_error_nm,
            s.dc_j / 3600.0,
            s.max_voltage_ratio,
            s.voltage_limited_share()
        );
    }
    Ok(())
}

/// A clap parser of a vocabulary's names (help lists them; parsing is the enum's `FromStr`).
fn vocabulary_parser<T>(
    names: &'static [&'static str],
) -> impl clap::builder::TypedValueParser<Value = T>
where
    T: std::str::FromStr + Clone + Send + Sync + 'static,
{
    clap::builder::PossibleValuesParser::new(names)
        .try_map(|s: String| s.parse::<T>().map_err(|_| format!("unknown value {s:?}")))
}

/// The run the flags ask for (`vehicle`: the text of `--vehicle`, read by the caller).
fn simulation<'a>(cli: &'a Cli, vehicle: Option<&'a str>) -> Result<Simulation<'a>, Error> {
    let mut motor = motor_of(cli.motor.as_deref())?;
    if let Some(r) = cli.voltage_reserve {
        motor = motor.with_voltage_reserve(r)?;
    }
    let options = ScenarioOptions {
        speed_rpm: cli.speed_rpm,
        cycle: &cli.cycle,
        data: cli
            .data
            .as_deref()
            .map_or(DataSource::Builtin, DataSource::Dir),
        vdc: cli.vdc,
        fuel_cell: cli.fuel_cell,
        vehicle_toml: vehicle,
        gear_ratio: cli.gear_ratio,
        repeat: cli.repeat,
        temperature: temperature(cli, &motor)?,
    };
    Ok(Simulation {
        scenario: cli.scenario,
        strategy: cli.strategy,
        motor,
        options,
        log_every: cli.log_every,
        log: cli.out.clone(),
    })
}

/// The text of `--vehicle`, if given.
fn vehicle_text(cli: &Cli) -> Result<Option<String>, Error> {
    let Some(p) = cli.vehicle.as_deref() else {
        return Ok(None);
    };
    std::fs::read_to_string(p)
        .map(Some)
        .map_err(|source| Error::Read {
            path: p.into(),
            source,
        })
}

/// The strategies side by side: DC link, DC energy, the loss split, and each one's saving of
/// DC-link energy against MTPA.
fn print_comparison(results: &[(StrategyKind, Summary)]) {
    let wh = |j: f64| j / 3600.0;
    if let Some((_, s)) = results.first() {
        println!("\nDC link {:.1}..{:.1} V", s.min_vdc_v, s.max_vdc_v);
    }
    println!(
        "{:<10} {:>12} {:>14} {:>14} {:>14} {:>12} {:>10}",
        "strategy", "dc_Wh", "motor_loss_Wh", "inverter_Wh", "motor+inv_Wh", "clipped_Wh", "rms_A"
    );
    for (st, s) in results {
        println!(
            "{:<10} {:>12.3} {:>14.3} {:>14.3} {:>14.3} {:>12.3} {:>10.3}",
            st.name(),
            wh(s.dc_j),
            wh(s.motor_loss_j()),
            wh(s.inverter_j),
            wh(s.motor_loss_j() + s.inverter_j),
            wh(s.clipped_j),
            s.rms_tracking_a
        );
    }
    let Some(m) = results
        .iter()
        .find(|r| r.0 == StrategyKind::Mtpa)
        .map(|r| r.1)
    else {
        return;
    };
    for (st, l) in results.iter().filter(|r| r.0 != StrategyKind::Mtpa) {
        let saving = m.dc_j - l.dc_j;
        println!(
            "{} saves {:.3} Wh of DC-link energy against mtpa ({:.2} %); motor + inverter loss {:.3} -> {:.3} Wh",
            st.name(),
            wh(saving),
            100.0 * saving / m.dc_j.abs().max(1e-9),
            wh(m.motor_loss_j() + m.inverter_j),
            wh(l.motor_loss_j() + l.inverter_j)
        );
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match real_main(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("lmc-sim: error: {e}");
            ExitCode::from(1)
        }
    }
}

fn real_main(cli: &Cli) -> Result<(), Error> {
    if cli.scenario == ScenarioKind::Temperature {
        return temperature_scenario(cli);
    }
    let strategies = if cli.compare {
        let mut s = vec![
            StrategyKind::LmcDrive,
            StrategyKind::LmcMotor,
            StrategyKind::Mtpa,
        ];
        if !cli.no_exact {
            s.push(StrategyKind::Exact);
        }
        s
    } else {
        vec![cli.strategy]
    };
    let vehicle = vehicle_text(cli)?;
    let base = simulation(cli, vehicle.as_deref())?;
    let mut results: Vec<(StrategyKind, Summary)> = Vec::new();
    for &st in &strategies {
        // Only the selected strategy is logged.
        let log = base.log.clone().filter(|_| st == cli.strategy);
        let s = Simulation {
            strategy: st,
            log,
            ..base.clone()
        }
        .run()?;
        print_summary(&format!("{:?} / {}", cli.scenario, st.name()), &s);
        results.push((st, s));
    }
    if cli.compare {
        print_comparison(&results);
    }
    if let Some(path) = &cli.out {
        println!("log: {}", path.display());
    }
    Ok(())
}
