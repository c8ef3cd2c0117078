//! The editor: layer stack, parameters, preview, exploration tools.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, channel};

use eframe::egui::{self, Button, Color32, ColorImage, Slider, TextureHandle, TextureOptions, Ui};
use serde::{Deserialize, Serialize};
use texcore::glam::Vec3;
use texcore::render::{Geometry, PassReport, Scene, render_thumbnails};
use texcore::{BumpMethod, Layer, Material, ParamKind, SplitMix64, find_texture, registry};

use crate::gallery::{Action, Gallery};
use crate::history::History;
use crate::library::Library;
use crate::params_ui::param_row;
use crate::worker::RenderWorker;
use crate::{explore, plots, shipped_presets_dir, user_presets_dir};

/// What is remembered between sessions.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default)]
pub struct AppState {
    /// The material being edited, as preset text.
    pub preset_text: String,
    /// Where it was loaded from or saved to.
    pub path: Option<PathBuf>,
    /// The selected layer.
    pub selected: usize,
    /// Preview shape name.
    pub geometry: String,
    /// Direction toward the light.
    pub light: [f32; 3],
    /// Animation time.
    pub time: f32,
    /// Show the unprojected bump mapping instead of the correct one.
    pub naive_bump: bool,
    /// How far randomize may go beyond the suggested ranges (0 to 1).
    pub beyond: f32,
}

impl Default for AppState {
    fn default() -> Self {
        Self {
            preset_text: String::new(),
            path: None,
            selected: 0,
            geometry: "sphere".into(),
            light: texcore::render::Light::default().direction.to_array(),
            time: 0.0,
            naive_bump: false,
            beyond: 0.0,
        }
    }
}

/// Polish mode (the chapter's "polish" step): each parameter in turn, the
/// current value beside a step up and a step down; the user keeps the best.
struct Polish {
    /// Index into the selected layer's numeric parameters.
    param: usize,
    candidates: Vec<Material>,
    thumbs: Vec<Option<TextureHandle>>,
    incoming: Option<Receiver<(usize, ColorImage)>>,
}

/// The previewer application.
pub struct PatinaApp {
    material: Material,
    path: Option<PathBuf>,
    selected: usize,
    scene: Scene,
    worker: RenderWorker,
    requested: Option<(Material, Scene)>,
    texture: Option<TextureHandle>,
    last_pass: Option<PassReport>,
    shown_generation: u64,
    history: History,
    locks: BTreeSet<(usize, String)>,
    rng: SplitMix64,
    messages: Vec<String>,
    playing: bool,
    beyond: f32,
    polish: Option<Polish>,
    library: Option<Library>,
    save_as_name: String,
    preview_size: usize,
    export: ExportForm,
    gallery: Option<Gallery>,
}

/// The export form: bake the current material through the bake library.
struct ExportForm {
    path: String,
    size: (usize, usize),
    mapping: usize,
    channel: usize,
    samples: u32,
    running: Option<Receiver<String>>,
}

impl Default for ExportForm {
    fn default() -> Self {
        let dir = user_presets_dir()
            .and_then(|d| d.parent().map(|p| p.join("exports")))
            .unwrap_or_else(|| PathBuf::from("."));
        Self {
            path: dir.join("patina-map.png").display().to_string(),
            size: (2048, 1024),
            mapping: 0,
            channel: 0,
            samples: 2,
            running: None,
        }
    }
}

const EXPORT_MAPPINGS: [&str; 3] = ["sphere", "cylinder", "plane"];
const EXPORT_CHANNELS: [&str; 5] = ["color", "height", "normal", "emission", "opacity"];

/// The preset the previewer opens first.
#[must_use]
pub fn default_preset() -> PathBuf {
    shipped_presets_dir().join("marble.toml")
}

impl PatinaApp {
    /// An editor on `material` (from `path`, if any). `ctx` is asked to
    /// repaint as render passes arrive.
    #[must_use]
    pub fn new(material: Material, path: Option<PathBuf>, ctx: Option<egui::Context>) -> Self {
        let geometry = material.preview.unwrap_or_default();
        Self {
            material,
            path,
            selected: 0,
            scene: Scene { geometry, ..Scene::default() },
            worker: RenderWorker::spawn(ctx),
            requested: None,
            texture: None,
            last_pass: None,
            shown_generation: 0,
            history: History::default(),
            locks: BTreeSet::new(),
            rng: SplitMix64::new(0x5eed),
            messages: Vec::new(),
            playing: false,
            beyond: 0.0,
            polish: None,
            library: None,
            save_as_name: String::new(),
            preview_size: 512,
            export: ExportForm::default(),
            gallery: None,
        }
    }

    /// The editor as eframe starts it: the preset at `path` if given, else
    /// the last session, else the default preset.
    #[must_use]
    pub fn from_creation_context(cc: &eframe::CreationContext<'_>, path: Option<PathBuf>) -> Self {
        let saved: Option<AppState> = cc.storage.and_then(|s| eframe::get_value(s, eframe::APP_KEY));
        let mut messages = Vec::new();
        let (material, from, state) = match path {
            Some(p) => match texcore::load_preset(&p) {
                Ok(parsed) => (parsed.material, Some(p), None),
                Err(e) => {
                    messages.push(e.to_string());
                    (load_or_empty(&default_preset(), &mut messages), Some(default_preset()), None)
                }
            },
            None => match saved.as_ref().map(|s| texcore::parse_preset(&s.preset_text, "last session")) {
                Some(Ok(parsed)) => (parsed.material, saved.as_ref().and_then(|s| s.path.clone()), saved),
                _ => (load_or_empty(&default_preset(), &mut messages), Some(default_preset()), None),
            },
        };
        let mut app = Self::new(material, from, Some(cc.egui_ctx.clone()));
        app.messages = messages;
        if let Some(s) = state {
            app.selected = s.selected;
            app.scene.geometry = Geometry::from_name(&s.geometry).unwrap_or_default();
            app.scene.light.direction = Vec3::from_array(s.light).try_normalize().unwrap_or(app.scene.light.direction);
            app.scene.time = s.time;
            app.scene.bump = if s.naive_bump { BumpMethod::Unprojected } else { BumpMethod::SurfaceGradient };
            app.beyond = s.beyond;
        }
        app
    }

    /// What the next session restores.
    #[must_use]
    pub fn state(&self) -> AppState {
        AppState {
            preset_text: texcore::preset_to_toml(&self.material),
            path: self.path.clone(),
            selected: self.selected,
            geometry: self.scene.geometry.name().into(),
            light: self.scene.light.direction.to_array(),
            time: self.scene.time,
            naive_bump: self.scene.bump == BumpMethod::Unprojected,
            beyond: self.beyond,
        }
    }

    /// The material being edited.
    #[must_use]
    pub fn material(&self) -> &Material {
        &self.material
    }

    /// The render generation last requested.
    #[must_use]
    pub fn generation(&self) -> u64 {
        self.worker.generation()
    }

    /// The generation of the image on screen, and its last pass.
    #[must_use]
    pub fn shown(&self) -> (u64, Option<PassReport>) {
        (self.shown_generation, self.last_pass)
    }

    /// Messages (errors, notes) on screen.
    #[must_use]
    pub fn messages(&self) -> &[String] {
        &self.messages
    }

    /// The locked (layer, parameter) pairs.
    pub fn locks_mut(&mut self) -> &mut BTreeSet<(usize, String)> {
        &mut self.locks
    }

    /// Replaces the material as one undoable change.
    pub fn set_material(&mut self, material: Material, what: &str) {
        if material != self.material {
            self.history.record(&self.material, what, false);
            self.material = material;
            self.selected = self.selected.min(self.material.layers.len().saturating_sub(1));
        }
    }

    /// Undoes the last change.
    pub fn undo(&mut self) {
        if let Some(m) = self.history.undo(&self.material) {
            self.material = m;
        }
    }

    /// Redoes the last undone change.
    pub fn redo(&mut self) {
        if let Some(m) = self.history.redo(&self.material) {
            self.material = m;
        }
    }

    /// Varies every unlocked parameter wildly.
    pub fn randomize(&mut self) {
        let mut m = self.material.clone();
        explore::randomize(&mut m, &self.locks, &mut self.rng, self.beyond);
        self.set_material(m, "randomize");
    }

    /// Takes a small random step.
    pub fn mutate(&mut self) {
        let mut m = self.material.clone();
        explore::mutate(&mut m, &self.locks, &mut self.rng);
        self.set_material(m, "mutate");
    }

    /// Saves to `path` atomically; errors appear in the app.
    pub fn save_to(&mut self, path: &Path) -> bool {
        if let Some(dir) = path.parent()
            && let Err(e) = std::fs::create_dir_all(dir)
        {
            self.messages.push(format!("{}: {e}", dir.display()));
            return false;
        }
        match texcore::save_preset(&self.material, path) {
            Ok(()) => {
                self.path = Some(path.to_path_buf());
                self.messages.push(format!("saved {}", path.display()));
                self.library = None; // rescan, the new file may be new
                true
            }
            Err(e) => {
                self.messages.push(format!("save failed, nothing was overwritten: {e}"));
                false
            }
        }
    }

    /// Loads the preset at `path`; a failure keeps the current material.
    pub fn load_from(&mut self, path: &Path) -> bool {
        match texcore::load_preset(path) {
            Ok(parsed) => {
                if let Some(g) = parsed.material.preview {
                    self.scene.geometry = g;
                }
                self.set_material(parsed.material, "load");
                self.path = Some(path.to_path_buf());
                self.messages.extend(parsed.notes);
                true
            }
            Err(e) => {
                self.messages.push(e.to_string());
                false
            }
        }
    }

    /// Starts a render when anything it depends on changed.
    fn request_if_changed(&mut self) {
        let wanted = (self.material.clone(), self.scene);
        if self.requested.as_ref() != Some(&wanted) {
            self.worker.request(&self.material, self.scene, self.preview_size);
            self.requested = Some(wanted);
        }
    }

    /// Uploads the newest pass that has arrived (never waits).
    fn receive_passes(&mut self, ctx: &egui::Context) {
        if let Some(pass) = self.worker.latest() {
            // Coarse passes are blocks of one sample: show them as blocks.
            let filter = if pass.report.step > 1 { TextureOptions::NEAREST } else { TextureOptions::LINEAR };
            match &mut self.texture {
                Some(t) => t.set(pass.image, filter),
                None => self.texture = Some(ctx.load_texture("preview", pass.image, filter)),
            }
            self.shown_generation = pass.generation;
            self.last_pass = Some(pass.report);
        }
    }

    /// Draws the whole editor.
    pub fn ui(&mut self, ui: &mut Ui) {
        let ctx = ui.ctx().clone();
        self.receive_passes(&ctx);
        if self.playing {
            self.scene.time += ui.input(|i| i.stable_dt).min(0.1);
            ctx.request_repaint();
        }
        self.shortcuts(ui);
        egui::Panel::top("menu").show(ui, |ui| self.menu_bar(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status_line(ui));
        egui::Panel::left("layers").resizable(true).default_size(250.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                self.layers_panel(ui);
                ui.separator();
                ui.collapsing("Preset library", |ui| self.library_panel(ui));
            });
        });
        egui::Panel::right("params").resizable(true).default_size(380.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| self.params_panel(ui));
        });
        egui::CentralPanel::default().show(ui, |ui| {
            if self.gallery.is_some() {
                self.gallery_panel(ui);
            } else {
                self.preview_panel(ui);
            }
        });
        self.request_if_changed();
    }

    fn shortcuts(&mut self, ui: &Ui) {
        let (undo, redo) = ui.input_mut(|i| {
            let redo = i.consume_key(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z);
            (i.consume_key(egui::Modifiers::COMMAND, egui::Key::Z), redo)
        });
        if redo {
            self.redo();
        } else if undo {
            self.undo();
        }
    }

    fn menu_bar(&mut self, ui: &mut Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                let save_target = self.path.clone().filter(|p| !p.starts_with(shipped_presets_dir()));
                if ui
                    .add_enabled(save_target.is_some(), Button::new("Save"))
                    .on_hover_text("Save over the preset's own file")
                    .clicked()
                    && let Some(p) = save_target
                {
                    self.save_to(&p);
                    ui.close();
                }
                ui.horizontal(|ui| {
                    ui.add(
                        egui::TextEdit::singleline(&mut self.save_as_name)
                            .hint_text("new preset name")
                            .desired_width(140.0),
                    );
                    let can = !self.save_as_name.trim().is_empty();
                    if ui
                        .add_enabled(can, Button::new("Save as"))
                        .on_hover_text("Save into your preset folder")
                        .clicked()
                    {
                        if let Some(dir) = user_presets_dir() {
                            let file: String = self
                                .save_as_name
                                .trim()
                                .chars()
                                .map(|c| if c.is_alphanumeric() || c == '-' { c } else { '-' })
                                .collect();
                            self.material.name = self.save_as_name.trim().to_string();
                            self.save_to(&dir.join(format!("{file}.toml")));
                        } else {
                            self.messages.push("no data directory on this system to save into".into());
                        }
                        ui.close();
                    }
                });
            });
            ui.menu_button("Export", |ui| self.export_ui(ui));
            ui.menu_button("Edit", |ui| {
                if ui.add_enabled(self.history.can_undo(), Button::new("Undo")).clicked() {
                    self.undo();
                }
                if ui.add_enabled(self.history.can_redo(), Button::new("Redo")).clicked() {
                    self.redo();
                }
            });
            if ui.button("Randomize").on_hover_text("Vary every unlocked parameter wildly").clicked() {
                self.randomize();
            }
            ui.add(Slider::new(&mut self.beyond, 0.0..=1.0).text("beyond range"))
                .on_hover_text("How far randomize may go past the suggested ranges");
            if ui.button("Mutate").on_hover_text("A small random step from here").clicked() {
                self.mutate();
            }
            if ui
                .button(if self.gallery.is_some() { "Stop evolving" } else { "Evolve" })
                .on_hover_text("A gallery of variants that learns from your picks")
                .clicked()
            {
                self.gallery = match self.gallery {
                    Some(_) => None,
                    None => Some(Gallery::new(&self.material, &self.locks, self.rng.next_u64())),
                };
            }
            let polishing = self.polish.is_some();
            if ui
                .button(if polishing { "Stop polishing" } else { "Polish" })
                .on_hover_text("Try each parameter a little up and down, keep the best")
                .clicked()
            {
                self.polish = if polishing { None } else { Some(self.polish_step(0)) };
            }
        });
    }

    /// Bakes the current material to a file on a background thread, through
    /// the same code as the `bake` binary.
    pub fn export_to(
        &mut self,
        path: PathBuf,
        mapping: bake::bake::Mapping,
        channel: bake::bake::Channel,
        size: (usize, usize),
        samples: u32,
    ) {
        let material = self.material.clone();
        let time = self.scene.time;
        let (tx, rx) = std::sync::mpsc::channel();
        let _ = std::thread::Builder::new().name("patina-export".into()).spawn(move || {
            let result = (|| -> anyhow::Result<()> {
                let format = bake::write::Format::of(&path)?;
                if let Some(dir) = path.parent() {
                    std::fs::create_dir_all(dir)?;
                }
                let spec = bake::bake::BakeSpec {
                    mapping,
                    channel,
                    width: size.0,
                    height: size.1,
                    samples: samples as usize,
                    time,
                    filter: bake::bake::Filter::Box,
                    normal_space: bake::bake::NormalSpace::Tangent,
                    green: bake::bake::Green::Opengl,
                };
                let out = bake::Output { path: &path, format, bits: 8, margin: 4 };
                bake::bake_to_file(&material.prepare(), &spec, 0..size.1, &out, false)
            })();
            let _ = tx.send(match result {
                Ok(()) => format!("exported {}", path.display()),
                Err(e) => format!("export failed, nothing was written: {e:#}"),
            });
        });
        self.export.running = Some(rx);
    }

    /// Whether an export is still running.
    #[must_use]
    pub fn exporting(&self) -> bool {
        self.export.running.is_some()
    }

    fn export_ui(&mut self, ui: &mut Ui) {
        let f = &mut self.export;
        ui.horizontal(|ui| {
            ui.label("File");
            ui.add(egui::TextEdit::singleline(&mut f.path).desired_width(260.0))
                .on_hover_text("Output file, .png or .exr");
        });
        ui.horizontal(|ui| {
            let l = ui.label("Mapping");
            egui::ComboBox::from_id_salt("export-mapping")
                .selected_text(EXPORT_MAPPINGS[f.mapping])
                .show_ui(ui, |ui| {
                    for (i, m) in EXPORT_MAPPINGS.iter().enumerate() {
                        ui.selectable_value(&mut f.mapping, i, *m);
                    }
                })
                .response
                .labelled_by(l.id);
            let l = ui.label("Channel");
            egui::ComboBox::from_id_salt("export-channel")
                .selected_text(EXPORT_CHANNELS[f.channel])
                .show_ui(ui, |ui| {
                    for (i, c) in EXPORT_CHANNELS.iter().enumerate() {
                        ui.selectable_value(&mut f.channel, i, *c);
                    }
                })
                .response
                .labelled_by(l.id);
        });
        ui.horizontal(|ui| {
            let l = ui.label("Size");
            ui.add(egui::DragValue::new(&mut f.size.0).range(1..=16384)).labelled_by(l.id);
            ui.add(egui::DragValue::new(&mut f.size.1).range(1..=16384)).on_hover_text("Height");
            let l = ui.label("Samples");
            ui.add(egui::DragValue::new(&mut f.samples).range(1..=8)).labelled_by(l.id);
        });
        let busy = f.running.is_some();
        if ui.add_enabled(!busy, Button::new(if busy { "Exporting..." } else { "Export map" })).clicked() {
            let mapping = [bake::bake::Mapping::Sphere, bake::bake::Mapping::Cylinder, bake::bake::Mapping::Plane]
                [f.mapping]
                .clone();
            let channel = [
                bake::bake::Channel::Color,
                bake::bake::Channel::Height,
                bake::bake::Channel::Normal,
                bake::bake::Channel::Emission,
                bake::bake::Channel::Opacity,
            ][f.channel];
            let (path, size, samples) = (PathBuf::from(f.path.trim()), f.size, f.samples);
            self.export_to(path, mapping, channel, size, samples);
            ui.close();
        }
    }

    fn status_line(&mut self, ui: &mut Ui) {
        if let Some(rx) = &self.export.running
            && let Ok(message) = rx.try_recv()
        {
            self.messages.push(message);
            self.export.running = None;
        }
        if self.export.running.is_some() {
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(100));
        }
        ui.horizontal(|ui| {
            match self.last_pass {
                Some(r) => {
                    let stale = self.shown_generation != self.worker.generation();
                    ui.label(format!(
                        "pass {}, step {} px, {} px, {:.0} ms{}",
                        r.pass,
                        r.step,
                        self.preview_size,
                        r.elapsed.as_secs_f64() * 1e3,
                        if stale {
                            ", rendering..."
                        } else if r.last {
                            ", done"
                        } else {
                            ""
                        }
                    ));
                }
                None => {
                    ui.label("rendering...");
                }
            }
            if let Some(p) = &self.path {
                ui.label(p.display().to_string());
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

    fn layers_panel(&mut self, ui: &mut Ui) {
        ui.heading("Layers");
        let before = self.material.clone();
        let mut action: Option<(usize, &str)> = None;
        let count = self.material.layers.len();
        for i in (0..count).rev() {
            let layer = &mut self.material.layers[i];
            let label = find_texture(&layer.texture).map_or(layer.texture.as_str(), |t| t.label()).to_string();
            ui.horizontal(|ui| {
                ui.checkbox(&mut layer.enabled, "").on_hover_text(format!("Enable layer {}: {label}", i + 1));
                if ui.selectable_label(self.selected == i, format!("{}. {label}", i + 1)).clicked() {
                    self.selected = i;
                }
                if ui
                    .add_enabled(i + 1 < count, Button::new("up").small())
                    .accessible_name(format!("Move {label} up"))
                    .on_hover_text(format!("Move {label} up"))
                    .clicked()
                {
                    action = Some((i, "up"));
                }
                if ui
                    .add_enabled(i > 0, Button::new("down").small())
                    .accessible_name(format!("Move {label} down"))
                    .on_hover_text(format!("Move {label} down"))
                    .clicked()
                {
                    action = Some((i, "down"));
                }
                if ui
                    .small_button("remove")
                    .accessible_name(format!("Remove {label}"))
                    .on_hover_text(format!("Remove {label}"))
                    .clicked()
                {
                    action = Some((i, "remove"));
                }
            });
            ui.add(Slider::new(&mut layer.opacity, 0.0..=1.0).text("opacity"))
                .on_hover_text(format!("Opacity of layer {}", i + 1));
        }
        match action {
            Some((i, "up")) => {
                self.material.layers.swap(i, i + 1);
                self.selected = i + 1;
            }
            Some((i, "down")) => {
                self.material.layers.swap(i, i - 1);
                self.selected = i - 1;
            }
            Some((i, _)) => {
                self.material.layers.remove(i);
                self.selected = self.selected.min(self.material.layers.len().saturating_sub(1));
            }
            None => {}
        }
        egui::ComboBox::from_label("Add layer").selected_text("texture...").show_ui(ui, |ui| {
            for t in registry() {
                if ui.selectable_label(false, t.label()).on_hover_text(t.doc()).clicked()
                    && let Some(layer) = Layer::new(t.id())
                {
                    self.material.layers.push(layer);
                    self.selected = self.material.layers.len() - 1;
                }
            }
        });
        if self.material != before {
            let dragging = ui.ctx().input(|i| i.pointer.any_down());
            self.history.record(&before, "layers", dragging);
        }
    }

    fn library_panel(&mut self, ui: &mut Ui) {
        let library = self.library.get_or_insert_with(|| {
            let mut folders = vec![(shipped_presets_dir(), false)];
            if let Some(user) = user_presets_dir() {
                folders.push((user, true));
            }
            Library::scan(&folders)
        });
        if let Some(i) = library.ui(ui) {
            let path = library.entries[i].path.clone();
            self.load_from(&path);
        }
    }

    fn params_panel(&mut self, ui: &mut Ui) {
        if let Some(polish) = &mut self.polish {
            if Self::polish_ui(polish, ui, &mut self.material, &mut self.history) {
                let next = polish.param + 1;
                self.polish = Some(self.polish_step(next));
            }
            ui.separator();
        }
        let Some(layer) = self.material.layers.get(self.selected) else {
            ui.label("Add a layer to begin.");
            return;
        };
        let Some(texture) = find_texture(&layer.texture) else {
            ui.label(format!("unknown texture {}", layer.texture));
            return;
        };
        ui.heading(texture.label());
        ui.label(texture.doc());
        ui.separator();
        let before = self.material.clone();
        let selected = self.selected;
        let mut continuing = false;
        let mut key = String::new();
        for spec in texture.params() {
            let lock_key = (selected, spec.id.to_string());
            let mut locked = self.locks.contains(&lock_key);
            let edit = param_row(ui, spec, &mut self.material.layers[selected].params, &mut locked);
            if locked {
                self.locks.insert(lock_key);
            } else {
                self.locks.remove(&lock_key);
            }
            if edit.changed {
                continuing |= edit.dragging;
                key = format!("{selected}.{}", spec.id);
            }
        }
        if self.material != before {
            self.history.record(&before, &key, continuing);
        }
        ui.separator();
        plots::layer_plots(ui, &self.material.layers[selected]);
        if texture.animated() {
            ui.label("This texture changes with time: press Play under the preview.");
        }
    }

    /// The evolution gallery, when it is open.
    #[must_use]
    pub fn gallery(&self) -> Option<&Gallery> {
        self.gallery.as_ref()
    }

    fn gallery_panel(&mut self, ui: &mut Ui) {
        let Some(gallery) = &mut self.gallery else { return };
        match gallery.ui(ui) {
            Some(Action::Open(m)) => {
                self.set_material(m, "evolve");
                self.gallery = None;
            }
            Some(Action::Close) => self.gallery = None,
            None => {}
        }
    }

    fn preview_panel(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            for g in Geometry::ALL {
                ui.selectable_value(&mut self.scene.geometry, g, g.name());
            }
            ui.separator();
            let mut naive = self.scene.bump == BumpMethod::Unprojected;
            ui.checkbox(&mut naive, "unprojected bump")
                .on_hover_text("Compare with the naive bump mapping that adds the gradient to the normal");
            self.scene.bump = if naive { BumpMethod::Unprojected } else { BumpMethod::SurfaceGradient };
        });
        let side = ui.available_width().min(ui.available_height() - 40.0).max(64.0);
        let (rect, response) = ui.allocate_exact_size(egui::vec2(side, side), egui::Sense::click_and_drag());
        let response = response.on_hover_text("Drag to move the light");
        if let Some(t) = &self.texture {
            ui.painter().image(
                t.id(),
                rect,
                egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                Color32::WHITE,
            );
        }
        if (response.dragged() || response.clicked())
            && let Some(pos) = response.interact_pointer_pos()
        {
            // The pointer's place on a hemisphere facing the viewer.
            let x = ((pos.x - rect.center().x) / (rect.width() * 0.5)).clamp(-1.0, 1.0);
            let y = ((rect.center().y - pos.y) / (rect.height() * 0.5)).clamp(-1.0, 1.0);
            let z = (1.0 - x * x - y * y).max(0.05).sqrt();
            let camera = texcore::render::Camera::framing(self.scene.geometry);
            let forward = (-camera.eye).normalize();
            let right = forward.cross(camera.up).normalize();
            let up = right.cross(forward);
            self.scene.light.direction = (right * x + up * y - forward * z).normalize();
        }
        ui.horizontal(|ui| {
            let label = if self.playing { "Pause" } else { "Play" };
            if ui.button(label).on_hover_text(if self.playing { "Pause" } else { "Play" }).clicked() {
                self.playing = !self.playing;
            }
            ui.add(
                Slider::new(&mut self.scene.time, 0.0..=20.0).text("time (s)").clamping(egui::SliderClamping::Never),
            );
        });
    }

    /// Sets up polish for the `index`-th numeric parameter of the selected
    /// layer: the current material, a step up and a step down, rendered in
    /// the background.
    fn polish_step(&self, index: usize) -> Polish {
        let mut candidates = vec![self.material.clone()];
        let numeric: Vec<&texcore::ParamSpec> = self
            .material
            .layers
            .get(self.selected)
            .and_then(|l| find_texture(&l.texture))
            .map(|t| t.params().iter().filter(|s| matches!(s.kind, ParamKind::Float | ParamKind::Int)).collect())
            .unwrap_or_default();
        if let Some(spec) = numeric.get(index) {
            let layer = &self.material.layers[self.selected];
            let current = layer.params.get(spec.id).cloned().unwrap_or_else(|| spec.default.clone());
            if let Some(u) = spec.to_unit(&current) {
                for delta in [0.08, -0.08] {
                    if let Some(v) = spec.from_unit(u + delta) {
                        let mut m = self.material.clone();
                        m.layers[self.selected].params.set(spec.id, v);
                        candidates.push(m);
                    }
                }
            }
        }
        let (tx, rx) = channel();
        let jobs = candidates.clone();
        let scene = self.scene;
        let _ = std::thread::Builder::new().name("patina-polish".into()).spawn(move || {
            let prepared: Vec<_> = jobs.iter().map(Material::prepare).collect();
            let batch: Vec<_> = prepared.iter().map(|p| (p, scene)).collect();
            for (i, image) in render_thumbnails(&batch, 128, 128).into_iter().enumerate() {
                let _ = tx.send((i, ColorImage::from_rgba_unmultiplied([128, 128], &image.to_srgba8())));
            }
        });
        let n = candidates.len();
        Polish {
            param: if numeric.is_empty() { usize::MAX } else { index },
            candidates,
            thumbs: vec![None; n],
            incoming: Some(rx),
        }
    }

    /// The polish row; returns true when the user picked and polish should
    /// move on to the next parameter.
    fn polish_ui(polish: &mut Polish, ui: &mut Ui, material: &mut Material, history: &mut History) -> bool {
        if let Some(rx) = &polish.incoming {
            for (i, image) in rx.try_iter() {
                polish.thumbs[i] = Some(ui.ctx().load_texture(format!("polish-{i}"), image, TextureOptions::LINEAR));
            }
        }
        if polish.candidates.len() < 2 {
            ui.label("Polish: no more numeric parameters on this layer.");
            return false;
        }
        ui.label(format!("Polish, parameter {}: keep the one you like best", polish.param + 1));
        let mut picked = None;
        ui.horizontal(|ui| {
            for (i, name) in ["current", "higher", "lower"].iter().enumerate().take(polish.candidates.len()) {
                ui.vertical(|ui| {
                    match &polish.thumbs[i] {
                        Some(t) => {
                            ui.image((t.id(), egui::vec2(96.0, 96.0)));
                        }
                        None => {
                            ui.allocate_exact_size(egui::vec2(96.0, 96.0), egui::Sense::hover());
                            ui.ctx().request_repaint_after(std::time::Duration::from_millis(50));
                        }
                    }
                    if ui.button(format!("Keep {name}")).clicked() {
                        picked = Some(i);
                    }
                });
            }
        });
        if let Some(i) = picked {
            if i > 0 {
                history.record(material, "polish", false);
                *material = polish.candidates[i].clone();
            }
            return true;
        }
        false
    }
}

fn load_or_empty(path: &Path, messages: &mut Vec<String>) -> Material {
    match texcore::load_preset(path) {
        Ok(p) => p.material,
        Err(e) => {
            messages.push(e.to_string());
            Material {
                name: "Untitled".into(),
                layers: Layer::new("noise_color").into_iter().collect(),
                ..Material::default()
            }
        }
    }
}

impl eframe::App for PatinaApp {
    fn ui(&mut self, ui: &mut Ui, _frame: &mut eframe::Frame) {
        PatinaApp::ui(self, ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.state());
    }
}
