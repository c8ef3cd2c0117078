//! The evolution gallery: variants of the current material side by side;
//! the user picks favorites (in order) and asks for the next generation.
//! Any variant opens in the editor; earlier generations can be revisited
//! and branched from.

use std::collections::BTreeSet;
use std::sync::mpsc::{Receiver, channel};

use eframe::egui::{self, Button, ColorImage, TextureHandle, TextureOptions, Ui};
use texcore::Material;
use texcore::evolve::{Evolution, thumbnail_judge};
use texcore::render::{Scene, render_thumbnails};

/// Variants per gallery (3 × 3).
pub const GALLERY: usize = 9;
/// Thumbnail judge size: small, it only compares and rejects.
const JUDGE: usize = 20;
const THUMB: usize = 112;

/// The gallery's state.
pub struct Gallery {
    evolution: Evolution,
    /// Picks in the shown generation, best first.
    pub picks: Vec<usize>,
    shown: usize,
    thumbs: Vec<Option<TextureHandle>>,
    incoming: Option<Receiver<(usize, ColorImage)>>,
}

/// What the user asked the app to do.
pub enum Action {
    /// Open this material in the editor.
    Open(Material),
    /// Close the gallery.
    Close,
}

impl Gallery {
    /// A gallery evolving `material`, leaving `locks` alone.
    #[must_use]
    pub fn new(material: &Material, locks: &BTreeSet<(usize, String)>, seed: u64) -> Self {
        let evolution = Evolution::new(material, locks, GALLERY, seed, &mut thumbnail_judge(JUDGE));
        let mut g = Self { evolution, picks: Vec::new(), shown: 0, thumbs: Vec::new(), incoming: None };
        g.render_thumbnails();
        g
    }

    /// Generations so far.
    #[must_use]
    pub fn generation_count(&self) -> usize {
        self.evolution.generations().len()
    }

    fn render_thumbnails(&mut self) {
        let materials: Vec<Material> =
            self.evolution.generations()[self.shown].variants.iter().map(|v| v.material.clone()).collect();
        self.thumbs = vec![None; materials.len()];
        let (tx, rx) = channel();
        let _ = std::thread::Builder::new().name("patina-gallery".into()).spawn(move || {
            // One at a time (each on all cores), so they appear as they finish.
            for (i, m) in materials.iter().enumerate() {
                let prepared = m.prepare();
                let scene = Scene { geometry: m.preview.unwrap_or_default(), ..Scene::default() };
                let img = render_thumbnails(&[(&prepared, scene)], THUMB, THUMB).remove(0);
                if tx.send((i, ColorImage::from_rgba_unmultiplied([THUMB, THUMB], &img.to_srgba8()))).is_err() {
                    return; // the gallery moved on
                }
            }
        });
        self.incoming = Some(rx);
    }

    /// Toggles variant `i` in the picks (a new pick ranks after the others).
    pub fn toggle_pick(&mut self, i: usize) {
        match self.picks.iter().position(|&p| p == i) {
            Some(k) => {
                self.picks.remove(k);
            }
            None => self.picks.push(i),
        }
    }

    /// Learns from the picks and shows the next generation.
    pub fn next_generation(&mut self) {
        let last = self.generation_count() - 1;
        if self.shown == last {
            self.evolution.advance(&self.picks, &mut thumbnail_judge(JUDGE));
        } else if let Some(&first) = self.picks.first() {
            // Picking in an earlier generation branches from it.
            self.evolution.branch(self.shown, first, &mut thumbnail_judge(JUDGE));
        }
        self.picks.clear();
        self.shown = self.generation_count() - 1;
        self.render_thumbnails();
    }

    /// Draws the gallery; returns what the user asked for.
    pub fn ui(&mut self, ui: &mut Ui) -> Option<Action> {
        if let Some(rx) = &self.incoming {
            for (i, image) in rx.try_iter() {
                if let Some(slot) = self.thumbs.get_mut(i) {
                    *slot = Some(ui.ctx().load_texture(format!("gallery-{i}"), image, TextureOptions::LINEAR));
                }
            }
        }
        let mut action = None;
        let count = self.generation_count();
        ui.horizontal(|ui| {
            ui.label(format!("Generation {} of {count}, step {:.3}", self.shown + 1, self.evolution.search.sigma));
            if ui.add_enabled(self.shown > 0, Button::new("Earlier")).clicked() {
                self.shown -= 1;
                self.picks.clear();
                self.render_thumbnails();
            }
            if ui.add_enabled(self.shown + 1 < count, Button::new("Later")).clicked() {
                self.shown += 1;
                self.picks.clear();
                self.render_thumbnails();
            }
            if ui.button("Close gallery").clicked() {
                action = Some(Action::Close);
            }
        });
        let variants = self.evolution.generations()[self.shown].variants.clone();
        egui::Grid::new("gallery").show(ui, |ui| {
            for (i, v) in variants.iter().enumerate() {
                ui.vertical(|ui| {
                    match self.thumbs.get(i).and_then(Option::as_ref) {
                        Some(t) => {
                            ui.image((t.id(), egui::vec2(THUMB as f32, THUMB as f32)));
                        }
                        None => {
                            ui.allocate_exact_size(egui::vec2(THUMB as f32, THUMB as f32), egui::Sense::hover());
                            ui.ctx().request_repaint_after(std::time::Duration::from_millis(50));
                        }
                    }
                    ui.horizontal(|ui| {
                        let rank = self.picks.iter().position(|&p| p == i);
                        let text = match rank {
                            Some(r) => format!("#{}", r + 1),
                            None => "Pick".into(),
                        };
                        if ui
                            .add(Button::new(text).selected(rank.is_some()))
                            .accessible_name(format!("Pick variant {}", i + 1))
                            .clicked()
                        {
                            self.toggle_pick(i);
                        }
                        if ui
                            .button("Open")
                            .on_hover_text(format!("Open variant {} in the editor", i + 1))
                            .accessible_name(format!("Open variant {}", i + 1))
                            .clicked()
                        {
                            action = Some(Action::Open(v.material.clone()));
                        }
                    });
                });
                if i % 3 == 2 {
                    ui.end_row();
                }
            }
        });
        let label = if self.shown + 1 == count { "Next generation" } else { "Branch from pick" };
        if ui
            .add_enabled(!self.picks.is_empty(), Button::new(label))
            .on_hover_text("Pick favorites first, best first")
            .clicked()
        {
            self.next_generation();
        }
        action
    }
}
