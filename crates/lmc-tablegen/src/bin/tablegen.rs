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
use indicatif::{ProgressBar, ProgressStyle};
use lmc_core::TableLayout;
use lmc_tablegen::certificate::{self, Certificate};
use lmc_tablegen::check::{self, KktSummary, ScanSummary};
use lmc_tablegen::efficiency::efficiency_map;
use lmc_tablegen::generate::{Generated, generate};
use lmc_tablegen::lmc_io::atomic::write_atomic;
use lmc_tablegen::lmc_io::{MotorSpec, NamedFluxMapMotor, load_motor, load_motor_spec, preset};
use lmc_tablegen::scan::ScanRow;
use lmc_tablegen::{Error, NamedMotor, export, fit, fluxmap_table, report};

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
    /// Either kind of motor: a flux-map file or constant parameters.
    fn load_spec(&self) -> Result<MotorSpec, Error> {
        match &self.motor {
            Some(path) => Ok(load_motor_spec(path)?),
            None => Ok(MotorSpec::Constant(preset(&self.preset)?)),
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
    /// Also write report.html: plots of the envelope, the table, the efficiency map, the
    /// loss saved against MTPA and the cross-checks (self-contained, no JavaScript).
    #[arg(long)]
    report: bool,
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
    kkt: Option<Vec<Certificate>>,
    scan: Option<Vec<ScanRow>>,
}

fn run_checks(g: &Generated, which: &[Check], quiet: bool) -> Checks {
    fn with_bar<T>(quiet: bool, what: &str, f: impl FnOnce(&ProgressBar) -> T) -> T {
        let pb = progress(quiet, what);
        let out = f(&pb);
        pb.finish_and_clear();
        out
    }
    Checks {
        kkt: which
            .contains(&Check::Kkt)
            .then(|| with_bar(quiet, "kkt", |pb| check::certify_table(g, pb))),
        scan: which
            .contains(&Check::Scan)
            .then(|| with_bar(quiet, "scan", |pb| check::scan_table(g, pb))),
    }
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

fn run_generate(args: &GenerateArgs) -> Result<ExitCode, Error> {
    match args.motor.load_spec()? {
        MotorSpec::Constant(m) => run_generate_constant(args, m),
        MotorSpec::FluxMap(m) => run_generate_fluxmap(args, &m),
    }
}

/// The output folder: `--out`, else `out/NAME`.
fn out_dir(args: &GenerateArgs, name: &str) -> PathBuf {
    args.out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(name))
}

fn run_generate_fluxmap(args: &GenerateArgs, m: &NamedFluxMapMotor) -> Result<ExitCode, Error> {
    let start = Instant::now();
    for w in &m.warnings {
        eprintln!("tablegen: warning: {w}");
    }
    let motor = m.motor();
    let layout = TableLayout {
        n_speed: args.n_speed,
        n_torque: args.n_torque,
    };
    let out = out_dir(args, &m.name);
    let pb = progress(args.quiet, "table");
    let g = fluxmap_table::generate(motor, layout, &pb)?;
    pb.finish_and_clear();
    let t_gen = start.elapsed();
    if args.check.contains(&Check::Kkt) {
        println!(
            "kkt check: not for flux-map motors (the loss on a map is not convex); the dense scan runs instead"
        );
    }
    if args.report {
        eprintln!(
            "tablegen: note: report.html is made for constant-parameter motors only so far; not written"
        );
    }
    let scan =
        (!args.check.contains(&Check::None) || args.check.contains(&Check::Scan)).then(|| {
            let pb = progress(args.quiet, "scan");
            let rows = fluxmap_table::scan_grid(motor, &g, &pb);
            pb.finish_and_clear();
            rows
        });
    let t_check = start.elapsed() - t_gen;
    let passed = scan.as_deref().is_none_or(report_scan);
    let map = fluxmap_table::efficiency_map(motor, args.map_n_speed, args.map_n_torque)?;
    if let Some(rows) = &scan {
        write_atomic(
            &out.join("crosscheck.csv"),
            &export::crosscheck_csv(&g.points, None, Some(rows)),
        )?;
    }
    if !passed {
        eprintln!(
            "tablegen: cross-check failed (scan); table not written; see {}",
            out.join("crosscheck.csv").display()
        );
        return Ok(ExitCode::from(2));
    }
    let per_tick = fluxmap_table::PerTickTable::fill(motor)?;
    let files: [(&str, Vec<u8>); 7] = [
        ("table.csv", export::table_csv(&g.points)),
        ("table.bin", per_tick.image()),
        ("table.rs", per_tick.rust_source(&m.name).into_bytes()),
        ("table.h", per_tick.c_header(&m.name).into_bytes()),
        ("efficiency_map.csv", export::efficiency_csv(&map)),
        ("flux_map.csv", m.map().to_csv().into_bytes()),
        ("motor.toml", m.to_toml("flux_map.csv").into_bytes()),
    ];
    for (name, bytes) in &files {
        write_atomic(&out.join(name), bytes)?;
    }
    let p = motor.params();
    println!(
        "flux-map motor {}: {} speeds (0..={} rpm) x {} torques = {} exact points; map {} x {} ({}); peak torque {:.2} N·m at {} V",
        m.name,
        layout.n_speed,
        p.drive.rpm_max,
        layout.n_torque,
        layout.id_len(),
        m.map().id_a.len(),
        m.map().iq_a.len(),
        if m.map().mirrored {
            "mirrored from iq >= 0"
        } else {
            "both iq signs given"
        },
        g.envelope.first().map_or(0.0, |e| e.torque_nm),
        p.drive.vdc
    );
    println!(
        "wrote {} (table.csv, table.bin, table.rs, table.h, efficiency_map.csv, flux_map.csv, motor.toml{}); per-tick flux-map table {} bytes of f32 (table.bin format version 2, kind flux map); generation {:.3} s, checks {:.3} s, total {:.3} s",
        out.display(),
        if scan.is_some() {
            ", crosscheck.csv"
        } else {
            ""
        },
        per_tick.header().layout.data_bytes(),
        t_gen.as_secs_f64(),
        t_check.as_secs_f64(),
        start.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}

fn run_generate_constant(args: &GenerateArgs, motor: NamedMotor) -> Result<ExitCode, Error> {
    let start = Instant::now();
    let layout = TableLayout {
        n_speed: args.n_speed,
        n_torque: args.n_torque,
    };
    let out = out_dir(args, &motor.name);
    let pb = progress(args.quiet, "table");
    let g = generate(&motor, layout, &pb)?;
    pb.finish_and_clear();
    let t_gen = start.elapsed();
    let checks = run_checks(&g, &args.check, args.quiet);
    let t_check = start.elapsed() - t_gen;

    let mut failed = Vec::new();
    if checks.kkt.as_deref().is_some_and(|c| !report_kkt(c)) {
        failed.push("kkt");
    }
    if checks.scan.as_deref().is_some_and(|r| !report_scan(r)) {
        failed.push("scan");
    }

    let map = efficiency_map(&g.motor.motor, args.map_n_speed, args.map_n_torque)?;
    if checks.kkt.is_some() || checks.scan.is_some() {
        write_atomic(
            &out.join("crosscheck.csv"),
            &export::crosscheck_csv(&g.points, checks.kkt.as_deref(), checks.scan.as_deref()),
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
    let report = if args.report {
        let html = report::report_html(&g, &map, checks.kkt.as_deref(), checks.scan.as_deref())
            .map_err(|e| Error::Report(e.to_string()))?;
        Some(html.into_bytes())
    } else {
        None
    };
    let image = g.image()?;
    let files: [(&str, Vec<u8>); 6] = [
        ("table.csv", export::table_csv(&g.points)),
        ("table.bin", image.clone()),
        ("table.rs", export::rust_source(&g).into_bytes()),
        ("table.h", export::c_header(&g).into_bytes()),
        ("efficiency_map.csv", export::efficiency_csv(&map)),
        ("motor.toml", g.motor.to_toml().into_bytes()),
    ];
    for (name, bytes) in &files {
        write_atomic(&out.join(name), bytes)?;
    }
    if let Some(html) = &report {
        write_atomic(&out.join("report.html"), html)?;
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
        p.drive.rpm_max,
        l.n_torque,
        l.id_len(),
        l.data_bytes(),
        image_bytes
    );
    println!("envelope at {} V:", p.drive.vdc);
    println!(
        "  {:>8} {:>10} {:>10} {:>16}",
        "rpm", "Tmax_Nm", "Pmax_kW", "region"
    );
    let step = (l.n_speed / 8).max(1);
    for (i, e) in g.envelope.iter().enumerate() {
        if i % step == 0 || i + 1 == l.n_speed {
            let rpm = l.speed_rpm(p.drive.rpm_max, i);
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
        NamedMotor {
            name,
            motor: fitted,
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
