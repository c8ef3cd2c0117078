//! Filtering keeps the look: a small bake or a thumbnail of every shipped
//! preset has the average color of a large one. A texel or pixel that
//! cannot resolve a texture's detail shows that detail's average (see
//! `texcore::FilteredEqualizer` and `texcore::Prefiltered`), as a
//! photograph of a distant surface does.

use std::path::Path;

use bake::BakeSpec;
use texcore::color::linear_to_oklab;
use texcore::glam::Vec3;
use texcore::render::{Scene, render_thumbnails};

fn presets() -> Vec<(String, texcore::Material)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets");
    let mut all: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| (p.file_stem().unwrap().to_string_lossy().into_owned(), texcore::load_preset(&p).unwrap().material))
        .collect();
    all.sort_by(|a, b| a.0.cmp(&b.0));
    all
}

/// The mean linear color of a sphere bake of `width` × `width / 2`, each
/// texel weighted by the area it covers (cos latitude), so the mean is the
/// surface's.
fn baked_mean(material: &texcore::PreparedMaterial, width: usize) -> Vec3 {
    let height = width / 2;
    let spec = BakeSpec { width, height, ..BakeSpec::default() };
    let texels = bake::finished_rows(material, &spec, 0..height, 0);
    let (mut sum, mut weights) = (Vec3::ZERO, 0.0f32);
    for (y, row) in texels.chunks(width).enumerate() {
        let latitude = std::f32::consts::PI * (0.5 - (y as f32 + 0.5) / height as f32);
        let w = latitude.cos();
        for (c, _) in row {
            sum += Vec3::new(c[0], c[1], c[2]) * w;
            weights += w;
        }
    }
    sum / weights
}

fn delta_e(a: Vec3, b: Vec3) -> f32 {
    linear_to_oklab(a.max(Vec3::ZERO)).distance(linear_to_oklab(b.max(Vec3::ZERO)))
}

#[test]
fn small_bakes_have_the_average_color_of_large_ones() {
    let mut report = Vec::new();
    for (name, material) in presets() {
        let prepared = material.prepare();
        let (small, large) = (baked_mean(&prepared, 64), baked_mean(&prepared, 2048));
        report.push((delta_e(small, large), name));
    }
    report.sort_by(|a, b| b.0.total_cmp(&a.0));
    eprintln!("ΔE(Oklab) of 64×32 against 2048×1024, worst first: {report:?}");
    assert!(report[0].0 <= 0.02, "{} differs by ΔE {:.4}", report[0].1, report[0].0);
}

#[test]
fn thumbnails_have_the_average_color_of_large_renders() {
    let mut report = Vec::new();
    for (name, material) in presets() {
        let prepared = material.prepare();
        let scene = Scene { geometry: material.preview.unwrap_or_default(), ..Scene::default() };
        let mean = |size: usize| {
            let image = render_thumbnails(&[(&prepared, scene)], size, size).remove(0);
            image.pixels.iter().copied().sum::<Vec3>() / image.pixels.len() as f32
        };
        report.push((delta_e(mean(64), mean(768)), name));
    }
    report.sort_by(|a, b| b.0.total_cmp(&a.0));
    eprintln!("ΔE(Oklab) of 64² thumbnails against 768² renders, worst first: {report:?}");
    assert!(report[0].0 <= 0.02, "{} differs by ΔE {:.4}", report[0].1, report[0].0);
}
