//! The electro-thermal ratings of a motor of either kind ([`lmc_core::rating`]) with its
//! own `[thermal]` table: the S1 and short-time envelopes over speed.
use lmc_core::MachineModel;
use lmc_core::rating::{HeatCorners, Hold, Rated, RatingSetup, ThermalLimits, rated_torque};
use lmc_core::thermal::ThermalParams;

use crate::{AnyMotor, Error};

/// What a caller may override of a motor's thermal spec for a rating; `None` keeps the
/// motor's (its `[thermal]` table, or [`ThermalSpec::default`](crate::thermal_file::ThermalSpec::default) for a motor without one).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RatingOverrides {
    /// The network.
    pub network: Option<ThermalParams<f64>>,
    /// Coolant temperature (°C).
    pub coolant_c: Option<f64>,
    /// Winding limit (°C).
    pub winding_max_c: Option<f64>,
    /// Magnet limit (°C).
    pub magnet_max_c: Option<f64>,
    /// DC link (V; `None`: the motor's `vdc`).
    pub vdc: Option<f64>,
}

/// The setup of `motor`'s ratings: its thermal spec (or the default network) with
/// `overrides`, checked.
pub fn rating_setup(motor: &AnyMotor, overrides: &RatingOverrides) -> Result<RatingSetup, Error> {
    let spec = motor.thermal().copied().unwrap_or_default();
    let setup = RatingSetup {
        network: overrides.network.unwrap_or(spec.params),
        coolant_c: overrides.coolant_c.unwrap_or(spec.coolant_temp_c),
        limits: ThermalLimits {
            winding_max_c: overrides.winding_max_c.unwrap_or(spec.limits.winding_max_c),
            magnet_max_c: overrides.magnet_max_c.unwrap_or(spec.limits.magnet_max_c),
        },
        vdc: overrides.vdc.unwrap_or(motor.drive().vdc),
    };
    setup.check()?;
    Ok(setup)
}

/// The ratings of `motor` for `hold` at each of `speeds_rpm` (the machine built at the
/// corners of the temperature box once, then one bisection per speed).
pub fn thermal_envelope(
    motor: &AnyMotor,
    setup: &RatingSetup,
    hold: Hold,
    speeds_rpm: &[f64],
) -> Result<Vec<Rated>, Error> {
    setup.check()?;
    let corners = HeatCorners::new(motor, setup)?;
    speeds_rpm
        .iter()
        .map(|&n| rated_torque(&corners, setup, hold, n).map_err(Error::from))
        .collect()
}
