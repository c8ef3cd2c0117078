//! What the command-line tests share: running the built `bake` and finding
//! the shipped presets.

// Each test file is its own crate and uses some of these.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// `bake ARGS...`, run to the end.
pub fn bake(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bake")).args(args).output().expect("bake runs")
}

/// The path of shipped preset `name` ("marble.toml").
pub fn preset(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets").join(name).display().to_string()
}

/// `bake PRESET -o OUT --size SIZE MORE...` for shipped preset `name`.
pub fn bake_preset(name: &str, out: &Path, size: &str, more: &[&str]) -> Output {
    let mut args = vec![preset(name), "-o".into(), out.display().to_string(), "--size".into(), size.into()];
    args.extend(more.iter().map(|a| a.to_string()));
    Command::new(env!("CARGO_BIN_EXE_bake")).args(&args).output().expect("bake runs")
}

/// What a run wrote to its standard error.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}
