//! The bake benchmark's workload timed as the fastest of 12 runs, for
//! machines shared with other work, where criterion's mean includes every
//! interruption: a 2048×1024 color map of the sky at 8 octaves, 4 samples
//! per texel, in the 64-row bands the bake command streams.
//!
//! cargo run --release -p bake --example throughput
//! RAYON_NUM_THREADS=1 cargo run --release -p bake --example throughput

use std::path::Path;
use std::time::Instant;

use bake::bake::{BakeSpec, Channel, Filter, Green, Mapping, NormalSpace};

fn main() {
    let preset = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/sky-20-percent-clouds.toml");
    let mut material = texcore::load_preset(&preset).expect("shipped preset").material;
    bake::cli::apply_set(&mut material, "noise_color.octaves=8").expect("valid override");
    let material = material.prepare();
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
    let mut fastest = f64::INFINITY;
    for _ in 0..12 {
        let start = Instant::now();
        for first in (0..spec.height).step_by(bake::BAND) {
            let rows = first..(first + bake::BAND).min(spec.height);
            std::hint::black_box(bake::finished_rows(&material, &spec, rows, 0));
        }
        fastest = fastest.min(start.elapsed().as_secs_f64());
    }
    let samples = (spec.width * spec.height * spec.samples * spec.samples) as f64;
    println!(
        "fastest of 12: {:.1} ms, {:.1} million samples per second ({} threads)",
        fastest * 1e3,
        samples / fastest / 1e6,
        rayon::current_num_threads()
    );
}
