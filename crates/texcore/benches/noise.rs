//! Noise and fractal throughput beside the peers, in one run on one machine,
//! so the README's figures are ratios. Each group evaluates the same 4096
//! random 3D points; criterion's throughput line gives samples per second.
//!
//! cargo bench -p texcore --bench noise

// Every contender reads the same SoA slices by index, like the batch API.
#![allow(clippy::needless_range_loop)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use fastnoise_lite::{FastNoiseLite, FractalType, NoiseType};
use noise::{Fbm, MultiFractal, NoiseFn, Perlin};
use std::hint::black_box;
use texcore::{
    Basis, CellularConfig, CellularOutput, Footprint, Fractal, Noise, SplitMix64, cellular3, cellular3_batch,
};

const POINTS: usize = 4096;

struct Points {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
}

fn points() -> Points {
    let mut rng = SplitMix64::new(1);
    let mut axis = || (0..POINTS).map(|_| rng.range(-100.0, 100.0)).collect::<Vec<f32>>();
    Points { x: axis(), y: axis(), z: axis() }
}

fn gradient_noise(c: &mut Criterion) {
    let p = points();
    let mut out = vec![0.0f32; POINTS];
    let (mut gx, mut gy, mut gz) = (vec![0.0; POINTS], vec![0.0; POINTS], vec![0.0; POINTS]);
    let mut group = c.benchmark_group("gradient3");
    group.throughput(Throughput::Elements(POINTS as u64));
    let patina = Noise::new(Basis::Gradient, 1);
    group.bench_function(BenchmarkId::new("patina", "batch"), |b| {
        b.iter(|| patina.values3_batch(&p.x, &p.y, &p.z, black_box(&mut out)));
    });
    group.bench_function(BenchmarkId::new("patina", "batch+gradient"), |b| {
        b.iter(|| {
            patina.samples3_batch(&p.x, &p.y, &p.z, &mut out, [&mut gx, &mut gy, &mut gz]);
            black_box(&out);
        });
    });
    group.bench_function(BenchmarkId::new("patina", "per-point"), |b| {
        b.iter(|| {
            for i in 0..POINTS {
                out[i] = patina.value3(texcore::glam::Vec3::new(p.x[i], p.y[i], p.z[i]));
            }
            black_box(&out);
        });
    });
    let perlin = Perlin::new(1);
    group.bench_function(BenchmarkId::new("noise-rs", "Perlin"), |b| {
        b.iter(|| {
            for i in 0..POINTS {
                out[i] = perlin.get([f64::from(p.x[i]), f64::from(p.y[i]), f64::from(p.z[i])]) as f32;
            }
            black_box(&out);
        });
    });
    let mut fnl = FastNoiseLite::with_seed(1);
    fnl.set_noise_type(Some(NoiseType::Perlin));
    fnl.set_frequency(Some(1.0));
    group.bench_function(BenchmarkId::new("fastnoise-lite", "Perlin"), |b| {
        b.iter(|| {
            for i in 0..POINTS {
                out[i] = fnl.get_noise_3d(p.x[i], p.y[i], p.z[i]);
            }
            black_box(&out);
        });
    });
    group.finish();
}

fn fbm8(c: &mut Criterion) {
    let p = points();
    let mut out = vec![0.0f32; POINTS];
    let (mut gx, mut gy, mut gz) = (vec![0.0; POINTS], vec![0.0; POINTS], vec![0.0; POINTS]);
    let mut group = c.benchmark_group("fbm8");
    group.throughput(Throughput::Elements(POINTS as u64));
    let patina = Fractal { octaves: 8.0, scale: 8.0, rotate: true, ..Fractal::default() }.prepare();
    group.bench_function(BenchmarkId::new("patina", "rotated batch"), |b| {
        b.iter(|| patina.values3_batch([&p.x, &p.y, &p.z], Footprint::None, black_box(&mut out)));
    });
    group.bench_function(BenchmarkId::new("patina", "rotated batch+gradient"), |b| {
        b.iter(|| {
            patina.samples3_batch([&p.x, &p.y, &p.z], Footprint::None, &mut out, [&mut gx, &mut gy, &mut gz]);
            black_box(&out);
        });
    });
    group.bench_function(BenchmarkId::new("patina", "rotated per-point"), |b| {
        b.iter(|| {
            for i in 0..POINTS {
                out[i] = patina.value3(texcore::glam::Vec3::new(p.x[i], p.y[i], p.z[i]), 0.0);
            }
            black_box(&out);
        });
    });
    let fbm = Fbm::<Perlin>::new(1).set_octaves(8);
    group.bench_function(BenchmarkId::new("noise-rs", "Fbm<Perlin>"), |b| {
        b.iter(|| {
            for i in 0..POINTS {
                out[i] = fbm.get([f64::from(p.x[i]), f64::from(p.y[i]), f64::from(p.z[i])]) as f32;
            }
            black_box(&out);
        });
    });
    let mut fnl = FastNoiseLite::with_seed(1);
    fnl.set_noise_type(Some(NoiseType::Perlin));
    fnl.set_fractal_type(Some(FractalType::FBm));
    fnl.set_fractal_octaves(Some(8));
    group.bench_function(BenchmarkId::new("fastnoise-lite", "FBm Perlin"), |b| {
        b.iter(|| {
            for i in 0..POINTS {
                out[i] = fnl.get_noise_3d(p.x[i], p.y[i], p.z[i]);
            }
            black_box(&out);
        });
    });
    group.finish();
}

/// Batch values, and values with gradients, of one basis over the points
/// (4D adds a fourth coordinate from the same generator).
fn basis_group(c: &mut Criterion, name: &str, noise: &Noise, dims: usize) {
    let p = points();
    let w: Vec<f32> = p.x.iter().zip(&p.y).map(|(x, y)| (x - y) * 0.5).collect();
    let mut out = vec![0.0f32; POINTS];
    let mut g: [Vec<f32>; 4] = std::array::from_fn(|_| vec![0.0; POINTS]);
    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Elements(POINTS as u64));
    group.bench_function(BenchmarkId::new("patina", "batch"), |b| {
        b.iter(|| {
            if dims == 3 {
                noise.values3_batch(&p.x, &p.y, &p.z, black_box(&mut out));
            } else {
                noise.values4_batch(&p.x, &p.y, &p.z, &w, black_box(&mut out));
            }
        });
    });
    group.bench_function(BenchmarkId::new("patina", "batch+gradient"), |b| {
        b.iter(|| {
            let [gx, gy, gz, gw] = &mut g;
            if dims == 3 {
                noise.samples3_batch(&p.x, &p.y, &p.z, &mut out, [gx, gy, gz]);
            } else {
                noise.samples4_batch([&p.x, &p.y, &p.z, &w], &mut out, [gx, gy, gz, gw]);
            }
            black_box(&out);
        });
    });
    group.finish();
}

/// Cellular F1 and F2 − F1 (Euclidean), simplex, value and 4D gradient noise.
fn bases(c: &mut Criterion) {
    let cellular = |output| Basis::Cellular(CellularConfig { output, ..CellularConfig::default() });
    basis_group(c, "cellular3 F1", &Noise::new(cellular(CellularOutput::F1), 1), 3);
    basis_group(c, "cellular3 F2-F1", &Noise::new(cellular(CellularOutput::F2MinusF1), 1), 3);
    basis_group(c, "cellular4 F1", &Noise::new(cellular(CellularOutput::F1), 1), 4);
    basis_group(c, "simplex3", &Noise::new(Basis::Simplex, 1), 3);
    basis_group(c, "value3", &Noise::new(Basis::Value, 1), 3);
    basis_group(c, "gradient4", &Noise::new(Basis::Gradient, 1), 4);
}

/// Everything cellular noise knows, the exact distance to a cell's border
/// included (stones, paving and scales put their joints on it; it needs
/// every neighbour's bisector), per point and in batches.
fn cellular_border(c: &mut Criterion) {
    let p = points();
    let cfg = CellularConfig::default();
    let mut out = vec![0.0f32; POINTS];
    let mut group = c.benchmark_group("cellular3 border");
    group.throughput(Throughput::Elements(POINTS as u64));
    group.bench_function(BenchmarkId::new("patina", "per-point"), |b| {
        b.iter(|| {
            for i in 0..POINTS {
                out[i] = cellular3(texcore::glam::Vec3::new(p.x[i], p.y[i], p.z[i]), 1, &cfg).border;
            }
            black_box(&out);
        });
    });
    let mut samples = vec![cellular3(texcore::glam::Vec3::ZERO, 1, &cfg); POINTS];
    group.bench_function(BenchmarkId::new("patina", "batch"), |b| {
        b.iter(|| {
            cellular3_batch([&p.x, &p.y, &p.z], 1, &cfg, &mut samples);
            black_box(&samples);
        });
    });
    group.finish();
}

criterion_group!(benches, gradient_noise, fbm8, bases, cellular_border);
criterion_main!(benches);
