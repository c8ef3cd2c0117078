//! Renders every shipped preset on its preferred preview shape into one
//! labeled grid, fully refined and antialiased as the previewer shows it.
//!
//! cargo run --release -p texcore --example contact-sheet -- docs/contact-sheet.png [--cell 144] [--columns 6] [--only NAME]...
//!
//! `--only` (repeatable) keeps the presets whose file name contains NAME,
//! for a close look at a few at a larger `--cell`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use texcore::render::{RenderSettings, Scene, render};

/// Pixels per glyph row: a 5 × 7 bitmap font, one column of spacing.
const GLYPH_W: usize = 6;
const LABEL_H: usize = 14;

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let (mut out, mut cell, mut columns, mut only) = (None, 144usize, 6usize, Vec::new());
    while let Some(a) = args.next() {
        match a.as_str() {
            "--cell" => cell = args.next().and_then(|s| s.parse().ok()).filter(|&c| c >= 32).unwrap_or(144),
            "--columns" => columns = args.next().and_then(|s| s.parse().ok()).filter(|&c| c >= 1).unwrap_or(6),
            "--only" => only.extend(args.next()),
            _ => out = Some(PathBuf::from(a)),
        }
    }
    let Some(out) = out else {
        eprintln!("usage: contact-sheet OUT.png [--cell PIXELS] [--columns N] [--only NAME]...");
        return ExitCode::from(2);
    };
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets");
    let mut presets: Vec<PathBuf> = match std::fs::read_dir(&dir) {
        Ok(entries) => entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect(),
        Err(e) => {
            eprintln!("{}: {e}", dir.display());
            return ExitCode::from(2);
        }
    };
    presets.sort();
    let named =
        |p: &PathBuf| p.file_stem().is_some_and(|s| only.iter().any(|o| s.to_string_lossy().contains(o.as_str())));
    if !only.is_empty() {
        presets.retain(named);
        columns = columns.min(presets.len().max(1));
    }
    let rows = presets.len().div_ceil(columns);
    let (width, height) = (columns * cell, rows * (cell + LABEL_H));
    let mut sheet = image::RgbImage::from_pixel(width as u32, height as u32, image::Rgb([24, 24, 24]));
    for (k, path) in presets.iter().enumerate() {
        let parsed = match texcore::load_preset(path) {
            Ok(p) => p,
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::from(2);
            }
        };
        let scene = Scene { geometry: parsed.material.preview.unwrap_or_default(), ..Scene::default() };
        let settings = RenderSettings { width: cell, height: cell, ..RenderSettings::default() };
        let image = render(&parsed.material.prepare(), &scene, &settings, None, &mut |_, _| {})
            .expect("nothing cancels this render");
        let (x0, y0) = ((k % columns) * cell, (k / columns) * (cell + LABEL_H));
        for (i, px) in image.to_srgba8().chunks_exact(4).enumerate() {
            sheet.put_pixel((x0 + i % cell) as u32, (y0 + i / cell) as u32, image::Rgb([px[0], px[1], px[2]]));
        }
        let name = path.file_stem().map_or_else(String::new, |s| s.to_string_lossy().replace('-', " "));
        let fits = cell / GLYPH_W;
        let label: String = name.to_uppercase().chars().take(fits).collect();
        let left = x0 + (cell - label.len() * GLYPH_W) / 2;
        draw_text(&mut sheet, &label, left, y0 + cell + 4);
    }
    if let Err(e) = sheet.save(&out) {
        eprintln!("{}: {e}", out.display());
        return ExitCode::from(2);
    }
    println!("{}: {} presets, {width}x{height}", out.display(), presets.len());
    ExitCode::SUCCESS
}

/// Draws `text` (A–Z, 0–9, space and hyphen) in light gray with its top
/// left corner at (x, y).
fn draw_text(sheet: &mut image::RgbImage, text: &str, x: usize, y: usize) {
    for (i, c) in text.chars().enumerate() {
        for (row, bits) in glyph(c).iter().enumerate() {
            for col in 0..5 {
                if bits & (0x10 >> col) != 0 {
                    let (px, py) = ((x + i * GLYPH_W + col) as u32, (y + row) as u32);
                    if px < sheet.width() && py < sheet.height() {
                        sheet.put_pixel(px, py, image::Rgb([210, 210, 210]));
                    }
                }
            }
        }
    }
}

/// The 5 × 7 bitmap of `c`, a row per byte, bit 4 the leftmost column.
fn glyph(c: char) -> [u8; 7] {
    match c {
        'A' => [0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11],
        'B' => [0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E],
        'C' => [0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E],
        'D' => [0x1E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1E],
        'E' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F],
        'F' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10],
        'G' => [0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F],
        'H' => [0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11],
        'I' => [0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E],
        'J' => [0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C],
        'K' => [0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11],
        'L' => [0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F],
        'M' => [0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11],
        'N' => [0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11],
        'O' => [0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E],
        'P' => [0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10],
        'Q' => [0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D],
        'R' => [0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11],
        'S' => [0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E],
        'T' => [0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04],
        'U' => [0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E],
        'V' => [0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04],
        'W' => [0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A],
        'X' => [0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11],
        'Y' => [0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04],
        'Z' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F],
        '0' => [0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E],
        '1' => [0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E],
        '2' => [0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F],
        '3' => [0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E],
        '4' => [0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02],
        '5' => [0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E],
        '6' => [0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E],
        '7' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E],
        '9' => [0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C],
        '-' => [0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00],
        _ => [0; 7],
    }
}
