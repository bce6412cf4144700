//! Per-tick latency benchmarks (issue 6 extends these).
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn per_tick(c: &mut Criterion) {
    let _ = c;
    let _ = black_box(0);
}

criterion_group!(benches, per_tick);
criterion_main!(benches);
