//! Equalization table rebuild: 250,000 samples of an 8-octave fBm, sorted
//! into a percentile table (target <= 30 ms on 2 cores), 2-octave gradient
//! and cellular tables side by side, and the lookup
//! every shaded sample pays (percentile of a noise value).
//!
//! cargo bench -p texcore --bench equalize

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use texcore::{DEFAULT_SAMPLES, Equalizer, Footprint, Fractal, SplitMix64};

fn rebuild(c: &mut Criterion) {
    let fractal = Fractal { octaves: 8.0, ..Fractal::default() };
    let mut group = c.benchmark_group("equalize");
    group.sample_size(20);
    group.bench_function("rebuild 250k samples, 8-octave fBm", |b| {
        b.iter(|| black_box(Equalizer::build(&fractal, DEFAULT_SAMPLES, 1)));
    });
    // A 2-octave cellular fBm (stones, paving) against a gradient one: the
    // cellular table should cost at most 3x the gradient table.
    for (name, basis) in [
        ("gradient", texcore::Basis::Gradient),
        ("cellular", texcore::Basis::Cellular(texcore::CellularConfig::default())),
    ] {
        let fractal = Fractal { octaves: 2.0, basis, ..Fractal::default() };
        group.bench_function(format!("rebuild 250k samples, 2-octave {name} fBm"), |b| {
            b.iter(|| black_box(Equalizer::build(&fractal, DEFAULT_SAMPLES, 1)));
        });
    }
    group.finish();
}

fn lookup(c: &mut Criterion) {
    let fractal = Fractal { octaves: 8.0, ..Fractal::default() };
    let table = Equalizer::build(&fractal, DEFAULT_SAMPLES, 1);
    // Values as a texture meets them: the fractal at scattered points.
    let mut rng = SplitMix64::new(7);
    let mut axis = || (0..4096).map(|_| rng.range(-50.0, 50.0)).collect::<Vec<f32>>();
    let (x, y, z) = (axis(), axis(), axis());
    let mut values = vec![0.0; 4096];
    fractal.prepare().values3_batch([&x, &y, &z], Footprint::None, &mut values);
    let mut group = c.benchmark_group("equalize");
    group.throughput(criterion::Throughput::Elements(values.len() as u64));
    group.bench_function("fraction_below, 4096 fBm values", |b| {
        b.iter(|| values.iter().map(|&v| table.fraction_below(black_box(v))).sum::<f32>());
    });
    let mut out = vec![0.0; values.len()];
    group.bench_function("fractions_below, 4096 fBm values", |b| {
        b.iter(|| table.fractions_below(black_box(&values), &mut out));
    });
    group.finish();
}

criterion_group!(benches, rebuild, lookup);
criterion_main!(benches);
