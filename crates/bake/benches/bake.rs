//! Bake throughput in million samples per second (criterion's throughput
//! line) for the workload in `support/workload.rs`.
//!
//! cargo bench -p bake --bench bake

#[path = "support/workload.rs"]
mod workload;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn bake_color(c: &mut Criterion) {
    let (spec, material) = workload::workload();
    let mut group = c.benchmark_group("bake");
    group.sample_size(10);
    group.throughput(Throughput::Elements(workload::samples(&spec) as u64));
    group.bench_function("2048x1024 color, 8-octave sky, 4 samples per texel", |b| {
        b.iter(|| workload::bake_in_bands(&spec, &material));
    });
    group.finish();
}

criterion_group!(benches, bake_color);
criterion_main!(benches);
