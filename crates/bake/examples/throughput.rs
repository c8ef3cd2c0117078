//! The bake benchmark's workload (`benches/support/workload.rs`) timed as the
//! fastest of 12 runs, for machines shared with other work, where
//! criterion's mean counts every interruption.
//!
//! cargo run --release -p bake --example throughput
//! RAYON_NUM_THREADS=1 cargo run --release -p bake --example throughput

#[path = "../benches/support/workload.rs"]
mod workload;

use std::time::Instant;

fn main() {
    let (spec, material) = workload::workload();
    let mut fastest = f64::INFINITY;
    for _ in 0..12 {
        let start = Instant::now();
        workload::bake_in_bands(&spec, &material);
        fastest = fastest.min(start.elapsed().as_secs_f64());
    }
    println!(
        "fastest of 12: {:.1} ms, {:.1} million samples per second ({} threads)",
        fastest * 1e3,
        workload::samples(&spec) as f64 / fastest / 1e6,
        rayon::current_num_threads()
    );
}
