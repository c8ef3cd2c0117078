//! The preset library: shipped presets and the user's own, with thumbnails
//! rendered in the background.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::mpsc::{Receiver, channel};

use eframe::egui::{self, ColorImage, TextureHandle, TextureOptions, Ui};
use texcore::Material;
use texcore::render::{Scene, render_thumbnails};

/// One preset file.
pub struct Entry {
    /// Where it is.
    pub path: PathBuf,
    /// Its name, or the file name when it does not load.
    pub name: String,
    /// From the user's folder (not shipped).
    pub user: bool,
    /// The material, when it loads.
    pub material: Option<Material>,
    /// Why it does not load.
    pub error: Option<String>,
}

/// The browser's state.
#[derive(Default)]
pub struct Library {
    /// Every preset found.
    pub entries: Vec<Entry>,
    thumbs: Option<Receiver<(usize, ColorImage)>>,
    textures: HashMap<usize, TextureHandle>,
}

const THUMB: usize = 64;

impl Library {
    /// Reads every `.toml` in `folders` (shipped first, then the user's).
    #[must_use]
    pub fn scan(folders: &[(PathBuf, bool)]) -> Self {
        let mut entries = Vec::new();
        for (dir, user) in folders {
            let Ok(read) = std::fs::read_dir(dir) else { continue };
            let mut paths: Vec<PathBuf> = read
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == "toml"))
                .collect();
            paths.sort();
            for path in paths {
                let file_name = path.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
                let (name, material, error) = match texcore::load_preset(&path) {
                    Ok(p) => (p.material.name.clone(), Some(p.material), None),
                    Err(e) => (file_name, None, Some(e.to_string())),
                };
                entries.push(Entry { path, name, user: *user, material, error });
            }
        }
        Self { entries, thumbs: None, textures: HashMap::new() }
    }

    /// Starts rendering every thumbnail on a background thread.
    fn start_thumbnails(&mut self, ctx: &egui::Context) {
        let (tx, rx) = channel();
        let jobs: Vec<(usize, Material)> =
            self.entries.iter().enumerate().filter_map(|(i, e)| e.material.clone().map(|m| (i, m))).collect();
        let ctx = ctx.clone();
        let _ = std::thread::Builder::new().name("patina-thumbnails".into()).spawn(move || {
            // A few at a time, so the first appear quickly.
            for chunk in jobs.chunks(4) {
                let prepared: Vec<_> =
                    chunk.iter().map(|(_, m)| (m.prepare(), m.preview.unwrap_or_default())).collect();
                let batch: Vec<_> =
                    prepared.iter().map(|(p, g)| (p, Scene { geometry: *g, ..Scene::default() })).collect();
                for ((i, _), image) in chunk.iter().zip(render_thumbnails(&batch, THUMB, THUMB)) {
                    let bytes = image.to_srgba8();
                    let _ = tx.send((*i, ColorImage::from_rgba_unmultiplied([THUMB, THUMB], &bytes)));
                }
                ctx.request_repaint();
            }
        });
        self.thumbs = Some(rx);
    }

    /// The browser; returns the entry the user chose to open.
    pub fn ui(&mut self, ui: &mut Ui) -> Option<usize> {
        if self.thumbs.is_none() {
            self.start_thumbnails(ui.ctx());
        }
        if let Some(rx) = &self.thumbs {
            for (i, image) in rx.try_iter() {
                let t = ui.ctx().load_texture(format!("thumb-{i}"), image, TextureOptions::LINEAR);
                self.textures.insert(i, t);
            }
        }
        let mut chosen = None;
        for (i, e) in self.entries.iter().enumerate() {
            ui.horizontal(|ui| {
                match self.textures.get(&i) {
                    Some(t) => {
                        ui.image((t.id(), egui::vec2(32.0, 32.0)));
                    }
                    None => {
                        ui.allocate_exact_size(egui::vec2(32.0, 32.0), egui::Sense::hover());
                    }
                }
                let label = if e.user { format!("{} (mine)", e.name) } else { e.name.clone() };
                let button = ui.add_enabled(e.material.is_some(), egui::Button::new(label));
                let button = match &e.error {
                    Some(err) => button.on_disabled_hover_text(err),
                    None => button.on_hover_text(e.path.display().to_string()),
                };
                if button.clicked() {
                    chosen = Some(i);
                }
            });
        }
        chosen
    }
}
