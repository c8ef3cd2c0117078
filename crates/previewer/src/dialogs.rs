//! The modal dialogs: Save as (a name and a description, asking before
//! replacing a preset of the user's) and the unsaved-changes question asked
//! before a document is closed. Escape or a click beside a dialog cancels.

use std::path::{Path, PathBuf};

use eframe::egui::{self, Button, Id, Modal, TextEdit};

use crate::editor::Document;
use crate::export::file_stem_for;

/// What the user asked the Save as dialog for.
#[derive(Clone, Debug, PartialEq)]
pub enum SaveAsChoice {
    /// Save to `path` with this name and description.
    Save {
        /// The preset file.
        path: PathBuf,
        /// The preset's name.
        name: String,
        /// Its description.
        description: String,
    },
    /// Changed their mind.
    Cancel,
}

/// The Save as dialog.
pub struct SaveAsDialog {
    name: String,
    description: String,
    /// The description of the preset this one is saved from, as a hint.
    previous: String,
    /// The file exists: asking before replacing it.
    replacing: Option<PathBuf>,
}

impl SaveAsDialog {
    /// A dialog for saving `doc` under a new name. The description starts
    /// empty (the old one described another preset) with the old one as a
    /// hint to copy from.
    #[must_use]
    pub fn new(doc: &Document) -> Self {
        let name = if doc.shipped { format!("My {}", doc.name()) } else { doc.name() };
        Self { name, description: String::new(), previous: doc.material.description.clone(), replacing: None }
    }

    /// The file `name` saves to in `folder`.
    #[must_use]
    pub fn path_in(folder: &Path, name: &str) -> PathBuf {
        folder.join(format!("{}.toml", file_stem_for(name)))
    }

    /// Draws the dialog; `folder` is the user's preset folder (None: the
    /// system has no data folder to save into). Returns the user's choice
    /// once made.
    pub fn ui(&mut self, ctx: &egui::Context, folder: Option<&Path>) -> Option<SaveAsChoice> {
        let mut choice = None;
        let modal = Modal::new(Id::unique("save-as")).show(ctx, |ui| {
            ui.set_width(420.0);
            ui.heading("Save as");
            let Some(folder) = folder else {
                ui.label("This system has no data folder to save presets into.");
                if ui.button("Close").clicked() {
                    choice = Some(SaveAsChoice::Cancel);
                }
                return;
            };
            let l = ui.label("Name");
            let name = ui.add(TextEdit::singleline(&mut self.name).desired_width(400.0)).labelled_by(l.id);
            if ui.memory(|m| m.focused().is_none()) {
                name.request_focus();
            }
            if name.changed() {
                self.replacing = None;
            }
            let l = ui.label("Description: what is it for?");
            let hint = if self.previous.is_empty() { String::new() } else { format!("was: {}", self.previous) };
            ui.add(TextEdit::multiline(&mut self.description).hint_text(hint).desired_rows(2).desired_width(400.0))
                .labelled_by(l.id);
            let path = Self::path_in(folder, &self.name);
            ui.label(egui::RichText::new(format!("into {}", path.display())).small());
            let valid = !self.name.trim().is_empty();
            ui.separator();
            let save = |dialog: &Self| SaveAsChoice::Save {
                path: path.clone(),
                name: dialog.name.trim().to_string(),
                description: dialog.description.trim().to_string(),
            };
            if self.replacing.as_ref() == Some(&path) {
                ui.label(format!("You already have a preset in {}. Replace it?", path.display()));
                ui.horizontal(|ui| {
                    if ui.button("Replace").clicked() {
                        choice = Some(save(self));
                    }
                    if ui.button("Keep it").clicked() {
                        self.replacing = None;
                    }
                });
                return;
            }
            ui.horizontal(|ui| {
                let enter = name.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                if (ui.add_enabled(valid, Button::new("Save")).clicked() || (enter && valid)) && choice.is_none() {
                    if path.exists() {
                        self.replacing = Some(path.clone());
                    } else {
                        choice = Some(save(self));
                    }
                }
                if ui.button("Cancel").clicked() {
                    choice = Some(SaveAsChoice::Cancel);
                }
            });
        });
        if choice.is_none() && modal.should_close() {
            choice = Some(SaveAsChoice::Cancel);
        }
        choice
    }
}

/// The answer to "save the changes first?".
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnsavedChoice {
    /// Save them, then go on.
    Save,
    /// Throw them away and go on.
    Discard,
    /// Do not go on.
    Cancel,
}

/// Asks what to do with the unsaved changes of the document named `name`
/// before `doing` ("opening Granite", "quitting"). Returns the answer once
/// given.
pub fn unsaved_changes_ui(ctx: &egui::Context, name: &str, doing: &str) -> Option<UnsavedChoice> {
    let mut choice = None;
    let modal = Modal::new(Id::unique("unsaved-changes")).show(ctx, |ui| {
        ui.set_width(380.0);
        ui.heading("Unsaved changes");
        ui.label(format!("“{name}” has changes that are not saved. Save them before {doing}?"));
        ui.separator();
        ui.horizontal(|ui| {
            if ui.button("Save").clicked() {
                choice = Some(UnsavedChoice::Save);
            }
            if ui.button("Discard changes").clicked() {
                choice = Some(UnsavedChoice::Discard);
            }
            if ui.button("Cancel").clicked() {
                choice = Some(UnsavedChoice::Cancel);
            }
        });
    });
    if choice.is_none() && modal.should_close() {
        choice = Some(UnsavedChoice::Cancel);
    }
    choice
}
