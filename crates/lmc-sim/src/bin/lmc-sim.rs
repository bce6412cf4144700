//! `lmc-sim`: run a scenario, print its summary, log it to MCAP.
//!
//! `lmc-sim SCENARIO [--motor FILE] [--strategy lmc|mtpa|exact] [--compare [--no-exact]] [--voltage-reserve R] --out run.mcap`
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use clap::builder::TypedValueParser as _;
use lmc_sim::control::StrategyKind;
use lmc_sim::data::DataSource;
use lmc_sim::log::McapLog;
use lmc_sim::scenario::{ScenarioKind, ScenarioOptions};
use lmc_sim::sim::{Config, Summary, motor_of, print_summary, run};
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
    /// Log every n-th 125 us control tick [default: 1, drive cycles 80].
    #[arg(long)]
    log_every: Option<u64>,
    /// Folder with cycles/, vehicle_fcev.toml and fuel_cell_stack.toml [default: the
    /// built-in copies of the repository's data/].
    #[arg(long, value_name = "DIR")]
    data: Option<PathBuf>,
    /// A stiff DC link at this voltage (V) instead of the scenario's own (drive cycles: the
    /// fuel-cell stack); the table is made at it.
    #[arg(long, value_name = "V")]
    vdc: Option<f64>,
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

fn config(cli: &Cli, strategy: StrategyKind) -> Result<Config, Error> {
    let mut motor = motor_of(cli.motor.as_deref())?;
    if let Some(r) = cli.voltage_reserve {
        motor = motor.with_voltage_reserve(r)?;
    }
    let vehicle = cli
        .vehicle
        .as_deref()
        .map(|p| {
            std::fs::read_to_string(p).map_err(|source| Error::Read {
                path: p.into(),
                source,
            })
        })
        .transpose()?;
    let options = ScenarioOptions {
        speed_rpm: cli.speed_rpm,
        cycle: &cli.cycle,
        data: cli
            .data
            .as_deref()
            .map_or(DataSource::Builtin, DataSource::Dir),
        vdc: cli.vdc,
        vehicle_toml: vehicle.as_deref(),
        gear_ratio: cli.gear_ratio,
    };
    let mut cfg = scenario::config(cli.scenario, &motor, strategy, &options)?;
    if let Some(n) = cli.log_every {
        cfg.log_every = n;
    }
    Ok(cfg)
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
    let strategies = if cli.compare && cli.no_exact {
        vec![StrategyKind::Lmc, StrategyKind::Mtpa]
    } else if cli.compare {
        vec![StrategyKind::Lmc, StrategyKind::Mtpa, StrategyKind::Exact]
    } else {
        vec![cli.strategy]
    };
    let mut results: Vec<(StrategyKind, Summary)> = Vec::new();
    for &st in &strategies {
        let cfg = config(cli, st)?;
        let mut log = match (&cli.out, st == cli.strategy) {
            (Some(path), true) => Some(McapLog::create(path)?),
            _ => None,
        };
        let s = run(&cfg, log.as_mut())?;
        if let Some(log) = log {
            log.finish()?;
        }
        print_summary(&format!("{:?} / {}", cli.scenario, st.name()), &s);
        results.push((st, s));
    }
    if cli.compare {
        let wh = |j: f64| j / 3600.0;
        println!(
            "\n{:<8} {:>12} {:>14} {:>14} {:>12} {:>10}",
            "strategy", "dc_Wh", "motor_loss_Wh", "inverter_Wh", "clipped_Wh", "rms_A"
        );
        for (st, s) in &results {
            println!(
                "{:<8} {:>12.3} {:>14.3} {:>14.3} {:>12.3} {:>10.3}",
                st.name(),
                wh(s.dc_j),
                wh(s.motor_loss_j()),
                wh(s.inverter_j),
                wh(s.clipped_j),
                s.rms_tracking_a
            );
        }
        let get = |k: StrategyKind| results.iter().find(|r| r.0 == k).map(|r| r.1);
        if let (Some(l), Some(m)) = (get(StrategyKind::Lmc), get(StrategyKind::Mtpa)) {
            let saving = m.dc_j - l.dc_j;
            println!(
                "lmc saves {:.3} Wh of DC-link energy against mtpa ({:.2} %); motor + inverter loss {:.3} -> {:.3} Wh",
                wh(saving),
                100.0 * saving / m.dc_j.abs().max(1e-9),
                wh(m.motor_loss_j() + m.inverter_j),
                wh(l.motor_loss_j() + l.inverter_j)
            );
        }
    }
    if let Some(path) = &cli.out {
        println!("log: {}", path.display());
    }
    Ok(())
}
