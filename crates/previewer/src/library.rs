//! The preset library: shipped presets and the user's own, sorted by name,
//! with thumbnails. Folders are scanned on a background job that reads only
//! regular files under the preset size limit, so a FIFO or a device named
//! `*.toml` never blocks the UI; a folder that cannot be read is reported.

use std::path::PathBuf;

use eframe::egui::{self, Ui};
use texcore::Material;

use crate::background::Job;
use crate::thumbnails::Thumbnails;

/// One preset file.
#[derive(Clone, Debug)]
pub struct Entry {
    /// Where it is.
    pub path: PathBuf,
    /// Its name, or the file name when it does not load.
    pub name: String,
    /// What it is for (its description).
    pub description: String,
    /// From the user's folder (not shipped).
    pub user: bool,
    /// The material, when it loads.
    pub material: Option<Material>,
    /// Why it does not load.
    pub error: Option<String>,
}

/// What a scan found.
#[derive(Debug, Default)]
pub struct Scan {
    /// Every preset, sorted by display name (shipped and user's mixed).
    pub entries: Vec<Entry>,
    /// Folders that could not be read, with the reason.
    pub problems: Vec<String>,
}

/// Reads every `*.toml` in `folders` (each with whether it is the user's).
/// A missing user folder is not a problem (nothing saved yet).
#[must_use]
pub fn scan(folders: &[(PathBuf, bool)]) -> Scan {
    let mut found = Scan::default();
    for (dir, user) in folders {
        let read = match std::fs::read_dir(dir) {
            Ok(r) => r,
            Err(e) if *user && e.kind() == std::io::ErrorKind::NotFound => continue,
            Err(e) => {
                found.problems.push(format!("{}: cannot read the folder: {e}", dir.display()));
                continue;
            }
        };
        for entry in read.filter_map(Result::ok) {
            let path = entry.path();
            if path.extension().is_none_or(|e| e != "toml") {
                continue;
            }
            // Never open anything but a regular file (a FIFO would block).
            if !entry.file_type().is_ok_and(|t| t.is_file() || t.is_symlink()) || !path.is_file() {
                continue;
            }
            let file_name = path.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
            let (name, description, material, error) = match texcore::load_preset(&path) {
                Ok(p) => (p.material.name.clone(), p.material.description.clone(), Some(p.material), None),
                Err(e) => (file_name, String::new(), None, Some(e.to_string())),
            };
            found.entries.push(Entry { path, name, description, user: *user, material, error });
        }
    }
    found.entries.sort_by(|a, b| a.name.to_lowercase().cmp(&b.name.to_lowercase()).then(a.path.cmp(&b.path)));
    found
}

/// Thumbnail side in points: large enough to judge a surface.
pub const THUMB: usize = 96;

/// The browser's state.
pub struct Library {
    folders: Vec<(PathBuf, bool)>,
    scanning: Option<Job<(), Scan>>,
    scan: Option<Scan>,
    thumbs: Option<Thumbnails>,
}

impl Library {
    /// A library of `folders` (path, is the user's), not scanned yet.
    #[must_use]
    pub fn new(folders: Vec<(PathBuf, bool)>) -> Self {
        Self { folders, scanning: None, scan: None, thumbs: None }
    }

    /// Scans again (after a save), on the background job.
    pub fn rescan(&mut self, ctx: Option<&egui::Context>) {
        let folders = self.folders.clone();
        self.scanning = Some(Job::start("library", ctx.cloned(), move |_| scan(&folders)));
    }

    /// The last finished scan, if any.
    #[must_use]
    pub fn entries(&self) -> &[Entry] {
        self.scan.as_ref().map_or(&[], |s| &s.entries)
    }

    /// Takes what the background jobs delivered.
    fn poll(&mut self, ctx: &egui::Context) {
        if self.scan.is_none() && self.scanning.is_none() {
            self.rescan(Some(ctx));
        }
        if let Some(job) = &mut self.scanning
            && let Some(scan) = job.poll()
        {
            let items = scan
                .entries
                .iter()
                .map(|e| {
                    let m = e.material.clone().unwrap_or_default();
                    let scene = Thumbnails::scene_for(&m);
                    (m, scene)
                })
                .collect();
            self.thumbs =
                Some(Thumbnails::start_reusing("library-thumbnails", Some(ctx), items, THUMB, self.thumbs.as_ref()));
            self.scan = Some(scan);
            self.scanning = None;
        }
        if let Some(t) = &mut self.thumbs {
            t.poll(ctx);
        }
    }

    /// The thumbnails of the last scan.
    #[must_use]
    pub fn thumbnails(&self) -> Option<&Thumbnails> {
        self.thumbs.as_ref()
    }

    /// Whether a scan has finished.
    #[must_use]
    pub fn scanned(&self) -> bool {
        self.scan.is_some() && self.scanning.is_none()
    }

    /// The browser; returns the preset the user chose to open.
    pub fn ui(&mut self, ui: &mut Ui) -> Option<PathBuf> {
        let Self { scan, thumbs, scanning, .. } = self;
        let _ = scanning;
        let mut chosen = None;
        let Some(scan) = scan.as_ref() else {
            ui.label("Reading the preset folders...");
            return None;
        };
        for problem in &scan.problems {
            ui.colored_label(egui::Color32::from_rgb(230, 180, 80), problem);
        }
        if scan.entries.is_empty() {
            ui.label("No presets found.");
        }
        let columns = ((ui.available_width() / (THUMB as f32 + 12.0)).floor() as usize).max(1);
        egui::Grid::new("library-grid").spacing([6.0, 6.0]).show(ui, |ui| {
            for (i, e) in scan.entries.iter().enumerate() {
                ui.vertical(|ui| {
                    ui.set_width(THUMB as f32);
                    let hover = match &e.error {
                        Some(err) => err.clone(),
                        None if e.description.is_empty() => e.path.display().to_string(),
                        None => format!("{}\n{}", e.description, e.path.display()),
                    };
                    let picture = match thumbs {
                        Some(t) if e.material.is_some() => t.show(ui, i, THUMB as f32),
                        _ => ui.allocate_exact_size(egui::vec2(THUMB as f32, THUMB as f32), egui::Sense::hover()).1,
                    };
                    let label = if e.user { format!("{} (mine)", e.name) } else { e.name.clone() };
                    let button = ui
                        .add_enabled(
                            e.material.is_some(),
                            egui::Button::new(egui::RichText::new(&label).small()).wrap(),
                        )
                        .accessible_name(format!("Open preset {label}"));
                    let button = if e.error.is_some() {
                        button.on_disabled_hover_text(&hover)
                    } else {
                        button.on_hover_text(&hover)
                    };
                    if (button.clicked() || picture.on_hover_text(&hover).clicked()) && e.material.is_some() {
                        chosen = Some(e.path.clone());
                    }
                });
                if (i + 1) % columns == 0 {
                    ui.end_row();
                }
            }
        });
        chosen
    }

    /// Polls the jobs and draws the browser (see [`Library::ui`]).
    pub fn show(&mut self, ui: &mut Ui) -> Option<PathBuf> {
        self.poll(ui.ctx());
        self.ui(ui)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rescan_renders_only_the_thumbnails_whose_preset_changed() {
        let dir = tempfile::tempdir().unwrap();
        let write = |file: &str, name: &str, scale: f32| {
            let mut m = Material {
                name: name.into(),
                layers: vec![texcore::Layer::new("marble").unwrap()],
                ..Material::default()
            };
            m.layers[0].params.set("scale", texcore::ParamValue::Float(scale));
            texcore::save_preset(&m, &dir.path().join(file)).unwrap();
        };
        for (i, file) in ["a.toml", "b.toml", "c.toml"].iter().enumerate() {
            write(file, file, 1.0 + i as f32);
        }
        let ctx = egui::Context::default();
        let mut library = Library::new(vec![(dir.path().to_path_buf(), true)]);
        let settle = |library: &mut Library| {
            let start = std::time::Instant::now();
            while !(library.scanned() && library.thumbnails().is_some_and(Thumbnails::complete)) {
                assert!(start.elapsed().as_secs() < 60, "the thumbnails never arrived");
                library.poll(&ctx);
                std::thread::sleep(std::time::Duration::from_millis(5));
            }
        };
        settle(&mut library);
        assert_eq!(library.thumbnails().unwrap().rendering(), 3);
        write("b.toml", "b.toml", 5.0);
        library.rescan(None);
        settle(&mut library);
        assert_eq!(library.thumbnails().unwrap().rendering(), 1, "only the changed preset renders again");
    }

    #[test]
    fn scans_sort_by_name_skip_what_is_not_a_file_and_report_unreadable_folders() {
        let dir = tempfile::tempdir().unwrap();
        let write = |file: &str, name: &str| {
            let m = Material { name: name.into(), ..Material::default() };
            texcore::save_preset(&m, &dir.path().join(file)).unwrap();
        };
        write("a.toml", "Zinc");
        write("b.toml", "amber");
        std::fs::create_dir(dir.path().join("folder.toml")).unwrap();
        #[cfg(unix)]
        {
            // A FIFO named like a preset: opening it would block forever.
            let fifo = dir.path().join("pipe.toml");
            let ok = std::process::Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success());
            assert!(ok || !fifo.exists());
        }
        let missing = dir.path().join("missing");
        let found = scan(&[(dir.path().to_path_buf(), false), (missing.clone(), false), (missing, true)]);
        let names: Vec<&str> = found.entries.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(names, ["amber", "Zinc"]);
        assert_eq!(found.problems.len(), 1, "the missing shipped folder is reported: {:?}", found.problems);
    }
}
