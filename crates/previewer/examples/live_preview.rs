//! How the live preview feels, measured through the render worker exactly
//! as the previewer drives it (a request per change, passes drained as
//! they arrive, sRGB images ready to upload): for each preset and size, the
//! time from a parameter change to the first pass and to full refinement,
//! the time to relight after the light moves (to the relit image, before
//! its antialiasing), and playback frames per second.
//!
//! ```sh
//! cargo run --release -p previewer --example live_preview [PRESET-NAME | PRESET.toml ...]
//! ```

mod support;

use std::time::{Duration, Instant};

use previewer::{Mode, RenderWorker};
use support::{Passes, median, nudged, passes};
use texcore::glam::Vec3;
use texcore::render::{Geometry, Light, Scene};

fn main() -> std::process::ExitCode {
    let names: Vec<String> = std::env::args().skip(1).collect();
    let names = if names.is_empty() {
        ["marble", "granite", "gas-giant", "brick-wall", "led-countdown"].map(String::from).to_vec()
    } else {
        names
    };
    // A shipped preset's name, or a preset file's path; every one read
    // before the first is timed, so a bad name costs no wait.
    let mut presets = Vec::new();
    for name in &names {
        let path = if name.ends_with(".toml") {
            std::path::PathBuf::from(name)
        } else {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../presets/{name}.toml"))
        };
        match texcore::load_preset(&path) {
            Ok(parsed) => presets.push((
                path.file_stem().map_or_else(|| name.clone(), |s| s.to_string_lossy().into_owned()),
                parsed.material,
            )),
            Err(e) => {
                eprintln!("{e}\nusage: live_preview [PRESET-NAME | PRESET.toml ...]");
                return std::process::ExitCode::from(2);
            }
        }
    }
    let worker = RenderWorker::spawn(None);
    println!("| preset | size | first pass (ms) | full refinement (ms) | relight (ms) | playback (fps, step) |");
    println!("|---|---|---|---|---|---|");
    for (name, material) in &presets {
        let scene = Scene { geometry: material.preview.unwrap_or(Geometry::Sphere), ..Scene::default() };
        for size in [512, 1024] {
            // Warm up: tables measured, the cost per sample known.
            for factor in [1.0, 1.01] {
                let g = worker.request(&nudged(material, factor), scene, size, Mode::Still);
                passes(&worker, g, Instant::now());
            }
            let (mut firsts, mut fulls, mut relights) = (Vec::new(), Vec::new(), Vec::new());
            for round in 0..5 {
                let m = nudged(material, if round % 2 == 0 { 1.02 } else { 1.0 });
                let start = Instant::now();
                let g = worker.request(&m, scene, size, Mode::Still);
                let Passes { first, last: full, .. } = passes(&worker, g, start);
                firsts.push(first.as_secs_f64() * 1e3);
                fulls.push(full.as_secs_f64() * 1e3);
                // The light moves: the finished surfaces are relit.
                let moved = Light { direction: Vec3::new(0.3 * round as f32, -0.8, 0.5).normalize(), ..scene.light };
                let start = Instant::now();
                let g = worker.request(&m, Scene { light: moved, ..scene }, size, Mode::Still);
                // The relit image is the first pass; antialiasing follows.
                let Passes { first: relit, first_report, .. } = passes(&worker, g, start);
                assert_eq!(first_report.new_samples, 0, "relit, not rendered again");
                relights.push(relit.as_secs_f64() * 1e3);
            }
            // Playback: one request per frame at the clock's time, as the
            // previewer does while playing.
            let (start, mut frames, mut step) = (Instant::now(), 0u32, 0);
            while start.elapsed() < Duration::from_secs(2) {
                let time = start.elapsed().as_secs_f32();
                let g = worker.request(material, Scene { time, ..scene }, size, Mode::Playing);
                step = passes(&worker, g, Instant::now()).first_report.step;
                frames += 1;
            }
            let fps = f64::from(frames) / start.elapsed().as_secs_f64();
            println!(
                "| {name} | {size}² | {:.0} | {:.0} | {:.1} | {fps:.0}, step {step} |",
                median(firsts),
                median(fulls),
                median(relights)
            );
        }
    }
    std::process::ExitCode::SUCCESS
}
