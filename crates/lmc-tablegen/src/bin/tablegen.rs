//! `tablegen`: generate, cross-check and export a loss-minimizing current table, or fit
//! loss coefficients to measurements. `tablegen --help` for the options.
//!
//! Exit codes: 0 success; 1 bad input (motor file, flags, data); 2 a cross-check failed
//! (the table files are then not written; `crosscheck.csv` is, for diagnosis).
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ParallelProgressIterator, ProgressBar, ProgressStyle};
use lmc_core::TableLayout;
use lmc_tablegen::atomic::write_atomic;
use lmc_tablegen::efficiency::efficiency_map;
use lmc_tablegen::generate::{Generated, GridPoint, generate};
use lmc_tablegen::kkt::{self, CrossRow};
use lmc_tablegen::motor_file::{MotorFile, load_motor, preset};
use lmc_tablegen::scan::{self, ScanRow};
use lmc_tablegen::{Error, NamedMotor, export, fit};
use rayon::prelude::*;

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
    fn load(&self) -> Result<NamedMotor, Error> {
        match &self.motor {
            Some(path) => load_motor(path),
            None => preset(&self.preset),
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
    /// Speed-axis points of the table (0..=rpm_max).
    #[arg(long, default_value_t = TableLayout::DEFAULT.n_speed)]
    n_speed: usize,
    /// Torque-axis points of the table (0..=1 of the envelope).
    #[arg(long, default_value_t = TableLayout::DEFAULT.n_torque)]
    n_torque: usize,
    /// Cross-checks to run (repeatable).
    #[arg(long, value_enum, default_values_t = [Check::Kkt])]
    check: Vec<Check>,
    /// Speed points of the efficiency map.
    #[arg(long, default_value_t = 56)]
    map_n_speed: usize,
    /// Torque points of the efficiency map.
    #[arg(long, default_value_t = 41)]
    map_n_torque: usize,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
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

struct Checks {
    kkt: Option<Vec<CrossRow>>,
    scan: Option<Vec<ScanRow>>,
}

/// Run `check` on every grid point in parallel, with a progress bar named `what`.
fn check_points<T: Send>(
    g: &Generated,
    quiet: bool,
    what: &str,
    check: impl Fn(&GridPoint) -> T + Sync + Send,
) -> Vec<T> {
    let pb = progress(quiet, what);
    pb.set_length(g.points.len() as u64);
    let rows = g
        .points
        .par_iter()
        .progress_with(pb.clone())
        .map(check)
        .collect();
    pb.finish_and_clear();
    rows
}

fn run_checks(g: &Generated, which: &[Check], quiet: bool) -> Checks {
    let motor = &g.motor.motor;
    let vdc = motor.params().vdc;
    let kkt = which.contains(&Check::Kkt).then(|| {
        check_points(g, quiet, "kkt", |p| CrossRow {
            speed_rpm: p.speed_rpm,
            torque_nm: p.torque_nm,
            op: p.op,
            kkt: kkt::solve(motor, p.torque_nm, p.speed_rpm, vdc),
        })
    });
    let scan = which
        .contains(&Check::Scan)
        .then(|| check_points(g, quiet, "scan", |p| scan::scan_point(motor, p)));
    Checks { kkt, scan }
}

fn run_generate(args: &GenerateArgs) -> Result<ExitCode, Error> {
    let start = Instant::now();
    let motor = args.motor.load()?;
    let layout = TableLayout {
        n_speed: args.n_speed,
        n_torque: args.n_torque,
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&motor.name));
    let pb = progress(args.quiet, "table");
    let g = generate(&motor, layout, &pb)?;
    pb.finish_and_clear();
    let t_gen = start.elapsed();
    let checks = run_checks(&g, &args.check, args.quiet);
    let t_check = start.elapsed() - t_gen;

    // Verdicts.
    let mut failed = Vec::new();
    if let Some(rows) = &checks.kkt {
        let bad = rows.iter().filter(|r| !r.agrees()).count();
        let worst_i = rows
            .iter()
            .map(CrossRow::current_diff_a)
            .fold(0.0, f64::max);
        let worst_w = rows
            .iter()
            .map(|r| (r.op.loss.total_w - r.kkt.loss_w).abs())
            .fold(0.0, f64::max);
        let worst_l = rows
            .iter()
            .filter(|r| r.kkt.loss_w >= 1.0)
            .map(|r| r.loss_diff_rel().abs())
            .fold(0.0, f64::max);
        let unsolved = rows.iter().filter(|r| !r.kkt.solved).count();
        let active_v = rows.iter().filter(|r| r.kkt.voltage_active).count();
        let active_i = rows.iter().filter(|r| r.kkt.current_active).count();
        println!(
            "kkt check (clarabel SOCP, all inequality constraints): {} points, worst |d(id,iq)| = {worst_i:.2e} A, worst |d loss| = {worst_w:.2e} W ({worst_l:.2e} relative where loss >= 1 W), {unsolved} unsolved; active: voltage {active_v}, current {active_i}; tolerance {} A / {:.0e}: {}",
            rows.len(),
            kkt::TOLERANCE_A,
            kkt::TOLERANCE_LOSS,
            if bad == 0 {
                "PASS".to_string()
            } else {
                format!("FAIL ({bad} points)")
            }
        );
        if bad > 0 {
            failed.push("kkt");
        }
    }
    if let Some(rows) = &checks.scan {
        let bad = rows.iter().filter(|r| !r.agrees()).count();
        let scanned: Vec<_> = rows.iter().filter(|r| !r.id_scan_a.is_nan()).collect();
        let worst_id = scanned
            .iter()
            .map(|r| (r.id_scan_a - r.point.op.id_a).abs())
            .fold(0.0, f64::max);
        let worst_gain = scanned
            .iter()
            .map(|r| (r.point.op.loss.total_w - r.loss_scan_w) / r.loss_scan_w)
            .fold(f64::NEG_INFINITY, f64::max);
        println!(
            "scan check (paper's scanning method, {} A mesh): {} points scanned, worst |d id| = {worst_id:.3} A, largest loss the scan beat the table by = {:.2e} (relative; <= 0 means never): {}",
            scan::MESH_STEP_A,
            scanned.len(),
            worst_gain,
            if bad == 0 {
                "PASS".to_string()
            } else {
                format!("FAIL ({bad} points)")
            }
        );
        if bad > 0 {
            failed.push("scan");
        }
    }

    let map = efficiency_map(&g.motor.motor, args.map_n_speed, args.map_n_torque)?;
    if checks.kkt.is_some() || checks.scan.is_some() {
        write_atomic(
            &out.join("crosscheck.csv"),
            &export::crosscheck_csv(&g, checks.kkt.as_deref(), checks.scan.as_deref()),
        )?;
    }
    if !failed.is_empty() {
        eprintln!(
            "tablegen: cross-check failed ({}); table not written; see {}",
            failed.join(", "),
            out.join("crosscheck.csv").display()
        );
        return Ok(ExitCode::from(2));
    }
    let image = g.image()?;
    let files: [(&str, Vec<u8>); 6] = [
        ("table.csv", export::table_csv(&g)),
        ("table.bin", image.clone()),
        ("table.rs", export::rust_source(&g).into_bytes()),
        ("table.h", export::c_header(&g).into_bytes()),
        ("efficiency_map.csv", export::efficiency_csv(&map)),
        (
            "motor.toml",
            MotorFile::from_motor(&g.motor.name, &g.motor.motor)
                .to_toml()
                .into_bytes(),
        ),
    ];
    for (name, bytes) in &files {
        write_atomic(&out.join(name), bytes)?;
    }
    summary(&g, image.len(), &out, t_gen, t_check, start.elapsed());
    Ok(ExitCode::SUCCESS)
}

fn summary(
    g: &Generated,
    image_bytes: usize,
    out: &Path,
    t_gen: std::time::Duration,
    t_check: std::time::Duration,
    total: std::time::Duration,
) {
    let l = g.header.layout;
    let p = g.motor.motor.params();
    println!(
        "motor {}: table {} speeds (0..={} rpm) x {} torques = {} points; data {} bytes, table.bin {} bytes",
        g.motor.name,
        l.n_speed,
        p.rpm_max,
        l.n_torque,
        l.id_len(),
        l.data_bytes(),
        image_bytes
    );
    println!("envelope at {} V:", p.vdc);
    println!(
        "  {:>8} {:>10} {:>10} {:>16}",
        "rpm", "Tmax_Nm", "Pmax_kW", "region"
    );
    let step = (l.n_speed / 8).max(1);
    for (i, e) in g.envelope.iter().enumerate() {
        if i % step == 0 || i + 1 == l.n_speed {
            let rpm = l.speed_rpm(p.rpm_max, i);
            let kw = e.torque_nm * rpm * lmc_core::conventions::RPM_TO_RAD_S / 1e3;
            println!(
                "  {rpm:>8.0} {:>10.2} {kw:>10.2} {:>16}",
                e.torque_nm,
                e.region.name()
            );
        }
    }
    println!(
        "wrote {} (table.csv, table.bin, table.rs, table.h, efficiency_map.csv, motor.toml{}); generation {:.3} s, checks {:.3} s, total {:.3} s",
        out.display(),
        if out.join("crosscheck.csv").exists() {
            ", crosscheck.csv"
        } else {
            ""
        },
        t_gen.as_secs_f64(),
        t_check.as_secs_f64(),
        total.as_secs_f64()
    );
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
        MotorFile::from_motor(&name, &fitted).to_toml().as_bytes(),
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
