//! A combo box over every value of a closed list (a mapping, a channel),
//! labelled so screen readers and UI tests find it by its label.

use eframe::egui::{self, Response, Ui};

/// A combo box with salt `id` and the label `label` that picks `value`
/// among `all`, each shown by `name`.
pub(crate) fn pick_one<T: Copy + PartialEq>(
    ui: &mut Ui,
    id: &str,
    label: &Response,
    value: &mut T,
    all: impl IntoIterator<Item = T>,
    name: fn(T) -> &'static str,
) -> Response {
    egui::ComboBox::from_id_salt(id)
        .selected_text(name(*value))
        .show_ui(ui, |ui| {
            for v in all {
                ui.selectable_value(value, v, name(v));
            }
        })
        .response
        .labelled_by(label.id)
}
