//! The preview: the scene (shape, light, time, bump method), the render
//! worker that refines it coarse to fine, and the panel that shows it.
//! A new render starts only when something that changes the image changed
//! (the material as it renders, see `Material::effective`, or the scene).

use eframe::egui::{self, Color32, Slider, TextureHandle, TextureOptions, Ui};
use texcore::render::{Camera, Channel, Geometry, MapView, PassReport, Scene, View, map_aspect};
use texcore::{BumpMethod, Material};

use crate::pick_one::pick_one;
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
    /// The image's side on screen, in points.
    side: f32,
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
            side: PREVIEW_SIZE as f32,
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
    ///
    /// While playing, a frame that only moves time waits for the frame being
    /// rendered to arrive: asked for at once, it would cancel that one, and
    /// frames that take longer than the screen's refresh would never reach
    /// the screen. It is asked for as soon as the last frame is shown, at the
    /// clock's time then.
    pub fn request_if_changed(&mut self, material: &Material) {
        let mode = if self.playing { Mode::Playing } else { Mode::Still };
        let wanted = (material.effective(), self.scene, self.size, mode);
        let Some(requested) = &self.requested else {
            return self.request(material, wanted);
        };
        if *requested == wanted {
            return;
        }
        let only_time_moved = {
            let (m, scene, size, was) = requested;
            *was == mode && *m == wanted.0 && *size == wanted.2 && Scene { time: wanted.1.time, ..*scene } == wanted.1
        };
        if mode == Mode::Playing && only_time_moved && self.frame_pending() {
            return;
        }
        self.request(material, wanted);
    }

    fn request(&mut self, material: &Material, wanted: (Material, Scene, usize, Mode)) {
        self.worker.request(material, wanted.1, wanted.2, wanted.3);
        self.requested = Some(wanted);
    }

    /// Whether the last pass of the render last asked for has not been
    /// shown yet.
    fn frame_pending(&self) -> bool {
        self.shown_generation != self.worker.generation() || !self.last_pass.is_some_and(|r| r.last)
    }

    /// The side in pixels the preview renders at: the panel's size in
    /// physical pixels, up to [`MAX_PREVIEW_SIZE`].
    #[must_use]
    pub fn size(&self) -> usize {
        self.size
    }

    /// The image's side on screen, in points.
    #[must_use]
    pub fn side(&self) -> f32 {
        self.side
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

    /// The preview panel: shape buttons and the view, the channel, the image
    /// (drag to move the light; in the map view drag pans, the wheel zooms
    /// and Shift+drag moves the light) and the animation controls.
    pub fn ui(&mut self, ui: &mut Ui) {
        let Self { scene, playing, texture, size, clock, side: shown_side, .. } = self;
        ui.horizontal_wrapped(|ui| {
            for g in Geometry::ALL {
                ui.selectable_value(&mut scene.geometry, g, g.name()).on_hover_text(shape_tip(g));
            }
            ui.separator();
            view_controls(ui, scene);
        });
        // A row of its own: the map view's controls would push it apart.
        ui.horizontal_wrapped(|ui| surface_controls(ui, scene));
        let side = ui.available_width().min(ui.available_height() - 40.0).max(64.0);
        // Render at the panel's physical pixels, so the image is shown
        // one to one: sharp, with no stretched blocks or stair-stepped rim.
        let pixels = (side * ui.ctx().pixels_per_point()).round() as usize;
        *shown_side = side;
        *size = pixels.clamp(64, MAX_PREVIEW_SIZE);
        let (rect, response) = ui.allocate_exact_size(egui::vec2(side, side), egui::Sense::click_and_drag());
        let map = matches!(scene.view, View::Map(_));
        let response = response.on_hover_text(if map {
            "Drag to pan, scroll to zoom, Shift+drag to move the light"
        } else {
            "Drag to move the light"
        });
        if let Some(t) = texture {
            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            ui.painter().image(t.id(), rect, uv, Color32::WHITE);
        }
        let shift = ui.input(|i| i.modifiers.shift);
        if let View::Map(view) = &mut scene.view
            && !shift
        {
            pan_and_zoom(ui, &response, rect, scene.geometry, view);
        } else if (response.dragged() || response.clicked())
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

/// What each preview shape is for.
fn shape_tip(g: Geometry) -> &'static str {
    match g {
        Geometry::Sphere => "A sphere: how the texture wraps a curved surface",
        Geometry::Plane => "The flat square the flat textures (LED, radar, Mandelbrot) live on",
        Geometry::Cylinder => "A cylinder with a flat cap",
        Geometry::Torus => "A torus: curvature of both signs",
        Geometry::Box => "A box with rounded edges: tiles and bricks on flat faces",
        Geometry::Tile => {
            "The tile mapping's square, four copies edge to edge: the maps `bake --mapping tile` writes repeat without seams"
        }
    }
}

/// The 3D / map switch, the map's tiling, and the channel shown.
fn view_controls(ui: &mut Ui, scene: &mut Scene) {
    let mut map = matches!(scene.view, View::Map(_));
    ui.selectable_value(&mut map, false, "3D").on_hover_text("The shape, lit");
    ui.selectable_value(&mut map, true, "map").on_hover_text(
        "The map the bake writes through this shape's mapping (the box's is the plane's): drag to pan, scroll to zoom",
    );
    scene.view = match (map, scene.view) {
        (true, View::Shape) => View::Map(MapView::default()),
        (false, View::Map(_)) => View::Shape,
        (_, view) => view,
    };
    if let View::Map(view) = &mut scene.view {
        ui.checkbox(&mut view.tiled, "tile 2×2").on_hover_text("Repeat the map to check that its edges meet");
        if ui.button("fit").on_hover_text("Show the whole map again").clicked() {
            *view = MapView { tiled: view.tiled, ..MapView::default() };
        }
    }
}

/// What the preview shows of the surface: the lit surface or one channel,
/// and how bumps tilt its normals.
fn surface_controls(ui: &mut Ui, scene: &mut Scene) {
    let label = ui.label("channel");
    pick_one(ui, "preview-channel", &label, &mut scene.channel, Channel::ALL, Channel::name)
        .on_hover_text("What the preview shows: the lit surface or one of the maps the bake writes");
    ui.separator();
    let mut naive = scene.bump == BumpMethod::Unprojected;
    ui.checkbox(&mut naive, "unprojected bump")
        .on_hover_text("Compare with the naive bump mapping that adds the gradient to the normal");
    scene.bump = if naive { BumpMethod::Unprojected } else { BumpMethod::SurfaceGradient };
}

/// The map view's pan (drag) and zoom (wheel, about the pointer).
fn pan_and_zoom(ui: &Ui, response: &egui::Response, rect: egui::Rect, geometry: Geometry, view: &mut MapView) {
    let copies = if view.tiled { 2.0 } else { 1.0 };
    // Map heights per point at zoom 1, as `MapView::locate` frames it.
    let per_point = (map_aspect(geometry) * copies).max(copies) / rect.width().max(1.0);
    if response.dragged() {
        let d = response.drag_delta();
        view.pan -= texcore::glam::Vec2::new(d.x, d.y) * per_point / view.zoom;
    }
    if response.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0
            && let Some(pos) = ui.input(|i| i.pointer.hover_pos())
        {
            let zoom = (view.zoom * (scroll * 0.005).exp()).clamp(0.25, 64.0);
            // Keep the map point under the pointer where it is.
            let offset = pos - rect.center();
            let offset = texcore::glam::Vec2::new(offset.x, offset.y) * per_point;
            view.pan += offset * (1.0 / view.zoom - 1.0 / zoom);
            view.zoom = zoom;
        }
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

    #[test]
    fn a_playing_frame_is_not_cancelled_by_the_next_one() {
        let ctx = egui::Context::default();
        let mut p = Preview::new(Geometry::Sphere, None);
        p.size = 64;
        let mut material = Material::default();
        material.layers.push(texcore::Layer::new("marble").expect("marble"));
        // Waits until the render last asked for is on screen.
        let show = |p: &mut Preview| {
            let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
            while p.frame_pending() {
                assert!(std::time::Instant::now() < deadline, "the frame never arrived");
                p.receive_passes(&ctx);
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
        };
        p.request_if_changed(&material);
        show(&mut p);
        p.playing = true;
        p.tick(0.0);
        p.request_if_changed(&material);
        let playing = p.generation();
        assert!(p.frame_pending());
        // The screen refreshes before the frame arrives: time moved, but
        // the frame being rendered is not replaced.
        p.tick(0.01);
        p.request_if_changed(&material);
        assert_eq!(p.generation(), playing, "the frame in flight is kept");
        show(&mut p);
        assert_eq!(p.shown().0, playing, "and reaches the screen");
        // Once it is shown, the next frame is asked for at the clock's time.
        p.tick(0.5);
        p.request_if_changed(&material);
        assert_eq!(p.generation(), playing + 1);
        assert_eq!(p.requested.as_ref().map(|r| r.1.time), Some(0.5));
        // A change other than time is asked for at once, frame in flight or not.
        p.scene.light.key = 0.5;
        p.request_if_changed(&material);
        assert_eq!(p.generation(), playing + 2, "the light moved");
        p.playing = false;
        p.request_if_changed(&material);
        assert_eq!(p.generation(), playing + 3, "paused: a full refinement");
    }
}
