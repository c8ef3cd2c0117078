//! The preview: the scene (shape, light, time, bump method), the render
//! worker that refines it coarse to fine, and the panel that shows it.
//! A new render starts only when something that changes the image changed
//! (the material as it renders, see `Material::effective`, or the scene).

use eframe::egui::{self, Color32, Slider, TextureHandle, TextureOptions, Ui};
use texcore::render::{Camera, Geometry, PassReport, Scene};
use texcore::{BumpMethod, Material};

use crate::worker::RenderWorker;

/// Preview image side in pixels.
pub const PREVIEW_SIZE: usize = 512;

/// The preview's state.
pub struct Preview {
    /// What is rendered besides the material.
    pub scene: Scene,
    /// Playing animation time forward.
    pub playing: bool,
    worker: RenderWorker,
    requested: Option<(Material, Scene)>,
    texture: Option<TextureHandle>,
    last_pass: Option<PassReport>,
    shown_generation: u64,
    size: usize,
}

impl Preview {
    /// A preview of `geometry`; `ctx` is asked to repaint as passes arrive.
    #[must_use]
    pub fn new(geometry: Geometry, ctx: Option<egui::Context>) -> Self {
        Self {
            scene: Scene { geometry, ..Scene::default() },
            playing: false,
            worker: RenderWorker::spawn(ctx),
            requested: None,
            texture: None,
            last_pass: None,
            shown_generation: 0,
            size: PREVIEW_SIZE,
        }
    }

    /// The render generation last requested.
    #[must_use]
    pub fn generation(&self) -> u64 {
        self.worker.generation()
    }

    /// The generation of the image on screen, and its last pass.
    #[must_use]
    pub fn shown(&self) -> (u64, Option<PassReport>) {
        (self.shown_generation, self.last_pass)
    }

    /// Starts a render when the image would differ from the one requested.
    pub fn request_if_changed(&mut self, material: &Material) {
        let wanted = (material.effective(), self.scene);
        if self.requested.as_ref() != Some(&wanted) {
            self.worker.request(material, self.scene, self.size);
            self.requested = Some(wanted);
        }
    }

    /// Uploads the newest pass that has arrived (never waits).
    pub fn receive_passes(&mut self, ctx: &egui::Context) {
        if let Some(pass) = self.worker.latest() {
            // Coarse passes are blocks of one sample: show them as blocks.
            let filter = if pass.report.step > 1 { TextureOptions::NEAREST } else { TextureOptions::LINEAR };
            match &mut self.texture {
                Some(t) => t.set(pass.image, filter),
                None => self.texture = Some(ctx.load_texture("preview", pass.image, filter)),
            }
            self.shown_generation = pass.generation;
            self.last_pass = Some(pass.report);
        }
    }

    /// Moves time forward while playing.
    pub fn advance_time(&mut self, ui: &Ui) {
        if self.playing {
            self.scene.time += ui.input(|i| i.stable_dt).min(0.1);
            ui.ctx().request_repaint();
        }
    }

    /// The status text of the render ("pass 3, step 4 px, ...").
    #[must_use]
    pub fn status(&self) -> String {
        match self.last_pass {
            Some(r) => {
                let stale = self.shown_generation != self.worker.generation();
                let state = if stale {
                    ", rendering..."
                } else if r.last {
                    ", done"
                } else {
                    ""
                };
                format!(
                    "pass {}, step {} px, {} px, {:.0} ms{state}",
                    r.pass,
                    r.step,
                    self.size,
                    r.elapsed.as_secs_f64() * 1e3
                )
            }
            None => "rendering...".into(),
        }
    }

    /// The preview panel: shape buttons, the image (drag to move the light)
    /// and the animation controls.
    pub fn ui(&mut self, ui: &mut Ui) {
        let Self { scene, playing, texture, .. } = self;
        ui.horizontal(|ui| {
            for g in Geometry::ALL {
                ui.selectable_value(&mut scene.geometry, g, g.name());
            }
            ui.separator();
            let mut naive = scene.bump == BumpMethod::Unprojected;
            ui.checkbox(&mut naive, "unprojected bump")
                .on_hover_text("Compare with the naive bump mapping that adds the gradient to the normal");
            scene.bump = if naive { BumpMethod::Unprojected } else { BumpMethod::SurfaceGradient };
        });
        let side = ui.available_width().min(ui.available_height() - 40.0).max(64.0);
        let (rect, response) = ui.allocate_exact_size(egui::vec2(side, side), egui::Sense::click_and_drag());
        let response = response.on_hover_text("Drag to move the light");
        if let Some(t) = texture {
            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            ui.painter().image(t.id(), rect, uv, Color32::WHITE);
        }
        if (response.dragged() || response.clicked())
            && let Some(pos) = response.interact_pointer_pos()
        {
            // The pointer's place on a hemisphere facing the viewer.
            let x = ((pos.x - rect.center().x) / (rect.width() * 0.5)).clamp(-1.0, 1.0);
            let y = ((rect.center().y - pos.y) / (rect.height() * 0.5)).clamp(-1.0, 1.0);
            let z = (1.0 - x * x - y * y).max(0.05).sqrt();
            let (right, up, forward) = Camera::framing(scene.geometry).basis();
            scene.light.direction = (right * x + up * y - forward * z).normalize();
        }
        ui.horizontal(|ui| {
            let label = if *playing { "Pause" } else { "Play" };
            if ui.button(label).on_hover_text(label).clicked() {
                *playing = !*playing;
            }
            ui.add(Slider::new(&mut scene.time, 0.0..=20.0).text("time (s)").clamping(egui::SliderClamping::Never));
        });
    }
}
