//! Patina's previewer: a sphere of fractal noise whose parameters sit on
//! sliders. The full editor (layers, presets, progressive refinement) grows
//! from here.

use eframe::egui;
use texcore::{Fractal, glam::Vec3};

const SIZE: usize = 256;

struct App {
    fractal: Fractal,
    texture: Option<egui::TextureHandle>,
    dirty: bool,
}

/// Shades a unit sphere seen along -Y with the fractal as its gray level.
fn render_sphere(fractal: &Fractal) -> egui::ColorImage {
    let prepared = fractal.prepare();
    let light = Vec3::new(-0.5, -0.7, 0.6).normalize();
    let mut pixels = vec![egui::Color32::from_gray(40); SIZE * SIZE];
    for (i, px) in pixels.iter_mut().enumerate() {
        let (col, row) = (i % SIZE, i / SIZE);
        let x = (col as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0;
        let z = 1.0 - (row as f32 + 0.5) / SIZE as f32 * 2.0;
        let r2 = x * x + z * z;
        if r2 >= 1.0 {
            continue;
        }
        let p = Vec3::new(x, -(1.0 - r2).sqrt(), z);
        let v = prepared.value3(p, 2.0 / SIZE as f32);
        let shade = p.dot(light).max(0.0) * 0.8 + 0.2;
        let gray = ((0.5 + 0.5 * v).clamp(0.0, 1.0) * shade).powf(1.0 / 2.2);
        *px = egui::Color32::from_gray((gray * 255.0) as u8);
    }
    egui::ColorImage::new([SIZE, SIZE], pixels)
}

impl eframe::App for App {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let f = &mut self.fractal;
        let mut changed = false;
        changed |= ui.add(egui::Slider::new(&mut f.scale, 0.05..=4.0).text("scale")).changed();
        changed |= ui.add(egui::Slider::new(&mut f.octaves, 1.0..=10.0).text("octaves")).changed();
        changed |= ui.add(egui::Slider::new(&mut f.amplitude_ratio, 0.2..=0.8).text("amplitude ratio")).changed();
        changed |= ui.add(egui::Slider::new(&mut f.seed, 0..=100).text("seed")).changed();
        changed |= ui.checkbox(&mut f.rotate, "rotate octaves").changed();
        if changed || self.dirty || self.texture.is_none() {
            let image = render_sphere(&self.fractal);
            match &mut self.texture {
                Some(t) => t.set(image, egui::TextureOptions::LINEAR),
                None => {
                    self.texture = Some(ui.ctx().load_texture("sphere", image, egui::TextureOptions::LINEAR));
                }
            }
            self.dirty = false;
        }
        if let Some(t) = &self.texture {
            ui.image((t.id(), egui::vec2(SIZE as f32 * 2.0, SIZE as f32 * 2.0)));
        }
    }
}

fn main() -> eframe::Result {
    let options = eframe::NativeOptions {
        renderer: eframe::Renderer::Glow,
        viewport: egui::ViewportBuilder::default().with_inner_size([560.0, 720.0]).with_title("Patina"),
        ..Default::default()
    };
    eframe::run_native(
        "Patina",
        options,
        Box::new(|_cc| {
            Ok(Box::new(App { fractal: Fractal { scale: 0.6, ..Fractal::default() }, texture: None, dirty: true }))
        }),
    )
}
