//! A path field with a browse list: the folder's subfolders and the files
//! with the wanted extensions, a click to enter a folder or take a file.
//! Built into the app rather than a native dialog, so it works the same on
//! every desktop (and under Xvfb) and needs no system libraries.

use std::path::{Path, PathBuf};

use eframe::egui::{self, Ui};

/// Folder entries listed at most (a huge folder stays responsive).
const MAX_ENTRIES: usize = 500;

/// A folder's entries: (name, is a folder), or why it cannot be read.
type Listing = Result<Vec<(String, bool)>, String>;

/// A path being chosen.
pub struct PathField {
    /// The path as typed or picked.
    pub text: String,
    extensions: &'static [&'static str],
    /// Picking where to write: entering a folder keeps the file name.
    saving: bool,
    browsing: bool,
    listing: Option<(PathBuf, Listing)>,
}

impl PathField {
    /// A field for a file to read, starting at `path`, browsing files
    /// ending in `extensions`.
    #[must_use]
    pub fn open(path: &Path, extensions: &'static [&'static str]) -> Self {
        Self { text: path.display().to_string(), extensions, saving: false, browsing: false, listing: None }
    }

    /// A field for a file to write: entering a folder in the list keeps the
    /// file name.
    #[must_use]
    pub fn save(path: &Path, extensions: &'static [&'static str]) -> Self {
        Self { saving: true, ..Self::open(path, extensions) }
    }

    /// The path.
    #[must_use]
    pub fn path(&self) -> PathBuf {
        PathBuf::from(self.text.trim())
    }

    /// The folder the browse list shows: the path if it is a folder, else
    /// its parent.
    fn folder(&self) -> PathBuf {
        let p = self.path();
        if p.is_dir() {
            return p;
        }
        match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        }
    }

    fn list(&self, dir: &Path) -> Listing {
        let read = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let mut entries: Vec<(String, bool)> = read
            .filter_map(Result::ok)
            .filter_map(|e| {
                let name = e.file_name().to_string_lossy().into_owned();
                if name.starts_with('.') {
                    return None;
                }
                let is_dir = e.path().is_dir();
                let wanted = self.extensions.iter().any(|x| name.to_lowercase().ends_with(&format!(".{x}")));
                (is_dir || wanted).then_some((name, is_dir))
            })
            .take(MAX_ENTRIES)
            .collect();
        entries.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.to_lowercase().cmp(&b.0.to_lowercase())));
        Ok(entries)
    }

    /// The field, a Browse toggle and, while browsing, the list. `label`
    /// names the field for screen readers and tests. Returns true when the
    /// path changed.
    pub fn ui(&mut self, ui: &mut Ui, label: &str) -> bool {
        let mut changed = false;
        ui.horizontal(|ui| {
            let l = ui.label(label);
            changed |=
                ui.add(egui::TextEdit::singleline(&mut self.text).desired_width(320.0)).labelled_by(l.id).changed();
            if ui
                .selectable_label(self.browsing, "Browse")
                .on_hover_text(format!("Pick the {} from a list", label.to_lowercase()))
                .clicked()
            {
                self.browsing = !self.browsing;
            }
        });
        if !self.browsing {
            return changed;
        }
        let folder = self.folder();
        if self.listing.as_ref().is_none_or(|(d, _)| *d != folder) {
            self.listing = Some((folder.clone(), self.list(&folder)));
        }
        let file_name = self.path().file_name().filter(|_| !self.path().is_dir()).map(|n| n.to_os_string());
        let mut go: Option<PathBuf> = None;
        egui::Frame::group(ui.style()).show(ui, |ui| {
            ui.label(folder.display().to_string());
            egui::ScrollArea::vertical().max_height(160.0).id_salt(("browse", label)).show(ui, |ui| {
                if let Some(up) = folder.parent()
                    && ui.button(".. (parent folder)").clicked()
                {
                    go = Some(up.to_path_buf());
                }
                match self.listing.as_ref().map(|(_, l)| l) {
                    Some(Ok(entries)) => {
                        for (name, is_dir) in entries {
                            let text = if *is_dir { format!("{name}/") } else { name.clone() };
                            if ui.selectable_label(false, text).clicked() {
                                go = Some(folder.join(name));
                            }
                        }
                    }
                    Some(Err(e)) => {
                        ui.colored_label(egui::Color32::from_rgb(230, 180, 80), e);
                    }
                    None => {}
                }
            });
        });
        if let Some(target) = go {
            if target.is_dir() {
                // Entering a folder keeps the file name being written.
                self.text = match &file_name {
                    Some(n) if self.saving && !target.join(n).is_dir() => target.join(n),
                    _ => target,
                }
                .display()
                .to_string();
            } else {
                self.text = target.display().to_string();
                self.browsing = false;
            }
            changed = true;
        }
        changed
    }
}
