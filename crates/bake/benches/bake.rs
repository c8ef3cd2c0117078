//! Bake throughput in million samples per second (criterion's throughput
//! line) for the workload in `support/workload.rs`.
//!
//! cargo bench -p bake --bench bake

#[path = "support/workload.rs"]
mod workload;

use bake::Channel;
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

/// A material set against a color map of the same preset, both written
/// to files (PNG, and EXR for height), so encoding counts on both sides.
fn material_set(c: &mut Criterion) {
    let (spec, material) = workload::workload();
    let dir = tempfile::tempdir().expect("a temporary folder");
    let mut group = c.benchmark_group("files");
    group.sample_size(10);
    group.throughput(Throughput::Elements(workload::samples(&spec) as u64));
    let color = dir.path().join("sky.png");
    group.bench_function("color map", |b| {
        let maps = [map(&color, Channel::Color)];
        b.iter(|| bake::bake_set_to_files(&material, &spec, 0..spec.height, &maps, 0, &()).expect("written"));
    });
    let paths: Vec<_> = Channel::ALL
        .iter()
        .map(|c| dir.path().join(format!("sky_{}.{}", c.name(), if *c == Channel::Height { "exr" } else { "png" })))
        .collect();
    group.bench_function("material set (all six maps)", |b| {
        let maps: Vec<_> = Channel::ALL.iter().zip(&paths).map(|(&c, p)| map(p, c)).collect();
        b.iter(|| bake::bake_set_to_files(&material, &spec, 0..spec.height, &maps, 0, &()).expect("written"));
    });
    group.finish();
}

/// The 8-bit map of `channel` at `path`.
fn map(path: &std::path::Path, channel: Channel) -> bake::MapFile<'_> {
    let format = bake::write::Format::of(path).expect("png or exr");
    bake::MapFile { path, channel, format, bits: 8 }
}

criterion_group!(benches, bake_color, material_set);
criterion_main!(benches);
