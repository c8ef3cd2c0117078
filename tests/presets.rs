//! Every shipped preset loads, covers the texture library, and renders a
//! non-constant, deterministic image.

use std::collections::BTreeSet;

use patina_tests::workspace_root;
use texcore::render::{RenderSettings, Scene, render, render_once};
use texcore::{load_preset, registry};

fn presets() -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(workspace_root().join("presets"))
        .expect("presets/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn at_least_24_presets_cover_every_texture() {
    let files = presets();
    assert!(files.len() >= 24, "{} presets", files.len());
    let mut used = BTreeSet::new();
    for f in &files {
        let parsed = load_preset(f).unwrap_or_else(|e| panic!("{e}"));
        assert!(parsed.notes.is_empty(), "{}: {:?}", f.display(), parsed.notes);
        assert!(!parsed.material.name.is_empty() && !parsed.material.description.is_empty());
        for layer in &parsed.material.layers {
            used.insert(layer.texture.clone());
        }
    }
    for t in registry() {
        assert!(used.contains(t.id()), "no preset uses {}", t.id());
    }
}

#[test]
fn every_preset_renders_a_non_constant_deterministic_image() {
    for f in presets() {
        let material = load_preset(&f).unwrap().material;
        let prepared = material.prepare();
        let scene = Scene { geometry: material.preview.unwrap_or_default(), time: 1.5, ..Scene::default() };
        let a = render_once(&prepared, &scene, 64, 64);
        assert!(!a.is_constant(), "{} renders a constant image", f.display());
        assert!(a.luminance_spread() > 0.01, "{}: spread {}", f.display(), a.luminance_spread());
        // A fresh preparation and the progressive path give the same pixels.
        let settings = RenderSettings { width: 64, height: 64, ..RenderSettings::default() };
        let b = render(&material.prepare(), &scene, &settings, None, &mut |_, _| {}).unwrap();
        assert_eq!(a, b, "{} is not deterministic", f.display());
    }
}
