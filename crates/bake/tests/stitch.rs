//! `stitch` puts a farm's bands back together: byte for byte the map one
//! machine bakes, and nothing written from a set of pieces that is not one
//! whole map.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bake(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bake")).args(args).output().expect("bake runs")
}

fn stitch(out: &Path, pieces: &[PathBuf]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stitch")).arg("-o").arg(out).args(pieces).output().expect("stitch runs")
}

fn preset(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets").join(name).display().to_string()
}

/// Bakes `extra` whole and as `n` bands into `dir`; returns the whole map
/// and the bands.
fn whole_and_bands(dir: &Path, name: &str, extra: &[&str], n: usize) -> (PathBuf, Vec<PathBuf>) {
    whole_and_bands_as(dir, name, "png", extra, n)
}

/// [`whole_and_bands`] in format `ext`.
fn whole_and_bands_as(dir: &Path, name: &str, ext: &str, extra: &[&str], n: usize) -> (PathBuf, Vec<PathBuf>) {
    let run = |out: &Path, more: &[&str]| {
        let mut args = vec![preset("granite.toml"), "-o".into(), out.display().to_string()];
        args.extend(extra.iter().chain(more).map(|s| s.to_string()));
        let r = bake(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    };
    let whole = dir.join(format!("{name}.{ext}"));
    run(&whole, &[]);
    let bands = (1..=n)
        .map(|i| {
            let band = dir.join(format!("{name}.band{i}.{ext}"));
            run(&band, &["--tile", &format!("{i}/{n}")]);
            band
        })
        .collect();
    (whole, bands)
}

#[test]
fn stitched_bands_are_the_whole_map_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    for (name, extra) in [
        ("color", &["--size", "96x50", "--samples", "2"][..]),
        ("normal16", &["--size", "64x30", "--channel", "normal", "--bit-depth", "16"][..]),
        ("roughness16", &["--size", "64x30", "--channel", "roughness", "--bit-depth", "16"][..]),
    ] {
        let (whole, mut bands) = whole_and_bands(dir.path(), name, extra, 4);
        bands.reverse(); // any order
        let out = dir.path().join(format!("{name}.stitched.png"));
        let r = stitch(&out, &bands);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        assert!(std::fs::read(&out).unwrap() == std::fs::read(&whole).unwrap(), "{name}: stitched bytes differ");
    }
}

#[test]
fn a_set_that_is_not_one_map_is_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let (whole, bands) = whole_and_bands(dir.path(), "a", &["--size", "64x30"], 3);
    let (_, other) = whole_and_bands(dir.path(), "b", &["--size", "64x40"], 3);
    let out = dir.path().join("out.png");
    let cases: [(Vec<PathBuf>, &str); 5] = [
        (vec![bands[0].clone(), bands[2].clone()], "missing"),
        (vec![bands[0].clone(), bands[1].clone(), bands[1].clone(), bands[2].clone()], "both hold"),
        (vec![bands[0].clone(), bands[1].clone(), other[2].clone()], "different maps"),
        (vec![whole.clone()], "not a piece"),
        (vec![bands[0].clone(), dir.path().join("nowhere.png")], "cannot read"),
    ];
    for (pieces, needle) in cases {
        let r = stitch(&out, &pieces);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{needle}: {err}");
        assert!(err.contains(needle) && err.lines().count() == 1, "{needle}: {err}");
        assert!(!out.exists(), "{needle}: nothing is written");
    }
    // Nor may the output replace a piece.
    let r = stitch(&bands[0], &bands);
    assert_eq!(r.status.code(), Some(2));
}

#[test]
fn a_job_array_of_tasks_bakes_every_band_of_every_frame_and_stitches_to_each_frame() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("led.png");
    let common = |more: &[&str]| {
        let mut a = vec![preset("led-countdown.toml"), "-o".into(), out.display().to_string()];
        a.extend(["--mapping", "plane", "--size", "48x30", "--frames", "1..2", "--fps", "2"].map(String::from));
        a.extend(more.iter().map(|s| s.to_string()));
        a
    };
    let run = |a: Vec<String>| bake(&a.iter().map(String::as_str).collect::<Vec<_>>());
    // The plan: frames × bands, frame by frame.
    let plan = run(common(&["--tiles", "3", "--plan"]));
    assert!(plan.status.success(), "{}", String::from_utf8_lossy(&plan.stderr));
    let text = String::from_utf8(plan.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], r#"{"tasks":6}"#);
    assert!(
        lines[5].contains(r#""task":4,"frame":2,"tile":[2,3]"#) && lines[5].contains("led.tile2of3.0002.png"),
        "{text}"
    );
    // Every task, the way a job array runs them (one through the environment).
    for k in 0..6 {
        let r = if k == 4 {
            Command::new(env!("CARGO_BIN_EXE_bake"))
                .args(common(&["--tiles", "3", "--task-env", "PATINA_TEST_TASK"]))
                .env("PATINA_TEST_TASK", "4")
                .output()
                .unwrap()
        } else {
            run(common(&["--tiles", "3", "--task", &k.to_string()]))
        };
        assert!(r.status.success(), "task {k}: {}", String::from_utf8_lossy(&r.stderr));
    }
    // Each frame's bands stitch to that frame baked whole.
    for frame in [1, 2] {
        let bands: Vec<PathBuf> = (1..=3).map(|i| dir.path().join(format!("led.tile{i}of3.{frame:04}.png"))).collect();
        let stitched = dir.path().join(format!("stitched.{frame:04}.png"));
        assert!(stitch(&stitched, &bands).status.success());
        let whole = dir.path().join("whole.png");
        let mut a = common(&[]);
        a[2] = whole.display().to_string();
        a[8] = format!("{frame}..{frame}");
        assert!(run(a).status.success());
        let whole = dir.path().join(format!("whole.{frame:04}.png"));
        assert!(std::fs::read(&stitched).unwrap() == std::fs::read(&whole).unwrap(), "frame {frame}");
    }
    // A task past the plan, or bands without tasks, say so.
    let r = run(common(&["--tiles", "3", "--task", "6"]));
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("the plan has 6 tasks"));
    let r = run(common(&["--tiles", "3"]));
    assert_eq!(r.status.code(), Some(2));
}

#[test]
fn bands_from_machines_with_different_instruction_sets_stitch_to_the_same_bytes() {
    // A farm's nodes differ: each band baked at another SIMD level (as far
    // as this processor has them; the kernels round alike at every level)
    // stitches to the map one machine bakes.
    let dir = tempfile::tempdir().unwrap();
    let levels = ["scalar", "avx2", "avx512"];
    let run = |out: &Path, more: &[&str], simd: Option<&str>| {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_bake"));
        cmd.arg(preset("granite.toml")).arg("-o").arg(out).args(["--size", "96x48", "--samples", "2"]).args(more);
        if let Some(level) = simd {
            cmd.env("PATINA_SIMD", level);
        }
        let r = cmd.output().unwrap();
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    };
    let whole = dir.path().join("whole.png");
    run(&whole, &[], None);
    let bands: Vec<PathBuf> = (1..=3)
        .map(|i| {
            let band = dir.path().join(format!("band{i}.png"));
            run(&band, &["--tile", &format!("{i}/3")], Some(levels[i - 1]));
            band
        })
        .collect();
    let out = dir.path().join("stitched.png");
    let r = stitch(&out, &bands);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(std::fs::read(&out).unwrap() == std::fs::read(&whole).unwrap(), "stitched bytes differ");
}

#[test]
fn exr_bands_stitch_to_the_whole_map_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    for (name, extra) in [
        ("color", &["--size", "96x50", "--samples", "2"][..]),
        ("normal", &["--size", "64x30", "--channel", "normal"][..]),
        ("height", &["--size", "64x30", "--channel", "height"][..]),
    ] {
        let (whole, mut bands) = whole_and_bands_as(dir.path(), name, "exr", extra, 3);
        bands.swap(0, 2); // any order
        let out = dir.path().join(format!("{name}.stitched.exr"));
        let r = stitch(&out, &bands);
        assert!(r.status.success(), "{name}: {}", String::from_utf8_lossy(&r.stderr));
        assert!(std::fs::read(&out).unwrap() == std::fs::read(&whole).unwrap(), "{name}: stitched bytes differ");
    }
    // Bad sets of EXR pieces are refused like PNG ones.
    let (whole, bands) = whole_and_bands_as(dir.path(), "a", "exr", &["--size", "64x30"], 3);
    let (_, pngs) = whole_and_bands(dir.path(), "p", &["--size", "64x30"], 3);
    let (_, taller) = whole_and_bands_as(dir.path(), "b", "exr", &["--size", "64x40"], 3);
    let out = dir.path().join("out.exr");
    for (pieces, needle) in [
        (vec![bands[0].clone(), bands[2].clone()], "missing"),
        (vec![bands[0].clone(), bands[1].clone(), bands[1].clone(), bands[2].clone()], "both hold"),
        (vec![bands[0].clone(), bands[1].clone(), taller[2].clone()], "different maps"),
        (vec![bands[0].clone(), bands[1].clone(), pngs[2].clone()], "different maps"),
        (vec![whole.clone()], "not a piece"),
    ] {
        let r = stitch(&out, &pieces);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{needle}: {err}");
        assert!(err.contains(needle) && err.lines().count() == 1, "{needle}: {err}");
        assert!(!out.exists(), "{needle}: nothing is written");
    }
}
