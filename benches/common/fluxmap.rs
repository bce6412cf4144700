//! The PM270L8 FEA map's per-tick flux-map table and fixed, seeded inputs for it.
#![allow(dead_code)]

use lmc::core::Flags;
use lmc::core::fluxmap::solver::max_torque;
use lmc::core::table::fluxmap::FluxTable;
use lmc_tablegen::lmc_io::NamedFluxMapMotor;
use lmc_tablegen::lmc_io::owned::OwnedFluxTable;
use rand::{Rng, SeedableRng, rngs::StdRng};

/// `(torque_nm, speed_rpm, vdc)` inputs.
pub type Input = (f32, f32, f32);

/// The PM270L8 motor of `data/flux-maps/pm270l8` ([`lmc_testkit::pm270l8`]), kept for the run.
pub fn pm270l8() -> &'static NamedFluxMapMotor {
    let motor: &'static std::sync::Arc<NamedFluxMapMotor> =
        Box::leak(Box::new(lmc_testkit::pm270l8::motor()));
    motor
}

/// Its default per-tick table, kept for the whole run.
pub fn table() -> FluxTable<'static> {
    let owned = OwnedFluxTable::generate(
        pm270l8().motor(),
        lmc_core::table::fluxmap::FluxTableLayout::DEFAULT,
    )
    .expect("fills");
    *Box::leak(Box::new(owned)).table()
}

fn draw(n: usize, seed: u64, vdc_range: (f64, f64), keep: impl Fn(Flags) -> bool) -> Vec<Input> {
    let m = pm270l8();
    let table = table();
    let p = m.params();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let speed = rng.random_range(0.0..p.drive.rpm_max);
        let vdc = if vdc_range.1 > vdc_range.0 {
            rng.random_range(vdc_range.0..vdc_range.1)
        } else {
            vdc_range.0
        };
        let Ok(env) = max_torque(m.motor(), speed, vdc) else {
            continue;
        };
        let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let torque = sign * rng.random_range(0.0..1.0) * env.torque_nm;
        let input = (torque as f32, speed as f32, vdc as f32);
        if keep(table.lookup(input.0, input.1, input.2).flags) {
            out.push(input);
        }
    }
    out
}

/// Points feasible at 400 V without correction.
pub fn feasible(n: usize) -> Vec<Input> {
    draw(n, 3, (400.0, 400.0), |f| f.is_empty())
}

/// Points at 240–400 V moved onto the flux limit.
pub fn vdc_corrected(n: usize) -> Vec<Input> {
    draw(n, 4, (240.0, 400.0), |f| {
        f.contains(Flags::VOLTAGE_LIMITED) && !f.contains(Flags::DERATED)
    })
}
