//! The farm recipes in `deploy/`: the Slurm scripts run here as a job
//! array would run them (each task with its SLURM_ARRAY_TASK_ID, a stand-in
//! `sbatch` recording the submissions), and the Kubernetes manifests carry
//! what an Indexed Job needs. No scheduler runs in this test.

use std::path::{Path, PathBuf};
use std::process::Command;

fn deploy(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../deploy").join(path)
}

fn preset(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets").join(name).display().to_string()
}

#[test]
fn the_slurm_array_scripts_bake_every_piece_and_stitch_every_frame() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("led.png");
    let script = |name: &str| {
        let mut c = Command::new("bash");
        c.arg(deploy(&format!("slurm/{name}")))
            .env("BAKE", env!("CARGO_BIN_EXE_bake"))
            .env("STITCH", env!("CARGO_BIN_EXE_stitch"))
            .env("PRESET", preset("led-countdown.toml"))
            .env("OUT", &out)
            .env("FRAMES", "1..2")
            .env("TILES", "2")
            .env("SIZE", "48x30")
            .env("EXTRA", "--mapping plane --fps 2");
        c
    };
    for task in 0..4 {
        let r = script("bake-array.sbatch").env("SLURM_ARRAY_TASK_ID", task.to_string()).output().unwrap();
        assert!(r.status.success(), "task {task}: {}", String::from_utf8_lossy(&r.stderr));
    }
    let r = script("stitch.sbatch").output().unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    for frame in [1, 2] {
        let whole = dir.path().join("whole.png");
        let r = Command::new(env!("CARGO_BIN_EXE_bake"))
            .args([&preset("led-countdown.toml"), "-o", whole.to_str().unwrap(), "--size", "48x30"])
            .args(["--frames", &format!("{frame}..{frame}"), "--mapping", "plane", "--fps", "2"])
            .output()
            .unwrap();
        assert!(r.status.success());
        let stitched = std::fs::read(dir.path().join(format!("led.{frame:04}.png"))).unwrap();
        assert!(stitched == std::fs::read(dir.path().join(format!("whole.{frame:04}.png"))).unwrap(), "frame {frame}");
    }
    // submit.sh sizes the array from the plan and makes the stitch wait.
    let bin = dir.path().join("bin");
    std::fs::create_dir(&bin).unwrap();
    let log = dir.path().join("sbatch.log");
    let fake = format!("#!/bin/sh\necho \"$@\" >> {}\necho 4242\n", log.display());
    std::fs::write(bin.join("sbatch"), fake).unwrap();
    Command::new("chmod").arg("+x").arg(bin.join("sbatch")).status().unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let r = script("submit.sh").env("PATH", path).output().unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let calls = std::fs::read_to_string(&log).unwrap();
    let lines: Vec<&str> = calls.lines().collect();
    assert!(lines[0].contains("--array=0-3") && lines[0].ends_with("bake-array.sbatch"), "{calls}");
    assert!(lines[1].contains("--dependency=afterok:4242") && lines[1].ends_with("stitch.sbatch"), "{calls}");
}

#[test]
fn the_kubernetes_manifests_describe_an_indexed_bake_and_its_stitch() {
    let read = |name: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(deploy(&format!("kubernetes/{name}"))).unwrap()).unwrap()
    };
    let bake = read("bake-job.json");
    assert_eq!((bake["apiVersion"].as_str(), bake["kind"].as_str()), (Some("batch/v1"), Some("Job")));
    let spec = &bake["spec"];
    assert_eq!(spec["completionMode"], "Indexed");
    let completions = spec["completions"].as_u64().unwrap();
    let container = &spec["template"]["spec"]["containers"][0];
    let args: Vec<&str> = container["args"].as_array().unwrap().iter().map(|a| a.as_str().unwrap()).collect();
    let at = args.iter().position(|a| *a == "--task-env").expect("the task index from the environment");
    assert_eq!(args[at + 1], "JOB_COMPLETION_INDEX");
    // Its completions are the plan's task count.
    let plan = Command::new(env!("CARGO_BIN_EXE_bake")).args(&args[..at]).arg("--plan").output().unwrap();
    let first = String::from_utf8(plan.stdout).unwrap().lines().next().unwrap_or_default().to_string();
    assert_eq!(first, format!("{{\"tasks\":{completions}}}"));
    assert_eq!(spec["template"]["spec"]["restartPolicy"], "Never");
    let stitch = read("stitch-job.json");
    assert_eq!(stitch["kind"], "Job");
    let env = stitch["spec"]["template"]["spec"]["containers"][0]["env"].as_array().unwrap();
    let value = |name: &str| env.iter().find(|e| e["name"] == name).and_then(|e| e["value"].as_str());
    assert_eq!(value("OUT"), Some("/maps/led.png"));
    assert_eq!(value("TILES"), Some("4"));
}
