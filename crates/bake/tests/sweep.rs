//! Variant sweeps: seeds and parameter ranges baked as pieces of one plan,
//! named by their values and listed in a manifest.

use std::path::Path;
use std::process::{Command, Output};

fn bake(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bake")).args(args).output().expect("bake runs")
}

fn marble() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/marble.toml").display().to_string()
}

fn ok(out: &Output) {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn a_sweep_bakes_every_combination_named_and_listed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.png");
    let o = out.to_str().unwrap();
    let sweep = ["--size", "48x24", "--variants", "2", "--sweep", "1.scale=0.5..1:2", "--sweep", "1.turbulence=0..2:3"];
    let mut args = vec![marble(), "-o".into(), o.into()];
    args.extend(sweep.iter().map(|s| s.to_string()));
    ok(&bake(&args.iter().map(String::as_str).collect::<Vec<_>>()));
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("m.manifest.json")).unwrap()).unwrap();
    let variants = manifest["variants"].as_array().unwrap();
    assert_eq!(variants.len(), 12, "2 seeds × 2 scales × 3 turbulences");
    assert_eq!(variants[5]["label"], "seed0-scale1-turbulence2");
    assert_eq!(variants[5]["sets"]["1.scale"], 1.0);
    assert_eq!(variants[5]["sets"]["1.turbulence"], 2.0);
    assert_eq!(variants[7]["seed_offset"], 1);
    for v in variants {
        let file = v["files"][0].as_str().unwrap();
        assert!(Path::new(file).is_file(), "{file} written");
    }
    // A variant is the plain bake of its values.
    let plain = dir.path().join("plain.png");
    ok(&bake(&[
        &marble(),
        "-o",
        plain.to_str().unwrap(),
        "--size",
        "48x24",
        "--set",
        "1.scale=1",
        "--set",
        "1.turbulence=0",
        "--seed-offset",
        "1",
    ]));
    let variant = dir.path().join("m.seed1-scale1-turbulence0.png");
    assert_eq!(std::fs::read(&plain).unwrap(), std::fs::read(&variant).unwrap());
    // Different seeds are different pictures (where the noise shows:
    // marble without turbulence is plain stripes).
    let seed = |k: u32| std::fs::read(dir.path().join(format!("m.seed{k}-scale1-turbulence2.png"))).unwrap();
    assert!(seed(0) != seed(1), "the seed changes the marble");
}

#[test]
fn the_plan_covers_variants_frames_and_bands_and_each_task_bakes_its_piece() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("led.png");
    let led = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/led-countdown.toml").display().to_string();
    let common = |extra: &[&str]| {
        let mut a = vec![
            led.clone(),
            "-o".into(),
            out.to_str().unwrap().into(),
            "--mapping".into(),
            "plane".into(),
            "--size".into(),
            "32x32".into(),
            "--frames".into(),
            "1..2".into(),
            "--sweep".into(),
            "1.digit_height=0.2..0.4:3".into(),
            "--tiles".into(),
            "2".into(),
        ];
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let run = |a: Vec<String>| bake(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let plan = run(common(&["--plan"]));
    ok(&plan);
    let lines: Vec<serde_json::Value> =
        String::from_utf8(plan.stdout).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines[0]["tasks"], 12, "3 variants × 2 frames × 2 bands");
    assert_eq!(lines.len(), 13);
    let last = &lines[12];
    assert_eq!((last["variant"].clone(), last["frame"].clone()), (2.into(), 2.into()));
    assert_eq!(last["sets"][0], "1.digit_height=0.4");
    assert!(last["output"].as_str().unwrap().ends_with("led.digit_height0.4.tile2of2.0002.png"), "{last}");
    // Every task writes the file its line names.
    for line in &lines[1..] {
        let k = line["task"].to_string();
        ok(&run(common(&["--task", &k])));
        assert!(Path::new(line["output"].as_str().unwrap()).is_file(), "task {k}");
    }
    // The manifest lists whole maps of every frame; the farm's last job writes it.
    ok(&run(common(&["--manifest"])));
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("led.manifest.json")).unwrap()).unwrap();
    let files = &manifest["variants"][1]["files"];
    assert_eq!(files.as_array().unwrap().len(), 2);
    assert!(files[1].as_str().unwrap().ends_with("led.digit_height0.3.0002.png"), "{files}");
}

#[test]
fn material_sets_sweep_too() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.png");
    ok(&bake(&[&marble(), "-o", out.to_str().unwrap(), "--size", "16x8", "--channel", "all", "--variants", "2"]));
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("m.manifest.json")).unwrap()).unwrap();
    let files = manifest["variants"][1]["files"].as_array().unwrap();
    assert_eq!(files.len(), 7, "every map of the set");
    assert!(files.iter().any(|f| f.as_str().unwrap().ends_with("m.seed1_height.exr")), "{files:?}");
    for f in files {
        assert!(Path::new(f.as_str().unwrap()).is_file());
    }
}

#[test]
fn bad_sweeps_are_refused_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.png");
    let o = out.to_str().unwrap();
    for bad in [
        vec!["--sweep", "1.scale=1..2"],
        vec!["--sweep", "1.scale=1..2:0"],
        vec!["--variants", "0"],
        // The second value is valid, the parameter is not: nothing bakes.
        vec!["--sweep", "1.scale=0.5..1:2", "--sweep", "1.bogus=0..1:2"],
        vec!["--manifest"],
    ] {
        let mut args = vec![marble(), "-o".to_string(), o.to_string(), "--size".into(), "8x8".into()];
        args.extend(bad.iter().map(|s| s.to_string()));
        let run = bake(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(run.status.code(), Some(2), "{bad:?}");
        let said = String::from_utf8_lossy(&run.stderr);
        assert_eq!(said.trim().lines().count(), 1, "{bad:?}: {said}");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "{bad:?} wrote something");
    }
}
