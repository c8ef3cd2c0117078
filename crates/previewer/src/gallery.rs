//! The evolution gallery: variants of the current material side by side;
//! the user picks favorites (in order) and asks for the next generation.
//! Any variant opens in the editor; earlier generations can be revisited
//! and branched from.

use std::collections::BTreeSet;

use eframe::egui::{self, Button, Ui};
use texcore::Material;
use texcore::evolve::{Evolution, thumbnail_judge};

use crate::thumbnails::Thumbnails;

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
    thumbs: Thumbnails,
    repaint: Option<egui::Context>,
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
    pub fn new(
        material: &Material,
        locks: &BTreeSet<(usize, String)>,
        seed: u64,
        repaint: Option<egui::Context>,
    ) -> Self {
        let evolution = Evolution::new(material, locks, GALLERY, seed, &mut thumbnail_judge(JUDGE));
        let thumbs = Thumbnails::start("gallery", repaint.as_ref(), Vec::new(), THUMB);
        let mut g = Self { evolution, picks: Vec::new(), shown: 0, thumbs, repaint };
        g.render_thumbnails();
        g
    }

    /// Generations so far.
    #[must_use]
    pub fn generation_count(&self) -> usize {
        self.evolution.generations().len()
    }

    fn render_thumbnails(&mut self) {
        let items = self.evolution.generations()[self.shown]
            .variants
            .iter()
            .map(|v| (v.material.clone(), Thumbnails::scene_for(&v.material)))
            .collect();
        self.thumbs = Thumbnails::start("gallery", self.repaint.as_ref(), items, THUMB);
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
        self.thumbs.poll(ui.ctx());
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
                    self.thumbs.show(ui, i, THUMB as f32);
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
