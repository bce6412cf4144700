//! Temperature: how the magnet flux and the winding resistance follow the magnet and
//! winding temperatures, stated once for both machine kinds.
//!
//! * Constant parameters: `ψm(θm) = ψm·(1 + α_ψ·(θm − θref))` (NdFeB: α_ψ ≈ −0.0009 …
//!   −0.0012 /K) and `rs(θw) = rs·(1 + α_r·(θw − θref))` (copper: α_r = 0.00393 /K), with
//!   `θref = temp_ref_c`. At `θref` everything is as given.
//! * Flux maps: maps at two or more magnet temperatures on one current grid, interpolated
//!   linearly in temperature between the two that bracket it (fluxes and loss columns); `rs`
//!   as above.
//!
//! [`crate::model::AtTemperature`] (beside [`crate::MachineModel`]) is the seam: a machine at
//! given temperatures is again a [`crate::MachineModel`], so every solver, envelope,
//! efficiency map and certificate works at any temperature. The winding rule is written once,
//! [`drive_at_winding`].
use crate::drive::DriveParams;
use core::fmt;

pub use crate::drive::{COPPER_RS_TEMP_COEFF, DEFAULT_TEMP_REF_C};
#[doc(no_inline)]
pub use crate::model::AtTemperature;

/// Temperatures a model accepts at all (°C): beyond them no magnet or winding survives.
pub const PHYSICAL_RANGE_C: (f64, f64) = (-60.0, 250.0);

/// Magnet and winding temperatures (°C).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Temperatures {
    /// Magnet temperature θm (°C).
    pub magnet_c: f64,
    /// Winding temperature θw (°C).
    pub winding_c: f64,
}

impl Temperatures {
    /// Both at `c` (°C).
    pub const fn both(c: f64) -> Temperatures {
        Temperatures {
            magnet_c: c,
            winding_c: c,
        }
    }
}

/// Which temperature an error is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// The magnet temperature.
    Magnet,
    /// The winding temperature.
    Winding,
}

impl Which {
    fn name(self) -> &'static str {
        match self {
            Which::Magnet => "magnet_temp_c",
            Which::Winding => "winding_temp_c",
        }
    }
}

/// A temperature the model cannot take.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TemperatureError {
    /// NaN or ±∞.
    NotFinite {
        /// Which temperature.
        which: Which,
    },
    /// Outside the range the model covers (its maps, or [`PHYSICAL_RANGE_C`]).
    OutOfRange {
        /// Which temperature.
        which: Which,
        /// The value (°C).
        value_c: f64,
        /// The lowest covered (°C).
        min_c: f64,
        /// The highest covered (°C).
        max_c: f64,
    },
}

impl fmt::Display for TemperatureError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            TemperatureError::NotFinite { which } => {
                write!(f, "`{}` must be a finite temperature (°C)", which.name())
            }
            TemperatureError::OutOfRange {
                which,
                value_c,
                min_c,
                max_c,
            } => write!(
                f,
                "`{}` = {value_c} °C is outside the range the motor covers, {min_c} ..= {max_c} °C",
                which.name()
            ),
        }
    }
}

impl core::error::Error for TemperatureError {}

/// Check `value_c` for `which` against `min_c ..= max_c`.
pub fn check(
    which: Which,
    value_c: f64,
    (min_c, max_c): (f64, f64),
) -> Result<f64, TemperatureError> {
    if !value_c.is_finite() {
        return Err(TemperatureError::NotFinite { which });
    }
    if !(min_c..=max_c).contains(&value_c) {
        return Err(TemperatureError::OutOfRange {
            which,
            value_c,
            min_c,
            max_c,
        });
    }
    Ok(value_c)
}

/// `1 + coeff·(θ − θref)`: the factor a linear temperature coefficient gives.
pub fn linear_factor(coeff: f64, temp_c: f64, temp_ref_c: f64) -> f64 {
    1.0 + coeff * (temp_c - temp_ref_c)
}

/// The least factor [`linear_factor`] may reach: below it a coefficient is extrapolated past
/// any physical meaning (ψm or rs near zero).
pub const MIN_FACTOR: f64 = 0.05;

/// The temperatures (°C) within [`PHYSICAL_RANGE_C`] where `linear_factor(coeff, θ, θref)`
/// stays at or above [`MIN_FACTOR`].
pub fn linear_range_c(coeff: f64, temp_ref_c: f64) -> (f64, f64) {
    let (lo, hi) = PHYSICAL_RANGE_C;
    let edge = temp_ref_c + (MIN_FACTOR - 1.0) / coeff;
    if coeff > 0.0 {
        (lo.max(edge), hi)
    } else if coeff < 0.0 {
        (lo, hi.min(edge))
    } else {
        (lo, hi)
    }
}

/// The drive at winding temperature `winding_c` (°C): `rs(θw) = rs·(1 + rs_temp_coeff·(θw −
/// temp_ref_c))`, everything else unchanged — the one winding rule of both machine kinds. An
/// error for a temperature outside [`linear_range_c`] of the coefficient.
pub fn drive_at_winding(d: &DriveParams, winding_c: f64) -> Result<DriveParams, TemperatureError> {
    let range = linear_range_c(d.rs_temp_coeff, d.temp_ref_c);
    let winding = check(Which::Winding, winding_c, range)?;
    Ok(DriveParams {
        rs: d.rs * linear_factor(d.rs_temp_coeff, winding, d.temp_ref_c),
        ..*d
    })
}
