//! Bakes stream: peak memory does not grow with the map. This file holds a
//! single test so the process's high-water mark is the bakes' own.

use std::path::Path;

use bake::cli::{Args, run};
use clap::Parser;

/// The process's peak resident memory so far, in bytes (Linux only).
fn peak_resident_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

fn bake(args: &[&str]) {
    let preset = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/sky-20-percent-clouds.toml");
    let mut all = vec!["bake", preset.to_str().unwrap(), "--samples", "1", "--set", "noise_color.octaves=2"];
    all.extend(args);
    run(&Args::parse_from(all)).expect("bake succeeds");
}

#[test]
fn peak_memory_does_not_grow_with_the_map() {
    let Some(_) = peak_resident_bytes() else {
        eprintln!("no /proc/self/status here: peak memory not measured");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let cube = dir.path().join("cube.obj");
    std::fs::write(&cube, bake::shapes::TriMesh::cube(1.0, 0.02).to_obj()).unwrap();
    let cube = cube.to_str().unwrap();
    // A small map of each kind first, so code, thread pools and tables are
    // already counted; then maps 16 times larger.
    let kinds: [(&str, &[&str]); 3] =
        [("png", &[]), ("exr", &[]), ("png", &["--mapping", "mesh", "--mesh", cube, "--margin", "8"])];
    for (i, (ext, extra)) in kinds.iter().enumerate() {
        let small = out(&format!("small{i}.{ext}"));
        bake(&[&["-o", small.as_str(), "--size", "1024x512"], *extra].concat());
    }
    let before = peak_resident_bytes().unwrap();
    for (i, (ext, extra)) in kinds.iter().enumerate() {
        let big = out(&format!("big{i}.{ext}"));
        bake(&[&["-o", big.as_str(), "--size", "4096x2048"], *extra].concat());
    }
    let growth = peak_resident_bytes().unwrap().saturating_sub(before);
    // The whole map as float RGBA would be 128 MiB (a mesh bake holding it
    // for dilation, several times that); a band of rows is a few MiB. Half
    // the map leaves room for allocator slack.
    let whole_map = 4096 * 2048 * 16;
    assert!(growth < whole_map / 2, "peak memory grew by {} MiB for maps of {} MiB", growth >> 20, whole_map >> 20);
    eprintln!("peak memory grew by {} MiB (whole map: {} MiB)", growth >> 20, whole_map >> 20);
}
