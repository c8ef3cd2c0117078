//! Times the relight alone: renders a preset once at pixel level keeping
//! its shaded surfaces, then relights them into sRGB bytes under a key
//! light that circles, and prints the best and mean of the relights.
//!
//! cargo run --release -p texcore --example relight -- presets/led-countdown.toml [--size 1024] [--times 60]

use std::process::ExitCode;

use texcore::glam::Vec3;
use texcore::render::{Light, RenderSettings, Scene, render_keeping};

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let (mut preset, mut size, mut times) = (None, 1024usize, 60usize);
    const USAGE: &str = "usage: relight PRESET.toml [--size N] [--times N] (N a whole number from 1)";
    while let Some(a) = args.next() {
        let mut count = || args.next().and_then(|s| s.parse::<usize>().ok()).filter(|&n| n >= 1);
        match a.as_str() {
            "--size" | "--times" => match count() {
                Some(n) if a == "--size" => size = n,
                Some(n) => times = n,
                None => {
                    eprintln!("{a}: {USAGE}");
                    return ExitCode::from(2);
                }
            },
            // One preset, and no option this example does not know.
            _ if preset.is_none() && !a.starts_with("--") => preset = Some(a),
            _ => {
                eprintln!("{a}: {USAGE}");
                return ExitCode::from(2);
            }
        }
    }
    let Some(preset) = preset else {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    };
    let parsed = match texcore::load_preset(std::path::Path::new(&preset)) {
        Ok(parsed) => parsed,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let scene = Scene { geometry: parsed.material.preview.unwrap_or_default(), ..Scene::default() };
    let settings = RenderSettings { width: size, height: size, antialias_passes: 0, ..RenderSettings::default() };
    let material = parsed.material.prepare();
    let kept = render_keeping(&material, &scene, &settings, None, &mut |_, _| {}, true).map(|(_, kept)| kept);
    let Ok(Some(shaded)) = kept else {
        eprintln!("{preset}: the render kept no surfaces to relight");
        return ExitCode::from(1);
    };
    let mut screen = vec![[0u8; 4]; shaded.width * shaded.height];
    let (mut best, mut total) = (f64::INFINITY, 0.0);
    for i in 0..times {
        let angle = i as f32 * 0.1;
        let direction = Vec3::new(angle.cos(), angle.sin(), 0.6).normalize();
        let light = Light { direction, ..scene.light };
        let start = std::time::Instant::now();
        shaded.relight_srgba8_into(&light, &mut screen);
        let ms = start.elapsed().as_secs_f64() * 1e3;
        (best, total) = (best.min(ms), total + ms);
    }
    println!(
        "{preset} at {size}²: {} pixels covered; relight best {best:.2} ms, mean {:.2} ms of {times}",
        shaded.covered(),
        total / times as f64
    );
    ExitCode::SUCCESS
}
