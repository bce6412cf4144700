//! `tablegen`: generate, cross-check and export a loss-minimizing current table, or fit
//! loss coefficients to measurements. `tablegen --help` for the options.
//!
//! Exit codes: 0 success; 1 bad input (motor file, flags, data); 2 a cross-check failed
//! (the table files are then not written; `crosscheck.csv` is, for diagnosis).
use lmc_core::AtTemperature as _;
use lmc_core::table::PerTickTable as _;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use lmc_core::{MachineModel, TableLayout};
use lmc_tablegen::certificate::{self, Certificate};
use lmc_tablegen::check::{KktSummary, ScanSummary};
use lmc_tablegen::generate::Generated;
use lmc_tablegen::job;
use lmc_tablegen::lmc_io::atomic::write_atomic;
use lmc_tablegen::lmc_io::{AnyMotor, load_motor, load_motor_spec, preset};
use lmc_tablegen::scan::ScanRow;
use lmc_tablegen::{Error, NamedMotor, fit};

/// Loss-minimizing current tables for IPM motors (Lee, Nam et al., 2009).
#[derive(Parser, Debug)]
#[command(name = "tablegen", version, args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    generate: GenerateArgs,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Fit rs, c_fe, c_str and gamma to measured losses (CSV: speed_rpm,id_a,iq_a,loss_w).
    Fit(FitArgs),
    /// Write an analytic saturated machine (a co-energy with self- and cross-saturation) as a
    /// flux-map motor: DIR/synthetic.csv and DIR/synthetic.toml.
    Synth(SynthArgs),
}

#[derive(Args, Debug)]
struct SynthArgs {
    /// Folder to write synthetic.csv and synthetic.toml into.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Grid nodes per axis (5..=201).
    #[arg(long, default_value_t = 25)]
    n: usize,
    /// Strong saturation (incremental Lq down to 25 % at 400 A) instead of mild.
    #[arg(long)]
    strong: bool,
}

#[derive(Args, Debug, Clone)]
struct MotorArgs {
    /// Motor TOML file (keys: name, ld, lq, rs, psi_m, poles, i_max, vdc, c_fe, c_str, gamma, rpm_max).
    #[arg(long, value_name = "FILE", conflicts_with = "preset")]
    motor: Option<PathBuf>,
    /// Built-in motor: `paper` (the paper's Tables 1-2) or `strong-iron`.
    #[arg(long, value_name = "NAME", default_value = "paper")]
    preset: String,
}

impl MotorArgs {
    /// Either kind of motor: a flux-map file or constant parameters.
    fn load_spec(&self) -> Result<AnyMotor, Error> {
        match &self.motor {
            Some(path) => Ok(load_motor_spec(path)?),
            None => Ok(AnyMotor::from(preset(&self.preset)?)),
        }
    }

    fn load(&self) -> Result<NamedMotor, Error> {
        match &self.motor {
            Some(path) => Ok(load_motor(path)?),
            None => Ok(preset(&self.preset)?),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Check {
    /// Solve every point again as an SOCP with clarabel (Kuhn-Tucker cross-check).
    Kkt,
    /// The paper's scanning method on a 0.05 A mesh.
    Scan,
    /// No cross-check.
    None,
}

#[derive(Args, Debug)]
struct GenerateArgs {
    #[command(flatten)]
    motor: MotorArgs,
    /// Output folder [default: out/NAME, NAME from the motor].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Speed-axis points of the table (0..=rpm_max) [default: 64; a flux-map motor's
    /// per-tick table: 48].
    #[arg(long)]
    n_speed: Option<usize>,
    /// Torque-axis points of the table (0..=1 of the envelope) [default: 32; a flux-map
    /// motor's per-tick table: 24].
    #[arg(long)]
    n_torque: Option<usize>,
    /// Cross-checks to run (repeatable).
    #[arg(long, value_enum, default_values_t = [Check::Kkt])]
    check: Vec<Check>,
    /// Speed points of the efficiency map.
    #[arg(long, default_value_t = 56)]
    map_n_speed: usize,
    /// Torque points of the efficiency map.
    #[arg(long, default_value_t = 41)]
    map_n_torque: usize,
    /// Also write report.html: plots of the envelope, the table, the efficiency map, the
    /// loss saved against MTPA and the cross-checks (self-contained, no JavaScript).
    #[arg(long)]
    report: bool,
    /// Magnet temperatures (°C, comma-separated, strictly increasing) of a table set over
    /// magnet temperature, e.g. `-40,20,80,150` [default: that for a constant motor with a
    /// `psi_m_temp_coeff`, the maps' temperatures for maps at several temperatures; else one
    /// table]. `none`: one table.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    magnet_temps: Option<String>,
    /// Winding temperatures (°C, comma-separated, strictly increasing) of the set's second
    /// axis, e.g. `-40,180`: one table per magnet and winding temperature, blended at the
    /// estimated winding temperature too (firmware: `TableSet::blend_with_winding`, C
    /// `lmc_table_from_set_winding`) [default: none, the tables made at the reference
    /// winding temperature]. At most 16 tables in all.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    winding_temps: Option<String>,
    /// What the table minimizes: `drive` (motor + inverter loss, what the DC link pays; the
    /// motor file's `[inverter]`) or `motor` (the motor's loss alone, the paper's objective).
    #[arg(long, default_value = "drive", value_parser = ["drive", "motor"])]
    objective: String,
    /// Requests per temperature of the per-tick check (random, at 60–100 % Vdc).
    #[arg(long, default_value_t = 400)]
    tick_requests: usize,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// The magnet temperatures of the table set to make, if any.
fn magnet_temps(arg: Option<&str>, motor: &AnyMotor) -> Result<Option<Vec<f64>>, Error> {
    match arg {
        Some("none") => Ok(None),
        Some(list) => {
            use lmc_tablegen::lmc_io::temperature_maps::{
                check_set_temperatures, parse_temperature_list,
            };
            let usage = |e: String| Error::Usage(format!("--magnet-temps {list}: {e}"));
            let temps = parse_temperature_list(list).map_err(usage)?;
            check_set_temperatures(&temps, motor.magnet_range_c()).map_err(usage)?;
            if !motor.depends_on_magnet_temperature() {
                eprintln!(
                    "tablegen: warning: --magnet-temps {list}: motor `{}` does not depend on the magnet temperature (a constant motor without psi_m_temp_coeff, or one flux map): every slice of the set is the same table",
                    motor.name()
                );
            }
            Ok(Some(temps))
        }
        None => Ok(job::default_magnet_temps_c(motor)),
    }
}

/// The winding temperatures of the set's winding axis, if any (checked against the motor's
/// range where the set is made).
fn winding_temps(arg: Option<&str>) -> Result<Vec<f64>, Error> {
    match arg {
        None | Some("none") => Ok(Vec::new()),
        Some(list) => lmc_tablegen::lmc_io::temperature_maps::parse_temperature_list(list)
            .map_err(|e| Error::Usage(format!("--winding-temps {list}: {e}"))),
    }
}

/// Print the per-tick check of the single table; `true` if it passed.
fn report_tick(stats: &lmc_tablegen::tick_check::TickStats) -> bool {
    let ok = stats.within_limits(job::TICK_LIMIT_TOLERANCE);
    println!(
        "per-tick check (the table.bin lookup vs the exact optimum, random requests at 60-100 % Vdc): {}; verdict on the limits only (at most {} % beyond the current and voltage limits; torque error and excess loss are reported, not judged): {}",
        stats.summary(),
        100.0 * job::TICK_LIMIT_TOLERANCE,
        if ok { "PASS" } else { "FAIL" }
    );
    ok
}

/// Print the per-temperature check of a set; `true` if every row passed.
fn report_temperatures(rows: &[lmc_tablegen::temperature_check::TemperatureRow]) -> bool {
    let mut ok = true;
    for r in rows {
        let pass = r.set.within_limits(job::TICK_LIMIT_TOLERANCE);
        ok &= pass;
        println!(
            "magnet {:>6.1} °C{}: Tmax(0 rpm) {:.1} N·m; set: {}: {}; one table at the reference temperature: torque error max {:.2} %, beyond the voltage limit max {:.2} %",
            r.magnet_temp_c,
            if r.is_slice { " (slice)" } else { " (blend)" },
            r.envelope[0].1,
            r.set.summary(),
            if pass { "PASS" } else { "FAIL" },
            100.0 * r.single.torque_error_max,
            100.0 * r.single.voltage_excess_max
        );
    }
    ok
}

#[derive(Args, Debug)]
struct FitArgs {
    /// Measured points, CSV with header speed_rpm,id_a,iq_a,loss_w.
    #[arg(long, value_name = "FILE.csv")]
    data: PathBuf,
    /// The motor whose inductances, magnet flux and poles the fit uses.
    #[command(flatten)]
    motor: MotorArgs,
    /// Where to write the fitted motor TOML [default: DATA-fit.toml beside the data].
    #[arg(long, value_name = "FILE.toml")]
    out: Option<PathBuf>,
    /// Smallest iron-loss exponent tried.
    #[arg(long, default_value_t = 1.0)]
    gamma_min: f64,
    /// Largest iron-loss exponent tried.
    #[arg(long, default_value_t = 2.5)]
    gamma_max: f64,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Fit(args)) => run_fit(&args),
        Some(Command::Synth(args)) => run_synth(&args),
        None => run_generate(&cli.generate),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("tablegen: error: {e}");
            ExitCode::from(1)
        }
    }
}

fn progress(quiet: bool, what: &str) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(0);
    pb.set_style(
        ProgressStyle::with_template("{msg:>12} [{bar:40}] {pos}/{len} {elapsed}")
            .expect("static template")
            .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb
}

fn pass_fail(passed: bool, bad: usize) -> String {
    if passed {
        "PASS".to_string()
    } else {
        format!("FAIL ({bad} points)")
    }
}

/// Print the KKT verdict; `true` if it passed.
fn report_kkt(certs: &[Certificate]) -> bool {
    let s = KktSummary::of(certs);
    println!(
        "kkt check (clarabel SOCP certificate, all inequality constraints): {} points: {} certified, {} uncertified, {} infeasible, {} beaten; {} re-solved; worst certified gap {:.2e} of the loss ({:.2} of the allowed {:.0e} + {:.0e} x rated copper loss); worst |d(id,iq)| to clarabel {:.2e} A, {} beyond {} A where the valley is steep; active: voltage {}, current {}: {}",
        s.points,
        s.certified,
        s.uncertified,
        s.infeasible,
        s.beaten,
        s.resolved,
        s.worst_gap_rel,
        s.worst_gap_fraction,
        certificate::GAP_REL,
        certificate::GAP_FLOOR_REL,
        s.worst_current_diff_a,
        s.current_disagreements,
        certificate::CURRENT_TOL_A,
        s.voltage_active,
        s.current_active,
        pass_fail(s.passed(), s.infeasible + s.beaten)
    );
    s.passed()
}

/// Print the scan verdict; `true` if it passed.
fn report_scan(rows: &[ScanRow]) -> bool {
    let s = ScanSummary::of(rows);
    println!(
        "scan check (paper's scanning method, {:.3} A mesh): {} points scanned, worst |d id| = {:.3} A, largest loss the scan beat the table by = {:.2e} (relative; <= 0 means never; allowed {:.0e}): {}",
        s.step_a,
        s.scanned,
        s.worst_id_diff_a,
        s.worst_gain_rel,
        certificate::GAP_REL,
        pass_fail(s.passed(), s.beaten)
    );
    s.passed()
}

/// The output folder: `--out`, else `out/NAME`.
fn out_dir(args: &GenerateArgs, name: &str) -> PathBuf {
    args.out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(name))
}

/// The job the flags ask for on `motor`.
fn job_of(args: &GenerateArgs, motor: &AnyMotor) -> Result<job::Job, Error> {
    let d = TableLayout::DEFAULT;
    Ok(job::Job {
        layout: TableLayout {
            n_speed: args.n_speed.unwrap_or(d.n_speed),
            n_torque: args.n_torque.unwrap_or(d.n_torque),
        },
        per_tick: (args.n_speed, args.n_torque),
        magnet_temps_c: magnet_temps(args.magnet_temps.as_deref(), motor)?,
        winding_temps_c: winding_temps(args.winding_temps.as_deref())?,
        kkt: args.check.contains(&Check::Kkt),
        scan: args.check.contains(&Check::Scan),
        tick_requests: args.tick_requests,
        map_n: (args.map_n_speed, args.map_n_torque),
        report: args.report,
    })
}

/// Print every check's verdict (the KKT and scan checks, the per-tick table, the set).
fn report_checks(checked: &job::Checked, motor: &AnyMotor) {
    if checked.kkt_refused {
        println!(
            "kkt check: not for {} motors (the loss on a map is not convex); the dense scan runs instead",
            motor.kind_name()
        );
    }
    checked.kkt.as_deref().map(report_kkt);
    checked.scan.as_deref().map(report_scan);
    report_tick(&checked.tick);
    checked.temperatures.as_deref().map(report_temperatures);
}

/// Make, check and export the table of a motor of either kind: the library's stages
/// ([`job`]) with their verdicts printed and their times.
fn run_generate(args: &GenerateArgs) -> Result<ExitCode, Error> {
    let start = Instant::now();
    let objective = args
        .objective
        .parse()
        .map_err(|e| Error::Usage(format!("--objective: {e}")))?;
    let motor = args.motor.load_spec()?.with_objective(objective)?;
    let job = job_of(args, &motor)?;
    if let AnyMotor::FluxMap(m) = &motor {
        let d = m.params().drive;
        let findings = lmc_io::map_findings::MapFindings::of(m.map(), d.poles, d.i_max);
        println!("{findings}");
    }
    for w in motor.warnings() {
        eprintln!("tablegen: warning: {w}");
    }
    let out = out_dir(args, motor.name());
    let pb = progress(args.quiet, "table");
    let made = job::make(&motor, &job, &pb)?;
    pb.finish_and_clear();
    let t_gen = start.elapsed();
    let checked = job::check(&made, &job, &|what| progress(args.quiet, what))?;
    let t_check = start.elapsed() - t_gen;
    report_checks(&checked, &motor);
    if let Some(csv) = checked.crosscheck_csv(&made) {
        write_atomic(&out.join("crosscheck.csv"), &csv)?;
    }
    let failed = checked.failed();
    if !failed.is_empty() {
        eprintln!(
            "tablegen: cross-check failed ({}); table not written; see {}",
            failed.join(", "),
            out.join("crosscheck.csv").display()
        );
        return Ok(ExitCode::from(2));
    }
    let files = job::files(&made, &checked, &job)?;
    job::write(&out, &files)?;
    let names: Vec<&str> = files.iter().map(|f| f.0.as_str()).collect();
    summary(
        &made.generated,
        made.set.as_ref(),
        &out,
        &names,
        [t_gen, t_check, start.elapsed()],
    );
    Ok(ExitCode::SUCCESS)
}

/// What was made: the motor, its tables (a set's slices), the envelope, the files, the times.
fn summary(
    g: &Generated,
    set: Option<&lmc_io::OwnedTables>,
    out: &Path,
    files: &[&str],
    [t_gen, t_check, total]: [Duration; 3],
) {
    let l = g.layout;
    let d = g.motor.drive();
    let (kind, data) = (g.per_tick().kind_name(), g.per_tick().data_bytes());
    let tables = match set {
        Some(set) => format!(
            "per-tick table set over magnet temperature: {} {kind} tables of {data} data bytes at {:?} °C (reference {} °C){}",
            set.slices().len(),
            set.magnet_temps_c().unwrap_or_default(),
            set.reference_temp_c(),
            set.winding_temps_c()
                .map_or(String::new(), |w| format!(" x winding {w:?} °C"))
        ),
        None => format!("per-tick {kind} table: {data} data bytes"),
    };
    let bin = set.map_or_else(|| g.per_tick().image().len(), |s| s.image().len());
    println!(
        "{} motor {}: {} speeds (0..={} rpm) x {} torques = {} exact points; {tables}; table.bin {bin} bytes",
        g.motor.kind_name(),
        g.motor.name(),
        l.n_speed,
        d.rpm_max,
        l.n_torque,
        l.id_len(),
    );
    println!(
        "envelope at {} V (voltage limit {:.2} V = (1 - reserve {}) x modulation {} x Vdc/sqrt(3)):",
        d.vdc,
        g.motor.vmax(d.vdc),
        d.voltage_reserve,
        d.modulation_limit
    );
    println!(
        "  {:>8} {:>10} {:>10} {:>16}",
        "rpm", "Tmax_Nm", "Pmax_kW", "region"
    );
    let step = (l.n_speed / 8).max(1);
    for (i, e) in g.envelope.iter().enumerate() {
        if i % step == 0 || i + 1 == l.n_speed {
            let rpm = l.speed_rpm(d.rpm_max, i);
            let kw = e.torque_nm * rpm * lmc_core::conventions::RPM_TO_RAD_S / 1e3;
            println!(
                "  {rpm:>8.0} {:>10.2} {kw:>10.2} {:>16}",
                e.torque_nm,
                e.region.name()
            );
        }
    }
    print_loss_split(&g.motor);
    let checked = if out.join("crosscheck.csv").exists() {
        ", crosscheck.csv"
    } else {
        ""
    };
    println!(
        "wrote {} ({}{checked}); generation {:.3} s, checks {:.3} s, total {:.3} s",
        out.display(),
        files.join(", "),
        t_gen.as_secs_f64(),
        t_check.as_secs_f64(),
        total.as_secs_f64()
    );
}

/// The loss split at the corner and top speed, and a warning on stderr per broken rule.
fn print_loss_split(motor: &lmc_io::AnyMotor) {
    let Ok(points) = lmc_tablegen::loss_split::loss_split(motor) else {
        return;
    };
    println!("loss split at peak torque, loss-minimizing current:");
    println!(
        "  {:<10} {:>8} {:>10} {:>9} {:>10} {:>9} {:>9} {:>11} {:>10}",
        "point",
        "rpm",
        "torque_Nm",
        "shaft_kW",
        "copper_W",
        "iron_W",
        "stray_W",
        "inverter_W",
        "drive_eff"
    );
    for p in &points {
        println!(
            "  {:<10} {:>8.0} {:>10.2} {:>9.2} {:>10.0} {:>9.0} {:>9.0} {:>11.0} {:>9.2}%",
            p.point,
            p.speed_rpm,
            p.torque_nm,
            p.shaft_w / 1e3,
            p.copper_w,
            p.iron_w,
            p.stray_w,
            p.inverter_w,
            100.0 * p.drive_efficiency()
        );
    }
    for w in points.iter().flat_map(|p| p.warnings()) {
        eprintln!("tablegen: warning: {w}");
    }
}

fn run_fit(args: &FitArgs) -> Result<ExitCode, Error> {
    let base = args.motor.load()?;
    let data = fit::read_measurements(&args.data)?;
    let f = fit::fit(&base.motor, &data, args.gamma_min, args.gamma_max)?;
    let fitted = f.apply(&base.motor)?;
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args
            .data
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "data".into());
        args.data.with_file_name(format!("{stem}-fit.toml"))
    });
    let name = format!("{}-fit", base.name);
    write_atomic(
        &out,
        NamedMotor {
            name,
            motor: fitted,
            thermal: None,
        }
        .to_toml()
        .as_bytes(),
    )?;
    println!(
        "fit of {} points to {} (inductances, flux and poles of {}):",
        f.n,
        args.data.display(),
        base.name
    );
    println!("  rs    = {:.6e} ohm", f.rs);
    println!("  c_fe  = {:.6e}", f.c_fe);
    println!("  c_str = {:.6e}", f.c_str);
    println!("  gamma = {:.4}", f.gamma);
    println!("  residual RMS = {:.4} W, R^2 = {:.6}", f.rms_w, f.r2);
    println!("wrote {}", out.display());
    Ok(ExitCode::SUCCESS)
}

fn run_synth(args: &SynthArgs) -> Result<ExitCode, Error> {
    for (name, bytes) in lmc_tablegen::synth::files(args.n, args.strong)? {
        write_atomic(&args.out.join(name), &bytes)?;
    }
    println!("{}", args.out.join("synthetic.toml").display());
    Ok(ExitCode::SUCCESS)
}
