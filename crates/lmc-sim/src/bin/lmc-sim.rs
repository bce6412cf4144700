//! `lmc-sim`: run a scenario, print its summary, log it to MCAP.
//!
//! `lmc-sim SCENARIO [--motor FILE] [--strategy lmc|mtpa|exact] [--compare [--no-exact]] [--voltage-reserve R] --out run.mcap`
//! `lmc-sim estimate --log FILE.csv [--motor FILE] [--mode fused|thermal|flux] [--out FILE.csv]`
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use clap::builder::TypedValueParser as _;
use lmc_core::MachineModel as _;
use lmc_sim::control::StrategyKind;
use lmc_sim::data::DataSource;
use lmc_sim::estimation::EstimatorKind;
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
    /// `[thermal]` table, else a traction default), heated by the loss; the torque command
    /// derated near the table's `winding_max_c` / `magnet_max_c` (see --no-derate).
    #[arg(long)]
    thermal: bool,
    /// With --thermal, do not derate the torque command near the temperature limits.
    #[arg(long, requires = "thermal")]
    no_derate: bool,
    /// With --thermal, the band (K) below each limit over which the torque command falls
    /// to zero.
    #[arg(long, value_name = "K", default_value_t = lmc_core::derating::DEFAULT_BAND_K)]
    derate_band_k: f64,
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
    /// Winding temperatures (°C, comma-separated) of the table set's winding axis, blended at
    /// the controller's winding estimate [default: none].
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    winding_temps: Option<String>,
    /// Drive the cycle this many times back to back (drive-cycle).
    #[arg(long, default_value_t = 1)]
    repeat: usize,
    /// Where the controller's magnet temperature comes from: the plant's truth (plus
    /// --temp-bias-c), or an estimator fed what a drive sees (fused, thermal, flux; all three
    /// run and are judged, the controller follows this one).
    #[arg(long, default_value = "truth", value_parser = vocabulary_parser::<EstimatorKind>(EstimatorKind::NAMES))]
    estimator: EstimatorKind,
    /// The controller's belief of the thermal network: a TOML file with a `[thermal]` table
    /// (a motor file will do) [default: the plant's].
    #[arg(long, value_name = "FILE.toml")]
    controller_thermal: Option<PathBuf>,
    /// A real inverter's dead time (us; 0: ideal) [default: the motor's `[inverter]
    /// dead_time_s` when an estimator runs, else an ideal inverter].
    #[arg(long, value_name = "US")]
    dead_time_us: Option<f64>,
}

/// The temperature setup of the command line.
fn temperature(
    cli: &Cli,
    motor: &lmc_io::AnyMotor,
) -> Result<lmc_sim::sim::TemperatureSetup, Error> {
    use lmc_sim::sim::{PlantTemperature, TemperatureSetup};
    let reference = (motor.reference_magnet_temp_c(), motor.drive().temp_ref_c);
    let spec = motor.thermal().copied().unwrap_or_default();
    let derating = (cli.thermal && !cli.no_derate)
        .then(|| lmc_core::derating::ThermalDerating::new(spec.limits, cli.derate_band_k))
        .transpose()
        .map_err(|e| Error::Input {
            message: format!("--derate-band-k: {e}"),
        })?;
    let plant = if cli.thermal {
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
    let list = |flag: &str, list: &str| {
        lmc_io::temperature_maps::parse_temperature_list(list).map_err(|e| Error::Input {
            message: format!("--{flag}: {e}"),
        })
    };
    let scheduled_c = cli
        .magnet_temps
        .as_deref()
        .map(|l| list("magnet-temps", l))
        .transpose()?;
    let scheduled_winding_c = match cli.winding_temps.as_deref() {
        Some(l) => list("winding-temps", l)?,
        None => Vec::new(),
    };
    let controller_thermal = cli
        .controller_thermal
        .as_deref()
        .map(|p| {
            lmc_io::thermal_file::load_thermal(p)?
                .map(|s| s.params)
                .ok_or_else(|| Error::Input {
                    message: format!("--controller-thermal {}: no `[thermal]` table", p.display()),
                })
        })
        .transpose()?;
    Ok(TemperatureSetup {
        plant,
        scheduled_c,
        scheduled_winding_c,
        estimate_bias_c: cli.temp_bias_c,
        estimator: cli.estimator,
        controller_thermal,
        estimator_initial_c: None,
        derating,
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

/// The estimator scenario: the matrix of drives and thermal corners, one line per run.
fn estimator_scenario(cli: &Cli, vehicle: Option<&str>) -> Result<(), Error> {
    let sim = simulation(cli, vehicle)?;
    let runs = lmc_sim::estimator_scenario::estimator_runs(&sim.motor, cli.strategy, &sim.options)?;
    println!(
        "{:<20} {:<16} {:<6} {:>9} {:>22} {:>22} {:>22} {:>14} {:>16}",
        "drive",
        "controller_thermal",
        "table",
        "magnet_max_C",
        "fused_worst/rms_K",
        "thermal_worst/rms_K",
        "flux_worst/rms_K",
        "winding_worst_K",
        "torque_err_mean/max_%"
    );
    for r in runs {
        let s = run(&r.config, None)?;
        let [f, t, x] = s.estimates;
        let pair = |e: &lmc_sim::estimation::EstimateError| {
            if r.truth {
                "-".to_string()
            } else {
                format!("{:.2} / {:.2}", e.magnet_worst_k, e.magnet_rms_k)
            }
        };
        println!(
            "{:<20} {:<16} {:<6} {:>9.1} {:>22} {:>22} {:>22} {:>14} {:>16}",
            r.drive,
            r.corner,
            if r.truth { "truth" } else { "fused" },
            s.max_magnet_c,
            pair(&f),
            pair(&t),
            pair(&x),
            if r.truth {
                "-".to_string()
            } else {
                format!("{:.2}", f.winding_worst_k)
            },
            format!(
                "{:.3} / {:.2}",
                100.0 * s.reference_torque.mean_relative(),
                100.0 * s.reference_torque.max_relative
            )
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
        dead_time_s: cli.dead_time_us.map(|us| us * 1e-6),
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

/// `lmc-sim estimate`: the magnet-temperature estimator on a drive's CSV log
/// ([`lmc_sim::offline`]): columns `t_s, id_a, iq_a, ud_v, uq_v, speed_rpm[, coolant_c]`.
#[derive(Parser, Debug)]
#[command(name = "lmc-sim estimate", version)]
struct EstimateCli {
    /// The drive's log: a CSV with t_s, id_a, iq_a, ud_v, uq_v, speed_rpm[, coolant_c]
    /// (ud_v, uq_v: the voltage the drive believes reaches the motor, its command less its
    /// dead-time compensation).
    #[arg(long, value_name = "FILE.csv")]
    log: PathBuf,
    /// Motor TOML file [default: the paper's motor].
    #[arg(long, value_name = "FILE")]
    motor: Option<PathBuf>,
    /// fused (observer + thermal network), thermal (the network alone) or flux (the
    /// observer alone).
    #[arg(long, default_value = "fused", value_parser = vocabulary_parser::<lmc_core::estimator::EstimatorMode>(lmc_core::estimator::EstimatorMode::NAMES))]
    mode: lmc_core::estimator::EstimatorMode,
    /// The controller's belief of the thermal network: a TOML file with a `[thermal]` table
    /// [default: the motor file's, else the traction default].
    #[arg(long, value_name = "FILE.toml")]
    controller_thermal: Option<PathBuf>,
    /// Coolant temperature (°C) where the log has no coolant_c column [default: the
    /// `[thermal]` table's, 65].
    #[arg(long, value_name = "C", allow_hyphen_values = true)]
    coolant_c: Option<f64>,
    /// Every node's starting temperature (°C) [default: the coolant's].
    #[arg(long, value_name = "C", allow_hyphen_values = true)]
    initial_c: Option<f64>,
    /// Where to write the log with its estimates [default: FILE.estimate.csv beside the log].
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
}

/// `lmc-sim estimate`.
fn estimate_main(cli: &EstimateCli) -> Result<(), Error> {
    let motor = motor_of(cli.motor.as_deref())?;
    let from = |p: &std::path::Path| lmc_io::thermal_file::load_thermal(p);
    let motor_spec = cli.motor.as_deref().map(from).transpose()?.flatten();
    let spec = match &cli.controller_thermal {
        Some(p) => from(p)?.ok_or_else(|| Error::Input {
            message: format!("--controller-thermal {}: no `[thermal]` table", p.display()),
        })?,
        None => motor_spec.unwrap_or_default(),
    };
    let coolant = cli.coolant_c.unwrap_or(spec.coolant_temp_c);
    let mut est = lmc_io::estimator::Estimator::new(
        &motor,
        cli.mode,
        &spec.params,
        cli.initial_c.unwrap_or(coolant),
    )?;
    let out = cli
        .out
        .clone()
        .unwrap_or_else(|| cli.log.with_extension("estimate.csv"));
    let n = lmc_sim::offline::estimate_csv(&mut est, &motor, &cli.log, coolant, &out)?;
    println!(
        "{n} samples: magnet {:.2} °C, winding {:.2} °C at the end ({} estimate); {}",
        est.magnet_c(),
        est.winding_c(),
        cli.mode.name(),
        out.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    if std::env::args().nth(1).as_deref() == Some("estimate") {
        let args = std::env::args()
            .enumerate()
            .filter(|(k, _)| *k != 1)
            .map(|a| a.1);
        let cli = EstimateCli::parse_from(args);
        return match estimate_main(&cli) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("lmc-sim estimate: error: {e}");
                ExitCode::from(1)
            }
        };
    }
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
    if cli.scenario == ScenarioKind::Estimator {
        return estimator_scenario(cli, vehicle.as_deref());
    }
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
