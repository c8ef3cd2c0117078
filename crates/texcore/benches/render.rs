//! Preview rendering of every shipped preset at 512×512: time to the first
//! pass on screen and to full refinement (targets: 16 ms and 100 ms), and
//! the provisional equalization tables a changed noise renders from first
//! (target: no longer than the first pass); and a light moved over a
//! finished 1024×1024 preview, relit from its kept surfaces, and that
//! image converted to 8-bit sRGB for the screen.
//!
//! cargo bench -p texcore --bench render

use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use texcore::render::{Light, RenderSettings, Scene, render, render_keeping};
use texcore::{Equalizer, PROVISIONAL_SAMPLES};

fn presets(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets");
    // Presets only: the folder also holds their pictures (presets/images).
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("presets/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    let settings = RenderSettings { width: 512, height: 512, ..RenderSettings::default() };
    let mut group = c.benchmark_group("render512");
    group.sample_size(10).warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_secs(2));
    for f in files {
        let name = f.file_stem().expect("file name").to_string_lossy().into_owned();
        let material = texcore::load_preset(&f).expect("shipped preset").material;
        // Derived data (equalization tables) is prepared once per parameter
        // change, outside the timing, as in the previewer.
        let prepared = material.prepare();
        let scene = Scene { geometry: material.preview.unwrap_or_default(), ..Scene::default() };
        group.bench_function(format!("{name}/first pass"), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let mut first = None;
                    render(&prepared, &scene, &settings, None, &mut |r, _| {
                        first.get_or_insert(r.elapsed);
                    })
                    .expect("not cancelled");
                    total += first.unwrap_or_default();
                }
                total
            });
        });
        // A changed noise configuration first renders from provisional
        // tables: their cost comes before the first pass (target: no more
        // than the pass itself).
        let fractals: Vec<_> = material.layers.iter().filter_map(texcore::Layer::fractal).collect();
        if !fractals.is_empty() {
            group.bench_function(format!("{name}/provisional tables"), |b| {
                b.iter(|| {
                    for f in &fractals {
                        std::hint::black_box(Equalizer::build(f, PROVISIONAL_SAMPLES, u64::from(f.seed)));
                    }
                });
            });
        }
        group.bench_function(format!("{name}/full"), |b| {
            b.iter(|| render(&prepared, &scene, &settings, None, &mut |_, _| {}).expect("not cancelled"));
        });
    }
    group.finish();
}

/// Moving the light over a finished 1024×1024 preview: the kept surfaces
/// relit, against rendering the material again.
fn relight(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/granite.toml");
    let material = texcore::load_preset(&path).expect("shipped preset").material.prepare();
    let scene = Scene::default();
    let settings = RenderSettings { width: 1024, height: 1024, ..RenderSettings::default() };
    let (_, shaded) = render_keeping(&material, &scene, &settings, None, &mut |_, _| {}, true).expect("not cancelled");
    let shaded = shaded.expect("pixel level reached");
    let mut group = c.benchmark_group("light1024");
    group.sample_size(10).warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_secs(2));
    let moved = Light { direction: texcore::glam::Vec3::new(0.6, 0.3, 0.75).normalize(), ..scene.light };
    group.bench_function("granite/relight", |b| b.iter(|| shaded.relight(&moved)));
    // What the previewer does with every pass: 8-bit sRGB for the screen.
    let relit = shaded.relight(&moved);
    group.bench_function("granite/to sRGB bytes", |b| b.iter(|| relit.to_srgba8()));
    // What the previewer does when the light moves: relit straight into
    // the screen texture's bytes, reused from one relight to the next.
    let mut screen = vec![[0u8; 4]; 1024 * 1024];
    group.bench_function("granite/relight to sRGB bytes", |b| {
        b.iter(|| shaded.relight_srgba8_into(&moved, &mut screen))
    });
    let relit_scene = Scene { light: moved, ..scene };
    group.bench_function("granite/render again", |b| {
        b.iter(|| render(&material, &relit_scene, &settings, None, &mut |_, _| {}).expect("not cancelled"));
    });
    group.finish();
}

criterion_group!(benches, presets, relight);
criterion_main!(benches);
