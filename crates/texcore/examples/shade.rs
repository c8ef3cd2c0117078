//! Loads a preset and shades a unit sphere with it, point by point, into a
//! PNG: the library's core loop without the renderer (which adds
//! progressive refinement, antialiasing, threads and lighting options).
//!
//! cargo run --release -p texcore --example shade -- [PRESET.toml] [OUT.png] [--size N]
//!
//! Without arguments it shades the shipped marble into `shade.png`.

use std::path::PathBuf;
use std::process::ExitCode;

use texcore::color::linear_to_srgb8;
use texcore::glam::{Vec2, Vec3};
use texcore::{ShadingContext, load_preset};

fn main() -> ExitCode {
    let mut paths = Vec::new();
    let mut size = 256u32;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        if arg == "--size" {
            match args.next().and_then(|s| s.parse().ok()).filter(|&n| (8..=4096).contains(&n)) {
                Some(n) => size = n,
                None => {
                    eprintln!("shade: --size takes a whole number of pixels from 8 to 4096");
                    return ExitCode::from(2);
                }
            }
        } else {
            paths.push(PathBuf::from(arg));
        }
    }
    let preset = paths
        .first()
        .cloned()
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../presets/marble.toml")));
    let out = paths.get(1).cloned().unwrap_or_else(|| PathBuf::from("shade.png"));
    let parsed = match load_preset(&preset) {
        Ok(parsed) => parsed,
        Err(e) => {
            eprintln!("shade: {e}");
            return ExitCode::from(2);
        }
    };
    for note in &parsed.notes {
        eprintln!("note: {note}");
    }
    let material = parsed.material.prepare();
    let light = Vec3::new(-0.4, -0.8, 0.6).normalize();
    let pixel = 2.0 / size as f32;
    let mut image = image::RgbImage::new(size, size);
    for (x, y, rgb) in image.enumerate_pixels_mut() {
        // Looking down −Y at the sphere, Z up, one pixel `pixel` world units wide.
        let screen = Vec2::new((x as f32 + 0.5) * pixel - 1.0, 1.0 - (y as f32 + 0.5) * pixel);
        let r2 = screen.length_squared();
        if r2 >= 1.0 {
            *rgb = image::Rgb([24, 24, 28]);
            continue;
        }
        let p = Vec3::new(screen.x, -(1.0 - r2).sqrt(), screen.y);
        let mut ctx = ShadingContext::at(p, p);
        ctx.footprint = pixel;
        let s = material.shade(&ctx);
        // Lambert light plus a little ambient, then whatever glows.
        let lit = s.color * (0.15 + 0.85 * s.normal.dot(light).max(0.0)) + s.emission;
        *rgb = image::Rgb(lit.to_array().map(linear_to_srgb8));
    }
    if let Err(e) = image.save(&out) {
        eprintln!("shade: cannot write {}: {e}", out.display());
        return ExitCode::from(1);
    }
    println!("{}: {size}×{size} shaded from {}", out.display(), preset.display());
    ExitCode::SUCCESS
}
