//! The editor window: the panels, the dialogs, and the commands that tie
//! them to the document. Each panel lives in its own module; this one lays
//! them out and carries out what they ask.

use std::path::{Path, PathBuf};

use eframe::egui::{self, Color32, Ui, ViewportCommand};
use texcore::render::Geometry;
use texcore::{BumpMethod, Material, SplitMix64};

use crate::dialogs::{SaveAsChoice, SaveAsDialog, UnsavedChoice, unsaved_changes_ui};
use crate::editor::{Document, Editor, SaveError, blank_material};
use crate::export::{ExportWindow, Outcome, default_export_dir, outcome_ui};
use crate::gallery::{Action, Gallery};
use crate::library::Library;
use crate::menu::{Command, MenuState, menu_bar, pressed_shortcut};
use crate::params::{Locks, params_panel};
use crate::polish::Polish;
use crate::preview::Preview;
use crate::session::{Session, restore};
use crate::{Paths, explore, layers, plots};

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
    messages: Vec<String>,
    polish: Option<Polish>,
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
        let doc = match (file, restored.material, &restored.session) {
            (Some(p), _, _) => match texcore::load_preset(&p) {
                Ok(parsed) => {
                    messages.extend(parsed.notes);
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
        Self::with_document(doc, paths, ctx, messages, restored.session)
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
            messages,
            polish: None,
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

    /// The side in pixels the preview renders at (the panel's physical size).
    #[must_use]
    pub fn preview_size(&self) -> usize {
        self.preview.size()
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

    /// Carries out a command (as the menus and shortcuts do).
    pub fn run(&mut self, command: Command) {
        let ctx = self.repaint.clone();
        match command {
            Command::New => self.ask_then(Pending::New),
            Command::Save => self.save(None),
            Command::SaveAs => self.save_as = Some((SaveAsDialog::new(self.editor.doc()), None)),
            Command::Export => self.export.open_for(&self.editor.doc().name(), self.preview.scene.time),
            Command::Quit => self.ask_then(Pending::Quit),
            Command::Undo => self.editor.undo(),
            Command::Redo => self.editor.redo(),
            Command::Randomize => {
                let mut m = self.editor.material().clone();
                explore::randomize(&mut m, &self.locks, &mut self.rng, self.beyond);
                self.editor.replace_material(m, "randomize");
            }
            Command::Mutate => {
                let mut m = self.editor.material().clone();
                explore::mutate(&mut m, &self.locks, &mut self.rng);
                self.editor.replace_material(m, "mutate");
            }
            Command::Evolve => {
                self.gallery = match self.gallery {
                    Some(_) => None,
                    None => Some(Gallery::new(self.editor.material(), &self.locks, self.rng.next_u64(), ctx)),
                };
            }
            Command::Polish => {
                self.polish = match self.polish {
                    Some(_) => None,
                    None => {
                        let doc = self.editor.doc();
                        Some(Polish::new(&doc.material, doc.selected, 0, self.preview.scene, ctx.as_ref()))
                    }
                };
            }
        }
    }

    /// Does `then` now, or first asks about unsaved changes.
    fn ask_then(&mut self, then: Pending) {
        if self.editor.is_dirty() {
            self.unsaved = Some(then);
        } else {
            self.proceed(then);
        }
    }

    fn proceed(&mut self, pending: Pending) {
        match pending {
            Pending::Open(path) => match self.editor.open(&path) {
                Ok(notes) => {
                    self.messages.extend(notes);
                    if let Some(g) = self.editor.material().preview {
                        self.preview.scene.geometry = g;
                    }
                    self.polish = None;
                }
                Err(e) => self.messages.push(e.to_string()),
            },
            Pending::New => self.editor.new_document(),
            Pending::Quit => {
                self.closing = true;
                if let Some(ctx) = &self.repaint {
                    ctx.send_viewport_cmd(ViewportCommand::Close);
                }
            }
        }
    }

    /// Opens the preset at `path` (asking first about unsaved changes).
    pub fn open(&mut self, path: &Path) {
        self.ask_then(Pending::Open(path.to_path_buf()));
    }

    /// Save; for shipped and untitled documents, the Save as dialog (and
    /// `then` after it).
    fn save(&mut self, then: Option<Pending>) {
        match self.editor.save() {
            Ok(path) => {
                self.messages.push(format!("saved {}", path.display()));
                self.library.rescan(self.repaint.as_ref());
                if let Some(p) = then {
                    self.proceed(p);
                }
            }
            Err(SaveError::NeedsName) => self.save_as = Some((SaveAsDialog::new(self.editor.doc()), then)),
            Err(e) => self.messages.push(e.to_string()),
        }
    }

    /// Draws the whole editor.
    pub fn ui(&mut self, ui: &mut Ui) {
        let ctx = ui.ctx().clone();
        self.zoom = ctx.zoom_factor();
        self.preview.receive_passes(&ctx);
        self.preview.advance_time(ui);
        // Escape closes an open picker or menu first, then a dialog.
        if egui::Popup::is_any_open(&ctx) && ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::Escape))
        {
            egui::Popup::close_all(&ctx);
        }
        if let Some(command) = pressed_shortcut(&ctx) {
            self.run(command);
        }
        egui::Panel::top("menu").show(ui, |ui| {
            let state = MenuState {
                can_undo: self.editor.can_undo(),
                can_redo: self.editor.can_redo(),
                evolving: self.gallery.is_some(),
                polishing: self.polish.is_some(),
                beyond: &mut self.beyond,
            };
            if let Some(command) = menu_bar(ui, state) {
                self.run(command);
            }
        });
        egui::Panel::bottom("status").show(ui, |ui| self.status_line(ui));
        egui::Panel::left("layers").resizable(true).default_size(250.0).show(ui, |ui| self.left_panel(ui));
        egui::Panel::right("params").resizable(true).default_size(380.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| self.right_panel(ui));
        });
        egui::CentralPanel::default().show(ui, |ui| self.central_panel(ui));
        self.dialogs(&ctx);
        self.window_state(&ctx);
        self.preview.request_if_changed(self.editor.material());
    }

    fn left_panel(&mut self, ui: &mut Ui) {
        let half = ui.available_height() * 0.45;
        egui::ScrollArea::vertical().id_salt("layer-stack").max_height(half).show(ui, |ui| {
            layers::layers_panel(ui, &mut self.editor);
        });
        ui.separator();
        ui.heading("Preset library");
        egui::ScrollArea::vertical().id_salt("library").show(ui, |ui| {
            if let Some(path) = self.library.show(ui) {
                self.open(&path);
            }
        });
    }

    fn right_panel(&mut self, ui: &mut Ui) {
        if let Some(polish) = &mut self.polish {
            if let Some(next) = polish.ui(ui, &mut self.editor, self.preview.scene) {
                self.polish = Some(next);
            }
            ui.separator();
        }
        params_panel(ui, &mut self.editor, &mut self.locks);
        if let Some(layer) = self.editor.doc().selected_layer() {
            ui.separator();
            plots::layer_plots(ui, layer);
            if texcore::find_texture(&layer.texture).is_some_and(|t| t.animated()) {
                ui.label("This texture changes with time: press Play under the preview.");
            }
        }
    }

    fn central_panel(&mut self, ui: &mut Ui) {
        let Some(gallery) = &mut self.gallery else {
            self.preview.ui(ui);
            return;
        };
        match gallery.ui(ui) {
            Some(Action::Open(m)) => {
                self.editor.replace_material(m, "evolve");
                self.gallery = None;
            }
            Some(Action::Close) => self.gallery = None,
            None => {}
        }
    }

    fn dialogs(&mut self, ctx: &egui::Context) {
        if let Some(outcome) = self.export.ui(ctx, self.editor.material()) {
            self.messages.push(match &outcome {
                Outcome::Written(p) => format!("exported {}", p.display()),
                Outcome::Cancelled => "export cancelled; nothing was written".into(),
                Outcome::Failed(e) => format!("export failed, nothing was written: {e}"),
            });
        }
        if let Some((dialog, _)) = &mut self.save_as
            && let Some(choice) = dialog.ui(ctx, self.paths.user_presets().as_deref())
        {
            let then = self.save_as.take().and_then(|(_, then)| then);
            if let SaveAsChoice::Save { path, name, description } = choice {
                match self.editor.save_as(&path, &name, &description) {
                    Ok(()) => {
                        self.messages.push(format!("saved {}", path.display()));
                        self.library.rescan(Some(ctx));
                        if let Some(p) = then {
                            self.proceed(p);
                        }
                    }
                    Err(e) => self.messages.push(e.to_string()),
                }
            }
        }
        if let Some(pending) = self.unsaved.clone()
            && let Some(choice) = unsaved_changes_ui(ctx, &self.editor.doc().name(), &pending.doing())
        {
            self.unsaved = None;
            match choice {
                UnsavedChoice::Save => self.save(Some(pending)),
                UnsavedChoice::Discard => {
                    self.editor.revert();
                    self.proceed(pending);
                }
                UnsavedChoice::Cancel => {}
            }
        }
    }

    /// The title bar, the close button, the session.
    fn window_state(&mut self, ctx: &egui::Context) {
        let title = self.editor.title();
        if title != self.title {
            ctx.send_viewport_cmd(ViewportCommand::Title(title.clone()));
            self.title = title;
        }
        if ctx.input(|i| i.viewport().close_requested()) && !self.closing {
            if self.editor.is_dirty() {
                ctx.send_viewport_cmd(ViewportCommand::CancelClose);
                self.unsaved = Some(Pending::Quit);
            } else {
                self.closing = true;
            }
        }
        let now = ctx.input(|i| i.time);
        if now - self.last_autosave >= AUTOSAVE_SECONDS {
            self.last_autosave = now;
            self.save_session();
        }
    }

    fn status_line(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            ui.label(self.preview.status());
            if let Some(p) = &self.editor.doc().file {
                ui.label(p.display().to_string());
            }
            if let Some(outcome @ Outcome::Written(_)) = self.export.outcome() {
                outcome_ui(ui, outcome);
            }
        });
        let mut dismiss = None;
        for (i, m) in self.messages.iter().enumerate().rev().take(3) {
            ui.horizontal(|ui| {
                ui.colored_label(Color32::from_rgb(230, 180, 80), m);
                if ui.small_button("Dismiss").clicked() {
                    dismiss = Some(i);
                }
            });
        }
        if let Some(i) = dismiss {
            self.messages.remove(i);
        }
    }
}

impl eframe::App for PatinaApp {
    fn ui(&mut self, ui: &mut Ui, _frame: &mut eframe::Frame) {
        PatinaApp::ui(self, ui);
    }

    fn on_exit(&mut self, _gl: Option<&eframe::glow::Context>) {
        self.save_session();
    }
}
