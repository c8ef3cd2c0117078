//! Thumbnails of many materials, rendered one after another on a
//! background job (each on every core, so they appear as they finish) and
//! uploaded as they arrive. The preset library, the evolution gallery and
//! polish all show theirs through this one type.

use eframe::egui::{self, ColorImage, TextureHandle, TextureOptions};
use texcore::Material;
use texcore::render::{Scene, render_thumbnails};

use crate::background::Job;

/// A set of thumbnails being rendered or shown.
pub struct Thumbnails {
    name: &'static str,
    job: Job<(usize, ColorImage), ()>,
    items: Vec<(Material, Scene)>,
    size: usize,
    textures: Vec<Option<TextureHandle>>,
    rendering: usize,
}

impl Thumbnails {
    /// Starts rendering `size`² thumbnails of `items` (each material with
    /// the scene to show it in).
    #[must_use]
    pub fn start(name: &'static str, ctx: Option<&egui::Context>, items: Vec<(Material, Scene)>, size: usize) -> Self {
        Self::start_reusing(name, ctx, items, size, None)
    }

    /// Like [`Thumbnails::start`], but items already rendered in `previous`
    /// (the same material, scene and size) keep their picture: a rescan of
    /// the library after one save renders one thumbnail, not all of them.
    #[must_use]
    pub fn start_reusing(
        name: &'static str,
        ctx: Option<&egui::Context>,
        items: Vec<(Material, Scene)>,
        size: usize,
        previous: Option<&Thumbnails>,
    ) -> Self {
        let reused = |item: &(Material, Scene)| {
            let previous = previous.filter(|p| p.size == size)?;
            let j = previous.items.iter().position(|old| old == item)?;
            previous.get(j).cloned()
        };
        let textures: Vec<Option<TextureHandle>> = items.iter().map(reused).collect();
        let work: Vec<(usize, Material, Scene)> = items
            .iter()
            .zip(&textures)
            .enumerate()
            .filter(|(_, (_, t))| t.is_none())
            .map(|(i, ((m, scene), _))| (i, m.clone(), *scene))
            .collect();
        let rendering = work.len();
        let job = Job::start(name, ctx.cloned(), move |cx| {
            for (i, material, scene) in &work {
                if cx.cancelled() {
                    return;
                }
                let prepared = material.prepare();
                let image = render_thumbnails(&[(&prepared, *scene)], size, size).remove(0);
                let bytes = image.to_srgba8();
                if !cx.send((*i, ColorImage::from_rgba_unmultiplied([size, size], &bytes))) {
                    return;
                }
            }
        });
        Self { name, job, items, size, textures, rendering }
    }

    /// How many thumbnails this set renders (the others were reused).
    #[must_use]
    pub fn rendering(&self) -> usize {
        self.rendering
    }

    /// Whether every thumbnail has its picture.
    #[must_use]
    pub fn complete(&self) -> bool {
        self.textures.iter().all(Option::is_some)
    }

    /// A scene showing `material` on its preferred shape.
    #[must_use]
    pub fn scene_for(material: &Material) -> Scene {
        Scene { geometry: material.preview.unwrap_or_default(), ..Scene::default() }
    }

    /// Uploads what has arrived; call once per frame.
    pub fn poll(&mut self, ctx: &egui::Context) {
        for (i, image) in self.job.partials() {
            if let Some(slot) = self.textures.get_mut(i) {
                *slot = Some(ctx.load_texture(format!("{}-{i}", self.name), image, TextureOptions::LINEAR));
            }
        }
        let _ = self.job.poll();
    }

    /// Thumbnail `i`, once rendered.
    #[must_use]
    pub fn get(&self, i: usize) -> Option<&TextureHandle> {
        self.textures.get(i).and_then(Option::as_ref)
    }

    /// Shows thumbnail `i` at `side` points, or an empty square (and a
    /// request to redraw soon) while it renders.
    pub fn show(&self, ui: &mut egui::Ui, i: usize, side: f32) -> egui::Response {
        match self.get(i) {
            Some(t) => ui.add(egui::Image::new((t.id(), egui::vec2(side, side))).sense(egui::Sense::click())),
            None => {
                ui.ctx().request_repaint_after(std::time::Duration::from_millis(50));
                ui.allocate_exact_size(egui::vec2(side, side), egui::Sense::click()).1
            }
        }
    }
}
