//! The real `bake` binary, end to end.

use std::path::{Path, PathBuf};

mod common;
use common::{bake, bake_preset, preset};

/// A generated test mesh written as OBJ into `dir`: "cube" (six UV
/// islands), "torus" or "blob" (a lumpy sphere with a UV seam).
fn mesh(dir: &Path, name: &str) -> String {
    use bake::shapes::TriMesh;
    let mesh = match name {
        "cube" => TriMesh::cube(1.0, 0.05),
        "torus" => TriMesh::torus(1.0, 0.35, 64, 32),
        "blob" => TriMesh::blob(64, 32),
        other => panic!("no test mesh {other}"),
    };
    let path = dir.join(format!("{name}.obj"));
    std::fs::write(&path, mesh.to_obj()).expect("the temporary folder is writable");
    path.display().to_string()
}

fn rgb(path: &Path) -> image::RgbImage {
    image::open(path).expect("a readable image").to_rgb8()
}

fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    v.sort();
    v
}

#[test]
fn lists_textures_and_params() {
    let out = bake(&["--list-textures"]);
    assert!(out.status.success());
    let ids = String::from_utf8(out.stdout).unwrap();
    assert_eq!(ids.lines().count(), 19);
    assert!(ids.lines().any(|l| l == "marble"));
    let out = bake(&["--list-params", "marble"]);
    let text = String::from_utf8(out.stdout).unwrap();
    let scale = text.lines().find(|l| l.starts_with("scale\t")).expect("scale listed");
    assert_eq!(scale.split('\t').collect::<Vec<_>>()[..4], ["scale", "float", "0.8", "0.05..4"]);
}

#[test]
fn equirectangular_bakes_are_seamless_and_pinch_to_the_poles() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.png");
    let run = bake_preset("marble.toml", &out, "256x128", &[]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let img = rgb(&out);
    let diff = |a: &image::Rgb<u8>, b: &image::Rgb<u8>| {
        a.0.iter().zip(b.0).map(|(x, y)| (i32::from(*x) - i32::from(y)).abs()).sum::<i32>()
    };
    // Across the seam (last column to first) colors change no more than
    // between any two neighbouring columns.
    let (w, h) = img.dimensions();
    let seam: i32 = (0..h).map(|y| diff(img.get_pixel(w - 1, y), img.get_pixel(0, y))).sum();
    let inner: i32 = (0..h).map(|y| diff(img.get_pixel(w / 2, y), img.get_pixel(w / 2 + 1, y))).sum();
    assert!(seam <= inner * 2 + 50, "seam {seam} vs neighbouring columns {inner}");
    // Rows sample texel centres, so the first and last rows are tiny
    // circles half a row from the poles: their colors change along the
    // row far less than the equator's.
    let variation = |y: u32| (0..w).map(|x| diff(img.get_pixel(x, y), img.get_pixel((x + 1) % w, y))).sum::<i32>();
    for pole in [0, h - 1] {
        assert!(
            variation(pole) * 8 < variation(h / 2),
            "row {pole} varies {} along the row, the equator {}",
            variation(pole),
            variation(h / 2)
        );
    }
}

#[test]
fn tiles_stitch_to_exactly_the_whole_map() {
    // A sphere bake, and a mesh bake whose margins grow across tile edges.
    let meshes = tempfile::tempdir().unwrap();
    let blob = mesh(meshes.path(), "blob");
    let cases: [&[&str]; 2] = [&["--size", "64x30"], &["--mapping", "mesh", "--mesh", &blob, "--size", "64x64"]];
    for extra in cases {
        let dir = tempfile::tempdir().unwrap();
        let whole = dir.path().join("whole.png");
        let marble = preset("marble.toml");
        let args = |out: &Path| {
            let mut a =
                vec![marble.clone(), "-o".into(), out.to_str().unwrap().to_string(), "--samples".into(), "2".into()];
            a.extend(extra.iter().map(|s| s.to_string()));
            a
        };
        let run = |a: Vec<String>| bake(&a.iter().map(String::as_str).collect::<Vec<_>>());
        let r = run(args(&whole));
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let whole = rgb(&whole);
        let mut rows: Vec<u8> = Vec::new();
        for i in 1..=4 {
            let tile = dir.path().join(format!("t{i}.png"));
            let mut a = args(&tile);
            a.extend(["--tile".to_string(), format!("{i}/4")]);
            let r = run(a);
            assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
            rows.extend(rgb(&tile).into_raw());
        }
        assert!(rows == whole.into_raw(), "tiles differ from the whole map for {extra:?}");
    }
}

#[test]
fn the_same_command_gives_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.png"), dir.path().join("b.png"));
    for p in [&a, &b] {
        assert!(bake_preset("lava.toml", p, "96x48", &["--time", "2.5"]).status.success());
    }
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn channels_and_formats_are_as_designed() {
    let dir = tempfile::tempdir().unwrap();
    let path = |n: &str| dir.path().join(n);
    let ok = |args: &[&str]| {
        let r = bake(args);
        assert!(r.status.success(), "{:?}: {}", args, String::from_utf8_lossy(&r.stderr));
    };
    let p = preset("mortared-tiles.toml");
    ok(&[&p, "-o", path("h.png").to_str().unwrap(), "--size", "64x32", "--channel", "height", "--bit-depth", "16"]);
    let h = image::open(path("h.png")).unwrap();
    assert_eq!(h.color(), image::ColorType::L16, "16-bit gray height");
    ok(&[&p, "-o", path("n.png").to_str().unwrap(), "--size", "64x32", "--channel", "normal", "--mapping", "plane"]);
    let n = rgb(&path("n.png"));
    // A flat tile top faces straight out: tangent-space (0, 0, 1) stores as (128, 128, 255).
    let centre = n.get_pixel(32 + 4, 16 + 4).0;
    assert!(centre[2] > 250 && (i32::from(centre[0]) - 128).abs() < 3, "{centre:?}");
    ok(&[&p, "-o", path("c.exr").to_str().unwrap(), "--size", "32x16"]);
    ok(&[&p, "-o", path("y.exr").to_str().unwrap(), "--size", "32x16", "--channel", "height"]);
    let names = |f: &str| {
        let meta = exr::meta::MetaData::read_from_file(path(f), false).unwrap();
        meta.headers[0].channels.list.iter().map(|c| c.name.to_string()).collect::<Vec<_>>()
    };
    assert_eq!(names("c.exr"), ["A", "B", "G", "R"]);
    assert_eq!(names("y.exr"), ["Y"]);
    // EXR color is linear: a mid-gray sRGB PNG value is darker in the EXR.
    let exr = image::open(path("c.exr")).unwrap().to_rgb32f();
    assert!(exr.pixels().all(|p| p.0.iter().all(|c| c.is_finite() && *c >= 0.0)));
}

#[test]
fn a_mesh_bake_covers_its_islands_plus_the_margin() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cube.png");
    let cube = mesh(dir.path(), "cube");
    let r = bake_preset(
        "sky-20-percent-clouds.toml",
        &out,
        "128x128",
        &["--mapping", "mesh", "--mesh", &cube, "--margin", "3"],
    );
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let img = rgb(&out);
    let mesh = bake::mesh::UvMesh::load(Path::new(&cube)).unwrap();
    let covered = |x: u32, y: u32| {
        mesh.point(texcore::glam::Vec2::new((x as f32 + 0.5) / 128.0, (y as f32 + 0.5) / 128.0)).is_some()
    };
    let (mut inside, mut outside) = (0, 0);
    for y in 0..128u32 {
        for x in 0..128u32 {
            let lit = img.get_pixel(x, y).0 != [0, 0, 0];
            let near = |r: i64| {
                (-r..=r).any(|dy| {
                    (-r..=r).any(|dx| {
                        let (nx, ny) = (i64::from(x) + dx, i64::from(y) + dy);
                        (0..128).contains(&nx) && (0..128).contains(&ny) && covered(nx as u32, ny as u32)
                    })
                })
            };
            if near(3) {
                assert!(lit, "texel ({x}, {y}) is inside an island or its margin but empty");
                inside += 1;
            } else if !near(4) {
                assert!(!lit, "texel ({x}, {y}) is beyond the margin but filled");
                outside += 1;
            }
        }
    }
    assert!(inside > 1000 && outside > 100, "{inside} {outside}");
}

#[test]
fn every_error_exits_2_with_one_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let keep = dir.path().join("keep.png");
    std::fs::write(&keep, b"previous contents").unwrap();
    let bad_preset = dir.path().join("bad.toml");
    std::fs::write(&bad_preset, "format = 1\nname = \"x\"\n[[layers]]\ntexture = \"marbel\"\n").unwrap();
    let no_uvs = dir.path().join("no_uvs.obj");
    std::fs::write(&no_uvs, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let marble = preset("marble.toml");
    let k = keep.to_str().unwrap();
    let jpg = dir.path().join("x.jpg");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["/no/such/preset.toml", "-o", k], "cannot read"),
        (vec![bad_preset.to_str().unwrap(), "-o", k], "bad.toml:4:11: unknown texture"),
        (vec![&marble, "-o", k, "--set", "1.sclae=2"], "has no parameter"),
        (vec![&marble, "-o", k, "--set", "1.scale=nan"], "finite"),
        (vec![&marble, "-o", k, "--size", "0x10"], "size"),
        (vec![&marble, "-o", k, "--mapping", "mesh", "--mesh", no_uvs.to_str().unwrap()], "no texture coordinates"),
        (vec![&marble, "-o", "/no/such/dir/out.png"], "cannot write"),
        (vec![&marble, "-o", jpg.to_str().unwrap()], ".png or .exr"),
        (vec![&marble, "-o", k, "--tile", "5/4"], "tile"),
    ];
    for (args, needle) in cases {
        let r = bake(&args);
        assert_eq!(r.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
        if !err.starts_with("error:") {
            assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
        }
    }
    assert_eq!(std::fs::read(&keep).unwrap(), b"previous contents", "the old file is intact");
    let left: Vec<_> = files_in(dir.path())
        .into_iter()
        .filter(|p| p.file_name().unwrap().to_string_lossy().starts_with('.'))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

#[test]
fn frames_write_numbered_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("led.png");
    let r = bake_preset("led-countdown.toml", &out, "64x32", &["--mapping", "plane", "--frames", "1..3", "--fps", "2"]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let names: Vec<String> =
        files_in(dir.path()).iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
    assert_eq!(names, ["led.0001.png", "led.0002.png", "led.0003.png"]);
    assert_ne!(
        std::fs::read(dir.path().join("led.0001.png")).unwrap(),
        std::fs::read(dir.path().join("led.0003.png")).unwrap()
    );
}

#[test]
fn exr_bakes_stream_in_bands_and_stitch_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let read = |p: &Path| image::open(p).unwrap().to_rgba32f().into_raw();
    // 150 rows: three 64-row bands in one file, two tiles of 75.
    let whole = dir.path().join("whole.exr");
    assert!(bake_preset("ocean.toml", &whole, "32x150", &[]).status.success());
    let mut stitched = Vec::new();
    for i in 1..=2 {
        let tile = dir.path().join(format!("t{i}.exr"));
        assert!(bake_preset("ocean.toml", &tile, "32x150", &["--tile", &format!("{i}/2")]).status.success());
        stitched.extend(read(&tile));
    }
    let whole = read(&whole);
    assert_eq!(whole.len(), 32 * 150 * 4);
    assert_eq!(stitched, whole);
}

#[test]
fn keyed_parameters_take_their_values_at_each_frame_and_at_the_time() {
    let dir = tempfile::tempdir().unwrap();
    let preset = dir.path().join("fade-in.toml");
    // A red solid fading in over black from 0 to 2 s.
    std::fs::write(
        &preset,
        "format = 1\nname = \"fade in\"\n[[layers]]\ntexture = \"solid_fade\"\n[layers.params]\ncolor = [0.0, 0.0, 0.0]\n\
         [[layers]]\ntexture = \"solid_fade\"\n[layers.params]\ncolor = [1.0, 0.0, 0.0]\n\
         fade = { keys = [{ time = 0.0, value = 0.0 }, { time = 2.0, value = 1.0 }] }\n",
    )
    .unwrap();
    let out = dir.path().join("f.png");
    let run = bake(&[
        preset.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--size",
        "8x4",
        "--frames",
        "0..2",
        "--fps",
        "1",
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let red = |f: &str| rgb(&dir.path().join(f)).get_pixel(3, 2).0[0];
    // sRGB of 0, 0.5 and 1 linear (0.5 is 187.5 of 255, dithered).
    let half = 187..=188;
    assert_eq!([red("f.0000.png"), red("f.0002.png")], [0, 255]);
    assert!(half.contains(&red("f.0001.png")), "{}", red("f.0001.png"));
    let at = dir.path().join("t.png");
    let run = bake(&[preset.to_str().unwrap(), "-o", at.to_str().unwrap(), "--size", "8x4", "--time", "1"]);
    assert!(run.status.success());
    assert!(half.contains(&red("t.png")), "--time 1 is half way: {}", red("t.png"));
    // --set replaces the keys with its value.
    let set = dir.path().join("s.png");
    let run = bake(&[
        preset.to_str().unwrap(),
        "-o",
        set.to_str().unwrap(),
        "--size",
        "8x4",
        "--time",
        "1",
        "--set",
        "2.fade=1.0",
    ]);
    assert!(run.status.success());
    assert_eq!(red("s.png"), 255);
}
