//! Per-tick latency (criterion): the table lookup with and without the run-time Vdc
//! correction, against solving the optimum on line (exact solver, the paper's A2 march,
//! a clarabel SOCP), and the flux-map table of the PM270L8 FEA map. `cargo bench --bench per_tick`. Each call takes the next of a fixed,
//! seeded set of inputs so branch prediction cannot memorise one point; times are per call.
use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use lmc::core::constant::march::a2_march;
use lmc::core::conventions::{flux_limit_wb, vmax_from_vdc};
use lmc::core::{Motor, optimal_current};

#[path = "common/inputs.rs"]
mod inputs;

#[path = "common/fluxmap.rs"]
mod fluxmap;

const N: usize = 1024;

fn per_tick(c: &mut Criterion) {
    let table = inputs::table();
    let feasible = inputs::feasible(N);
    let corrected = inputs::vdc_corrected(N);
    let motor = Motor::paper();
    let mut g = c.benchmark_group("per_tick");
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));

    let cycle = |pts: &[inputs::Input], k: &mut usize| {
        *k = (*k + 1) & (N - 1);
        pts[*k]
    };
    g.bench_function("table_lookup", |b| {
        let mut k = 0;
        b.iter(|| {
            let (t, s, v) = cycle(&feasible, &mut k);
            table.lookup(black_box(t), black_box(s), black_box(v))
        })
    });
    g.bench_function("table_lookup_vdc_corrected", |b| {
        let mut k = 0;
        b.iter(|| {
            let (t, s, v) = cycle(&corrected, &mut k);
            table.lookup(black_box(t), black_box(s), black_box(v))
        })
    });
    let fm_table = fluxmap::table();
    let fm_feasible = fluxmap::feasible(N);
    let fm_corrected = fluxmap::vdc_corrected(N);
    g.bench_function("fluxmap_lookup", |b| {
        let mut k = 0;
        b.iter(|| {
            let (t, s, v) = cycle(&fm_feasible, &mut k);
            fm_table.lookup(black_box(t), black_box(s), black_box(v))
        })
    });
    g.bench_function("fluxmap_lookup_vdc_corrected", |b| {
        let mut k = 0;
        b.iter(|| {
            let (t, s, v) = cycle(&fm_corrected, &mut k);
            fm_table.lookup(black_box(t), black_box(s), black_box(v))
        })
    });
    g.bench_function("exact_online", |b| {
        let mut k = 0;
        b.iter(|| {
            let (t, s, v) = cycle(&corrected, &mut k);
            optimal_current(
                &motor,
                black_box(f64::from(t)),
                black_box(f64::from(s)),
                black_box(f64::from(v)),
            )
        })
    });
    let m32 = motor.machine().to_f32();
    let rad_s_per_rpm = table.header().limits.rad_s_per_rpm;
    g.bench_function("paper_a2_march", |b| {
        let mut k = 0;
        b.iter(|| {
            let (t, s, v) = cycle(&corrected, &mut k);
            let id0 = table.interpolate(s.abs(), t.abs());
            let rho = flux_limit_wb(vmax_from_vdc(v), s * rad_s_per_rpm);
            a2_march(
                &m32,
                black_box(t.abs()),
                black_box(id0),
                black_box(rho),
                0.1,
                100_000,
            )
        })
    });
    g.sample_size(20);
    g.bench_function("kkt_clarabel", |b| {
        let mut k = 0;
        b.iter(|| {
            let (t, s, v) = cycle(&corrected, &mut k);
            lmc_tablegen::kkt::solve(
                &motor,
                black_box(f64::from(t)),
                black_box(f64::from(s)),
                black_box(f64::from(v)),
                1000.0,
            )
        })
    });
    g.finish();
}

criterion_group!(benches, per_tick);
criterion_main!(benches);
