//! The editor's commands: what the menus, shortcuts and dialogs ask for,
//! carried out on the document (asking first when unsaved changes would be
//! lost).

use std::path::Path;

use eframe::egui::ViewportCommand;

use crate::dialogs::SaveAsDialog;
use crate::editor::SaveError;
use crate::explore;
use crate::gallery::Gallery;
use crate::menu::Command;
use crate::polish::Polish;

use super::{PatinaApp, Pending};

impl PatinaApp {
    /// Carries out a command (as the menus and shortcuts do).
    pub fn run(&mut self, command: Command) {
        let ctx = self.repaint.clone();
        match command {
            Command::New => self.ask_then(Pending::New),
            Command::Save => self.save(None),
            Command::SaveAs => self.save_as = Some((SaveAsDialog::new(self.editor.doc()), None)),
            Command::Export => {
                let scene = self.preview.scene;
                self.export.open_for(&self.editor.doc().name(), scene.time, scene.geometry);
            }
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
    pub(super) fn ask_then(&mut self, then: Pending) {
        if self.editor.is_dirty() {
            self.unsaved = Some(then);
        } else {
            self.proceed(then);
        }
    }

    pub(super) fn proceed(&mut self, pending: Pending) {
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
    pub(super) fn save(&mut self, then: Option<Pending>) {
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
}
