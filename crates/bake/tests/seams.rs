//! Island margins continue the surface across UV seams: sampled with
//! bilinear filtering at the seam, the two islands show the same color,
//! as the surface does there.
//!
//! `data/blob.obj` is a lumpy icosphere (5,120 triangles) unwrapped into
//! many islands, as a modelling package's automatic unwrap gives.

use std::path::Path;
use std::sync::Arc;

use bake::mesh::UvMesh;
use bake::{BakeSpec, Channel, Mapping, NormalSpace, Texel};
use texcore::glam::{Quat, Vec2, Vec3, Vec4};

fn blob() -> UvMesh {
    UvMesh::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/blob.obj")).unwrap()
}

fn preset(name: &str) -> texcore::PreparedMaterial {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets").join(name);
    texcore::load_preset(&path).unwrap().material.prepare()
}

/// The map bilinearly filtered at `uv` (image rows down), as a GPU samples
/// it without mip-maps.
fn bilinear(texels: &[Texel], size: usize, uv: Vec2) -> Vec4 {
    let p = uv * size as f32 - 0.5;
    let (x0, y0) = (p.x.floor(), p.y.floor());
    let (fx, fy) = (p.x - x0, p.y - y0);
    let at = |x: f32, y: f32| {
        let (x, y) = ((x as i64).clamp(0, size as i64 - 1) as usize, (y as i64).clamp(0, size as i64 - 1) as usize);
        Vec4::from_array(texels[y * size + x].0)
    };
    let top = at(x0, y0).lerp(at(x0 + 1.0, y0), fx);
    let bottom = at(x0, y0 + 1.0).lerp(at(x0 + 1.0, y0 + 1.0), fx);
    top.lerp(bottom, fy)
}

/// The mean color difference across the mesh's seams (the same surface
/// point sampled in each of its two islands), relative to the mean
/// difference between horizontally neighbouring texels inside islands.
fn seam_jump(mesh: &UvMesh, texels: &[Texel], size: usize) -> f32 {
    let rgb = |v: Vec4| v.truncate();
    let (mut across, mut n) = (0.0f32, 0usize);
    for ([a, b], [c, d]) in mesh.seam_edges() {
        for k in 1..8 {
            let t = k as f32 / 8.0;
            across += rgb(bilinear(texels, size, a.lerp(b, t)) - bilinear(texels, size, c.lerp(d, t))).length();
            n += 1;
        }
    }
    let (mut step, mut m) = (0.0f32, 0usize);
    for row in texels.chunks(size) {
        for pair in row.windows(2) {
            if pair[0].1 && pair[1].1 {
                step += rgb(Vec4::from_array(pair[0].0) - Vec4::from_array(pair[1].0)).length();
                m += 1;
            }
        }
    }
    (across / n as f32) / (step / m as f32)
}

#[test]
fn colors_match_across_every_seam_of_an_unwrapped_mesh() {
    let mesh = Arc::new(blob());
    let (borders, seams) = mesh.border_counts();
    assert!(seams > 100 && seams == borders, "a closed surface: every border is a seam ({seams} of {borders})");
    let size = 512;
    for name in ["marble.toml", "granite.toml"] {
        let material = preset(name);
        let spec = BakeSpec { mapping: Mapping::Mesh(mesh.clone()), width: size, height: size, ..BakeSpec::default() };
        let texels = bake::finished_rows(&material, &spec, 0..size, 4);
        let jump = seam_jump(&mesh, &texels, size);
        eprintln!("{name}: seam jump {jump:.3} of an ordinary texel step");
        // Extending islands instead leaves a jump of about one texel step
        // (1.1 to 1.4 on this mesh); Blender's adjacent-faces margin 0.22 to 0.30.
        assert!(jump < 0.35, "{name}: the seam jumps by {jump:.2} of an ordinary texel step");
    }
}

#[test]
fn normal_map_margins_are_in_the_islands_frame() {
    let material = preset("granite.toml");
    let size = 256;
    let bake = |mesh: &Arc<UvMesh>, normal_space| {
        let mapping = Mapping::Mesh(mesh.clone());
        let spec = BakeSpec {
            mapping,
            width: size,
            height: size,
            channel: Channel::Normal,
            normal_space,
            ..BakeSpec::default()
        };
        bake::finished_rows(&material, &spec, 0..size, 4)
    };
    // Object-space normals continue across seams like colors do.
    let blob = Arc::new(blob());
    let jump = seam_jump(&blob, &bake(&blob, NormalSpace::Object), size);
    assert!(jump < 0.35, "object-space normals jump by {jump:.2} of a texel step");
    // The cube's six islands each run u and v their own way, so a frame
    // taken from the face across would be turned a quarter or half turn.
    let mesh = Arc::new(UvMesh::from_obj(bake::shapes::TriMesh::cube(1.0, 0.05).to_obj_mesh()).unwrap());
    let (tangent, object) = (bake(&mesh, NormalSpace::Tangent), bake(&mesh, NormalSpace::Object));
    // A margin texel's tangent-space normal is relative to the island's
    // frame turned over the cube's edge onto the face across (whose normal
    // is the axis nearest the object-space normal there): decoded in that
    // frame it gives the object-space normal.
    let centre = |x: usize, y: usize| Vec2::new(x as f32 + 0.5, y as f32 + 0.5) / size as f32;
    let axis = |v: Vec3| {
        let a = v.abs();
        let k = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        let mut out = Vec3::ZERO;
        out[k] = v[k].signum();
        out
    };
    let (mut error, mut n) = (0.0f32, 0usize);
    for y in 1..size - 1 {
        for x in 1..size - 1 {
            let i = y * size + x;
            if !tangent[i].1 || mesh.point(centre(x, y)).is_some() {
                continue;
            }
            let neighbours = [(x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)];
            let Some(frame) = neighbours.into_iter().find_map(|(x, y)| mesh.point(centre(x, y))) else { continue };
            let expected = Vec3::from_slice(&object[i].0[..3]);
            let face_across = axis(expected);
            if face_across == frame.n {
                continue; // past a corner, on the island's own plane
            }
            let hinge = Quat::from_rotation_arc(frame.n, face_across);
            let [tx, ty, tz, _] = tangent[i].0;
            let decoded = (hinge * frame.tangent * tx + hinge * frame.bitangent * ty + face_across * tz).normalize();
            error += decoded.distance(expected);
            n += 1;
        }
    }
    let error = error / n as f32;
    eprintln!("tangent-space margins decoded in the island's frame: mean error {error:.4} over {n} texels");
    assert!(n > 1000 && error < 0.002, "mean error {error:.3} over {n} margin texels");
}
