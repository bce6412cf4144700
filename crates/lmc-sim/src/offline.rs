//! `lmc-sim estimate --log FILE.csv`: the magnet-temperature estimator on a drive's logged
//! samples, its estimates written beside them.
//!
//! The log is a CSV with the header `t_s, id_a, iq_a, ud_v, uq_v, speed_rpm[, coolant_c]`
//! (any order; other columns are carried through): time (s, increasing), measured dq
//! currents (A, peak, d on the magnet), the dq voltages the drive believes reach the motor
//! (its command less its own dead-time compensation, V), speed (rpm), and optionally the
//! coolant temperature (°C). Each sample advances the estimator by the time since the one
//! before ([`lmc_io::estimator::Estimator::advance`]); a cell that is not a number counts
//! as NaN and the sample is skipped by the observer. The output is the log's columns plus
//! `magnet_c, winding_c, magnet_sigma_k, observed`, written whole or not at all.
use std::path::Path;

use lmc_core::MachineModel as _;
use lmc_core::estimator::observer::Sample;
use lmc_io::AnyMotor;
use lmc_io::estimator::Estimator;

use crate::Error;

/// The columns the log needs, in the order [`estimate_csv`] reads them.
pub const LOG_COLUMNS: [&str; 6] = ["t_s", "id_a", "iq_a", "ud_v", "uq_v", "speed_rpm"];
/// The columns the output adds.
pub const ESTIMATE_COLUMNS: [&str; 4] = ["magnet_c", "winding_c", "magnet_sigma_k", "observed"];

/// A log read: its header, its rows as text, and where the needed columns are.
struct Log {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
    at: [usize; 6],
    coolant: Option<usize>,
}

fn read_log(path: &Path) -> Result<Log, Error> {
    let bad = |message: String| Error::Data {
        path: path.into(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.into(),
        source,
    })?;
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header: Vec<String> = r
        .headers()
        .map_err(|e| bad(e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    let find = |name: &str| header.iter().position(|h| h == name);
    let mut at = [0; 6];
    for (slot, name) in at.iter_mut().zip(LOG_COLUMNS) {
        *slot = find(name).ok_or_else(|| {
            bad(format!(
                "the log needs a column `{name}` (needs {}; optional coolant_c)",
                LOG_COLUMNS.join(", ")
            ))
        })?;
    }
    let mut rows = Vec::new();
    for (k, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| bad(format!("row {}: {e}", k + 2)))?;
        rows.push(rec.iter().map(str::to_string).collect());
    }
    if rows.is_empty() {
        return Err(bad("the log has no samples".into()));
    }
    let coolant = find("coolant_c");
    Ok(Log {
        header,
        rows,
        at,
        coolant,
    })
}

/// A cell as a number (NaN if it is not one).
fn number(row: &[String], k: usize) -> f64 {
    row.get(k).and_then(|c| c.parse().ok()).unwrap_or(f64::NAN)
}

/// Run `est` over the log at `log_path` (coolant `coolant_c` where the log has none) and
/// write the log with its estimates to `out`. Returns the number of samples. An error
/// names a missing column, a time that does not increase, or the file.
pub fn estimate_csv(
    est: &mut Estimator,
    motor: &AnyMotor,
    log_path: &Path,
    coolant_c: f64,
    out: &Path,
) -> Result<usize, Error> {
    let log = read_log(log_path)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    let csv_err = |e: csv::Error| Error::Data {
        path: out.into(),
        message: e.to_string(),
    };
    let header = log
        .header
        .iter()
        .map(String::as_str)
        .chain(ESTIMATE_COLUMNS);
    w.write_record(header).map_err(csv_err)?;
    let mut t_prev = f64::NAN;
    let mut coolant = coolant_c;
    for (k, row) in log.rows.iter().enumerate() {
        let v: Vec<f64> = log.at.iter().map(|&c| number(row, c)).collect();
        let t = v[0];
        if !t.is_finite() || t <= t_prev {
            return Err(Error::Data {
                path: log_path.into(),
                message: format!("row {}: `t_s` = {t} must be finite and increase", k + 2),
            });
        }
        let dt = if t_prev.is_finite() { t - t_prev } else { 0.0 };
        t_prev = t;
        if let Some(c) = log
            .coolant
            .map(|c| number(row, c))
            .filter(|c| c.is_finite())
        {
            coolant = c;
        }
        let s = Sample {
            id_a: v[1] as f32,
            iq_a: v[2] as f32,
            ud_v: v[3] as f32,
            uq_v: v[4] as f32,
            omega_rad_s: motor.omega(v[5]) as f32,
        };
        est.advance(dt.max(0.0), &s, coolant);
        let e = est.last();
        let added = [
            format!("{:.3}", e.magnet_c),
            format!("{:.3}", e.winding_c),
            format!("{:.3}", e.magnet_sigma_k),
            u8::from(e.observed.is_some()).to_string(),
        ];
        w.write_record(row.iter().cloned().chain(added))
            .map_err(csv_err)?;
    }
    let bytes = w.into_inner().map_err(|e| Error::Data {
        path: out.into(),
        message: e.to_string(),
    })?;
    lmc_io::atomic::write_atomic(out, &bytes)?;
    Ok(log.rows.len())
}
