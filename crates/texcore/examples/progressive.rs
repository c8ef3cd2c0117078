//! Renders a preset progressively and prints each pass: step, new samples,
//! time since the start.
//!
//! cargo run --release -p texcore --example progressive -- presets/marble.toml [--size 512] [--antialias 2] [--png out.png]
//!
//! `--antialias N` adds the N antialiasing passes the previewer ends with.

use std::path::PathBuf;
use std::process::ExitCode;

use texcore::render::{RenderSettings, Scene, render};

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let (mut preset, mut size, mut antialias, mut png) = (None, 512usize, 0usize, None);
    const USAGE: &str = "usage: progressive PRESET.toml [--size N] [--antialias N] [--png OUT.png] \
                         (size a whole number from 1, antialiasing passes from 0)";
    while let Some(a) = args.next() {
        let mut number = |least: usize| args.next().and_then(|s| s.parse::<usize>().ok()).filter(|&n| n >= least);
        let understood = match a.as_str() {
            "--size" => number(1).map(|n| size = n),
            "--antialias" => number(0).map(|n| antialias = n),
            "--png" => args.next().map(|p| png = Some(PathBuf::from(p))),
            // One preset, and no option this example does not know.
            _ if preset.is_none() && !a.starts_with("--") => {
                preset = Some(PathBuf::from(&a));
                Some(())
            }
            _ => None,
        };
        if understood.is_none() {
            eprintln!("{a}: {USAGE}");
            return ExitCode::from(2);
        }
    }
    let Some(preset) = preset else {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    };
    let parsed = match texcore::load_preset(&preset) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let scene = Scene { geometry: parsed.material.preview.unwrap_or_default(), ..Scene::default() };
    let settings =
        RenderSettings { width: size, height: size, antialias_passes: antialias, ..RenderSettings::default() };
    // What the previewer does after a change to the noise: a first pass from
    // provisional tables while the real ones are measured.
    // The previewer's worker threads are running already: start the pool
    // first so its start-up is not counted.
    rayon::broadcast(|_| ());
    let start = std::time::Instant::now();
    if let Some(quick) = parsed.material.prepare_provisional() {
        let tables = start.elapsed();
        let coarse = RenderSettings { max_passes: Some(1), ..settings };
        render(&quick, &scene, &coarse, None, &mut |_, _| {}).expect("nothing cancels this render");
        println!(
            "first pass from provisional tables after {:.1} ms ({:.1} ms of them building the tables)",
            start.elapsed().as_secs_f64() * 1e3,
            tables.as_secs_f64() * 1e3
        );
    }
    let prepare_start = std::time::Instant::now();
    let material = parsed.material.prepare();
    println!("{}: prepared in {:.1} ms", parsed.material.name, prepare_start.elapsed().as_secs_f64() * 1e3);
    println!("{:>4} {:>5} {:>10} {:>10}", "pass", "step", "samples", "ms");
    let image = render(&material, &scene, &settings, None, &mut |r, _| {
        println!("{:>4} {:>5} {:>10} {:>10.2}", r.pass, r.step, r.new_samples, r.elapsed.as_secs_f64() * 1e3);
    })
    .expect("nothing cancels this render");
    if let Some(path) = png {
        let bytes = image.to_srgba8();
        let buffer = image::RgbaImage::from_raw(size as u32, size as u32, bytes).expect("sizes match");
        if let Err(e) = buffer.save(&path) {
            eprintln!("{}: {e}", path.display());
            return ExitCode::from(2);
        }
    }
    ExitCode::SUCCESS
}
