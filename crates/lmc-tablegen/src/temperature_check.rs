//! A table set over magnet temperature checked per temperature: at each slice's temperature
//! and midway between slices (where the blend is interpolated), the envelope and the per-tick
//! check of the set's working table ([`crate::tick_check`]) on the motor at that temperature,
//! beside the same requests through the one table made at the reference temperature — the
//! torque error and limit excess a single-temperature table would make.
use lmc_core::MachineModel;
use lmc_core::table::PerTickTable as _;
use lmc_io::AnyMotor;
use lmc_io::owned::{OwnedAnyTable, OwnedTables};

use crate::Error;
use crate::tick_check::{TickStats, judge, random_requests};

/// One temperature's numbers.
#[derive(Clone, Debug)]
pub struct TemperatureRow {
    /// Magnet temperature (°C).
    pub magnet_temp_c: f64,
    /// Whether it is a slice's own temperature (else midway between two).
    pub is_slice: bool,
    /// `(speed_rpm, max torque N·m)` at the motor's Vdc, at 0, ¼, ½, ¾ and 1 of rpm_max.
    pub envelope: Vec<(f64, f64)>,
    /// The set's working table at this temperature.
    pub set: TickStats,
    /// The table made at the reference temperature, at this temperature.
    pub single: TickStats,
}

/// The temperatures checked: every slice's and the midpoints between them.
fn checked_temperatures(slices: &[f32]) -> Vec<(f64, bool)> {
    let mut out = Vec::new();
    for (k, &t) in slices.iter().enumerate() {
        out.push((f64::from(t), true));
        if let Some(&next) = slices.get(k + 1) {
            out.push((0.5 * f64::from(t + next), false));
        }
    }
    out
}

/// The rows of `set` for `motor`, `n` random requests per temperature (seeded).
pub fn temperature_rows(
    motor: &AnyMotor,
    set: &OwnedTables,
    single: &OwnedAnyTable,
    n: usize,
) -> Result<Vec<TemperatureRow>, Error> {
    let d = motor.drive();
    checked_temperatures(set.magnet_temps_c().unwrap_or_default())
        .into_iter()
        .enumerate()
        .map(|(k, (t, is_slice))| {
            let hot = motor.at_temperatures(Some(t), None)?;
            let envelope = (0..=4)
                .map(|q| {
                    let s = d.rpm_max * f64::from(q) / 4.0;
                    Ok((s, hot.max_torque(s, d.vdc)?.torque_nm))
                })
                .collect::<Result<Vec<_>, lmc_core::SolveError>>()?;
            let requests = random_requests(&*hot, n, 1000 + k as u64);
            let (blend, _) = set.blend_at(t as f32).map_err(lmc_io::Error::Image)?;
            Ok(TemperatureRow {
                magnet_temp_c: t,
                is_slice,
                envelope,
                set: judge(&*hot, &requests, |a, b, c| blend.lookup(a, b, c)),
                single: judge(&*hot, &requests, |a, b, c| single.lookup(a, b, c)),
            })
        })
        .collect()
}
