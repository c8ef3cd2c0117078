//! Polish (the chapter's last editing pass): each numeric parameter of the
//! selected layer in turn, the current value beside a step up and a step
//! down; the user keeps the best and polish moves to the next parameter.

use eframe::egui::{self, Ui};
use texcore::render::Scene;
use texcore::{Edit, Material, ParamKind, ParamSpec, find_texture};

use crate::editor::Editor;
use crate::thumbnails::Thumbnails;

/// The step, as a fraction of the suggested range: enough to see.
const STEP: f32 = 0.08;
/// Thumbnail side.
const SIDE: usize = 128;

/// The polish pass over one layer.
pub struct Polish {
    layer: usize,
    /// Index into the layer's numeric parameters.
    param: usize,
    /// The current material first, then the steps that exist ("higher",
    /// "lower"; none past a hard limit).
    candidates: Vec<(&'static str, Material)>,
    thumbs: Thumbnails,
}

fn numeric_specs(material: &Material, layer: usize) -> Vec<&'static ParamSpec> {
    material
        .layers
        .get(layer)
        .and_then(|l| find_texture(&l.texture))
        .map(|t| t.params().iter().filter(|s| matches!(s.kind, ParamKind::Float | ParamKind::Int)).collect())
        .unwrap_or_default()
}

impl Polish {
    /// Polish of the `index`-th numeric parameter of layer `layer` of
    /// `material`, rendered in `scene`.
    #[must_use]
    pub fn new(material: &Material, layer: usize, index: usize, scene: Scene, ctx: Option<&egui::Context>) -> Self {
        let mut candidates = vec![("current", material.clone())];
        if let Some(spec) = numeric_specs(material, layer).get(index) {
            // The value shown at the preview's time, which a pick keys
            // there when the parameter is animated.
            let shown = material.layers[layer].params.at(scene.time);
            let current = shown.get(spec.id).cloned().unwrap_or_else(|| spec.default.clone());
            if let Some(u) = spec.to_unit(&current) {
                for (name, delta) in [("higher", STEP), ("lower", -STEP)] {
                    let mut m = material.clone();
                    if let Some(v) = spec.from_unit(u + delta).filter(|v| *v != current)
                        && m.layers[layer].set_param(spec.id, v, Edit::ByHand { time: scene.time }).is_ok()
                    {
                        candidates.push((name, m));
                    }
                }
            }
        }
        let items = candidates.iter().map(|(_, m)| (m.clone(), scene)).collect();
        let thumbs = Thumbnails::start("polish", ctx, items, SIDE);
        Self { layer, param: index, candidates, thumbs }
    }

    /// The polish row; picks are undo steps in `editor`. Returns the polish
    /// of the next parameter once the user picked.
    pub fn ui(&mut self, ui: &mut Ui, editor: &mut Editor, scene: Scene) -> Option<Polish> {
        self.thumbs.poll(ui.ctx());
        let numeric = numeric_specs(&self.candidates[0].1, self.layer);
        let Some(spec) = numeric.get(self.param) else {
            ui.label("Polish: no more numeric parameters on this layer.");
            return None;
        };
        ui.label(format!(
            "Polish {} ({} of {}): keep the one you like best",
            spec.label,
            self.param + 1,
            numeric.len()
        ));
        let mut picked = None;
        ui.horizontal(|ui| {
            for (i, (name, _)) in self.candidates.iter().enumerate() {
                ui.vertical(|ui| {
                    self.thumbs.show(ui, i, 96.0);
                    if ui.button(format!("Keep {name}")).clicked() {
                        picked = Some(i);
                    }
                });
            }
        });
        let i = picked?;
        if i > 0 {
            editor.replace_material(self.candidates[i].1.clone(), "polish");
        }
        Some(Polish::new(editor.material(), self.layer, self.param + 1, scene, Some(ui.ctx())))
    }
}
