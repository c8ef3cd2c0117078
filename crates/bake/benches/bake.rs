//! Bake throughput: a 2048×1024 color map of an 8-octave preset (the sky
//! with its clouds at 8 octaves) with 4 samples per texel, baked in the
//! 64-row bands the bake command streams, in million samples per second
//! (criterion's throughput line).
//!
//! cargo bench -p bake --bench bake

use std::path::Path;

use bake::bake::{BakeSpec, Channel, Filter, Green, Mapping, NormalSpace};
use texcore::PreparedMaterial;

/// The whole map in the streaming bands the bake command writes.
fn bake_in_bands(spec: &BakeSpec, material: &PreparedMaterial) {
    for start in (0..spec.height).step_by(bake::BAND) {
        let rows = start..(start + bake::BAND).min(spec.height);
        std::hint::black_box(bake::finished_rows(material, spec, rows, 0));
    }
}
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn bake_color(c: &mut Criterion) {
    let preset = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/sky-20-percent-clouds.toml");
    let mut material = texcore::load_preset(&preset).expect("shipped preset").material;
    bake::cli::apply_set(&mut material, "noise_color.octaves=8").expect("valid override");
    let prepared = material.prepare();
    let spec = BakeSpec {
        mapping: Mapping::Sphere,
        channel: Channel::Color,
        width: 2048,
        height: 1024,
        samples: 2,
        time: 0.0,
        filter: Filter::Box,
        normal_space: NormalSpace::Tangent,
        green: Green::Opengl,
    };
    let mut group = c.benchmark_group("bake");
    group.sample_size(10);
    group.throughput(Throughput::Elements((2048 * 1024 * 4) as u64));
    group.bench_function("2048x1024 color, 8-octave sky, 4 samples per texel", |b| {
        b.iter(|| bake_in_bands(&spec, &prepared));
    });
    group.finish();
}

criterion_group!(benches, bake_color);
criterion_main!(benches);
