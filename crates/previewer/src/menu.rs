//! The menu bar and keyboard shortcuts: every menu item is a [`Command`],
//! shows its shortcut, and the app carries commands out in one place.

use eframe::egui::{self, Button, Key, KeyboardShortcut, Modifiers, Slider, Ui};

/// Something the user asked for from a menu or a shortcut.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Command {
    /// Start an untitled document.
    New,
    /// Save over the document's own file (Save as for shipped presets).
    Save,
    /// Save under a new name in the user's preset folder.
    SaveAs,
    /// Open the Export window.
    Export,
    /// Leave the app (asking first about unsaved changes).
    Quit,
    /// Undo the last change.
    Undo,
    /// Redo the last undone change.
    Redo,
    /// Vary every unlocked parameter wildly.
    Randomize,
    /// Take a small random step.
    Mutate,
    /// Open or close the evolution gallery.
    Evolve,
    /// Start or stop polishing.
    Polish,
}

impl Command {
    /// The keyboard shortcut, if the command has one.
    #[must_use]
    pub fn shortcut(self) -> Option<KeyboardShortcut> {
        let cmd = |key| Some(KeyboardShortcut::new(Modifiers::COMMAND, key));
        let cmd_shift = |key| Some(KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, key));
        match self {
            Command::New => cmd(Key::N),
            Command::Save => cmd(Key::S),
            Command::SaveAs => cmd_shift(Key::S),
            Command::Export => cmd(Key::E),
            Command::Quit => cmd(Key::Q),
            Command::Undo => cmd(Key::Z),
            Command::Redo => cmd_shift(Key::Z),
            Command::Randomize => cmd(Key::R),
            Command::Mutate => cmd(Key::M),
            Command::Evolve | Command::Polish => None,
        }
    }

    /// Commands with shortcuts, the ones with more modifiers first (so
    /// Ctrl+Shift+Z is not taken for Ctrl+Z).
    const WITH_SHORTCUTS: [Command; 9] = [
        Command::SaveAs,
        Command::Redo,
        Command::New,
        Command::Save,
        Command::Export,
        Command::Quit,
        Command::Undo,
        Command::Randomize,
        Command::Mutate,
    ];
}

/// The command whose shortcut was pressed this frame, if any (consumed).
pub fn pressed_shortcut(ctx: &egui::Context) -> Option<Command> {
    ctx.input_mut(|i| {
        Command::WITH_SHORTCUTS.into_iter().find(|c| c.shortcut().is_some_and(|s| i.consume_shortcut(&s)))
    })
}

/// What the menus need to know to enable and label their items.
pub struct MenuState<'a> {
    /// There is something to undo.
    pub can_undo: bool,
    /// There is something to redo.
    pub can_redo: bool,
    /// The evolution gallery is open.
    pub evolving: bool,
    /// Polish is running.
    pub polishing: bool,
    /// How far randomize may go beyond the suggested ranges.
    pub beyond: &'a mut f32,
}

fn item(ui: &mut Ui, enabled: bool, text: &str, command: Command, hover: &str) -> Option<Command> {
    let mut button = Button::new(text);
    if let Some(s) = command.shortcut() {
        button = button.shortcut_text(ui.ctx().format_shortcut(&s));
    }
    let clicked = ui.add_enabled(enabled, button).on_hover_text(hover).clicked();
    if clicked {
        ui.close();
    }
    clicked.then_some(command)
}

/// The menu bar; returns the command chosen.
pub fn menu_bar(ui: &mut Ui, state: MenuState<'_>) -> Option<Command> {
    let mut chosen = None;
    egui::MenuBar::new().ui(ui, |ui| {
        ui.menu_button("File", |ui| {
            chosen = chosen
                .or(item(ui, true, "New", Command::New, "Start an untitled material"))
                .or(item(ui, true, "Save", Command::Save, "Save over the preset's own file (shipped presets: Save as)"))
                .or(item(ui, true, "Save as...", Command::SaveAs, "Save under a new name into your preset folder"))
                .or(item(ui, true, "Export map...", Command::Export, "Bake the material into a PNG or EXR map"));
            ui.separator();
            chosen = chosen.or(item(ui, true, "Quit", Command::Quit, "Leave Patina"));
        });
        ui.menu_button("Edit", |ui| {
            chosen = chosen.or(item(ui, state.can_undo, "Undo", Command::Undo, "Undo the last change")).or(item(
                ui,
                state.can_redo,
                "Redo",
                Command::Redo,
                "Redo the last undone change",
            ));
        });
        ui.menu_button("Explore", |ui| {
            chosen = chosen
                .or(item(ui, true, "Randomize", Command::Randomize, "Vary every unlocked parameter wildly"))
                .or(item(ui, true, "Mutate", Command::Mutate, "A small random step from here"));
            ui.add(Slider::new(state.beyond, 0.0..=1.0).text("beyond range"))
                .on_hover_text("How far randomize may go past the suggested ranges");
        });
        // The exploration tools also sit on the bar itself, one click away.
        if ui.button("Randomize").on_hover_text("Vary every unlocked parameter wildly").clicked() {
            chosen = Some(Command::Randomize);
        }
        if ui.button("Mutate").on_hover_text("A small random step from here").clicked() {
            chosen = Some(Command::Mutate);
        }
        let evolve = if state.evolving { "Stop evolving" } else { "Evolve" };
        if ui.button(evolve).on_hover_text("A gallery of variants that learns from your picks").clicked() {
            chosen = Some(Command::Evolve);
        }
        let polish = if state.polishing { "Stop polishing" } else { "Polish" };
        if ui.button(polish).on_hover_text("Try each parameter a little up and down, keep the best").clicked() {
            chosen = Some(Command::Polish);
        }
    });
    chosen
}
