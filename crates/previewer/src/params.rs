//! The parameters panel: a widget for every parameter of the selected
//! layer, generated from its `ParamSpec` — sliders over the suggested range
//! (typing any value inside the hard limits is allowed), color pickers,
//! choice boxes, the spline editor and level fields; each with the doc line
//! and the `--set` id as tooltip, a reset to default and a lock. Parameters
//! that do nothing with the current choices are greyed out and say why.

use std::collections::BTreeSet;

use eframe::egui::{self, Button, Checkbox, ComboBox, DragValue, Slider, SliderClamping, Ui};
use texcore::glam::Vec3;
use texcore::{ParamKind, ParamSet, ParamSpec, ParamValue, find_texture};

use crate::editor::Editor;
use crate::spline_editor::spline_editor;

/// The locked (layer, parameter id) pairs: randomize, mutate and evolution
/// leave them alone.
pub type Locks = BTreeSet<(usize, String)>;

/// The tooltip of a parameter: its doc line and the id `bake --set` takes.
#[must_use]
pub fn tooltip(spec: &ParamSpec) -> String {
    format!("{}\n\nid: {} (bake --set LAYER.{}=…)", spec.doc, spec.id, spec.id)
}

/// The panel for the selected layer at animation time `time`; every change
/// is an undo step (a drag or a typed value is one). A keyed parameter
/// shows its value at `time`, and editing it keys it there; the key strip
/// below the parameters moves `time` between keys.
pub fn params_panel(ui: &mut Ui, editor: &mut Editor, locks: &mut Locks, time: &mut f32) {
    let doc = editor.doc();
    let selected = doc.selected;
    let Some(layer) = doc.selected_layer() else {
        ui.label("Add a layer to begin.");
        return;
    };
    let Some(texture) = find_texture(&layer.texture) else {
        ui.label(format!("unknown texture {}", layer.texture));
        return;
    };
    ui.heading(texture.label());
    ui.label(texture.doc());
    ui.separator();
    let before = layer.params.clone();
    let mut edited = layer.clone();
    let (mut key, mut continuing) = (None, false);
    for spec in texture.params() {
        let lock_key = (selected, spec.id.to_string());
        let mut locked = locks.contains(&lock_key);
        let inactive = spec.inactive_reason(&before, texture.params());
        // The row shows and edits the value at the current time.
        let mut shown = edited.params.at(*time).into_owned();
        let keying = texcore::keys::keyable(spec.kind).then(|| Keying::of(&edited.params, spec.id, *time));
        let row = ui.add_enabled_ui(inactive.is_none(), |ui| param_row(ui, spec, &mut shown, &mut locked, keying));
        if let Some(why) = inactive {
            row.response.on_disabled_hover_text(why);
        }
        if row.inner.changed
            && let Some(value) = shown.get(spec.id).cloned()
        {
            key = Some(format!("{selected}.{}", spec.id));
            continuing |= row.inner.dragging;
            // The row gives only values of the parameter's kind, within its
            // hard limits; one it could not take would be left out.
            let _ = edited.set_param(spec.id, value, texcore::Edit::ByHand { time: *time });
        }
        if row.inner.key_toggled
            && let Some(value) = shown.get(spec.id).cloned()
        {
            key = Some(format!("{selected}.{}.keys", spec.id));
            let params = &mut edited.params;
            match params.keys(spec.id) {
                Some(keys) if keys.has_key_at(*time) => {
                    let rest = keys.clone().without(*time);
                    params.set_keys(spec.id, rest);
                    params.set(spec.id, value);
                }
                _ => params.key(spec.id, *time, value),
            }
        }
        if locked {
            locks.insert(lock_key);
        } else {
            locks.remove(&lock_key);
        }
    }
    key_strip(ui, &edited.params, time);
    if let Some(key) = key {
        editor.edit(&key, continuing, |d| d.material.layers[selected].params = edited.params);
    }
}

/// A keyable parameter's keys as its row shows them.
#[derive(Clone, Copy)]
pub struct Keying {
    /// The parameter has keys.
    pub keyed: bool,
    /// One of them is at the current time.
    pub here: bool,
}

impl Keying {
    fn of(params: &ParamSet, id: &str, time: f32) -> Self {
        let keys = params.keys(id);
        Self { keyed: keys.is_some(), here: keys.is_some_and(|k| k.has_key_at(time)) }
    }
}

/// The times of the layer's keys on a strip, with buttons that step the
/// time to the previous and next key.
fn key_strip(ui: &mut Ui, params: &ParamSet, time: &mut f32) {
    let mut times: Vec<f32> = params.keyed().flat_map(|(_, k)| k.keys().iter().map(|(t, _)| *t)).collect();
    if times.is_empty() {
        return;
    }
    times.sort_by(f32::total_cmp);
    times.dedup_by(|a, b| (*a - *b).abs() < texcore::keys::SAME_TIME);
    ui.separator();
    ui.horizontal(|ui| {
        let previous = times.iter().rev().copied().find(|t| *t < *time - texcore::keys::SAME_TIME);
        let next = times.iter().copied().find(|t| *t > *time + texcore::keys::SAME_TIME);
        if ui
            .add_enabled(previous.is_some(), Button::new("previous key"))
            .on_hover_text("Go to the previous key")
            .clicked()
        {
            *time = previous.unwrap_or(*time);
        }
        let span = times.last().copied().unwrap_or(0.0).max(*time).max(1.0);
        let (rect, response) = ui.allocate_exact_size(egui::vec2(200.0, 18.0), egui::Sense::click());
        let painter = ui.painter();
        painter.rect_filled(rect, 2.0, ui.visuals().extreme_bg_color);
        let x = |t: f32| rect.left() + rect.width() * (t / span).clamp(0.0, 1.0);
        for &t in &times {
            let centre = egui::pos2(x(t), rect.center().y);
            painter.circle_filled(centre, 4.0, ui.visuals().selection.bg_fill);
        }
        painter.vline(x(*time), rect.y_range(), ui.visuals().widgets.active.fg_stroke);
        if response.clicked()
            && let Some(pos) = response.interact_pointer_pos()
        {
            *time = ((pos.x - rect.left()) / rect.width() * span).max(0.0);
        }
        response.on_hover_text(format!(
            "Keys at {} s; click to set the time",
            times.iter().map(|t| format!("{t:.2}")).collect::<Vec<_>>().join(", ")
        ));
        if ui.add_enabled(next.is_some(), Button::new("next key")).on_hover_text("Go to the next key").clicked() {
            *time = next.unwrap_or(*time);
        }
    });
}

/// What happened to one parameter this frame.
#[derive(Default)]
pub struct Edit {
    /// The value changed.
    pub changed: bool,
    /// The change is part of a continuing drag (one undo step for all of it).
    pub dragging: bool,
    /// The key button was clicked: key the value at the current time, or
    /// remove the key there.
    pub key_toggled: bool,
}

/// One parameter row: label, widget, reset, lock, and for a keyable
/// parameter its key button.
pub fn param_row(
    ui: &mut Ui,
    spec: &ParamSpec,
    params: &mut ParamSet,
    locked: &mut bool,
    keying: Option<Keying>,
) -> Edit {
    let mut edit = Edit::default();
    let current = params.get(spec.id).cloned().unwrap_or_else(|| spec.default.clone());
    ui.horizontal(|ui| {
        let label = ui.label(spec.label).on_hover_text(tooltip(spec));
        let mut value = current.clone();
        let response = match (&spec.kind, &mut value) {
            (ParamKind::Float, ParamValue::Float(v)) => {
                let (lo, hi) = spec.range.unwrap_or((0.0, 1.0));
                let mut slider =
                    Slider::new(v, lo..=hi).clamping(SliderClamping::Never).logarithmic(spec.logarithmic());
                if !spec.unit.is_empty() {
                    slider = slider.suffix(format!(" {}", spec.unit));
                }
                Some(ui.add(slider).labelled_by(label.id))
            }
            (ParamKind::Int, ParamValue::Int(v)) => {
                let (lo, hi) = spec.range.unwrap_or((0.0, 100.0));
                Some(
                    ui.add(Slider::new(v, lo as i64..=hi as i64).clamping(SliderClamping::Never)).labelled_by(label.id),
                )
            }
            (ParamKind::Bool, ParamValue::Bool(b)) => Some(ui.add(Checkbox::without_text(b)).labelled_by(label.id)),
            (ParamKind::Color, ParamValue::Color(c)) => {
                let mut rgb = c.to_array();
                let r = ui.color_edit_button_rgb(&mut rgb).labelled_by(label.id);
                *c = Vec3::from_array(rgb);
                Some(r)
            }
            (ParamKind::Choice(options), ParamValue::Choice(i)) => {
                let before = *i;
                let inner = ComboBox::from_id_salt(spec.id)
                    .selected_text(options.get(*i).copied().unwrap_or("?"))
                    .show_ui(ui, |ui| {
                        for (k, name) in options.iter().enumerate() {
                            ui.selectable_value(i, k, *name);
                        }
                    });
                let mut r = inner.response.labelled_by(label.id);
                if *i != before {
                    r.mark_changed();
                }
                Some(r)
            }
            (ParamKind::Levels, ParamValue::Levels(l)) => {
                let names = ["T1 begin", "T1 end", "T2 begin", "T2 end"];
                let mut any: Option<egui::Response> = None;
                for (v, name) in l.iter_mut().zip(names) {
                    let r = ui
                        .add(DragValue::new(v).speed(0.005).range(0.0..=1.0).max_decimals(3))
                        .on_hover_text(format!("{} {name}", spec.label));
                    any = Some(match any {
                        Some(a) => a | r,
                        None => r,
                    });
                }
                any
            }
            (ParamKind::File, ParamValue::File(path)) => {
                let r = ui
                    .add(egui::TextEdit::singleline(path).hint_text("path to a PNG, JPEG or EXR").desired_width(180.0))
                    .labelled_by(label.id);
                // Say at once when the picture cannot be used.
                if !path.is_empty()
                    && let Err(why) = texcore::picture::Picture::load(std::path::Path::new(path.as_str()))
                {
                    ui.colored_label(egui::Color32::from_rgb(230, 140, 80), "!").on_hover_text(why.to_string());
                }
                Some(r)
            }
            (ParamKind::ColorSpline, ParamValue::Spline(_)) => None,
            _ => None,
        };
        if let Some(r) = response {
            edit.changed |= r.changed() && value != current;
            edit.dragging |= r.dragged() || r.has_focus();
        }
        if edit.changed {
            // Typed values beyond the hard limits stop at them.
            params.set(spec.id, spec.clamp(value));
        }
        let reset_name = format!("Reset {} to its default", spec.label);
        let reset = ui.add(Button::new("reset").small()).accessible_name(&reset_name).on_hover_text(reset_name);
        if reset.clicked() && current != spec.default {
            params.set(spec.id, spec.default.clone());
            edit.changed = true;
        }
        ui.add(Checkbox::without_text(locked))
            .on_hover_text(format!("Lock {} (randomize, mutate and evolution leave it alone)", spec.label));
        if let Some(k) = keying {
            let (text, name) = match (k.keyed, k.here) {
                (_, true) => ("unkey", format!("Remove the key of {} at this time", spec.label)),
                (true, false) => ("key", format!("Key {} at this time (it has keys at other times)", spec.label)),
                (false, _) => ("key", format!("Key {} at this time (animate it)", spec.label)),
            };
            let button = ui.add(Button::new(text).small().selected(k.keyed)).accessible_name(&name).on_hover_text(name);
            edit.key_toggled = button.clicked();
        }
    });
    if let (ParamKind::ColorSpline, Some(ParamValue::Spline(s))) = (&spec.kind, params.get(spec.id).cloned()) {
        let mut spline = s;
        let (changed, dragging) = spline_editor(ui, spec.id, spec.label, &mut spline);
        if changed {
            params.set(spec.id, ParamValue::Spline(spline));
            edit.changed = true;
            edit.dragging |= dragging;
        }
    }
    edit
}
