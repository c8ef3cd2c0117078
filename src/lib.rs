//! Helpers shared by Patina's end-to-end tests in `tests/`.

use std::path::PathBuf;

/// The workspace root (where `presets/` and `Cargo.toml` live).
#[must_use]
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}
