//! Fixed, seeded per-tick inputs over the paper motor's envelope, shared by the criterion
//! and the instruction-count benchmarks.
#![allow(dead_code)]

use lmc::core::MachineModel;
use lmc::core::{Flags, Motor, Table};
use rand::{Rng, SeedableRng, rngs::StdRng};

/// The paper motor's default table, filled by the core (as `tablegen` does) and kept for
/// the whole benchmark run.
pub fn table() -> Table<'static> {
    let layout = lmc::core::TableLayout::DEFAULT;
    let tmax: &'static mut [f32] = Box::leak(vec![0.0; layout.n_speed].into_boxed_slice());
    let id: &'static mut [f32] = Box::leak(vec![0.0; layout.id_len()].into_boxed_slice());
    let header = lmc::core::table::fill(&Motor::paper(), layout, tmax, id).expect("paper motor");
    Table::new(header, tmax, id).expect("filled table is valid")
}

/// `(torque_nm, speed_rpm, vdc)` inputs.
pub type Input = (f32, f32, f32);

fn draw(n: usize, seed: u64, vdc_range: (f64, f64), keep: impl Fn(Flags) -> bool) -> Vec<Input> {
    let motor = Motor::paper();
    let table = table();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let speed: f64 = rng.random_range(0.0..11_000.0);
        let vdc: f64 = if vdc_range.0 < vdc_range.1 {
            rng.random_range(vdc_range.0..vdc_range.1)
        } else {
            vdc_range.0
        };
        let tmax = motor.max_torque(speed, 240.0).unwrap().torque_nm;
        let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let torque = sign * rng.random_range(0.0..1.0) * tmax;
        let input = (torque as f32, speed as f32, vdc as f32);
        if keep(table.lookup(input.0, input.1, input.2).flags) {
            out.push(input);
        }
    }
    out
}

/// Points whose table value is feasible at the actual Vdc (240 V): no correction.
pub fn feasible(n: usize) -> Vec<Input> {
    draw(n, 1, (240.0, 240.0), |f| f.is_empty())
}

/// Points at Vdc in 160–240 V that need the run-time correction onto the smaller ellipse.
pub fn vdc_corrected(n: usize) -> Vec<Input> {
    draw(n, 2, (160.0, 240.0), |f| {
        f.contains(Flags::VOLTAGE_LIMITED) && !f.contains(Flags::DERATED)
    })
}
