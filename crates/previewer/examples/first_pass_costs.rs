//! The cost of a sample the render worker measures for every shipped
//! preset at 512² (its preferred shape, still, antialiased), as a TOML
//! table: the figures the previewer's first-pass test holds to the
//! first pass's budget. Each figure is the median of five changes after
//! two to warm up, as the worker measured them. Prints the table and,
//! once every preset is measured, writes it over
//! `crates/previewer/tests/first-pass-costs.toml` (atomically: a failed
//! run leaves the old figures).
//!
//! ```sh
//! cargo run --release -p previewer --example first_pass_costs
//! ```

mod support;

use std::time::Instant;

use previewer::{FIRST_PASS_BUDGET, Mode, RenderWorker, first_step_for};
use support::{median, nudged, passes};
use texcore::render::{Geometry, Scene};

/// The preview's side the figures are measured at.
const SIZE: usize = 512;

fn main() -> std::process::ExitCode {
    // The shipped presets as the library finds them, by file name.
    let scan = previewer::library::scan(&[(previewer::shipped_presets_dir(), false)]);
    if let Some(problem) = scan.problems.first() {
        eprintln!("{problem}");
        return std::process::ExitCode::from(2);
    }
    let mut entries = scan.entries;
    entries.sort_by(|a, b| a.path.cmp(&b.path));
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .find_map(|l| l.strip_prefix("model name").map(|m| m.trim_start_matches([' ', '\t', ':']).to_owned()))
        })
        .unwrap_or_else(|| "an unknown processor".into());
    let threads = std::thread::available_parallelism().map_or(1, usize::from);
    let mut table = format!(
        "# The cost of a sample (ns) the render worker measured for each shipped preset\n\
         # at {SIZE}², on {cpu} ({threads} threads), and the first step it sets:\n\
         #   cargo run --release -p previewer --example first_pass_costs\n\
         [ns_per_sample]\n"
    );
    print!("{table}");
    let worker = RenderWorker::spawn(None);
    for entry in &entries {
        let Some(material) = &entry.material else {
            eprintln!("{}: {}", entry.path.display(), entry.error.as_deref().unwrap_or("does not load"));
            return std::process::ExitCode::from(1);
        };
        let scene = Scene { geometry: material.preview.unwrap_or(Geometry::Sphere), ..Scene::default() };
        let mut costs = Vec::new();
        for round in 0..7 {
            let m = nudged(material, if round % 2 == 0 { 1.02 } else { 1.0 });
            let g = worker.request(&m, scene, SIZE, Mode::Still);
            let measured = passes(&worker, g, Instant::now()).ns_per_sample;
            // The first two warm up: tables measured, caches filled.
            if round >= 2
                && let Some(ns) = measured
            {
                costs.push(ns);
            }
        }
        let name = entry.path.file_stem().map(|s| s.to_string_lossy()).unwrap_or_default();
        if costs.is_empty() {
            eprintln!("{name}: the worker measured no cost");
            return std::process::ExitCode::from(1);
        }
        let ns = median(costs);
        let step = first_step_for(Some(ns), SIZE, SIZE, FIRST_PASS_BUDGET);
        let line = format!("{:<24} = {ns:>6.1} # step {step}\n", format!("\"{name}\""));
        print!("{line}");
        table.push_str(&line);
    }
    let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/first-pass-costs.toml");
    if let Err(e) = texcore::file::write_atomically(&out, table.as_bytes()) {
        eprintln!("{e}");
        return std::process::ExitCode::from(1);
    }
    eprintln!("wrote {}", out.display());
    std::process::ExitCode::SUCCESS
}
