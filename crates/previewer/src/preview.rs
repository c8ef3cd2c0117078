//! The preview: the scene (shape, light, time, bump method), the render
//! worker that refines it coarse to fine, and the panel that shows it.
//! A new render starts only when something that changes the image changed
//! (the material as it renders, see `Material::effective`, or the scene).

use eframe::egui::{self, Color32, Slider, TextureHandle, TextureOptions, Ui};
use texcore::render::{Camera, Geometry, PassReport, Scene};
use texcore::{BumpMethod, Material};

use crate::worker::{Mode, RenderWorker};

/// Preview image side in pixels before the panel is measured.
pub const PREVIEW_SIZE: usize = 512;
/// The largest preview side rendered (physical pixels); a bigger panel
/// shows this image scaled.
pub const MAX_PREVIEW_SIZE: usize = 2048;

/// The preview's state.
pub struct Preview {
    /// What is rendered besides the material.
    pub scene: Scene,
    /// Playing animation time forward.
    pub playing: bool,
    worker: RenderWorker,
    requested: Option<(Material, Scene, usize, Mode)>,
    /// While playing: the clock time (seconds) and animation time when play
    /// started, so animation time follows the wall clock exactly.
    clock: Option<(f64, f32)>,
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
            clock: None,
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

    /// Starts a render when the image would differ from the one requested:
    /// a full refinement when still, one frame-sized pass while playing.
    pub fn request_if_changed(&mut self, material: &Material) {
        let mode = if self.playing { Mode::Playing } else { Mode::Still };
        let wanted = (material.effective(), self.scene, self.size, mode);
        if self.requested.as_ref() != Some(&wanted) {
            self.worker.request(material, self.scene, self.size, mode);
            self.requested = Some(wanted);
        }
    }

    /// The side in pixels the preview renders at: the panel's size in
    /// physical pixels, up to [`MAX_PREVIEW_SIZE`].
    #[must_use]
    pub fn size(&self) -> usize {
        self.size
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

    /// Moves time forward while playing, following the clock.
    pub fn advance_time(&mut self, ui: &Ui) {
        let now = ui.input(|i| i.time);
        self.tick(now);
        if self.playing {
            ui.ctx().request_repaint();
        }
    }

    /// Sets animation time from the clock (`now`, seconds): while playing it
    /// is the time at which play started plus the clock time since, however
    /// slow the frames are.
    pub fn tick(&mut self, now: f64) {
        match (self.playing, self.clock) {
            (true, None) => self.clock = Some((now, self.scene.time)),
            (true, Some((start, time))) => self.scene.time = time + (now - start) as f32,
            (false, _) => self.clock = None,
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
                let state = if self.playing && !stale { ", playing" } else { state };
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
        let Self { scene, playing, texture, size, clock, .. } = self;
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
        // Render at the panel's physical pixels, so the image is shown
        // one to one: sharp, with no stretched blocks or stair-stepped rim.
        let pixels = (side * ui.ctx().pixels_per_point()).round() as usize;
        *size = pixels.clamp(64, MAX_PREVIEW_SIZE);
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
            let r =
                ui.add(Slider::new(&mut scene.time, 0.0..=20.0).text("time (s)").clamping(egui::SliderClamping::Never));
            if r.changed() {
                // Scrubbing while playing restarts the clock from there.
                *clock = None;
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn playback_time_follows_the_clock_however_slow_the_frames() {
        let mut p = Preview::new(Geometry::Sphere, None);
        p.scene.time = 2.0;
        p.tick(10.0);
        assert_eq!(p.scene.time, 2.0, "paused: time stays");
        p.playing = true;
        p.tick(10.0);
        p.tick(10.5);
        assert_eq!(p.scene.time, 2.5);
        // A frame that took 3 s (a slow render) still advances 3 s.
        p.tick(13.5);
        assert_eq!(p.scene.time, 5.5);
        p.playing = false;
        p.tick(20.0);
        assert_eq!(p.scene.time, 5.5);
        p.playing = true;
        p.tick(30.0);
        p.tick(31.0);
        assert_eq!(p.scene.time, 6.5, "resumes where it paused");
    }
}
