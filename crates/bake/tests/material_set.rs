//! Material sets: every map of a preset from one evaluation per sample,
//! equal to the maps baked one at a time.

use std::path::Path;
use std::process::Output;

mod common;
use common::{bake, preset};

fn ok(args: &[&str]) -> Output {
    let r = bake(args);
    assert!(r.status.success(), "{args:?}: {}", String::from_utf8_lossy(&r.stderr));
    r
}

fn bytes(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn all_channels_write_every_map_equal_to_single_bakes() {
    let dir = tempfile::tempdir().unwrap();
    let cube = dir.path().join("cube.obj");
    std::fs::write(&cube, bake::shapes::TriMesh::cube(1.0, 0.05).to_obj()).unwrap();
    let cube = cube.to_str().unwrap().to_string();
    let mappings: [&[&str]; 2] = [&["--mapping", "sphere"], &["--mapping", "mesh", "--mesh", &cube, "--margin", "3"]];
    for (k, mapping) in mappings.iter().enumerate() {
        let set = dir.path().join(format!("rock{k}.png"));
        let common = [&preset("granite.toml"), "--size", "64x32", "--samples", "2"];
        ok(&[&common[..], &["-o", set.to_str().unwrap(), "--channel", "all"], mapping].concat());
        for channel in ["color", "normal", "height", "roughness", "specular", "emission", "opacity"] {
            let ext = if channel == "height" { "exr" } else { "png" };
            let map = dir.path().join(format!("rock{k}_{channel}.{ext}"));
            assert!(map.exists(), "{} is written", map.display());
            let single = dir.path().join(format!("single{k}_{channel}.{ext}"));
            ok(&[&common[..], &["-o", single.to_str().unwrap(), "--channel", channel], mapping].concat());
            // The encoders are deterministic: equal texels, equal files.
            assert!(bytes(&map) == bytes(&single), "{channel} of the set equals its single bake ({mapping:?})");
        }
    }
    // Granite's stone is matte: its roughness map stores the layer's 0.85.
    let roughness = image::open(dir.path().join("rock0_roughness.png")).unwrap().to_luma8();
    assert!(roughness.pixels().all(|p| (i32::from(p.0[0]) - 217).abs() <= 1), "0.85 of 255");
    // It sets no specular: the map stores the default 0.5.
    let specular = image::open(dir.path().join("rock0_specular.png")).unwrap().to_luma8();
    assert!(specular.pixels().all(|p| (i32::from(p.0[0]) - 128).abs() <= 1), "0.5 of 255");
    // The ripple glaze's layer sets 0.6.
    let glaze = dir.path().join("glaze.png");
    ok(&[&preset("ripple-glaze.toml"), "-o", glaze.to_str().unwrap(), "--size", "16x8", "--channel", "specular"]);
    let specular = image::open(&glaze).unwrap().to_luma8();
    assert!(specular.pixels().all(|p| (i32::from(p.0[0]) - 153).abs() <= 1), "0.6 of 255");
}

#[test]
fn names_follow_the_pattern_and_a_pattern_without_channel_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("hull.exr");
    let o = out.to_str().unwrap();
    let p = preset("ship-hull.toml");
    ok(&[&p, "-o", o, "--size", "16x8", "--channel", "color,roughness", "--names", "{channel}-{name}.{ext}"]);
    let mut names: Vec<String> =
        std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    assert_eq!(names, ["color-hull.exr", "roughness-hull.exr"]);
    let r = bake(&[&p, "-o", o, "--channel", "all", "--names", "{name}.{ext}"]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("{channel}"));
}

#[test]
fn a_map_that_misses_the_look_warns_which_channels_carry_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("gas.png");
    let r = ok(&[&preset("gas-giant.toml"), "-o", out.to_str().unwrap(), "--size", "32x16"]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("warning: the color map is constant") && err.contains("emission"), "{err}");
    let r = ok(&[&preset("gas-giant.toml"), "-o", out.to_str().unwrap(), "--size", "32x16", "--channel", "emission"]);
    assert!(!String::from_utf8_lossy(&r.stderr).contains("warning"));
    let r = ok(&[&preset("marble.toml"), "-o", out.to_str().unwrap(), "--size", "32x16"]);
    assert!(!String::from_utf8_lossy(&r.stderr).contains("warning"));
}

#[test]
fn gltf_scenes_reference_every_map_and_hold_every_corner() {
    let dir = tempfile::tempdir().unwrap();
    let shape = bake::shapes::TriMesh::cube(1.0, 0.05);
    let cube = dir.path().join("cube.obj");
    std::fs::write(&cube, shape.to_obj()).unwrap();
    let cases: [(&str, &[&str], usize); 3] = [
        ("cube", &["--mapping", "mesh", "--mesh", cube.to_str().unwrap()], 3 * shape.triangles.len()),
        ("globe", &["--mapping", "sphere"], 0),
        ("tile", &["--mapping", "plane"], 3 * 2),
    ];
    for (name, mapping, corners) in cases {
        let out = dir.path().join(format!("{name}.png"));
        let gltf_path = dir.path().join(format!("{name}.gltf"));
        let args = [&preset("ship-hull.toml"), "-o", out.to_str().unwrap(), "--size", "32x32", "--channel", "all"];
        ok(&[&args[..], mapping, &["--gltf", gltf_path.to_str().unwrap()]].concat());
        let gltf = gltf::Gltf::open(&gltf_path).unwrap_or_else(|e| panic!("{name}: {e}"));
        let material = gltf.materials().next().expect("a material");
        let pbr = material.pbr_metallic_roughness();
        let uri = |t: gltf::Texture| match t.source().source() {
            gltf::image::Source::Uri { uri, .. } => uri.to_string(),
            gltf::image::Source::View { .. } => panic!("maps are files"),
        };
        let expected = [
            (pbr.base_color_texture().map(|i| uri(i.texture())), "color.png"),
            (material.normal_texture().map(|i| uri(i.texture())), "normal.png"),
            (pbr.metallic_roughness_texture().map(|i| uri(i.texture())), "roughness.png"),
            (material.emissive_texture().map(|i| uri(i.texture())), "emission.png"),
        ];
        for (found, suffix) in expected {
            let found = found.unwrap_or_else(|| panic!("{name}: no {suffix}"));
            assert_eq!(found, format!("{name}_{suffix}"));
            assert!(dir.path().join(&found).exists(), "{found} exists");
        }
        assert_eq!(pbr.metallic_factor(), 0.0);
        // Specular through KHR_materials_specular: one derived texture,
        // its alpha the weight min(1, 2 s) and its color max(½, s).
        let specular = material.specular().unwrap_or_else(|| panic!("{name}: no KHR_materials_specular"));
        assert_eq!(specular.specular_color_factor(), [2.0; 3]);
        let texture = uri(specular.specular_texture().expect("a specular texture").texture());
        assert_eq!(texture, format!("{name}_specular_gltf.png"));
        assert_eq!(uri(specular.specular_color_texture().expect("a color texture").texture()), texture);
        let map = image::open(dir.path().join(format!("{name}_specular.png"))).unwrap().to_luma8();
        let derived = image::open(dir.path().join(&texture)).unwrap().to_rgba8();
        assert_eq!(map.dimensions(), derived.dimensions());
        for (gray, rgba) in map.pixels().zip(derived.pixels()) {
            let s = f32::from(gray[0]) / 255.0;
            let alpha = (2.0 * s).min(1.0) * 255.0;
            let color = texcore::color::linear_to_srgb(s.max(0.5)) * 255.0;
            assert!(
                (f32::from(rgba[3]) - alpha).abs() <= 0.5 && (f32::from(rgba[0]) - color).abs() <= 0.5,
                "{s}: {rgba:?}"
            );
        }
        let primitive = gltf.meshes().next().unwrap().primitives().next().unwrap();
        let count = primitive.get(&gltf::Semantic::Positions).unwrap().count();
        if corners > 0 {
            assert_eq!(count, corners, "{name}: one vertex per triangle corner");
        }
        for semantic in [gltf::Semantic::Normals, gltf::Semantic::TexCoords(0), gltf::Semantic::Tangents] {
            assert_eq!(primitive.get(&semantic).map(|a| a.count()), Some(count), "{name}: {semantic:?}");
        }
        let bin = std::fs::metadata(dir.path().join(format!("{name}.bin"))).unwrap().len() as usize;
        assert_eq!(bin, count * 4 * (3 + 3 + 2 + 4), "{name}: the buffer holds every attribute");
    }
}
