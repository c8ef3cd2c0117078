//! The Export window: bakes the current material into a map through the
//! bake library, exactly as the `bake` command does, on a background job
//! with a progress bar and Cancel. Settings start from the bake's own
//! defaults ([`BakeSpec::default`]); the output is never overwritten
//! without asking.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use bake::mesh::UvMesh;
use bake::write::Format;
use bake::{BakeProgress, Output};
use bake::{BakeSpec, Channel, Mapping, MappingKind};
use eframe::egui::{self, Button, ComboBox, DragValue, Ui};
use texcore::Material;
use texcore::render::{Geometry, map_aspect};

use crate::background::{Job, JobContext};
use crate::file_browser::PathField;
use crate::pick_one::pick_one;

/// What the user set up.
pub struct ExportSettings {
    /// How texels map to the surface.
    pub mapping: MappingKind,
    /// The OBJ for the mesh mapping.
    pub mesh: PathField,
    /// What the map stores.
    pub channel: Channel,
    /// Map size in texels.
    pub size: (usize, usize),
    /// Subsamples per axis.
    pub samples: usize,
    /// PNG bits per sample.
    pub bits: u8,
    /// Animation time in seconds.
    pub time: f32,
    /// Island margin in texels (mesh mapping).
    pub margin: usize,
    /// The output file.
    pub output: PathField,
}

impl ExportSettings {
    /// The bake's defaults, writing `output`.
    #[must_use]
    pub fn new(output: &Path) -> Self {
        let d = BakeSpec::default();
        Self {
            mapping: d.mapping.kind(),
            mesh: PathField::open(&home(), &["obj"]),
            channel: d.channel,
            size: (d.width, d.height),
            samples: 2,
            bits: 8,
            time: d.time,
            margin: 4,
            output: PathField::save(output, &["png", "exr"]),
        }
    }
}

/// Where a finished or failed export ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// The map was written here; when it is constant for the preset, the
    /// channels that carry the preset's look (the gas giant's color map is
    /// flat: its look is in emission).
    Written(PathBuf, Vec<Channel>),
    /// The user stopped it; nothing was written.
    Cancelled,
    /// It failed; nothing was written.
    Failed(String),
}

enum State {
    Editing,
    /// The output exists: asking before replacing it.
    ConfirmReplace,
    Running(Job<(), Outcome>),
    Finished(Outcome),
}

/// The Export window.
pub struct ExportWindow {
    /// Whether the window is open.
    pub open: bool,
    /// The settings.
    pub settings: ExportSettings,
    state: State,
    /// The material name the suggested output file follows.
    named: String,
    /// The output the window last suggested: while the field still holds
    /// it, the suggestion follows the channel and the material, so an
    /// emission map is not written over the color map by default.
    suggested: Option<String>,
    /// The mapping and size the window last suggested (at first the
    /// bake's defaults): while they are untouched, they follow the
    /// preview's shape.
    suggested_mapping: (MappingKind, (usize, usize)),
}

/// The bake mapping that writes the map of the preview `shape` (the box's
/// map is the plane's, see [`texcore::render::map_point`]); None for the
/// torus, which the bake has no mapping for.
#[must_use]
pub fn mapping_for(shape: Geometry) -> Option<MappingKind> {
    match shape {
        Geometry::Sphere => Some(MappingKind::Sphere),
        Geometry::Cylinder => Some(MappingKind::Cylinder),
        Geometry::Plane | Geometry::Box => Some(MappingKind::Plane),
        Geometry::Tile => Some(MappingKind::Tile),
        Geometry::Torus => None,
    }
}

/// The user's home folder (or the current one).
fn home() -> PathBuf {
    directories::UserDirs::new().map_or_else(|| PathBuf::from("."), |d| d.home_dir().to_path_buf())
}

/// The default folder for maps: the user's pictures folder, else home.
#[must_use]
pub fn default_export_dir() -> PathBuf {
    directories::UserDirs::new().and_then(|d| d.picture_dir().map(Path::to_path_buf)).unwrap_or_else(home)
}

/// The file an export suggests for material `name`'s `channel` map: the
/// color map under the material's name, any other as the bake names a
/// material set's maps ([`bake::cli::DEFAULT_NAMES`]: `gas-giant.png`, then
/// `gas-giant_emission.png`).
#[must_use]
pub fn suggested_file(name: &str, channel: Channel, ext: &str) -> String {
    let stem = file_stem_for(name);
    match channel {
        Channel::Color => format!("{stem}.{ext}"),
        other => {
            bake::cli::DEFAULT_NAMES.replace("{name}", &stem).replace("{channel}", other.name()).replace("{ext}", ext)
        }
    }
}

/// A file name for `name`: letters, digits and dashes.
#[must_use]
pub fn file_stem_for(name: &str) -> String {
    let stem: String = name
        .trim()
        .chars()
        .map(|c| if c.is_alphanumeric() { c.to_ascii_lowercase() } else { '-' })
        .collect::<String>()
        .split('-')
        .filter(|s| !s.is_empty())
        .collect::<Vec<_>>()
        .join("-");
    if stem.is_empty() { "untitled".into() } else { stem }
}

/// Reports bake progress to the job.
struct JobProgress<'a> {
    cx: &'a JobContext<()>,
    done: AtomicUsize,
    total: usize,
}

impl BakeProgress for JobProgress<'_> {
    fn rows_done(&self, rows: usize) {
        let done = self.done.fetch_add(rows, Ordering::Relaxed) + rows;
        self.cx.set_progress(done as f32 / self.total.max(1) as f32);
    }
    fn cancelled(&self) -> bool {
        self.cx.cancelled()
    }
}

/// Bakes `material` as `settings` say, into `path` (nothing is written on
/// failure or cancellation).
fn run_export(material: &Material, s: &ExportJob, cx: &JobContext<()>) -> Outcome {
    let result = (|| -> anyhow::Result<Vec<Channel>> {
        let format = Format::of(&s.path)?;
        let mapping = match s.mapping.analytic() {
            Some(m) => m,
            None => Mapping::Mesh(Arc::new(UvMesh::load(&s.mesh).map_err(|e| anyhow::anyhow!(e))?)),
        };
        if let Some(dir) = s.path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)?;
        }
        let spec = BakeSpec {
            mapping,
            channel: s.channel,
            width: s.size.0,
            height: s.size.1,
            samples: s.samples,
            time: s.time,
            ..BakeSpec::default()
        };
        let out = Output { path: &s.path, format, bits: s.bits, margin: s.margin };
        let progress = JobProgress { cx, done: AtomicUsize::new(0), total: s.size.1 };
        let prepared = bake::prepare_for(material, &spec.mapping, s.time).0;
        bake::bake_to_file(&prepared, &spec, 0..s.size.1, &out, &progress)?;
        Ok(bake::cli::constant_channels(&prepared, &spec, &[s.channel]))
    })();
    match result {
        Ok(look) => Outcome::Written(s.path.clone(), look),
        Err(e) if e.downcast_ref::<bake::Cancelled>().is_some() => Outcome::Cancelled,
        Err(e) => Outcome::Failed(format!("{e:#}")),
    }
}

/// The settings a job runs with (plain values, sent to its thread).
#[derive(Clone)]
struct ExportJob {
    mapping: MappingKind,
    mesh: PathBuf,
    channel: Channel,
    size: (usize, usize),
    samples: usize,
    bits: u8,
    time: f32,
    margin: usize,
    path: PathBuf,
}

impl ExportWindow {
    /// A closed window whose output defaults to `output`.
    #[must_use]
    pub fn new(output: &Path) -> Self {
        let settings = ExportSettings::new(output);
        Self {
            open: false,
            suggested_mapping: (settings.mapping, settings.size),
            settings,
            state: State::Editing,
            named: String::new(),
            suggested: None,
        }
    }

    /// Opens the window, suggesting a file named after `name` in the same
    /// folder as before, at animation time `time`, and the mapping of the
    /// preview's `shape` with a map of its proportions (unless the mapping
    /// or the size was set by hand here).
    pub fn open_for(&mut self, name: &str, time: f32, shape: Geometry) {
        if !self.is_running() {
            self.named = name.to_string();
            self.suggest();
            self.settings.time = time;
            self.state = State::Editing;
            self.suggest_mapping(shape);
        }
        self.open = true;
    }

    /// The mapping of `shape` and a map of its proportions, as wide as the
    /// one set, when what is set is the window's own suggestion.
    fn suggest_mapping(&mut self, shape: Geometry) {
        let s = &mut self.settings;
        if let (true, Some(mapping)) = (self.suggested_mapping == (s.mapping, s.size), mapping_for(shape)) {
            let width = s.size.0;
            let height = ((width as f32 / map_aspect(shape)).round() as usize).max(1);
            (s.mapping, s.size) = (mapping, (width, height));
            self.suggested_mapping = (s.mapping, s.size);
        }
    }

    /// Puts the file for the current name and channel in the output field,
    /// in the folder and with the extension it had.
    fn suggest(&mut self) {
        let s = &mut self.settings;
        let old = s.output.path();
        let dir = old.parent().map_or_else(default_export_dir, Path::to_path_buf);
        let ext = old.extension().and_then(|e| e.to_str()).unwrap_or("png").to_string();
        s.output.text = dir.join(suggested_file(&self.named, s.channel, &ext)).display().to_string();
        self.suggested = Some(s.output.text.clone());
    }

    /// Keeps an untouched suggestion in step with the material's `name`
    /// (a preset loaded while the window is open) and the chosen channel.
    fn follow(&mut self, name: &str) {
        if self.is_running() || self.suggested.as_deref() != Some(self.settings.output.text.as_str()) {
            return;
        }
        if !name.trim().is_empty() {
            self.named = name.to_string();
        }
        self.suggest();
    }

    /// Whether a bake is running.
    #[must_use]
    pub fn is_running(&self) -> bool {
        matches!(self.state, State::Running(_))
    }

    /// How the last export ended, if it has.
    #[must_use]
    pub fn outcome(&self) -> Option<&Outcome> {
        match &self.state {
            State::Finished(o) => Some(o),
            _ => None,
        }
    }

    /// Starts the bake of `material` (after the replace question, if any).
    pub fn start(&mut self, material: &Material, ctx: Option<&egui::Context>) {
        let s = &self.settings;
        let job = ExportJob {
            mapping: s.mapping,
            mesh: s.mesh.path(),
            channel: s.channel,
            size: s.size,
            samples: s.samples,
            bits: s.bits,
            time: s.time,
            margin: s.margin,
            path: s.output.path(),
        };
        let material = material.clone();
        self.state = State::Running(Job::start("export", ctx.cloned(), move |cx| run_export(&material, &job, cx)));
    }

    /// What is wrong with the settings, if anything.
    fn problem(&self) -> Option<String> {
        let s = &self.settings;
        let out = s.output.path();
        if let Err(e) = Format::of(&out) {
            return Some(e.to_string());
        }
        if out.is_dir() {
            return Some(format!("{} is a folder: add a file name", out.display()));
        }
        if s.mapping == MappingKind::Mesh && !s.mesh.path().is_file() {
            return Some("pick the mesh (an OBJ file with UVs)".into());
        }
        None
    }

    /// Draws the window; `material` is what Export bakes. Returns the
    /// outcome the moment an export ends (for the status line).
    pub fn ui(&mut self, ctx: &egui::Context, material: &Material) -> Option<Outcome> {
        let mut ended = None;
        if let State::Running(job) = &mut self.state
            && let Some(outcome) = job.poll()
        {
            ended = Some(outcome.clone());
            self.state = State::Finished(outcome);
        }
        if !self.open {
            return ended;
        }
        self.follow(&material.name);
        let mut open = self.open;
        let mut start = false;
        egui::Window::new("Export map").open(&mut open).collapsible(false).resizable(false).show(ctx, |ui| {
            let running = self.is_running();
            ui.add_enabled_ui(!running, |ui| self.settings_ui(ui));
            ui.separator();
            start = self.actions_ui(ui);
        });
        if ctx.input(|i| i.key_pressed(egui::Key::Escape)) && !self.is_running() && !egui::Popup::is_any_open(ctx) {
            open = false;
        }
        self.open = open;
        if start {
            self.start(material, Some(ctx));
        }
        ended
    }

    fn settings_ui(&mut self, ui: &mut Ui) {
        let s = &mut self.settings;
        egui::Grid::new("export-grid").num_columns(2).show(ui, |ui| {
            let l = ui.label("Mapping");
            pick_one(ui, "export-mapping", &l, &mut s.mapping, MappingKind::ALL, MappingKind::name);
            ui.end_row();
            let l = ui.label("Channel");
            pick_one(ui, "export-channel", &l, &mut s.channel, Channel::ALL, Channel::name);
            ui.end_row();
            let l = ui.label("Size");
            ui.horizontal(|ui| {
                ui.add(DragValue::new(&mut s.size.0).range(1..=65_535).suffix(" wide")).labelled_by(l.id);
                ui.add(DragValue::new(&mut s.size.1).range(1..=65_535).suffix(" high"))
                    .on_hover_text("Height in texels");
            });
            ui.end_row();
            let l = ui.label("Samples");
            ui.add(DragValue::new(&mut s.samples).range(1..=16).suffix(" per axis"))
                .labelled_by(l.id)
                .on_hover_text("Antialiasing: N × N jittered samples per texel");
            ui.end_row();
            let l = ui.label("Bit depth");
            ComboBox::from_id_salt("export-bits")
                .selected_text(format!("{} bit", s.bits))
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut s.bits, 8, "8 bit");
                    ui.selectable_value(&mut s.bits, 16, "16 bit");
                })
                .response
                .labelled_by(l.id)
                .on_hover_text("PNG bits per sample (EXR is always float)");
            ui.end_row();
            let l = ui.label("Time");
            ui.add(DragValue::new(&mut s.time).speed(0.05).suffix(" s"))
                .labelled_by(l.id)
                .on_hover_text("Animation time the map shows");
            ui.end_row();
            if s.mapping == MappingKind::Mesh {
                let l = ui.label("Margin");
                ui.add(DragValue::new(&mut s.margin).range(0..=256).suffix(" texels"))
                    .labelled_by(l.id)
                    .on_hover_text("How far UV islands grow, so mip-maps show no seams");
                ui.end_row();
            }
        });
        if s.mapping == MappingKind::Mesh {
            s.mesh.ui(ui, "Mesh");
        }
        s.output.ui(ui, "Output file");
    }

    /// The buttons and progress; returns true when the bake should start.
    fn actions_ui(&mut self, ui: &mut Ui) -> bool {
        let mut start = false;
        let problem = self.problem();
        match &self.state {
            State::Running(job) => {
                ui.add(egui::ProgressBar::new(job.progress()).show_percentage());
                if ui.button("Cancel").on_hover_text("Stop the bake; nothing is written").clicked() {
                    job.cancel();
                }
            }
            State::ConfirmReplace => {
                let out = self.settings.output.path();
                ui.label(format!("{} already exists. Replace it?", out.display()));
                ui.horizontal(|ui| {
                    if ui.button("Replace").clicked() {
                        start = true;
                    }
                    if ui.button("Keep it").clicked() {
                        self.state = State::Editing;
                    }
                });
            }
            State::Editing | State::Finished(_) => {
                if let State::Finished(outcome) = &self.state {
                    outcome_ui(ui, outcome);
                }
                if let Some(p) = &problem {
                    ui.colored_label(egui::Color32::from_rgb(230, 180, 80), p);
                }
                if ui.add_enabled(problem.is_none(), Button::new("Export")).clicked() {
                    if self.settings.output.path().exists() {
                        self.state = State::ConfirmReplace;
                    } else {
                        start = true;
                    }
                }
            }
        }
        start
    }
}

/// The result line, with a button to open the folder of a written map.
pub fn outcome_ui(ui: &mut Ui, outcome: &Outcome) {
    match outcome {
        Outcome::Written(path, look) => {
            ui.horizontal(|ui| {
                ui.label(format!("Exported {}", path.display()));
                if let Some(dir) = path.parent()
                    && ui.button("Open folder").on_hover_text(dir.display().to_string()).clicked()
                {
                    open_folder(dir);
                }
            });
            if let Some(note) = elsewhere(look) {
                ui.colored_label(egui::Color32::from_rgb(230, 180, 80), note);
            }
        }
        Outcome::Cancelled => {
            ui.label("Export cancelled; nothing was written.");
        }
        Outcome::Failed(e) => {
            ui.colored_label(egui::Color32::from_rgb(230, 120, 80), format!("Export failed, nothing was written: {e}"));
        }
    }
}

/// What an artist should know of an exported map that came out constant:
/// which channels carry the preset's look instead (None when it is not
/// constant).
#[must_use]
pub fn elsewhere(look: &[Channel]) -> Option<String> {
    let names: Vec<&str> = look.iter().map(|c| c.name()).collect();
    (!names.is_empty()).then(|| format!("This map is flat for this preset: its look is in {}.", names.join(", ")))
}

/// Shows `dir` in the desktop's file manager (without waiting for it).
pub fn open_folder(dir: &Path) {
    let opener = if cfg!(target_os = "macos") {
        "open"
    } else if cfg!(windows) {
        "explorer"
    } else {
        "xdg-open"
    };
    let _ = std::process::Command::new(opener)
        .arg(dir)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_export_suggests_the_previews_mapping_until_one_is_set_by_hand() {
        let mut window = ExportWindow::new(Path::new("/maps/patina-map.png"));
        let set = |w: &ExportWindow| (w.settings.mapping, w.settings.size);
        assert_eq!(set(&window), (MappingKind::Sphere, (2048, 1024)), "the bake's defaults");
        // The box and the plane show the plane's map: square.
        window.open_for("bricks", 0.0, Geometry::Box);
        assert_eq!(set(&window), (MappingKind::Plane, (2048, 2048)));
        window.open_for("bricks", 0.0, Geometry::Cylinder);
        assert_eq!(set(&window), (MappingKind::Cylinder, (2048, 1024)));
        window.open_for("bricks", 0.0, Geometry::Tile);
        assert_eq!(set(&window), (MappingKind::Tile, (2048, 2048)));
        // The bake has no torus mapping: what was suggested stays.
        window.open_for("ring", 0.0, Geometry::Torus);
        assert_eq!(set(&window), (MappingKind::Tile, (2048, 2048)));
        // A size typed in is the user's: the mapping and size stay put.
        window.settings.size = (512, 512);
        window.open_for("ball", 0.0, Geometry::Sphere);
        assert_eq!(set(&window), (MappingKind::Tile, (512, 512)));
        // As does a mapping picked by hand.
        let mut window = ExportWindow::new(Path::new("/maps/patina-map.png"));
        window.settings.mapping = MappingKind::Mesh;
        window.open_for("hull", 0.0, Geometry::Plane);
        assert_eq!(set(&window), (MappingKind::Mesh, (2048, 1024)));
    }
}
