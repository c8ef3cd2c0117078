use glam::Vec3;

use super::*;
use crate::hash::SplitMix64;
use crate::material::{Layer, Material};
use crate::param::ParamValue;
use crate::shading::ShadingContext;

use crate::choice::Choice;
use crate::mapping::Ramp;
use crate::texture::{BasisChoice, FractalChoice};

/// How a map of `width` texels lays its footprints on points.
#[derive(Clone, Copy, Debug)]
enum Map {
    /// A square 16 features across: every texel the same size.
    Plane,
    /// An equirectangular sphere 16 features around: texels shrink toward
    /// the poles (width ∝ cos latitude, height fixed).
    Sphere,
}

/// Points far apart (independent samples of the noise: 50,000 keep the
/// sampling error of a coverage near 0.2%) with the footprints
/// a `width`-texel map of `map` gives them.
fn contexts(map: Map, width: usize, seed: u64) -> Vec<ShadingContext> {
    let mut rng = SplitMix64::new(seed);
    (0..50_000)
        .map(|_| {
            let p = Vec3::new(rng.range(-400.0, 400.0), rng.range(-400.0, 400.0), rng.range(-400.0, 400.0));
            let mut ctx = ShadingContext::at(p, Vec3::Z);
            ctx.footprint = match map {
                Map::Plane => 16.0 / width as f32,
                Map::Sphere => {
                    // Area-uniform latitude; the texel's larger side.
                    let lat = rng.range(-1.0, 1.0).asin();
                    let around = 16.0 * lat.cos() / width as f32;
                    let down = 8.0 / (width / 2) as f32;
                    around.max(down)
                }
            };
            ctx
        })
        .collect()
}

/// A white noise-color layer over the mid-gray base whose levels step from
/// nothing to full at `level`.
fn stepping_at(basis: BasisChoice, kind: FractalChoice, level: f32) -> Material {
    let mut layer = Layer::new("noise_color").unwrap();
    let p = &mut layer.params;
    p.set("basis", ParamValue::of_choice(basis));
    p.set("fractal", ParamValue::of_choice(kind));
    p.set("levels", ParamValue::Levels([level, level, 1.0, 1.0]));
    p.set("ramp", ParamValue::of_choice(Ramp::Linear));
    p.set("color", ParamValue::Color(Vec3::ONE));
    p.set("seed", ParamValue::Int(7));
    Material { layers: vec![layer], ..Material::default() }
}

#[test]
fn coverage_holds_at_every_footprint_for_every_basis_and_kind() {
    // The share of the surface the color covers (its mean strength: a
    // prefiltered pixel is partly covered) must be 1 − level, from maps of
    // 4096 texels across (every octave resolved or nearly) to 64 (two
    // octaves left), for every basis and kind.
    let mut worst = (0.0f32, String::new());
    for &basis in BasisChoice::ALL {
        for &kind in FractalChoice::ALL {
            let materials: Vec<_> = [0.2, 0.5, 0.8].map(|l| (l, stepping_at(basis, kind, l).prepare())).into();
            for map in [Map::Plane, Map::Sphere] {
                for width in [64, 256, 1024, 4096] {
                    let ctxs = contexts(map, width, (basis.index() * 3 + kind.index()) as u64);
                    for (level, material) in &materials {
                        let surfaces = material.shade_batch(&ctxs);
                        let strength = surfaces.iter().map(|s| (s.color.x - 0.5) / 0.5).sum::<f32>();
                        let coverage = strength / surfaces.len() as f32;
                        let error = (coverage - (1.0 - level)).abs();
                        if error > worst.0 {
                            worst = (
                                error,
                                format!("{} {} {map:?} {width} at {level}: {coverage}", basis.name(), kind.name()),
                            );
                        }
                    }
                }
            }
        }
    }
    assert!(worst.0 < 0.01, "coverage off by {:.4}: {}", worst.0, worst.1);
    eprintln!("largest coverage error {:.4} ({})", worst.0, worst.1);
}

#[test]
fn the_mean_is_kept_and_centering_removes_it_at_every_footprint() {
    use crate::fractal::FractalKind;
    for kind in [FractalKind::Turbulence, FractalKind::RIDGED] {
        let fractal = Fractal { kind, octaves: 7.0, seed: 3, ..Fractal::default() };
        let prepared = fractal.prepare();
        let table = FilteredEqualizer::new(&fractal, Space::Three);
        let full_mean = table.full().mean();
        for footprint in [0.0, 0.01, 0.05, 0.2, 0.6] {
            let ctxs = contexts(Map::Plane, 64, 9);
            let (mut kept, mut centred) = (0.0f64, 0.0f64);
            let res = prepared.resolution(footprint);
            for c in &ctxs {
                let v = prepared.value3(c.p, footprint);
                kept += f64::from(table.mean_preserving(v, res));
                centred += f64::from(table.centered(v, res));
            }
            let n = ctxs.len() as f64;
            let spread = f64::from(table.full().std_dev());
            assert!((kept / n - f64::from(full_mean)).abs() < 0.03 * spread, "{kind:?} at {footprint}: {}", kept / n);
            assert!((centred / n).abs() < 0.03 * spread, "{kind:?} at {footprint}: centred mean {}", centred / n);
        }
    }
}

#[test]
fn a_resolved_pixel_takes_the_full_table_bit_for_bit() {
    let fractal = Fractal { octaves: 5.0, ..Fractal::default() };
    let table = FilteredEqualizer::new(&fractal, Space::Three);
    let res = fractal.prepare().resolution(0.0);
    for v in [-0.7, -0.1, 0.0, 0.3, 0.9] {
        assert_eq!(table.percentile(v, res), Filtered { percentile: table.full().fraction_below(v), unresolved: 0.0 });
    }
    // Nothing resolved: the average, whatever the value.
    let nothing = fractal.prepare().resolution(100.0);
    assert_eq!(nothing.weight, 0.0);
    assert_eq!(table.percentile(0.4, nothing).unresolved, 1.0);
}

#[test]
fn the_resolved_part_is_the_fractal_of_fewer_octaves() {
    // What `Resolution` promises: the clamped sum is weight × the
    // normalized fractal of `octaves` octaves.
    for kind in
        [crate::fractal::FractalKind::Fbm, crate::fractal::FractalKind::Turbulence, crate::fractal::FractalKind::RIDGED]
    {
        let full = Fractal { kind, octaves: 6.0, scale: 1.0, seed: 5, ..Fractal::default() };
        let prepared = full.prepare();
        for footprint in [0.02, 0.07, 0.3] {
            let res = prepared.resolution(footprint);
            let fewer = Fractal { octaves: res.octaves.max(1.0), ..full.clone() }.prepare();
            for i in 0..50 {
                let p = Vec3::new(i as f32 * 0.37, i as f32 * -0.21 + 1.0, 0.5 * i as f32);
                let clamped = prepared.value3(p, footprint);
                let expected = res.weight * fewer.value3(p, 0.0);
                assert!((clamped - expected).abs() < 1e-4, "{kind:?} {footprint}: {clamped} vs {expected}");
            }
        }
    }
}

#[test]
fn step_tables_from_partial_sums_equal_tables_measured_directly() {
    for kind in
        [crate::fractal::FractalKind::Fbm, crate::fractal::FractalKind::Turbulence, crate::fractal::FractalKind::RIDGED]
    {
        let fractal = Fractal { kind, octaves: 5.5, amplitude_ratio: 0.6, seed: 4, ..Fractal::default() };
        let table = FilteredEqualizer::new(&fractal, Space::Three);
        for j in [0, 3, 9, 17] {
            let octaves = table.octaves_of(j);
            let direct = Equalizer::build_in(&Fractal { octaves, ..fractal.clone() }, Space::Three, STEP_SAMPLES, 4);
            let step = table.table(j);
            for f in [0.01, 0.2, 0.5, 0.8, 0.99] {
                let (a, b) = (step.value_at(f), direct.value_at(f));
                assert!((a - b).abs() < 1e-4, "{kind:?} {octaves} octaves at {f}: {a} vs {b}");
            }
        }
    }
}
