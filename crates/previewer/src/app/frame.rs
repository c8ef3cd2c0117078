//! The editor's frame: the panels laid out, the dialogs on top, the title
//! and the status line.

use eframe::egui::{self, Color32, Ui, ViewportCommand};

use crate::dialogs::{SaveAsChoice, UnsavedChoice, unsaved_changes_ui};
use crate::export::{Outcome, elsewhere, outcome_ui};
use crate::gallery::Action;
use crate::layers;
use crate::menu::{MenuState, menu_bar, pressed_shortcut};
use crate::params::params_panel;

use super::{AUTOSAVE_SECONDS, PatinaApp, Pending};

impl PatinaApp {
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
        self.end_finished_interaction(&ctx);
        self.preview.request_if_changed(self.editor.material());
    }

    /// A drag ends when the pointer is let go and a typed value when its
    /// field loses focus: the next edit of the same parameter is then an
    /// undo step of its own, not merged into the last one.
    fn end_finished_interaction(&mut self, ctx: &egui::Context) {
        let focused = ctx.memory(egui::Memory::focused);
        if ctx.input(|i| i.pointer.any_released()) || focused != self.focused {
            self.editor.end_interaction();
        }
        self.focused = focused;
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
        params_panel(ui, &mut self.editor, &mut self.locks, &mut self.preview.scene.time);
        if let Some(layer) = self.editor.doc().selected_layer() {
            ui.separator();
            self.plots.show(ui, layer);
            if layer.params.is_keyed() || texcore::find_texture(&layer.texture).is_some_and(|t| t.animated()) {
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
                Outcome::Written(p, look) => match elsewhere(look) {
                    Some(note) => format!("exported {} ({note})", p.display()),
                    None => format!("exported {}", p.display()),
                },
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
            if let Some(outcome @ Outcome::Written(..)) = self.export.outcome() {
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
