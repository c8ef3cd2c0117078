//! Textures that look at the geometry see it on real meshes: a mesh bake
//! passes each texel's mean curvature (estimated at the mesh's vertices),
//! so dragon scales shrink where the blob bends sharply.

use std::path::Path;
use std::sync::Arc;

use bake::mesh::UvMesh;
use bake::{BakeSpec, Mapping};
use texcore::glam::Vec2;
use texcore::{Layer, Material, ParamValue};

/// Mean color change between neighbouring covered texels, for texels in
/// the lowest and in the highest third of curvature.
fn edges_by_curvature(mesh: &Arc<UvMesh>, response: f32) -> (f32, f32) {
    let mut layer = Layer::new("dragon_scales").unwrap();
    layer.params.set("size", ParamValue::Float(0.3));
    layer.params.set("curvature_response", ParamValue::Float(response));
    layer.params.set("bump", ParamValue::Float(0.0));
    // Scales told apart by color alone: strong variation between them, no
    // darker rim.
    layer.params.set("variation", ParamValue::Float(1.0));
    layer.params.set("edge_color", ParamValue::Color(texcore::glam::Vec3::new(0.1, 0.35, 0.15)));
    let material = Material { layers: vec![layer], ..Material::default() }.prepare();
    let size = 384;
    let spec = BakeSpec { mapping: Mapping::Mesh(mesh.clone()), width: size, height: size, ..BakeSpec::default() };
    let texels = bake::finished_rows(&material, &spec, 0..size, 0);
    let mut samples = Vec::new();
    for y in 0..size - 1 {
        for x in 0..size - 1 {
            let i = y * size + x;
            let uv = Vec2::new(x as f32 + 0.5, y as f32 + 0.5) / size as f32;
            let Some(k) = mesh.point(uv).and_then(|sp| sp.curvature) else { continue };
            if !(texels[i].1 && texels[i + 1].1 && texels[i + size].1) {
                continue;
            }
            let diff = |j: usize| (0..3).map(|c| (texels[i].0[c] - texels[j].0[c]).abs()).sum::<f32>();
            samples.push((k.abs(), diff(i + 1) + diff(i + size)));
        }
    }
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    let third = samples.len() / 3;
    let mean = |s: &[(f32, f32)]| s.iter().map(|(_, d)| d).sum::<f32>() / s.len() as f32;
    (mean(&samples[..third]), mean(&samples[samples.len() - third..]))
}

#[test]
fn dragon_scales_shrink_where_a_mesh_curves() {
    let mesh = Arc::new(UvMesh::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/blob.obj")).unwrap());
    // The mesh carries curvature, and it varies over the blob.
    let curvatures: Vec<f32> = (0..64)
        .flat_map(|y| (0..64).map(move |x| Vec2::new(x as f32 + 0.5, y as f32 + 0.5) / 64.0))
        .filter_map(|uv| mesh.point(uv).and_then(|sp| sp.curvature))
        .collect();
    let (lo, hi) = curvatures.iter().fold((f32::MAX, f32::MIN), |(lo, hi), &k| (lo.min(k), hi.max(k)));
    assert!(hi - lo > 0.5, "curvature from {lo} to {hi}");
    // Smaller scales mean more scale edges per texel where it is high;
    // without the response the two thirds look alike. Scales 0.3 wide and
    // a response of 1 keep the flat third at the full size and take the
    // curved third an octave down (stronger responses shrink both).
    let (flat_plain, curved_plain) = edges_by_curvature(&mesh, 0.0);
    let (flat, curved) = edges_by_curvature(&mesh, 1.0);
    let plain = curved_plain / flat_plain;
    let responding = curved / flat;
    assert!(
        responding > 1.25 * plain,
        "edge density high/low curvature: {responding:.2} with the response, {plain:.2} without"
    );
}
