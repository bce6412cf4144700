//! `tablegen`'s main job as stages in the library — [`make`] → [`check`] → [`files`] →
//! [`write()`] — so that a script, a test or another front end runs the same job as the CLI. The
//! binary parses its flags into a [`Job`], prints each stage's verdicts and times the stages.
use std::path::Path;

use indicatif::ProgressBar;
use lmc_core::table::PerTickTable as _;
use lmc_core::{MachineModel, TableLayout};
use lmc_io::AnyMotor;
use lmc_io::atomic::write_atomic;
use lmc_io::owned::OwnedTables;

use crate::certificate::Certificate;
use crate::check::{KktSummary, ScanSummary, certify_table, scan_table};
use crate::efficiency::{MapPoint, efficiency_map};
use crate::generate::{Generated, generate};
use crate::ratings::Ratings;
use crate::scan::ScanRow;
use crate::temperature_check::{TemperatureRow, temperature_rows};
use crate::tick_check::{TickStats, judge, random_requests};
use crate::{Error, export, report};

pub use crate::tick_check::TICK_LIMIT_TOLERANCE;

/// The seed of the per-tick check's random requests (the paper's year).
pub const TICK_SEED: u64 = 2009;

/// What to make and check.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    /// The exact grid's layout (the per-tick table's too, where given).
    pub layout: TableLayout,
    /// The per-tick table's `n_speed`, `n_torque` (`None`: the kind's default).
    pub per_tick: (Option<usize>, Option<usize>),
    /// Magnet temperatures (°C) of a table set over magnet temperature (`None`: one table).
    pub magnet_temps_c: Option<Vec<f64>>,
    /// Winding temperatures (°C) of the set's winding axis (empty: none).
    pub winding_temps_c: Vec<f64>,
    /// Run the KKT certificate (where the loss is convex; else the dense scan in its place).
    pub kkt: bool,
    /// Run the scan check.
    pub scan: bool,
    /// Requests per temperature of the per-tick check.
    pub tick_requests: usize,
    /// Speed × torque points of the efficiency map.
    pub map_n: (usize, usize),
    /// Also write `report.html`.
    pub report: bool,
}

/// The magnet temperatures a motor's table set is made at when none are asked for:
/// −40/20/80/150 °C for a constant motor with a `psi_m_temp_coeff`, the maps' temperatures
/// for maps at several temperatures, else none (one table).
pub fn default_magnet_temps_c(motor: &AnyMotor) -> Option<Vec<f64>> {
    match motor {
        AnyMotor::Constant(m) if m.motor.params().psi_m_temp_coeff != 0.0 => {
            Some(vec![-40.0, 20.0, 80.0, 150.0])
        }
        AnyMotor::FluxMap(m) => m
            .temperature_maps
            .as_ref()
            .map(|t| t.maps().iter().map(|m| m.magnet_temp_c).collect()),
        AnyMotor::Constant(_) => None,
    }
}

/// What [`make`] made.
#[derive(Debug)]
pub struct Made {
    /// The exact grid, the envelope and the per-tick table at the reference temperature.
    pub generated: Generated,
    /// The table set over magnet temperature, if one was asked for.
    pub set: Option<OwnedTables>,
    /// The efficiency map.
    pub map: Vec<MapPoint>,
    /// The ratings: S1 at the map's speeds, and with `job.report` the short-time ones.
    pub ratings: Ratings,
}

impl Made {
    /// The tables the firmware gets: the set if there is one, else the single table.
    pub fn tables(&self) -> &OwnedTables {
        self.set.as_ref().unwrap_or(&self.generated.tables)
    }
}

/// Stage 1: the exact grid and per-tick table (advancing `progress` per speed row), the
/// table set and the efficiency map.
pub fn make(motor: &AnyMotor, job: &Job, progress: &ProgressBar) -> Result<Made, Error> {
    let generated = generate(motor, job.layout, job.per_tick, progress)?;
    let set = match (&job.magnet_temps_c, job.winding_temps_c.is_empty()) {
        (None, true) => None,
        (magnet, _) => Some(OwnedTables::generate_over(
            motor,
            job.per_tick.0,
            job.per_tick.1,
            magnet.as_deref(),
            &job.winding_temps_c,
        )?),
    };
    let map = efficiency_map(motor, job.map_n.0, job.map_n.1)?;
    let ratings = make_ratings(motor, job)?;
    Ok(Made {
        generated,
        set,
        map,
        ratings,
    })
}

/// S1 at the efficiency map's speeds; with `job.report`, S1 and the short-time ratings of
/// [`crate::ratings::report_holds`] at [`crate::ratings::REPORT_SPEEDS`] speeds.
fn make_ratings(motor: &AnyMotor, job: &Job) -> Result<Ratings, Error> {
    let n = if job.report {
        crate::ratings::REPORT_SPEEDS
    } else {
        job.map_n.0
    };
    let rpm_max = motor.drive().rpm_max;
    let speeds = (0..n)
        .map(|k| rpm_max * k as f64 / (n.max(2) - 1) as f64)
        .collect();
    let holds = if job.report {
        crate::ratings::report_holds()
    } else {
        vec![lmc_core::rating::Hold::Continuous]
    };
    crate::ratings::ratings(motor, speeds, &holds)
}

/// What [`check`] found.
#[derive(Debug)]
pub struct Checked {
    /// The KKT certificates, if run and the loss is convex.
    pub kkt: Option<Vec<Certificate>>,
    /// Whether the KKT check was asked for but the motor's loss is not convex (the dense
    /// scan then ran in its place).
    pub kkt_refused: bool,
    /// The scan check's rows, if run.
    pub scan: Option<Vec<ScanRow>>,
    /// The per-tick check of the single table.
    pub tick: TickStats,
    /// The per-temperature check of the set, if there is one.
    pub temperatures: Option<Vec<TemperatureRow>>,
}

impl Checked {
    /// Whether the per-tick table stayed within [`TICK_LIMIT_TOLERANCE`] of the limits.
    pub fn tick_passed(&self) -> bool {
        self.tick.within_limits(TICK_LIMIT_TOLERANCE)
    }

    /// Whether the set stayed within the limits at every checked temperature.
    pub fn temperatures_passed(&self) -> bool {
        let rows = self.temperatures.as_deref().unwrap_or_default();
        rows.iter()
            .all(|r| r.set.within_limits(TICK_LIMIT_TOLERANCE))
    }

    /// The checks that failed, by name (empty: the table may be written).
    pub fn failed(&self) -> Vec<&'static str> {
        let kkt = self
            .kkt
            .as_deref()
            .is_some_and(|c| !KktSummary::of(c).passed());
        let scan = self
            .scan
            .as_deref()
            .is_some_and(|r| !ScanSummary::of(r).passed());
        [
            (kkt, "kkt"),
            (scan, "scan"),
            (!self.tick_passed(), "per-tick"),
            (!self.temperatures_passed(), "per-tick at temperature"),
        ]
        .into_iter()
        .filter_map(|(bad, name)| bad.then_some(name))
        .collect()
    }

    /// `crosscheck.csv`, if a cross-check ran.
    pub fn crosscheck_csv(&self, made: &Made) -> Option<Vec<u8>> {
        (self.kkt.is_some() || self.scan.is_some()).then(|| {
            export::crosscheck_csv(
                &made.generated.points,
                self.kkt.as_deref(),
                self.scan.as_deref(),
            )
        })
    }
}

/// Stage 2: the cross-checks asked for that hold for the motor (the KKT certificate where
/// the loss is convex, else the dense scan in its place), the per-tick check and the set's
/// per-temperature check. `progress(name)` gives each long check its bar.
pub fn check(
    made: &Made,
    job: &Job,
    progress: &dyn Fn(&str) -> ProgressBar,
) -> Result<Checked, Error> {
    let g = &made.generated;
    let kkt = job
        .kkt
        .then(|| with_bar(progress, "kkt", |pb| certify_table(g, pb)));
    let kkt_refused = matches!(kkt, Some(None));
    let scan =
        (job.scan || kkt_refused).then(|| with_bar(progress, "scan", |pb| scan_table(g, pb)));
    let motor = &g.motor;
    let requests = random_requests(motor, job.tick_requests, TICK_SEED);
    let tick = judge(motor, &requests, |a, b, c| g.per_tick().lookup(a, b, c));
    let temperatures = match &made.set {
        Some(set) => Some(temperature_rows(
            motor,
            set,
            g.per_tick(),
            job.tick_requests,
        )?),
        None => None,
    };
    Ok(Checked {
        kkt: kkt.flatten(),
        kkt_refused,
        scan,
        tick,
        temperatures,
    })
}

/// `f` under its own progress bar, cleared when done.
fn with_bar<T>(
    progress: &dyn Fn(&str) -> ProgressBar,
    what: &str,
    f: impl FnOnce(&ProgressBar) -> T,
) -> T {
    let pb = progress(what);
    let out = f(&pb);
    pb.finish_and_clear();
    out
}

/// Stage 3: the files of a table that passed: `table.csv`, the per-tick table's files
/// ([`export::table_files`]), `efficiency_map.csv`, the motor's own files and, with
/// `job.report`, `report.html`.
pub fn files(made: &Made, checked: &Checked, job: &Job) -> Result<Vec<(String, Vec<u8>)>, Error> {
    let g = &made.generated;
    let motor = &g.motor;
    let mut files = vec![(
        "table.csv".to_string(),
        export::table_csv(&g.points, motor.vmax(motor.drive().vdc)),
    )];
    files.extend(export::table_files(motor.name(), made.tables()));
    files.push((
        "efficiency_map.csv".into(),
        export::efficiency_csv(&made.map, &made.ratings),
    ));
    let own = motor.files("motor.toml").into_iter();
    files.extend(own.map(|(n, t)| (n, t.into_bytes())));
    if job.report {
        let html = report::report_html(
            g,
            &made.map,
            checked.kkt.as_deref(),
            checked.scan.as_deref(),
            checked.temperatures.as_deref(),
            Some(&checked.tick),
            Some(&made.ratings),
        )
        .map_err(|e| Error::Report(e.to_string()))?;
        files.push(("report.html".to_string(), html.into_bytes()));
    }
    Ok(files)
}

/// Stage 4: every file into `dir`, each written whole or not at all.
pub fn write(dir: &Path, files: &[(String, Vec<u8>)]) -> Result<(), Error> {
    for (name, bytes) in files {
        write_atomic(&dir.join(name), bytes)?;
    }
    Ok(())
}
