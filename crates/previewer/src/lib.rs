//! Patina's previewer: the texture editor.
//!
//! Every parameter of every layer sits on a widget generated from its
//! `ParamSpec`; the preview renders coarse to fine on a worker thread and
//! restarts the moment anything changes. Presets, randomize, mutate, polish,
//! evolution and undo make exploring fast, as the chapter asks; the document
//! model (see [`editor`]) makes sure no edit is ever lost or written over a
//! shipped preset.
//!
//! The UI is a plain struct, [`PatinaApp`], drawn by [`PatinaApp::ui`], so
//! tests drive it with egui_kittest without a window.

mod allocator;
mod app;
mod background;
pub mod dialogs;
pub mod editor;
pub mod explore;
pub mod export;
mod file_browser;
mod gallery;
mod history;
mod layers;
pub mod library;
pub mod menu;
mod params;
mod pick_one;
mod plots;
mod polish;
mod preview;
pub mod session;
mod spline_editor;
mod thumbnails;
mod worker;

pub use app::PatinaApp;
pub use explore::{mutate, randomize};
pub use gallery::Gallery;
pub use worker::{FIRST_PASS_BUDGET, Mode, RenderWorker, RenderedPass, first_step_for};

use std::path::PathBuf;

/// Where the previewer finds presets and keeps the user's things.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Paths {
    /// The shipped presets (never written).
    pub shipped: PathBuf,
    /// The data folder: the user's presets (in `presets/`) and the session.
    /// None: nothing is kept between sessions.
    pub data: Option<PathBuf>,
}

impl Paths {
    /// The shipped presets and the platform's data folder for Patina.
    #[must_use]
    pub fn standard() -> Self {
        let data = directories::ProjectDirs::from("org", "Patina", "Patina").map(|d| d.data_dir().to_path_buf());
        Self { shipped: shipped_presets_dir(), data }
    }

    /// The user's own preset folder.
    #[must_use]
    pub fn user_presets(&self) -> Option<PathBuf> {
        self.data.as_ref().map(|d| d.join("presets"))
    }
}

/// The folder of presets shipped with Patina.
#[must_use]
pub fn shipped_presets_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../presets");
    dir.canonicalize().unwrap_or(dir)
}
