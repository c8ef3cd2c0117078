//! Tests that walk every texture's parameter table.

use glam::Vec3;

use super::registry;
use crate::hash::SplitMix64;
use crate::param::{Gate, ParamKind, ParamSet, ParamSpec};
use crate::preset::value_from_toml;
use crate::shading::{ShadingContext, Surface};

/// The defaults of `specs` with `settings` over them, written as a preset
/// writes them: `"bands = 6, band_warp = 0"`.
pub(super) fn params_with(specs: &[ParamSpec], settings: &str) -> ParamSet {
    let table: toml::Table = format!("s = {{ {settings} }}").parse().unwrap_or_else(|e| panic!("{settings}: {e}"));
    let mut params = ParamSet::defaults(specs);
    for (id, value) in table["s"].as_table().unwrap() {
        let spec = specs.iter().find(|s| s.id == id).unwrap_or_else(|| panic!("no parameter {id}"));
        params.set(spec.id, value_from_toml(spec, value).unwrap());
    }
    params
}

fn random_context(rng: &mut SplitMix64) -> ShadingContext {
    let n = loop {
        let v = Vec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        if v.length_squared() > 0.01 {
            break v.normalize();
        }
    };
    let p = n * rng.range(0.5, 1.5) + Vec3::new(rng.range(-0.2, 0.2), rng.range(-0.2, 0.2), rng.range(-0.2, 0.2));
    let mut ctx = ShadingContext::at(p, n);
    ctx.ray_origin = p + Vec3::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0), 4.0);
    ctx.ray_dir = (p - ctx.ray_origin).normalize();
    ctx.time = rng.range(0.0, 20.0);
    ctx.footprint = if rng.next_u64().is_multiple_of(2) { 0.0 } else { rng.range(0.0, 0.05) };
    ctx.curvature = (rng.next_u64().is_multiple_of(2)).then(|| rng.range(-20.0, 20.0));
    ctx
}

#[test]
fn ids_are_unique_and_specs_are_sane() {
    let mut ids: Vec<&str> = registry().iter().map(|t| t.id()).collect();
    assert_eq!(ids.len(), 19, "the chapter's texture library has 18 textures, and the image map");
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), 19, "texture ids are unique");
    for t in registry() {
        let mut names: Vec<&str> = t.params().iter().map(|p| p.id).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), t.params().len(), "{}: parameter ids are unique", t.id());
        for spec in t.params() {
            assert!(!spec.label.is_empty() && !spec.doc.is_empty(), "{}.{} needs a label and a doc", t.id(), spec.id);
            assert_eq!(spec.check(&spec.default).map(|_| ()), Ok(()), "{}.{} default", t.id(), spec.id);
            match &spec.only_when {
                Some(Gate::Choice { choice, options: names }) => {
                    let gate = t.params().iter().find(|s| s.id == *choice);
                    let Some(ParamKind::Choice(options)) = gate.map(|g| &g.kind) else {
                        panic!("{}.{} is gated by a parameter that is not a choice", t.id(), spec.id)
                    };
                    assert!(
                        names.iter().all(|n| options.contains(n)),
                        "{}.{}: {names:?} among {options:?}",
                        t.id(),
                        spec.id
                    );
                }
                Some(Gate::Number { number, .. }) => {
                    let gate = t.params().iter().find(|s| s.id == *number);
                    assert!(
                        matches!(gate.map(|g| &g.kind), Some(ParamKind::Float | ParamKind::Int)),
                        "{}.{} is gated by a parameter that is not a number",
                        t.id(),
                        spec.id
                    );
                }
                None => {}
            }
            if matches!(spec.kind, ParamKind::Float | ParamKind::Int) {
                let (lo, hi) = spec.range.expect("numbers have a suggested range");
                assert!(lo < hi, "{}.{} range", t.id(), spec.id);
                assert!(
                    spec.check(&spec.default).unwrap().is_none(),
                    "{}.{} default is inside its range",
                    t.id(),
                    spec.id
                );
            }
        }
    }
}

#[test]
fn every_texture_gives_finite_attributes_and_unit_normals() {
    let mut rng = SplitMix64::new(42);
    for t in registry() {
        // Each round of random parameters of a noise texture measures its
        // equalization tables (a dozen at random footprints): 8 rounds.
        for round in 0..8 {
            let params =
                if round == 0 { ParamSet::defaults(t.params()) } else { ParamSet::random(t.params(), &mut rng, 0.0) };
            let shader = t.prepare(&params);
            for _ in 0..90 {
                let ctx = random_context(&mut rng);
                let mut s = Surface::base(&ctx);
                shader.shade(&ctx, &mut s);
                let what = format!("{} round {round} at {:?}", t.id(), ctx.p);
                assert!(s.color.is_finite() && s.emission.is_finite(), "{what}: {s:?}");
                assert!(s.opacity.is_finite() && s.height.is_finite() && s.roughness.is_finite(), "{what}: {s:?}");
                assert!((s.normal.length() - 1.0).abs() < 1e-4, "{what}: normal {}", s.normal);
                assert!(s.color.min_element() >= 0.0, "{what}: negative color {}", s.color);
            }
        }
    }
}

#[test]
fn batch_shading_equals_per_point_shading() {
    let mut rng = SplitMix64::new(7);
    for t in registry() {
        for round in 0..4 {
            let params =
                if round == 0 { ParamSet::defaults(t.params()) } else { ParamSet::random(t.params(), &mut rng, 0.0) };
            let shader = t.prepare(&params);
            let ctxs: Vec<ShadingContext> = (0..70).map(|_| random_context(&mut rng)).collect();
            let incoming: Vec<Surface> = ctxs
                .iter()
                .map(|c| Surface {
                    color: Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()),
                    ..Surface::base(c)
                })
                .collect();
            let mut batch = incoming.clone();
            shader.shade_batch(&ctxs, &mut batch);
            for ((ctx, mut one), b) in ctxs.iter().zip(incoming).zip(&batch) {
                shader.shade(ctx, &mut one);
                assert_eq!(one, *b, "{} round {round}", t.id());
            }
        }
    }
}

#[test]
fn batches_at_one_curvature_equal_per_point_shading() {
    // Textures that batch by curvature level (dragon scales) take their
    // fast path only where a batch shares one; the random contexts above
    // rarely do.
    let mut rng = SplitMix64::new(8);
    for id in ["dragon_scales", "cellular_stones"] {
        let t = registry().iter().find(|t| t.id() == id).expect("registered");
        for curvature in [None, Some(1.0), Some(3.3), Some(-7.5)] {
            let params = ParamSet::defaults(t.params());
            let shader = t.prepare(&params);
            let ctxs: Vec<ShadingContext> =
                (0..70).map(|_| ShadingContext { curvature, ..random_context(&mut rng) }).collect();
            let incoming: Vec<Surface> = ctxs.iter().map(Surface::base).collect();
            let mut batch = incoming.clone();
            shader.shade_batch(&ctxs, &mut batch);
            for ((ctx, mut one), b) in ctxs.iter().zip(incoming).zip(&batch) {
                shader.shade(ctx, &mut one);
                assert_eq!(one, *b, "{id} at curvature {curvature:?}");
            }
        }
    }
}

#[test]
fn equalization_tables_follow_the_noise_not_the_colors() {
    use crate::equalize::EqualizationCache;
    use crate::material::Layer;
    use crate::param::ParamValue;
    let cache = EqualizationCache::new();
    let mut layer = Layer::new("noise_color").unwrap();
    let first = cache.get(&layer.fractal().unwrap());
    // A color or level change reuses the table...
    layer.params.set("color", ParamValue::Color(Vec3::new(0.1, 0.7, 0.2)));
    layer.params.set("levels", ParamValue::Levels([0.1, 0.2, 0.3, 0.4]));
    assert!(std::sync::Arc::ptr_eq(&first, &cache.get(&layer.fractal().unwrap())));
    // ...an octave change measures a new one.
    layer.params.set("octaves", ParamValue::Float(3.0));
    assert!(!std::sync::Arc::ptr_eq(&first, &cache.get(&layer.fractal().unwrap())));
    assert_eq!(cache.len(), 2);
}

#[test]
fn wide_positive_ranges_get_logarithmic_sliders() {
    let logarithmic: Vec<String> = registry()
        .iter()
        .flat_map(|t| t.params().iter().filter(|s| s.logarithmic()).map(move |s| format!("{}.{}", t.id(), s.id)))
        .collect();
    assert!(logarithmic.contains(&"mandelbrot.zoom".to_string()), "{logarithmic:?}");
    assert!(!logarithmic.contains(&"marble.scale".to_string()), "{logarithmic:?}");
}

#[test]
fn labels_use_the_words_of_their_ids() {
    // The slider's label and the id a user types in `bake --set` say the
    // same thing: every word of the id is in the label.
    let mut wrong = Vec::new();
    for t in registry() {
        for spec in t.params() {
            let label = spec.label.to_lowercase();
            let words: Vec<&str> = label.split(|c: char| !c.is_alphanumeric()).collect();
            if !spec.id.split('_').all(|w| words.contains(&w)) {
                wrong.push(format!("{}.{} is labelled {:?}", t.id(), spec.id, spec.label));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
