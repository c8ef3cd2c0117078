//! texcore's noise kernels timed the way FastNoise2's benchmark recipe
//! (`shared/tools/fastnoise2-bench`) times FastNoise2's: 4096 points
//! uniform in [−100, 100]³, one thread, the best of 20 runs of 50 batches,
//! in ns per sample. Run it right after the recipe's binary, alternating a
//! few times, and compare the two best figures: best-of timing is what the
//! recipe prints, and on a shared machine it is far steadier than a mean.
//!
//! cargo run --release -p texcore --example fastnoise2-workload

use std::hint::black_box;
use std::time::Instant;

use texcore::{Basis, CellularConfig, CellularOutput, Footprint, Fractal, Noise, SplitMix64};

const POINTS: usize = 4096;
const RUNS: usize = 20;
const REPS: usize = 50;

/// The best of [`RUNS`] runs of `REPS` calls of `batch`, in ns per sample.
fn best_ns_per_sample(mut batch: impl FnMut()) -> f64 {
    batch();
    (0..RUNS)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..REPS {
                batch();
            }
            start.elapsed().as_secs_f64() * 1e9 / (REPS * POINTS) as f64
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let mut rng = SplitMix64::new(1);
    let mut axis = || (0..POINTS).map(|_| rng.range(-100.0, 100.0)).collect::<Vec<f32>>();
    let (x, y, z) = (axis(), axis(), axis());
    let mut out = vec![0.0f32; POINTS];
    let mut grad: [Vec<f32>; 3] = std::array::from_fn(|_| vec![0.0; POINTS]);
    let cellular = Noise::new(Basis::Cellular(CellularConfig { output: CellularOutput::F1, ..Default::default() }), 1);
    // Eight octaves, lacunarity 2, gain 0.5 as the recipe's FBm8_Perlin,
    // each octave rotated (texcore's default, which FastNoise2 lacks).
    let fbm = Fractal { octaves: 8.0, scale: 8.0, rotate: true, ..Fractal::default() }.prepare();
    let bases = [("Perlin", Noise::new(Basis::Gradient, 1)), ("Simplex", Noise::new(Basis::Simplex, 1))];
    let report = |name: &str, ns: f64| println!("patina {name} {ns:.3}");
    for (name, noise) in &bases {
        report(name, best_ns_per_sample(|| noise.values3_batch(&x, &y, &z, black_box(&mut out))));
        let [gx, gy, gz] = &mut grad;
        report(
            &format!("{name}+gradient"),
            best_ns_per_sample(|| noise.samples3_batch(&x, &y, &z, black_box(&mut out), [gx, gy, gz])),
        );
    }
    report("FBm8_Perlin", best_ns_per_sample(|| fbm.values3_batch([&x, &y, &z], Footprint::None, black_box(&mut out))));
    let [gx, gy, gz] = &mut grad;
    report(
        "FBm8_Perlin+gradient",
        best_ns_per_sample(|| fbm.samples3_batch([&x, &y, &z], Footprint::None, black_box(&mut out), [gx, gy, gz])),
    );
    report("CellularDistance_F1", best_ns_per_sample(|| cellular.values3_batch(&x, &y, &z, black_box(&mut out))));
    let [gx, gy, gz] = &mut grad;
    report(
        "CellularDistance_F1+gradient",
        best_ns_per_sample(|| cellular.samples3_batch(&x, &y, &z, black_box(&mut out), [gx, gy, gz])),
    );
}
