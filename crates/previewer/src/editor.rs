//! The document being edited and what keeps it safe.
//!
//! A [`Document`] is one value: the material, the file it belongs to,
//! whether that file is a shipped preset (never written), and the selected
//! layer. Undo and redo restore all of it, so a Save after an undo writes
//! where the restored material came from. The [`Editor`] also remembers
//! what each file on disk holds, so "unsaved changes" is always the plain
//! comparison of the document with its file.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use texcore::{Layer, Material};

use crate::history::History;

/// The material being edited, with where it belongs.
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    /// The material.
    pub material: Material,
    /// The preset file it was opened from or saved to (canonical path).
    pub file: Option<PathBuf>,
    /// The file is one of Patina's shipped presets: Save acts as Save as.
    pub shipped: bool,
    /// The selected layer (always a valid index, or 0 with no layers).
    pub selected: usize,
}

impl Document {
    /// A document with no file.
    #[must_use]
    pub fn untitled(material: Material) -> Self {
        Self { material, file: None, shipped: false, selected: 0 }
    }

    /// The name shown in the title bar and dialogs.
    #[must_use]
    pub fn name(&self) -> String {
        if !self.material.name.trim().is_empty() {
            return self.material.name.clone();
        }
        self.file
            .as_ref()
            .and_then(|f| f.file_stem())
            .map_or_else(|| "Untitled".to_string(), |s| s.to_string_lossy().into_owned())
    }

    /// The file Save writes: None for shipped presets and untitled
    /// documents (Save then asks for a name).
    #[must_use]
    pub fn writable_file(&self) -> Option<&Path> {
        self.file.as_deref().filter(|_| !self.shipped)
    }

    /// The selected layer, if there is one.
    #[must_use]
    pub fn selected_layer(&self) -> Option<&Layer> {
        self.material.layers.get(self.selected)
    }

    fn clamp_selection(&mut self) {
        self.selected = self.selected.min(self.material.layers.len().saturating_sub(1));
    }
}

/// A new document: one noise layer.
#[must_use]
pub fn blank_material() -> Material {
    Material { name: "Untitled".into(), layers: Layer::new("noise_color").into_iter().collect(), ..Material::default() }
}

/// Why a document could not be saved where asked.
#[derive(Debug)]
pub enum SaveError {
    /// The document has no file of its own, or its file is shipped: ask
    /// for a name (Save as).
    NeedsName,
    /// The target is a shipped preset.
    Shipped(PathBuf),
    /// Writing failed; the previous file is intact.
    Io(std::io::Error),
}

impl std::fmt::Display for SaveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SaveError::NeedsName => write!(f, "this preset has no file of its own yet: use Save as"),
            SaveError::Shipped(p) => write!(f, "{} is a shipped preset and is never overwritten", p.display()),
            SaveError::Io(e) => write!(f, "save failed, nothing was overwritten: {e}"),
        }
    }
}

/// The document, its undo history and what the files on disk hold.
pub struct Editor {
    doc: Document,
    history: History<Document>,
    /// The material each file held when last read or written here.
    on_disk: HashMap<PathBuf, Material>,
    /// What an untitled document starts as (unsaved changes: anything else).
    untitled_baseline: Material,
    shipped_dir: PathBuf,
}

/// `path` made absolute and resolved, where it exists.
#[must_use]
pub fn canonical(path: &Path) -> PathBuf {
    path.canonicalize().unwrap_or_else(|_| {
        if path.is_absolute() {
            path.to_path_buf()
        } else {
            std::env::current_dir().map_or_else(|_| path.to_path_buf(), |d| d.join(path))
        }
    })
}

impl Editor {
    /// An editor on `doc`; files under `shipped_dir` are never written.
    #[must_use]
    pub fn new(doc: Document, shipped_dir: &Path) -> Self {
        let shipped_dir = canonical(shipped_dir);
        let mut editor = Self {
            untitled_baseline: doc.material.clone(),
            doc,
            history: History::default(),
            on_disk: HashMap::new(),
            shipped_dir,
        };
        if let Some(file) = editor.doc.file.clone() {
            let file = canonical(&file);
            editor.doc.shipped = editor.is_shipped(&file);
            // What the file holds now decides whether the document differs.
            if let Ok(parsed) = texcore::load_preset(&file) {
                editor.on_disk.insert(file.clone(), parsed.material);
            }
            editor.doc.file = Some(file);
        }
        editor.doc.clamp_selection();
        editor
    }

    /// Whether `path` is one of the shipped presets.
    #[must_use]
    pub fn is_shipped(&self, path: &Path) -> bool {
        canonical(path).starts_with(&self.shipped_dir)
    }

    /// The document.
    #[must_use]
    pub fn doc(&self) -> &Document {
        &self.doc
    }

    /// The material being edited.
    #[must_use]
    pub fn material(&self) -> &Material {
        &self.doc.material
    }

    /// Whether the document differs from its file (or, untitled, from how
    /// it started).
    #[must_use]
    pub fn is_dirty(&self) -> bool {
        match &self.doc.file {
            Some(f) => self.on_disk.get(f) != Some(&self.doc.material),
            None => self.doc.material != self.untitled_baseline,
        }
    }

    /// The window title: the document's name, its file, and a marker when
    /// there are unsaved changes.
    #[must_use]
    pub fn title(&self) -> String {
        let marker = if self.is_dirty() { "● " } else { "" };
        let file = match &self.doc.file {
            Some(f) => {
                let name = f.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
                if self.doc.shipped { format!("{name}, shipped") } else { name }
            }
            None => "not saved".into(),
        };
        format!("{marker}{} ({file}) — Patina", self.doc.name())
    }

    /// Applies `change` to the document as one undoable step named `key`
    /// (`continuing`: part of the interaction that made the last step, so
    /// merged into it). Nothing is recorded when nothing changed.
    pub fn edit(&mut self, key: &str, continuing: bool, change: impl FnOnce(&mut Document)) {
        let before = self.doc.clone();
        change(&mut self.doc);
        self.doc.clamp_selection();
        // A change of selection alone is not a step of its own.
        if self.doc.material != before.material {
            self.history.record(&before, key, continuing);
        }
    }

    /// Replaces the material as one undoable step.
    pub fn replace_material(&mut self, material: Material, what: &str) {
        self.edit(what, false, |d| d.material = material);
    }

    /// Selects layer `i` (not an undo step).
    pub fn select(&mut self, i: usize) {
        self.doc.selected = i;
        self.doc.clamp_selection();
    }

    /// Ends the current interaction (the pointer was released, the field
    /// lost focus): the next edit starts a new undo step.
    pub fn end_interaction(&mut self) {
        self.history.break_merge();
    }

    /// Undoes the last step: material, file and selection together.
    pub fn undo(&mut self) {
        if let Some(d) = self.history.undo(&self.doc) {
            self.doc = d;
        }
    }

    /// Redoes the last undone step.
    pub fn redo(&mut self) {
        if let Some(d) = self.history.redo(&self.doc) {
            self.doc = d;
        }
    }

    /// Whether there is anything to undo.
    #[must_use]
    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }

    /// Whether there is anything to redo.
    #[must_use]
    pub fn can_redo(&self) -> bool {
        self.history.can_redo()
    }

    /// Opens the preset at `path` as one undoable step; returns its notes.
    ///
    /// # Errors
    /// The preset's error (with file:line:col); the document is unchanged.
    pub fn open(&mut self, path: &Path) -> Result<Vec<String>, texcore::PresetError> {
        let parsed = texcore::load_preset(path)?;
        let file = canonical(path);
        self.on_disk.insert(file.clone(), parsed.material.clone());
        let shipped = self.is_shipped(&file);
        let doc = Document { material: parsed.material, file: Some(file), shipped, selected: 0 };
        self.history.record(&self.doc, "open", false);
        self.doc = doc;
        Ok(parsed.notes)
    }

    /// Starts a new untitled document as one undoable step.
    pub fn new_document(&mut self) {
        let material = blank_material();
        self.untitled_baseline = material.clone();
        self.history.record(&self.doc, "new", false);
        self.doc = Document::untitled(material);
    }

    /// Saves over the document's own file.
    ///
    /// # Errors
    /// [`SaveError::NeedsName`] for shipped and untitled documents;
    /// [`SaveError::Io`] when writing fails (the file is then intact).
    pub fn save(&mut self) -> Result<PathBuf, SaveError> {
        let file = self.doc.writable_file().ok_or(SaveError::NeedsName)?.to_path_buf();
        self.write(&file)?;
        Ok(file)
    }

    /// Saves the document, named `name` and described by `description`,
    /// to `path`, which becomes its file. Renaming is part of the same
    /// undoable step.
    ///
    /// # Errors
    /// When `path` is a shipped preset, or writing fails.
    pub fn save_as(&mut self, path: &Path, name: &str, description: &str) -> Result<(), SaveError> {
        if self.is_shipped(path) {
            return Err(SaveError::Shipped(path.to_path_buf()));
        }
        let before = self.doc.clone();
        let mut doc = self.doc.clone();
        doc.material.name = name.trim().to_string();
        doc.material.description = description.trim().to_string();
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(SaveError::Io)?;
        }
        texcore::save_preset(&doc.material, path).map_err(SaveError::Io)?;
        let file = canonical(path);
        self.on_disk.insert(file.clone(), doc.material.clone());
        doc.file = Some(file);
        doc.shipped = false;
        if doc != before {
            self.history.record(&before, "save as", false);
        }
        self.doc = doc;
        Ok(())
    }

    fn write(&mut self, file: &Path) -> Result<(), SaveError> {
        if self.is_shipped(file) {
            return Err(SaveError::Shipped(file.to_path_buf()));
        }
        texcore::save_preset(&self.doc.material, file).map_err(SaveError::Io)?;
        self.on_disk.insert(file.to_path_buf(), self.doc.material.clone());
        Ok(())
    }

    /// Throws the unsaved changes away: back to what the file holds (or the
    /// untitled start), as one undoable step.
    pub fn revert(&mut self) {
        let material = match &self.doc.file {
            Some(f) => self.on_disk.get(f).cloned(),
            None => Some(self.untitled_baseline.clone()),
        };
        if let Some(m) = material {
            self.replace_material(m, "revert");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write_preset(dir: &Path, name: &str, texture: &str) -> PathBuf {
        let path = dir.join(format!("{name}.toml"));
        let m = Material { name: name.into(), layers: vec![Layer::new(texture).unwrap()], ..Material::default() };
        texcore::save_preset(&m, &path).unwrap();
        path
    }

    #[test]
    fn undo_after_save_as_and_loads_saves_where_the_material_came_from() {
        // Save as "X" -> load another -> load X -> undo -> Save must not
        // write the other preset's material into X.
        let shipped = tempfile::tempdir().unwrap();
        let user = tempfile::tempdir().unwrap();
        let other = write_preset(user.path(), "other", "checker_tiles");
        let mut e = Editor::new(Document::untitled(blank_material()), shipped.path());
        let x = user.path().join("x.toml");
        e.save_as(&x, "X", "").unwrap();
        let x_material = e.material().clone();
        e.open(&other).unwrap();
        e.open(&x).unwrap();
        e.undo();
        assert_eq!(e.doc().file.as_deref(), Some(canonical(&other).as_path()), "undo restores the file too");
        e.save().unwrap();
        assert_eq!(texcore::load_preset(&x).unwrap().material, x_material, "X.toml keeps X's material");
    }

    #[test]
    fn shipped_presets_are_never_written_however_they_were_opened() {
        let shipped = tempfile::tempdir().unwrap();
        let path = write_preset(shipped.path(), "granite", "cellular_stones");
        let before = std::fs::read(&path).unwrap();
        // A relative path, as the README's command gives it.
        let relative = pathdiff(&path);
        let mut e = Editor::new(Document::untitled(blank_material()), shipped.path());
        e.open(&relative).unwrap();
        assert!(e.doc().shipped);
        e.edit("scale", false, |d| d.material.layers[0].opacity = 0.5);
        assert!(matches!(e.save(), Err(SaveError::NeedsName)));
        assert!(matches!(e.save_as(&path, "granite", ""), Err(SaveError::Shipped(_))));
        assert_eq!(std::fs::read(&path).unwrap(), before);
    }

    /// `path` relative to the current folder when possible.
    fn pathdiff(path: &Path) -> PathBuf {
        let cwd = std::env::current_dir().unwrap();
        let mut up = PathBuf::new();
        let mut base = cwd.as_path();
        loop {
            if let Ok(rest) = path.strip_prefix(base) {
                return up.join(rest);
            }
            up.push("..");
            match base.parent() {
                Some(p) => base = p,
                None => return path.to_path_buf(),
            }
        }
    }

    #[test]
    fn the_dirty_marker_follows_the_file_through_edits_saves_and_undo() {
        let shipped = tempfile::tempdir().unwrap();
        let user = tempfile::tempdir().unwrap();
        let path = write_preset(user.path(), "mine", "marble");
        let mut e = Editor::new(Document::untitled(blank_material()), shipped.path());
        e.open(&path).unwrap();
        assert!(!e.is_dirty());
        assert_eq!(e.title(), "mine (mine.toml) — Patina");
        e.edit("opacity", false, |d| d.material.layers[0].opacity = 0.5);
        assert!(e.is_dirty());
        assert!(e.title().starts_with("● mine"), "{}", e.title());
        e.undo();
        assert!(!e.is_dirty(), "undoing back to the file's content is clean");
        e.redo();
        e.save().unwrap();
        assert!(!e.is_dirty());
        e.undo();
        assert!(e.is_dirty(), "the file now holds the edit, so the undone state differs");
    }

    #[test]
    fn undo_restores_a_selection_that_exists() {
        let shipped = tempfile::tempdir().unwrap();
        let mut e = Editor::new(Document::untitled(blank_material()), shipped.path());
        e.edit("add layer", false, |d| {
            d.material.layers.push(Layer::new("weathering").unwrap());
            d.selected = 1;
        });
        e.undo();
        assert_eq!(e.doc().selected, 0);
        assert!(e.doc().selected_layer().is_some());
    }
}
