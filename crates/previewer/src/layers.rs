//! The layer stack: top layer first, each with its enable switch, opacity,
//! optional roughness and specular, reorder and remove buttons; and the
//! Add layer menu. Every change is an undo step that remembers the selection, so undoing a reorder keeps the
//! same layer selected and undoing an add selects a layer that exists.

use eframe::egui::{self, Button, Slider, Ui};
use texcore::{Layer, find_texture, registry};

use crate::editor::Editor;

enum Change {
    Up(usize),
    Down(usize),
    Remove(usize),
    Add(&'static str),
}

/// Draws the stack and applies what the user did.
pub fn layers_panel(ui: &mut Ui, editor: &mut Editor) {
    ui.heading("Layers");
    let mut doc = editor.doc().clone();
    let mut change = None;
    let mut select = None;
    let mut dragging = false;
    let count = doc.material.layers.len();
    for i in (0..count).rev() {
        let layer = &mut doc.material.layers[i];
        let label = find_texture(&layer.texture).map_or(layer.texture.as_str(), |t| t.label()).to_string();
        ui.horizontal(|ui| {
            ui.checkbox(&mut layer.enabled, "").on_hover_text(format!("Enable layer {}: {label}", i + 1));
            if ui.selectable_label(doc.selected == i, format!("{}. {label}", i + 1)).clicked() {
                select = Some(i);
            }
            let small = |ui: &mut Ui, enabled: bool, text: &str, name: String| {
                ui.add_enabled(enabled, Button::new(text).small()).accessible_name(&name).on_hover_text(name).clicked()
            };
            if small(ui, i + 1 < count, "up", format!("Move {label} up")) {
                change = Some(Change::Up(i));
            }
            if small(ui, i > 0, "down", format!("Move {label} down")) {
                change = Some(Change::Down(i));
            }
            if small(ui, true, "remove", format!("Remove {label}")) {
                change = Some(Change::Remove(i));
            }
        });
        let r = ui
            .add(Slider::new(&mut layer.opacity, 0.0..=1.0).text("opacity"))
            .on_hover_text(format!("Opacity of layer {}", i + 1));
        dragging |= r.dragged() || r.has_focus();
        dragging |= finish_ui(ui, &mut layer.roughness, i + 1, &ROUGHNESS);
        dragging |= finish_ui(ui, &mut layer.specular, i + 1, &SPECULAR);
    }
    egui::ComboBox::from_label("Add layer").selected_text("texture...").show_ui(ui, |ui| {
        for t in registry() {
            if ui.selectable_label(false, t.label()).on_hover_text(t.doc()).clicked() {
                change = Some(Change::Add(t.id()));
            }
        }
    });
    let key = match change {
        Some(Change::Up(i)) => {
            doc.material.layers.swap(i, i + 1);
            doc.selected = i + 1;
            "move layer"
        }
        Some(Change::Down(i)) => {
            doc.material.layers.swap(i, i - 1);
            doc.selected = i - 1;
            "move layer"
        }
        Some(Change::Remove(i)) => {
            doc.material.layers.remove(i);
            if doc.selected > i {
                doc.selected -= 1;
            }
            "remove layer"
        }
        Some(Change::Add(id)) => {
            if let Some(layer) = Layer::new(id) {
                doc.material.layers.push(layer);
                doc.selected = doc.material.layers.len() - 1;
            }
            "add layer"
        }
        None => "layer settings",
    };
    if let Some(i) = select {
        editor.select(i);
        doc.selected = i;
    }
    if &doc != editor.doc() {
        editor.edit(key, dragging && key == "layer settings", |d| *d = doc);
    }
}

/// One of a layer's finish properties: what it is called and what its
/// tooltips say.
struct Finish {
    /// The slider's label ("roughness").
    name: &'static str,
    /// What the property is, for the tooltips.
    what: &'static str,
    /// What its ends mean ("0 glossy, 1 matte").
    range: &'static str,
}

const ROUGHNESS: Finish = Finish { name: "roughness", what: "specular roughness", range: "0 glossy, 1 matte" };
const SPECULAR: Finish = Finish {
    name: "specular",
    what: "specular reflectance",
    range: "0 no highlight, 0.5 paint or stone, 1 twice that",
};

/// A finish property of the layer (roughness, specular): a switch (off
/// leaves the value of the layers below, whose bare surface has 0.5) and,
/// when on, a slider. True while the slider is dragged.
fn finish_ui(ui: &mut Ui, value: &mut Option<f32>, number: usize, finish: &Finish) -> bool {
    let Finish { name, what, range } = finish;
    let mut dragging = false;
    ui.horizontal(|ui| {
        let mut on = value.is_some();
        let tip = format!("Whether layer {number} sets the surface's {what} ({range})");
        if ui.checkbox(&mut on, "").accessible_name(format!("Layer {number} sets {name}")).on_hover_text(tip).changed()
        {
            *value = on.then_some(value.unwrap_or(0.5));
        }
        let mut shown = value.unwrap_or(0.5);
        let r = ui
            .add_enabled(on, Slider::new(&mut shown, 0.0..=1.0).text(*name))
            .on_hover_text(format!("The {what} of layer {number}: {range}"))
            .on_disabled_hover_text(format!("Layer {number} keeps the {name} of the layers below"));
        if on {
            *value = Some(shown);
        }
        dragging = r.dragged() || r.has_focus();
    });
    dragging
}
