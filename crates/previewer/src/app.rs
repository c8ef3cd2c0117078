//! The editor window: its state, how it starts (from a file, a session or
//! nothing) and what tests and the session read of it. Each panel lives in
//! its own module; `frame` lays them out and draws the dialogs, `commands`
//! carries out what they ask.

use std::path::PathBuf;

use eframe::egui;
use texcore::render::Geometry;
use texcore::{BumpMethod, Material, SplitMix64};

use crate::Paths;
use crate::dialogs::SaveAsDialog;
use crate::editor::{Document, Editor, blank_material};
use crate::export::{ExportWindow, default_export_dir};
use crate::gallery::Gallery;
use crate::library::Library;
use crate::params::Locks;
use crate::plots::Plots;
use crate::polish::Polish;
use crate::preview::Preview;
use crate::session::{Session, restore};

mod commands;
mod frame;

/// What waits for the answer about unsaved changes (or for Save as).
#[derive(Clone, Debug, PartialEq)]
enum Pending {
    Open(PathBuf),
    New,
    Quit,
}

impl Pending {
    fn doing(&self) -> String {
        match self {
            Pending::Open(p) => {
                format!("opening {}", p.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned()))
            }
            Pending::New => "starting a new material".into(),
            Pending::Quit => "quitting".into(),
        }
    }
}

/// Seconds between automatic session saves (only when something changed).
const AUTOSAVE_SECONDS: f64 = 5.0;

/// The previewer application.
pub struct PatinaApp {
    editor: Editor,
    preview: Preview,
    locks: Locks,
    rng: SplitMix64,
    beyond: f32,
    zoom: f32,
    /// The widget with keyboard focus last frame (a change ends a typed
    /// value's undo step).
    focused: Option<egui::Id>,
    messages: Vec<String>,
    polish: Option<Polish>,
    plots: Plots,
    library: Library,
    gallery: Option<Gallery>,
    export: ExportWindow,
    save_as: Option<(SaveAsDialog, Option<Pending>)>,
    unsaved: Option<Pending>,
    paths: Paths,
    session_written: String,
    last_autosave: f64,
    title: String,
    closing: bool,
    repaint: Option<egui::Context>,
}

impl PatinaApp {
    /// An editor on `material` (from `path`, if any), with no data folder
    /// (nothing is saved between sessions). `ctx` is asked to repaint as
    /// render passes arrive.
    #[must_use]
    pub fn new(material: Material, path: Option<PathBuf>, ctx: Option<egui::Context>) -> Self {
        let paths = Paths { shipped: crate::shipped_presets_dir(), data: None };
        let doc = Document { material, file: path, shipped: false, selected: 0 };
        Self::with_document(doc, paths, ctx, Vec::new(), None)
    }

    /// The editor as a user starts it: the preset at `file` if given, else
    /// the last session (unsaved changes included), else the default preset.
    #[must_use]
    pub fn start(paths: Paths, file: Option<PathBuf>, ctx: Option<egui::Context>) -> Self {
        let restored = paths.data.as_deref().map(restore).unwrap_or_default();
        let mut messages = restored.problems;
        let default_doc = |messages: &mut Vec<String>| {
            let path = paths.shipped.join("marble.toml");
            match texcore::load_preset(&path) {
                Ok(p) => Document { material: p.material, file: Some(path), shipped: true, selected: 0 },
                Err(e) => {
                    messages.push(e.to_string());
                    Document::untitled(blank_material())
                }
            }
        };
        let mut session = restored.session;
        let doc = match (file, restored.material, &session) {
            (Some(p), _, _) => match texcore::load_preset(&p) {
                Ok(parsed) => {
                    messages.extend(parsed.notes);
                    // A preset opened by name shows on the shape it asks for.
                    if let (Some(s), Some(shape)) = (session.as_mut(), parsed.material.preview) {
                        s.geometry = shape.name().to_string();
                    }
                    Document { material: parsed.material, file: Some(p), shipped: false, selected: 0 }
                }
                Err(e) => {
                    messages.push(e.to_string());
                    default_doc(&mut messages)
                }
            },
            (None, Some(material), Some(s)) => {
                Document { material, file: s.path.clone(), shipped: false, selected: s.selected }
            }
            (None, _, _) => default_doc(&mut messages),
        };
        Self::with_document(doc, paths, ctx, messages, session)
    }

    fn with_document(
        doc: Document,
        paths: Paths,
        ctx: Option<egui::Context>,
        messages: Vec<String>,
        session: Option<Session>,
    ) -> Self {
        let geometry = doc.material.preview.unwrap_or_default();
        let mut folders = vec![(paths.shipped.clone(), false)];
        if let Some(user) = paths.user_presets() {
            folders.push((user, true));
        }
        let mut app = Self {
            editor: Editor::new(doc, &paths.shipped),
            preview: Preview::new(geometry, ctx.clone()),
            locks: Locks::new(),
            rng: SplitMix64::new(0x5eed),
            beyond: 0.0,
            zoom: 1.0,
            focused: None,
            messages,
            polish: None,
            plots: Plots::default(),
            library: Library::new(folders),
            gallery: None,
            export: ExportWindow::new(&default_export_dir().join("patina-map.png")),
            save_as: None,
            unsaved: None,
            paths,
            session_written: String::new(),
            last_autosave: 0.0,
            title: String::new(),
            closing: false,
            repaint: ctx,
        };
        if let Some(s) = session {
            let scene = &mut app.preview.scene;
            scene.geometry = Geometry::from_name(&s.geometry).unwrap_or_default();
            scene.view = if s.map_view {
                texcore::render::View::Map(texcore::render::MapView { tiled: s.tiled, ..Default::default() })
            } else {
                texcore::render::View::Shape
            };
            scene.channel =
                texcore::render::Channel::ALL.into_iter().find(|c| c.name() == s.channel).unwrap_or_default();
            scene.light.direction = texcore::glam::Vec3::from_array(s.light);
            scene.time = s.time;
            scene.bump = if s.naive_bump { BumpMethod::Unprojected } else { BumpMethod::SurfaceGradient };
            app.beyond = s.beyond;
            app.zoom = s.zoom;
        }
        app.session_written = app.session().to_toml();
        app
    }

    /// The editor as eframe starts it (see [`PatinaApp::start`]).
    #[must_use]
    pub fn from_creation_context(cc: &eframe::CreationContext<'_>, path: Option<PathBuf>) -> Self {
        let app = Self::start(Paths::standard(), path, Some(cc.egui_ctx.clone()));
        cc.egui_ctx.set_zoom_factor(app.zoom);
        app
    }

    /// What the next session restores.
    #[must_use]
    pub fn session(&self) -> Session {
        let doc = self.editor.doc();
        let scene = &self.preview.scene;
        Session {
            preset_text: texcore::preset_to_toml(&doc.material),
            path: doc.file.clone(),
            selected: doc.selected,
            geometry: scene.geometry.name().into(),
            map_view: matches!(scene.view, texcore::render::View::Map(_)),
            tiled: matches!(scene.view, texcore::render::View::Map(m) if m.tiled),
            channel: scene.channel.name().into(),
            light: scene.light.direction.to_array(),
            time: scene.time,
            naive_bump: scene.bump == BumpMethod::Unprojected,
            beyond: self.beyond,
            zoom: self.zoom,
        }
    }

    /// Writes the session now (when there is a data folder and it changed).
    pub fn save_session(&mut self) {
        let Some(dir) = self.paths.data.clone() else { return };
        let session = self.session();
        let text = session.to_toml();
        if text == self.session_written {
            return;
        }
        match session.save(&dir) {
            Ok(()) => self.session_written = text,
            Err(e) => self.messages.push(format!("the session could not be saved: {e}")),
        }
    }

    /// The editor's document model (for tests and the title bar).
    #[must_use]
    pub fn editor(&self) -> &Editor {
        &self.editor
    }

    /// The editor's document model, for changes made as the panels make them.
    pub fn editor_mut(&mut self) -> &mut Editor {
        &mut self.editor
    }

    /// The material being edited.
    #[must_use]
    pub fn material(&self) -> &Material {
        self.editor.material()
    }

    /// The render generation last requested.
    #[must_use]
    pub fn generation(&self) -> u64 {
        self.preview.generation()
    }

    /// The preview's scene (shape, light, time), as its controls set it.
    pub fn scene_mut(&mut self) -> &mut texcore::render::Scene {
        &mut self.preview.scene
    }

    /// The side in pixels the preview renders at (the panel's physical size).
    #[must_use]
    pub fn preview_size(&self) -> usize {
        self.preview.size()
    }

    /// The preview image's side on screen, in points.
    #[must_use]
    pub fn preview_side(&self) -> f32 {
        self.preview.side()
    }

    /// The generation of the image on screen, and its last pass.
    #[must_use]
    pub fn shown(&self) -> (u64, Option<texcore::render::PassReport>) {
        self.preview.shown()
    }

    /// Messages (errors, notes) on screen.
    #[must_use]
    pub fn messages(&self) -> &[String] {
        &self.messages
    }

    /// The locked (layer, parameter) pairs.
    pub fn locks_mut(&mut self) -> &mut Locks {
        &mut self.locks
    }

    /// The evolution gallery, when it is open.
    #[must_use]
    pub fn gallery(&self) -> Option<&Gallery> {
        self.gallery.as_ref()
    }

    /// The Export window.
    pub fn export_window(&mut self) -> &mut ExportWindow {
        &mut self.export
    }

    /// Whether the app has agreed to close.
    #[must_use]
    pub fn closing(&self) -> bool {
        self.closing
    }
}
