//! Patina's previewer: the texture editor.
//!
//! Every parameter of every layer sits on a widget generated from its
//! `ParamSpec`; the preview renders coarse to fine on a worker thread and
//! restarts the moment anything changes. Presets, randomize, mutate, polish
//! and undo make exploring fast, as the chapter asks.
//!
//! The UI is a plain struct, [`PatinaApp`], drawn by [`PatinaApp::ui`], so
//! tests drive it with egui_kittest without a window.

mod app;
mod explore;
mod gallery;
mod history;
mod library;
mod params_ui;
mod plots;
mod spline_editor;
mod worker;

pub use app::{AppState, PatinaApp};
pub use explore::{mutate, randomize};
pub use gallery::Gallery;
pub use history::History;
pub use worker::{RenderWorker, RenderedPass};

use std::path::PathBuf;

/// The folder of presets shipped with Patina.
#[must_use]
pub fn shipped_presets_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../presets");
    dir.canonicalize().unwrap_or(dir)
}

/// The user's own preset folder, in the platform's data directory.
#[must_use]
pub fn user_presets_dir() -> Option<PathBuf> {
    directories::ProjectDirs::from("org", "Patina", "Patina").map(|d| d.data_dir().join("presets"))
}
