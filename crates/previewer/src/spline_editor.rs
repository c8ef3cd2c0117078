//! The graphical color-spline editor: a gradient bar of the spline, a
//! handle per knot to drag along it, a click on the bar to add a knot there,
//! and a color picker and delete button for the selected knot.

use eframe::egui::{self, Color32, Role, Sense, Stroke, Ui, WidgetInfo};
use texcore::glam::Vec3;
use texcore::{ColorSpline, Knot};

/// Converts linear RGB to a screen color.
pub fn to_color32(c: Vec3) -> Color32 {
    let e = |v: f32| (texcore::color::linear_to_srgb(v) * 255.0 + 0.5) as u8;
    Color32::from_rgb(e(c.x), e(c.y), e(c.z))
}

/// Draws the editor; returns (changed, dragging).
pub fn spline_editor(ui: &mut Ui, id: &str, label: &str, spline: &mut ColorSpline) -> (bool, bool) {
    let (mut changed, mut dragging) = (false, false);
    let state_id = ui.make_persistent_id(("spline-selected", id));
    let mut selected: usize = ui.data(|d| d.get_temp(state_id)).unwrap_or(0);
    let width = ui.available_width().clamp(120.0, 360.0);
    let (bar, bar_response) = ui.allocate_exact_size(egui::vec2(width, 22.0), Sense::click());
    let bar_response = bar_response.on_hover_text(format!("{label}: click to add a knot"));
    let prepared = spline.prepare();
    let (lo, hi) = knot_range(spline);
    let painter = ui.painter_at(bar.expand(8.0));
    let strips = 64;
    for i in 0..strips {
        let t0 = i as f32 / strips as f32;
        let t1 = (i + 1) as f32 / strips as f32;
        let x = |t: f32| bar.left() + t * bar.width();
        let rect = egui::Rect::from_min_max(egui::pos2(x(t0), bar.top()), egui::pos2(x(t1) + 0.5, bar.bottom()));
        painter.rect_filled(rect, 0.0, to_color32(prepared.eval(lo + (t0 + 0.5 / strips as f32) * (hi - lo))));
    }
    painter.rect_stroke(bar, 0.0, Stroke::new(1.0, Color32::GRAY), egui::StrokeKind::Outside);
    let to_x = |p: f32| bar.left() + (p - lo) / (hi - lo) * bar.width();
    let from_x = |x: f32| lo + (x - bar.left()) / bar.width() * (hi - lo);
    if bar_response.clicked()
        && let Some(pos) = bar_response.interact_pointer_pos()
    {
        let position = from_x(pos.x);
        let value = prepared.eval(position).to_array();
        selected = spline.spline.insert(Knot { position, value });
        changed = true;
    }
    // Knot handles under the bar.
    let (handles, _) = ui.allocate_exact_size(egui::vec2(width, 12.0), Sense::hover());
    let mut moved: Option<(usize, f32)> = None;
    for (i, k) in spline.spline.knots().iter().enumerate() {
        let x = to_x(k.position);
        let rect = egui::Rect::from_center_size(egui::pos2(x, handles.center().y), egui::vec2(10.0, 12.0));
        let r = ui.interact(rect, ui.make_persistent_id((id, "knot", i)), Sense::click_and_drag());
        r.widget_info(|| {
            WidgetInfo::labeled(Role::Button, true, format!("{label} knot {} at {:.3}", i + 1, k.position))
        });
        if r.clicked() || r.drag_started() {
            selected = i;
        }
        if r.dragged() {
            dragging = true;
            moved = Some((i, from_x(x + r.drag_delta().x)));
        }
        let fill = to_color32(Vec3::from_array(k.value));
        let stroke =
            if i == selected { Stroke::new(2.0, Color32::WHITE) } else { Stroke::new(1.0, Color32::DARK_GRAY) };
        let tip = egui::pos2(x, handles.top());
        ui.painter().add(egui::Shape::convex_polygon(
            vec![tip, egui::pos2(x + 5.0, handles.bottom()), egui::pos2(x - 5.0, handles.bottom())],
            fill,
            stroke,
        ));
    }
    if let Some((i, position)) = moved
        && let Some(new_index) = spline.spline.move_knot(i, position)
    {
        selected = new_index;
        changed = true;
    }
    let count = spline.spline.knots().len();
    selected = selected.min(count.saturating_sub(1));
    ui.horizontal(|ui| {
        if let Some(k) = spline.spline.knots().get(selected).copied() {
            ui.label(format!("knot {} of {count}", selected + 1));
            let mut rgb = k.value;
            let swatch_name = format!("{label}: color of the selected knot");
            let swatch = ui.color_edit_button_rgb(&mut rgb);
            swatch.widget_info(|| WidgetInfo::labeled(Role::ColorWell, true, &swatch_name));
            if swatch.on_hover_text(&swatch_name).changed() {
                spline.spline.set_value(selected, rgb);
                changed = true;
            }
            let mut position = k.position;
            let r = ui
                .add(egui::DragValue::new(&mut position).speed(0.005).max_decimals(3))
                .on_hover_text(format!("{label}: position of the selected knot"));
            if r.changed() {
                if let Some(i) = spline.spline.move_knot(selected, position) {
                    selected = i;
                }
                changed = true;
                dragging |= r.dragged();
            }
            if ui
                .add_enabled(count > 1, egui::Button::new("Delete knot"))
                .on_hover_text(format!("{label}: delete the selected knot"))
                .clicked()
            {
                spline.spline.remove(selected);
                selected = selected.saturating_sub(1);
                changed = true;
            }
        }
    });
    ui.data_mut(|d| d.insert_temp(state_id, selected));
    (changed, dragging)
}

/// The span the bar shows: at least 0 to 1, wider when knots lie outside.
fn knot_range(spline: &ColorSpline) -> (f32, f32) {
    let knots = spline.spline.knots();
    let lo = knots.first().map_or(0.0, |k| k.position).min(0.0);
    let hi = knots.last().map_or(1.0, |k| k.position).max(1.0);
    (lo, if hi > lo { hi } else { lo + 1.0 })
}
