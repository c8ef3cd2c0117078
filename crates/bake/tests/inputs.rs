//! Bad input never panics, hangs or fills memory: every case is exit 2
//! with one line naming the file and line (or the flag), and nothing
//! written.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

mod common;
use common::{bake, bake_preset, preset, stderr};

fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

/// Asserts exit 2, one line containing every needle, and no output file.
fn refused(args: &[&str], needles: &[&str], out: &Path) {
    let r = bake(args);
    let err = stderr(&r);
    assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: one line, got {err:?}");
    for needle in needles {
        assert!(err.contains(needle), "{args:?}: {needle:?} not in {err:?}");
    }
    assert!(!out.exists(), "{args:?} wrote {}", out.display());
}

const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n";

#[test]
fn bad_meshes_name_the_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.png");
    let marble = preset("marble.toml");
    let cases: [(&str, String, &[&str]); 8] = [
        ("nan.obj", format!("{TRIANGLE}v nan 0 0\nf 1/1 2/2 3/3\n"), &["nan.obj:7:", "finite"]),
        ("inf.obj", format!("v 0 0 inf\n{TRIANGLE}f 2/1 3/2 4/3\n"), &["inf.obj:1:", "finite"]),
        ("short.obj", format!("{TRIANGLE}f 1/1 2/2\n"), &["short.obj:7:", "at least 3 corners"]),
        ("mixed.obj", format!("{TRIANGLE}f 1/1 2/2 3/3\nf 1 2 3\n"), &["mixed.obj:8:", "mixed"]),
        ("no_faces.obj", TRIANGLE.to_string(), &["no_faces.obj:", "no faces"]),
        ("range.obj", format!("{TRIANGLE}f 1/1 2/2 9/3\n"), &["range.obj:7:", "out of range"]),
        ("flat.obj", format!("{TRIANGLE}v 2 0 0\nf 1/1 2/2 4/3\n"), &["flat.obj:", "none of its 1 triangles"]),
        ("no_uvs.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".into(), &["no_uvs.obj:4:", "no texture coordinates"]),
    ];
    for (name, text, needles) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        let args = [&marble, "-o", out.to_str().unwrap(), "--mapping", "mesh", "--mesh", path.to_str().unwrap()];
        refused(&args, needles, &out);
    }
    // Operating-system errors carry their reason.
    let missing = dir.path().join("missing.obj");
    let args = [&marble, "-o", out.to_str().unwrap(), "--mapping", "mesh", "--mesh", missing.to_str().unwrap()];
    refused(&args, &["missing.obj", "No such file"], &out);
    let args = [&marble, "-o", out.to_str().unwrap(), "--mapping", "mesh", "--mesh", "/dev/zero"];
    refused(&args, &["/dev/zero", "not a regular file"], &out);
    let folder = dir.path().to_str().unwrap();
    let args = [&marble, "-o", out.to_str().unwrap(), "--mapping", "mesh", "--mesh", folder];
    refused(&args, &["folder"], &out);
}

#[test]
fn degenerate_triangles_are_skipped_with_a_count() {
    let dir = tempfile::tempdir().unwrap();
    let mut obj = bake::shapes::TriMesh::torus(1.0, 0.35, 32, 16).to_obj();
    // A line-thin triangle and one with all corners at one UV point.
    let n = obj.lines().filter(|l| l.starts_with("v ")).count();
    obj.push_str(&format!("f {a}/{a}/{a} {b}/{b}/{b} {a}/{b}/{a}\nf 1/1/1 2/1/1 3/1/1\n", a = n, b = n - 1));
    let mesh = dir.path().join("torus.obj");
    std::fs::write(&mesh, obj).unwrap();
    let out = dir.path().join("t.png");
    let r = bake_preset(
        "marble.toml",
        &out,
        "64x32",
        &["--mapping", "mesh", "--mesh", mesh.to_str().unwrap(), "--channel", "normal"],
    );
    assert!(r.status.success(), "{}", stderr(&r));
    assert!(stderr(&r).contains("left out 2 triangles without area"), "{}", stderr(&r));
    assert!(out.exists());
}

#[test]
fn triangles_spanning_the_whole_uv_square_keep_memory_bounded() {
    // Every triangle covers all of UV space: a grid that lists triangles
    // per cell of their bounding boxes holds triangles × cells entries.
    let dir = tempfile::tempdir().unwrap();
    let triangles = 60_000;
    let mut obj = String::from("vt 0 0\nvt 1 0\nvt 0 1\n");
    for i in 0..triangles {
        let x = i as f32 * 1e-3;
        obj.push_str(&format!("v {x} 0 0\nv {x} 1 0\nv {x} 0 1\n"));
    }
    for i in 0..triangles {
        let v = 3 * i + 1;
        obj.push_str(&format!("f {}/1 {}/2 {}/3\n", v, v + 1, v + 2));
    }
    let path = dir.path().join("huge.obj");
    std::fs::write(&path, obj).unwrap();
    let mesh = bake::mesh::UvMesh::load(&path).unwrap();
    assert!(mesh.grid_entries() <= 16 * triangles, "{} grid entries for {triangles} triangles", mesh.grid_entries());
    let out = dir.path().join("huge.png");
    let r = bake_preset("marble.toml", &out, "64x64", &["--mapping", "mesh", "--mesh", path.to_str().unwrap()]);
    assert!(r.status.success(), "{}", stderr(&r));
}

#[test]
fn a_margin_larger_than_the_map_stops_when_nothing_is_left_to_fill() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cube.obj");
    std::fs::write(&path, bake::shapes::TriMesh::cube(1.0, 0.05).to_obj()).unwrap();
    let mesh = std::sync::Arc::new(bake::mesh::UvMesh::load(&path).unwrap());
    let material = texcore::load_preset(Path::new(&preset("marble.toml"))).unwrap().material.prepare();
    let spec =
        bake::BakeSpec { mapping: bake::Mapping::Mesh(mesh), width: 64, height: 32, ..bake::BakeSpec::default() };
    // usize::MAX passes of dilation would never end.
    let texels = bake::finished_rows(&material, &spec, 0..32, usize::MAX);
    assert!(texels.iter().all(|t| t.1), "every texel is reached");
    let capped = bake::finished_rows(&material, &spec, 0..32, 64);
    assert!(texels == capped);
}

#[test]
fn flags_are_checked_with_one_line_each() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.png");
    let o = out.to_str().unwrap();
    let marble = preset("marble.toml");
    let cases: [(&[&str], &[&str]); 14] = [
        (&["--frames", "1..100000000"], &["at most 100000 frames"]),
        (&["--frames", "5..1"], &["A <= B"]),
        (&["--frames", "1..3", "--fps", "0"], &["fps", "positive"]),
        (&["--fps", "nan"], &["fps"]),
        (&["--fps", "-24"], &["fps", "positive"]),
        (&["--margin", "-5"], &["margin", "0 to 65535"]),
        (&["--margin", "1000000"], &["margin", "0 to 65535"]),
        (&["--samples", "0"], &["samples", "1 to 16"]),
        (&["--samples", "-2"], &["samples", "1 to 16"]),
        (&["--time", "inf"], &["time", "finite"]),
        (&["--size", "-5x3"], &["size"]),
        (&["--channel", "colour"], &["channel", "color, normal"]),
        (&["--bogus"], &["--bogus", "bake --help"]),
        (&["--size"], &["--size", "value"]),
    ];
    for (extra, needles) in cases {
        let args: Vec<&str> = [&[marble.as_str(), "-o", o], extra].concat();
        refused(&args, needles, &out);
    }
}

#[test]
fn inputs_are_read_with_a_limit_and_never_overwritten() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.png");
    refused(&["/dev/zero", "-o", out.to_str().unwrap()], &["/dev/zero", "not a regular file"], &out);
    // A preset whose name ends in .png, baked onto itself.
    let disguised = dir.path().join("marble.png");
    std::fs::copy(preset("marble.toml"), &disguised).unwrap();
    let before = std::fs::read(&disguised).unwrap();
    let r = bake(&[disguised.to_str().unwrap(), "-o", disguised.to_str().unwrap(), "--size", "16x8"]);
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr(&r).contains("would overwrite the input"), "{}", stderr(&r));
    assert_eq!(std::fs::read(&disguised).unwrap(), before);
    // Nor through the glTF scene's buffer.
    let out = dir.path().join("m.png");
    let mesh = dir.path().join("marble.obj");
    std::fs::write(&mesh, bake::shapes::TriMesh::cube(1.0, 0.05).to_obj()).unwrap();
    let mesh_before = std::fs::read(&mesh).unwrap();
    let gltf = dir.path().join("marble.gltf");
    let r = bake(&[
        &preset("marble.toml"),
        "-o",
        out.to_str().unwrap(),
        "--mapping",
        "mesh",
        "--mesh",
        mesh.to_str().unwrap(),
        "--gltf",
        gltf.with_extension("obj").to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(stderr(&r).contains("would overwrite the input"), "{}", stderr(&r));
    assert_eq!(std::fs::read(&mesh).unwrap(), mesh_before);
    assert!(!out.exists());
}

#[cfg(unix)]
#[test]
fn written_maps_get_the_usual_file_mode() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    // A file made the ordinary way shows what the umask allows.
    let plain = dir.path().join("plain.txt");
    std::fs::write(&plain, b"x").unwrap();
    let usual = std::fs::metadata(&plain).unwrap().permissions().mode() & 0o777;
    for name in ["m.png", "m.exr"] {
        let out = dir.path().join(name);
        let r = bake_preset("marble.toml", &out, "16x8", &[]);
        assert!(r.status.success(), "{}", stderr(&r));
        let mode = std::fs::metadata(&out).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, usual, "{name}: {mode:o} vs {usual:o}");
    }
}

/// Starts a long bake in `dir` and waits until its temporary file exists.
fn start_long_bake(dir: &Path) -> std::process::Child {
    let out = dir.join("big.png");
    let child = Command::new(env!("CARGO_BIN_EXE_bake"))
        .args([&preset("sky-20-percent-clouds.toml"), "-o", out.to_str().unwrap(), "--size", "8192x4096"])
        .args(["--samples", "4"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("bake starts");
    let start = Instant::now();
    while !files_in(dir).iter().any(|n| n.starts_with(".patina-")) {
        assert!(start.elapsed() < Duration::from_secs(60), "no temporary file appeared");
        std::thread::sleep(Duration::from_millis(20));
    }
    child
}

#[cfg(unix)]
#[test]
fn interrupted_bakes_remove_their_temporary_file() {
    for signal in ["INT", "TERM", "HUP"] {
        let dir = tempfile::tempdir().unwrap();
        let child = start_long_bake(dir.path());
        let killed = Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]).status().unwrap();
        assert!(killed.success());
        let r = child.wait_with_output().unwrap();
        assert_eq!(r.status.code(), Some(130), "SIG{signal}: {}", stderr(&r));
        assert!(stderr(&r).contains("interrupted"), "{}", stderr(&r));
        assert!(files_in(dir.path()).is_empty(), "SIG{signal} left {:?}", files_in(dir.path()));
    }
}

#[test]
fn a_failed_frame_says_which_frames_are_complete() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("led.png");
    // Frame 3's name is taken by a folder: its rename fails, as a full
    // disk would fail its write.
    std::fs::create_dir(dir.path().join("led.0003.png")).unwrap();
    let r = bake_preset("led-countdown.toml", &out, "32x16", &["--mapping", "plane", "--frames", "1..5"]);
    assert_eq!(r.status.code(), Some(2));
    let err = stderr(&r);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("led.0003.png failed; frames 1 to 2 are complete"), "{err}");
    assert_eq!(files_in(dir.path()), ["led.0001.png", "led.0002.png", "led.0003.png"]);
}
