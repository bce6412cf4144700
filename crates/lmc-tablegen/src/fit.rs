//! Loss-coefficient fitting (the paper "tuned c_fe and c_str from experimental results").
//!
//! Given measured points `(speed_rpm, id_a, iq_a, loss_w)` (total motor loss, W) and a
//! motor's inductances and magnet flux, the model of eqs. 6–8 is linear in
//! `(rs, c_fe, c_str)` for a fixed γ:
//!
//! ```text
//! loss = rs·(1.5·I²) + c_fe·(|ω|^γ·(λd² + λq²)) + c_str·(ω²·I²)
//! ```
//!
//! Each γ is fitted by linear least squares (QR, with **faer**, columns scaled to unit
//! norm); γ itself by a scan over `[gamma_min, gamma_max]` followed by golden-section
//! refinement of the residual.
use std::path::Path;

use faer::Mat;
use faer::linalg::solvers::SolveLstsq;
use lmc_core::numeric::golden_section_min;
use lmc_core::{Motor, MotorParams};
use serde::Deserialize;

use crate::Error;

/// Fewest measured points accepted.
pub const MIN_POINTS: usize = 8;

/// One measured point.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
pub struct Measurement {
    /// Speed (rpm).
    pub speed_rpm: f64,
    /// d current (A, peak).
    pub id_a: f64,
    /// q current (A, peak).
    pub iq_a: f64,
    /// Measured total motor loss (W).
    pub loss_w: f64,
}

/// Read measurements from CSV with the header `speed_rpm,id_a,iq_a,loss_w`. Rows with
/// non-finite values, and files with fewer than [`MIN_POINTS`] rows, are errors naming the
/// line.
pub fn read_measurements(path: &Path) -> Result<Vec<Measurement>, Error> {
    let bad = |message: String| Error::Data {
        path: path.to_path_buf(),
        message,
    };
    let mut reader = csv::Reader::from_path(path).map_err(|e| match e.kind() {
        csv::ErrorKind::Io(_) => Error::Read {
            path: path.to_path_buf(),
            source: std::io::Error::other(e.to_string()),
        },
        _ => bad(e.to_string()),
    })?;
    let mut out = Vec::new();
    for (k, row) in reader.deserialize::<Measurement>().enumerate() {
        let line = k + 2;
        let m = row.map_err(|e| bad(format!("line {line}: {e}")))?;
        if ![m.speed_rpm, m.id_a, m.iq_a, m.loss_w]
            .iter()
            .all(|v| v.is_finite())
        {
            return Err(bad(format!(
                "line {line}: values must be finite (got {m:?})"
            )));
        }
        if m.loss_w < 0.0 {
            return Err(bad(format!(
                "line {line}: loss_w must be >= 0 (got {})",
                m.loss_w
            )));
        }
        out.push(m);
    }
    if out.len() < MIN_POINTS {
        return Err(bad(format!(
            "{} measured points; the fit needs at least {MIN_POINTS}",
            out.len()
        )));
    }
    Ok(out)
}

/// The result of a fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    /// Stator resistance (Ω).
    pub rs: f64,
    /// Iron-loss coefficient.
    pub c_fe: f64,
    /// Stray-loss coefficient.
    pub c_str: f64,
    /// Iron-loss exponent.
    pub gamma: f64,
    /// RMS of the residual (W).
    pub rms_w: f64,
    /// Coefficient of determination.
    pub r2: f64,
    /// Points used.
    pub n: usize,
}

/// Least-squares `(rs, c_fe, c_str)` and residual sum of squares for one γ.
fn fit_linear(
    base: &MotorParams,
    data: &[Measurement],
    gamma: f64,
) -> Result<([f64; 3], f64), Error> {
    let n = data.len();
    let w_per_rpm = lmc_core::conventions::electrical_rad_s_per_rpm(base.drive.poles);
    let cols: Vec<[f64; 3]> = data
        .iter()
        .map(|d| {
            let w = d.speed_rpm * w_per_rpm;
            let i2 = d.id_a * d.id_a + d.iq_a * d.iq_a;
            let ld = base.ld * d.id_a + base.psi_m;
            let lq = base.lq * d.iq_a;
            [
                1.5 * i2,
                w.abs().powf(gamma) * (ld * ld + lq * lq),
                w * w * i2,
            ]
        })
        .collect();
    let mut norms = [0.0f64; 3];
    for c in &cols {
        for j in 0..3 {
            norms[j] += c[j] * c[j];
        }
    }
    for (j, v) in norms.iter_mut().enumerate() {
        *v = v.sqrt();
        if v.is_nan() || *v <= 0.0 {
            let what = [
                "current",
                "iron-loss (flux at speed)",
                "stray-loss (current at speed)",
            ][j];
            return Err(Error::Fit(format!(
                "the data do not excite the {what} term; measure at several speeds and currents"
            )));
        }
    }
    let a = Mat::<f64>::from_fn(n, 3, |i, j| cols[i][j] / norms[j]);
    let b = Mat::<f64>::from_fn(n, 1, |i, _| data[i].loss_w);
    let x = a.qr().solve_lstsq(&b);
    let coef = [
        x[(0, 0)] / norms[0],
        x[(1, 0)] / norms[1],
        x[(2, 0)] / norms[2],
    ];
    let rss: f64 = cols
        .iter()
        .zip(data)
        .map(|(c, d)| {
            let r = d.loss_w - (coef[0] * c[0] + coef[1] * c[1] + coef[2] * c[2]);
            r * r
        })
        .sum();
    if !coef.iter().all(|v| v.is_finite()) || !rss.is_finite() {
        return Err(Error::Fit(
            "least squares is singular for these data".into(),
        ));
    }
    Ok((coef, rss))
}

/// Fit `rs`, `c_fe`, `c_str` and γ ∈ `[gamma_min, gamma_max]` to `data`, using the
/// inductances, magnet flux and poles of `base`.
pub fn fit(
    base: &Motor,
    data: &[Measurement],
    gamma_min: f64,
    gamma_max: f64,
) -> Result<Fit, Error> {
    if data.len() < MIN_POINTS {
        return Err(Error::Fit(format!(
            "{} points; at least {MIN_POINTS} needed",
            data.len()
        )));
    }
    if !(gamma_min.is_finite() && gamma_max.is_finite() && gamma_min > 0.0 && gamma_max > gamma_min)
    {
        return Err(Error::Fit(format!(
            "bad gamma range [{gamma_min}, {gamma_max}]"
        )));
    }
    let p = base.params();
    let rss = |g: f64| fit_linear(p, data, g).map(|(_, r)| r);
    // Coarse scan, then golden section around the best.
    let steps = 60;
    let mut best = (gamma_min, f64::INFINITY);
    for k in 0..=steps {
        let g = gamma_min + (gamma_max - gamma_min) * k as f64 / steps as f64;
        let r = rss(g)?;
        if r < best.1 {
            best = (g, r);
        }
    }
    let h = (gamma_max - gamma_min) / steps as f64;
    let (a, b) = ((best.0 - h).max(gamma_min), (best.0 + h).min(gamma_max));
    // Every γ of the coarse scan solved, so an error inside its cell is not expected; one
    // would count as an infinite residual.
    let refine = |g: f64| rss(g).unwrap_or(f64::INFINITY);
    let (gamma, _) = golden_section_min(refine, (a, b), 60);
    let (coef, rss_best) = fit_linear(p, data, gamma)?;
    let mean = data.iter().map(|d| d.loss_w).sum::<f64>() / data.len() as f64;
    let tss: f64 = data.iter().map(|d| (d.loss_w - mean).powi(2)).sum();
    Ok(Fit {
        rs: coef[0],
        c_fe: coef[1],
        c_str: coef[2],
        gamma,
        rms_w: (rss_best / data.len() as f64).sqrt(),
        r2: if tss > 0.0 {
            1.0 - rss_best / tss
        } else {
            f64::NAN
        },
        n: data.len(),
    })
}

impl Fit {
    /// `base` with the fitted loss coefficients; an error if they are not physical.
    pub fn apply(&self, base: &Motor) -> Result<Motor, Error> {
        let b = *base.params();
        let p = MotorParams {
            c_fe: self.c_fe,
            gamma: self.gamma,
            drive: lmc_core::DriveParams {
                rs: self.rs,
                c_str: self.c_str,
                ..b.drive
            },
            ..b
        };
        Motor::new(p).map_err(|e| Error::Fit(format!("fitted coefficients are not physical: {e}")))
    }
}
