//! The native per-point cost of the block lookup on one thread, for
//! `benches/python_vectorised.py` to set `lmc.Table.lookup_many` against in the same run.
//!
//! `cargo run --release --example lookup_native -- INPUTS.f32` where the file holds `n`
//! torques, then `n` speeds, then `n` DC-link voltages (little-endian f32); the table is the
//! paper motor's default one (as `lmc.Table.generate(lmc.Motor.paper())`). Prints the best of
//! five passes in ns per point.
use std::time::Instant;

use lmc::core::table::{Command, PerTickTable};
use lmc::core::{Motor, Table, TableLayout};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: lookup_native INPUTS.f32")?;
    let bytes = std::fs::read(path)?;
    let values: Vec<f32> = bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    let n = values.len() / 3;
    let (t, rest) = values.split_at(n);
    let (s, v) = rest.split_at(n);
    let layout = TableLayout::DEFAULT;
    let (mut tmax, mut id) = (vec![0.0; layout.n_speed], vec![0.0; layout.id_len()]);
    let header = lmc::core::table::fill(&Motor::paper(), layout, &mut tmax, &mut id)?;
    let table = Table::new(header, &tmax, &id)?;
    let mut out = vec![Command::default(); n];
    let best = (0..5)
        .map(|_| {
            let start = Instant::now();
            table.lookup_block(t, s, v, &mut out);
            std::hint::black_box(&out);
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min);
    println!("{:.2}", best * 1e9 / n.max(1) as f64);
    Ok(())
}
