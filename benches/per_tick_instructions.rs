//! Instructions per call of the per-tick functions under callgrind (gungraun), one benchmark
//! per input of a fixed seeded set, so the worst case over the set is visible, not only the
//! mean. Needs valgrind and `gungraun-runner`: run `scripts/instructions.sh`.
#![allow(missing_docs)] // the gungraun macros generate undocumented modules

use std::hint::black_box;
use std::sync::OnceLock;

use gungraun::{library_benchmark, library_benchmark_group, main};
use lmc::core::constant::march::{A2Result, a2_march};
use lmc::core::conventions::{flux_limit_wb, vmax_from_vdc};
use lmc::core::{Command, Machine, Motor, OperatingPoint, SolveError, Table, optimal_current};

#[path = "common/inputs.rs"]
mod inputs;

const N: usize = 16;

/// The table, built once and passed by reference, so that only the lookup is counted (a
/// `Table` moved by value would add the copy of its 2.6 KiB to every call).
fn table_ref() -> &'static Table<'static> {
    static TABLE: OnceLock<Table<'static>> = OnceLock::new();
    TABLE.get_or_init(inputs::table)
}

fn feasible(k: usize) -> (&'static Table<'static>, inputs::Input) {
    (table_ref(), inputs::feasible(N)[k])
}

fn corrected(k: usize) -> (&'static Table<'static>, inputs::Input) {
    (table_ref(), inputs::vdc_corrected(N)[k])
}

fn exact(k: usize) -> (Motor, inputs::Input) {
    (Motor::paper(), inputs::vdc_corrected(N)[k])
}

fn march(k: usize) -> (Machine<f32>, f32, f32, f32) {
    let table = inputs::table();
    let (t, s, v) = inputs::vdc_corrected(N)[k];
    let id0 = table.interpolate(s.abs(), t.abs());
    let rho = flux_limit_wb(vmax_from_vdc(v), s * table.header().limits.rad_s_per_rpm);
    (Motor::paper().machine().to_f32(), t.abs(), id0, rho)
}

#[library_benchmark]
#[benches::points(args = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15], setup = feasible)]
fn table_lookup((table, (t, s, v)): (&'static Table<'static>, inputs::Input)) -> Command {
    black_box(table.lookup(black_box(t), black_box(s), black_box(v)))
}

#[library_benchmark]
#[benches::points(args = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15], setup = corrected)]
fn table_lookup_vdc_corrected(
    (table, (t, s, v)): (&'static Table<'static>, inputs::Input),
) -> Command {
    black_box(table.lookup(black_box(t), black_box(s), black_box(v)))
}

#[library_benchmark]
#[benches::points(args = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15], setup = exact)]
fn exact_online((motor, (t, s, v)): (Motor, inputs::Input)) -> Result<OperatingPoint, SolveError> {
    black_box(optimal_current(
        &motor,
        black_box(f64::from(t)),
        black_box(f64::from(s)),
        black_box(f64::from(v)),
    ))
}

#[library_benchmark]
#[benches::points(args = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15], setup = march)]
fn paper_a2_march((m, t, id0, rho): (Machine<f32>, f32, f32, f32)) -> A2Result<f32> {
    black_box(a2_march(
        &m,
        black_box(t),
        black_box(id0),
        black_box(rho),
        0.1,
        100_000,
    ))
}

#[library_benchmark]
#[benches::points(args = [0, 1, 2, 3], setup = exact)]
fn kkt_clarabel((motor, (t, s, v)): (Motor, inputs::Input)) -> lmc_tablegen::kkt::KktSolution {
    black_box(lmc_tablegen::kkt::solve(
        &motor,
        black_box(f64::from(t)),
        black_box(f64::from(s)),
        black_box(f64::from(v)),
        1000.0,
    ))
}

library_benchmark_group!(
    name = per_tick;
    benchmarks = table_lookup, table_lookup_vdc_corrected, exact_online, paper_a2_march, kkt_clarabel
);

main!(library_benchmark_groups = per_tick);
