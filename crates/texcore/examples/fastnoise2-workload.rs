//! texcore's noise kernels timed the way FastNoise2's benchmark recipe
//! (`shared/tools/fastnoise2-bench`) times FastNoise2's: 4096 points
//! uniform in [−100, 100]³, one thread, the best of 20 runs of 50 batches,
//! in ns per sample. Each basis's values and its values with gradients
//! take their runs in turn, and the ratio of the two bests is printed.
//! Run it right after the recipe's binary, alternating a few times, and
//! compare the two best figures: best-of timing is what the recipe prints,
//! and on a shared machine it is far steadier than a mean.
//!
//! cargo run --release -p texcore --example fastnoise2-workload

use std::hint::black_box;
use std::time::Instant;

use texcore::{Basis, CellularConfig, CellularOutput, Footprint, Fractal, Noise, SplitMix64};

const POINTS: usize = 4096;
const RUNS: usize = 20;
const REPS: usize = 50;

/// One run of `REPS` calls of `batch`, in ns per sample.
fn ns_per_sample(batch: &mut impl FnMut()) -> f64 {
    let start = Instant::now();
    for _ in 0..REPS {
        batch();
    }
    start.elapsed().as_secs_f64() * 1e9 / (REPS * POINTS) as f64
}

/// The best of [`RUNS`] runs each of `values` and `samples` (values with
/// gradients), their runs taken in turn: on a shared machine whose speed
/// drifts, a ratio of two figures timed minutes apart says more about the
/// drift than about the kernels.
fn best_pair(mut values: impl FnMut(), mut samples: impl FnMut()) -> (f64, f64) {
    values();
    samples();
    (0..RUNS).fold((f64::INFINITY, f64::INFINITY), |(v, s), _| {
        (v.min(ns_per_sample(&mut values)), s.min(ns_per_sample(&mut samples)))
    })
}

fn main() {
    let mut rng = SplitMix64::new(1);
    let mut axis = || (0..POINTS).map(|_| rng.range(-100.0, 100.0)).collect::<Vec<f32>>();
    let (x, y, z) = (axis(), axis(), axis());
    let (mut out, mut value) = (vec![0.0f32; POINTS], vec![0.0f32; POINTS]);
    let mut grad: [Vec<f32>; 3] = std::array::from_fn(|_| vec![0.0; POINTS]);
    let cellular = Noise::new(Basis::Cellular(CellularConfig { output: CellularOutput::F1, ..Default::default() }), 1);
    // Eight octaves, lacunarity 2, gain 0.5 as the recipe's FBm8_Perlin,
    // each octave rotated (texcore's default, which FastNoise2 lacks).
    let fbm = Fractal { octaves: 8.0, scale: 8.0, rotate: true, ..Fractal::default() }.prepare();
    let report = |name: &str, (values, samples): (f64, f64)| {
        println!("patina {name} {values:.3}");
        println!("patina {name}+gradient {samples:.3} ({:.2}x)", samples / values);
    };
    for (name, noise) in [("Perlin", Noise::new(Basis::Gradient, 1)), ("Simplex", Noise::new(Basis::Simplex, 1))] {
        let [gx, gy, gz] = &mut grad;
        report(
            name,
            best_pair(
                || noise.values3_batch(&x, &y, &z, black_box(&mut out)),
                || noise.samples3_batch(&x, &y, &z, black_box(&mut value), [gx, gy, gz]),
            ),
        );
    }
    let [gx, gy, gz] = &mut grad;
    report(
        "FBm8_Perlin",
        best_pair(
            || fbm.values3_batch([&x, &y, &z], Footprint::None, black_box(&mut out)),
            || fbm.samples3_batch([&x, &y, &z], Footprint::None, black_box(&mut value), [gx, gy, gz]),
        ),
    );
    let [gx, gy, gz] = &mut grad;
    report(
        "CellularDistance_F1",
        best_pair(
            || cellular.values3_batch(&x, &y, &z, black_box(&mut out)),
            || cellular.samples3_batch(&x, &y, &z, black_box(&mut value), [gx, gy, gz]),
        ),
    );
}
