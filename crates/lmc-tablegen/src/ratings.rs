//! The electro-thermal ratings of the motor being tabulated ([`lmc_core::rating`], with
//! the motor's `[thermal]` table or the traction default network, at its `vdc`): the S1
//! torque at each efficiency-map speed (a column of `efficiency_map.csv`) and the report's
//! S1, 60 s, 30 s and 10 s curves beside the electrical envelope.
use lmc_core::MachineModel;
use lmc_core::rating::{HeatCorners, Hold, RatingSetup, rated_torque};
use lmc_io::AnyMotor;
use lmc_io::ratings::{RatingOverrides, rating_setup};
use rayon::prelude::*;

use crate::Error;

/// The short-time ratings the report draws (s), beside S1.
pub const REPORT_DURATIONS_S: [f64; 3] = [60.0, 30.0, 10.0];
/// Speeds of the report's rating curves.
pub const REPORT_SPEEDS: usize = 33;

/// Rated torques over speed.
#[derive(Clone, Debug, PartialEq)]
pub struct Ratings {
    /// Speeds (rpm).
    pub speeds_rpm: Vec<f64>,
    /// The electrical envelope at each speed (N·m).
    pub electrical_nm: Vec<f64>,
    /// `(duration_s, torque per speed)`: `None` for S1.
    pub curves: Vec<(Option<f64>, Vec<f64>)>,
}

impl Ratings {
    /// The S1 curve (N·m per speed), if it was made.
    pub fn s1_nm(&self) -> Option<&[f64]> {
        self.curves
            .iter()
            .find(|c| c.0.is_none())
            .map(|c| c.1.as_slice())
    }

    /// The S1 torque (N·m) at `speed_rpm`, linear between the speeds (NaN without S1).
    pub fn s1_at(&self, speed_rpm: f64) -> f64 {
        let Some(s1) = self.s1_nm() else {
            return f64::NAN;
        };
        let s = &self.speeds_rpm;
        let k = s
            .partition_point(|&x| x < speed_rpm)
            .clamp(1, s.len().max(2) - 1);
        match (s.get(k - 1), s.get(k), s1.get(k - 1), s1.get(k)) {
            (Some(&a), Some(&b), Some(&ta), Some(&tb)) if b > a => {
                let w = ((speed_rpm - a) / (b - a)).clamp(0.0, 1.0);
                ta + w * (tb - ta)
            }
            _ => s1.first().copied().unwrap_or(f64::NAN),
        }
    }
}

/// The ratings of `motor` for each of `holds` at `speeds_rpm`, in parallel over speeds.
pub fn ratings(motor: &AnyMotor, speeds_rpm: Vec<f64>, holds: &[Hold]) -> Result<Ratings, Error> {
    let setup = rating_setup(motor, &RatingOverrides::default())?;
    let corners = HeatCorners::new(motor, &setup)?;
    let curve = |hold: Hold| -> Result<Vec<f64>, Error> {
        speeds_rpm
            .par_iter()
            .map(|&n| {
                Ok(rated_torque(&corners, &setup, hold, n)
                    .map_err(lmc_io::Error::from)?
                    .torque_nm)
            })
            .collect()
    };
    let curves = holds
        .iter()
        .map(|&h| Ok((h.duration_s(), curve(h)?)))
        .collect::<Result<Vec<_>, Error>>()?;
    let electrical_nm = electrical(motor, &setup, &speeds_rpm)?;
    Ok(Ratings {
        speeds_rpm,
        electrical_nm,
        curves,
    })
}

/// The report's holds: S1 and [`REPORT_DURATIONS_S`].
pub fn report_holds() -> Vec<Hold> {
    core::iter::once(Hold::Continuous)
        .chain(REPORT_DURATIONS_S.map(Hold::For))
        .collect()
}

/// The electrical envelope at the setup's DC link (the motor at its reference temperature).
fn electrical(motor: &AnyMotor, setup: &RatingSetup, speeds: &[f64]) -> Result<Vec<f64>, Error> {
    speeds
        .iter()
        .map(|&n| Ok(motor.max_torque(n, setup.vdc)?.torque_nm))
        .collect()
}
