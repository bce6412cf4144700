//! The drive limits every per-tick table carries, whatever its kind ([`TickLimits`]): one
//! struct embedded in both headers ([`crate::table::TableHeader::limits`],
//! [`crate::table::fluxmap::FluxTableHeader::limits`]), as [`crate::DriveParams`] is in both
//! parameter sets, so that a limit is declared, validated and turned into a voltage once.
//!
//! The voltage limit is the one of [`crate::conventions`]:
//! `Vmax = (1 − voltage_reserve)·modulation_limit·Vdc/√3`; each kind's lookup shrinks it by its
//! own inward margin (the constant table's [`crate::table::LIMIT_MARGIN`], the flux-map table's
//! [`crate::table::fluxmap::MARGIN`] and flux-grid margin), which are part of its bits.
use crate::conventions::electrical_rad_s_per_rpm;
use crate::drive::DriveParams;
use crate::rule::{MODULATION_RULE, RESERVE_RULE};

/// The limits and scales of a per-tick table (f32, as stored in flash).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickLimits {
    /// Torque constant `(3/2)(p/2) = 3p/4` (eq. 5; p = number of poles).
    pub torque_const: f32,
    /// Peak current limit Imax (A).
    pub i_max: f32,
    /// DC-link voltage (V) the table was made for (the largest; corrected on line).
    pub vdc: f32,
    /// Top of the speed axis (mechanical rpm).
    pub rpm_max: f32,
    /// Electrical rad/s per mechanical rpm (`2π/60 · p/2`), the speed scale.
    pub rad_s_per_rpm: f32,
    /// Modulation limit m of the drive ([`DriveParams::modulation_limit`]).
    pub modulation_limit: f32,
    /// Voltage reserve r of the current controller ([`DriveParams::voltage_reserve`]): the
    /// lookup keeps every point within `(1 − r)·m·Vdc/√3` of the measured Vdc.
    pub voltage_reserve: f32,
}

impl TickLimits {
    /// The limits of a table for `drive` at its `vdc` and `rpm_max`, with the machine's
    /// torque constant `torque_const`.
    pub fn for_drive(drive: &DriveParams, torque_const: f64) -> TickLimits {
        TickLimits {
            torque_const: torque_const as f32,
            i_max: drive.i_max as f32,
            vdc: drive.vdc as f32,
            rpm_max: drive.rpm_max as f32,
            rad_s_per_rpm: electrical_rad_s_per_rpm(drive.poles) as f32,
            modulation_limit: drive.modulation_limit as f32,
            voltage_reserve: drive.voltage_reserve as f32,
        }
    }

    /// `(1 − r)·m` in f32: the share of `Vdc/√3` a lookup may use.
    pub fn voltage_factor(&self) -> f32 {
        (1.0 - self.voltage_reserve) * self.modulation_limit
    }

    /// The constants that must be finite and positive, by name (the order of the images and
    /// the exports).
    pub fn positive_constants(&self) -> [(&'static str, f32); 5] {
        [
            ("torque_const", self.torque_const),
            ("i_max", self.i_max),
            ("vdc", self.vdc),
            ("rpm_max", self.rpm_max),
            ("rad_s_per_rpm", self.rad_s_per_rpm),
        ]
    }

    /// The one rule of the limits: the first constant that is not finite and positive, then
    /// a modulation limit or reserve outside [`MODULATION_RULE`] / [`RESERVE_RULE`], by name
    /// and value; `None` if all are admitted. Each kind wraps it in its own error.
    pub fn first_rejected(&self) -> Option<(&'static str, f32)> {
        let positive = self.positive_constants();
        if let Some(&bad) = positive.iter().find(|c| !(c.1.is_finite() && c.1 > 0.0)) {
            return Some(bad);
        }
        self.first_rejected_factor()
    }

    /// A modulation limit or reserve outside its rule, by name and value.
    pub fn first_rejected_factor(&self) -> Option<(&'static str, f32)> {
        [
            ("modulation_limit", self.modulation_limit, MODULATION_RULE),
            ("voltage_reserve", self.voltage_reserve, RESERVE_RULE),
        ]
        .into_iter()
        .find(|&(_, v, rule)| !rule.admits(f64::from(v)))
        .map(|(name, v, _)| (name, v))
    }
}
