//! The cost of a sample the render worker measures for every shipped
//! preset at 512² (its preferred shape, still, antialiased), as a TOML
//! table: the figures the previewer's first-pass test holds to the
//! first pass's budget. Each figure is the median of five changes after
//! two to warm up, as the worker measured them.
//!
//! ```sh
//! cargo run --release -p previewer --example first_pass_costs > crates/previewer/tests/first-pass-costs.toml
//! ```

mod support;

use std::time::Instant;

use previewer::{FIRST_PASS_BUDGET, Mode, RenderWorker, first_step_for};
use support::{median, nudged, passes};
use texcore::render::{Geometry, Scene};

/// The preview's side the figures are measured at.
const SIZE: usize = 512;

fn main() -> std::process::ExitCode {
    let dir = previewer::shipped_presets_dir();
    let mut paths: Vec<_> = match std::fs::read_dir(&dir) {
        Ok(entries) => {
            entries.flatten().map(|e| e.path()).filter(|p| p.extension().is_some_and(|e| e == "toml")).collect()
        }
        Err(e) => {
            eprintln!("{}: {e}", dir.display());
            return std::process::ExitCode::from(2);
        }
    };
    paths.sort();
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .find_map(|l| l.strip_prefix("model name").map(|m| m.trim_start_matches([' ', '\t', ':']).to_owned()))
        })
        .unwrap_or_else(|| "an unknown processor".into());
    let threads = std::thread::available_parallelism().map_or(1, usize::from);
    println!("# The cost of a sample (ns) the render worker measured for each shipped preset");
    println!("# at {SIZE}², on {cpu} ({threads} threads), and the first step it sets:");
    println!(
        "#   cargo run --release -p previewer --example first_pass_costs > crates/previewer/tests/first-pass-costs.toml"
    );
    println!("[ns_per_sample]");
    let worker = RenderWorker::spawn(None);
    for path in &paths {
        let material = match texcore::load_preset(path) {
            Ok(parsed) => parsed.material,
            Err(e) => {
                eprintln!("{e}");
                return std::process::ExitCode::from(1);
            }
        };
        let scene = Scene { geometry: material.preview.unwrap_or(Geometry::Sphere), ..Scene::default() };
        let mut costs = Vec::new();
        for round in 0..7 {
            let m = nudged(&material, if round % 2 == 0 { 1.02 } else { 1.0 });
            let g = worker.request(&m, scene, SIZE, Mode::Still);
            let measured = passes(&worker, g, Instant::now()).ns_per_sample;
            // The first two warm up: tables measured, caches filled.
            if round >= 2
                && let Some(ns) = measured
            {
                costs.push(ns);
            }
        }
        let name = path.file_stem().map(|s| s.to_string_lossy()).unwrap_or_default();
        if costs.is_empty() {
            eprintln!("{name}: the worker measured no cost");
            return std::process::ExitCode::from(1);
        }
        let ns = median(costs);
        let step = first_step_for(Some(ns), SIZE, SIZE, FIRST_PASS_BUDGET);
        println!("{:<24} = {ns:>6.1} # step {step}", format!("\"{name}\""));
    }
    std::process::ExitCode::SUCCESS
}
