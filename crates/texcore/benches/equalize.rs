//! Equalization table rebuild: 250,000 samples of an 8-octave fBm, sorted
//! into a percentile table (target <= 30 ms on 2 cores).
//!
//! cargo bench -p texcore --bench equalize

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use texcore::{DEFAULT_SAMPLES, Equalizer, Fractal};

fn rebuild(c: &mut Criterion) {
    let fractal = Fractal { octaves: 8.0, ..Fractal::default() };
    let mut group = c.benchmark_group("equalize");
    group.sample_size(20);
    group.bench_function("rebuild 250k samples, 8-octave fBm", |b| {
        b.iter(|| black_box(Equalizer::build(&fractal, DEFAULT_SAMPLES, 1)));
    });
    group.finish();
}

criterion_group!(benches, rebuild);
criterion_main!(benches);
