//! `bake`: bakes Patina presets into image maps.
//!
//! The full command line (DESIGN.md) arrives with presets; until then the
//! binary explains itself and exits with status 2, so scripts fail loudly.

use std::process::ExitCode;

fn main() -> ExitCode {
    eprintln!("bake: preset baking is not available in this build yet (texcore {})", env!("CARGO_PKG_VERSION"));
    ExitCode::from(2)
}
