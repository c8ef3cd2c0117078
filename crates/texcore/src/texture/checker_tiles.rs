//! Checkerboard tiles with ridged joints: mortar, grout or bevels in any
//! Fig. 6.4 shape.

use glam::Vec3;

use super::common::{JointShape, ridge, ridge_specs, vary};
use super::tiles::{JOINT_COLOR, TileShader, projection_spec};
use super::{Shader, Texture, texture_info};
use crate::handle::{Float, Rgb};
use crate::param::{ParamSet, ParamSpec};
use crate::pattern::{Checker, Figure};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const COLOR_A: Rgb = Rgb::new("color_a");
const COLOR_B: Rgb = Rgb::new("color_b");
const SIZE: Float = Float::new("size");
const VARIATION: Float = Float::new("variation");

pub(crate) struct CheckerTiles {
    specs: Vec<ParamSpec>,
}

impl CheckerTiles {
    pub(crate) fn new() -> Self {
        let mut specs = vec![
            SIZE.spec("Tile size", "Side of one square", 0.5, (0.05, 2.0)).with_unit("world units"),
            COLOR_A.spec("Tile color A", "Color of the even squares", Vec3::new(0.8, 0.78, 0.72)),
            COLOR_B.spec("Tile color B", "Color of the odd squares", Vec3::new(0.08, 0.08, 0.09)),
            JOINT_COLOR.spec("Joint color", "Color of the mortar or grout", Vec3::new(0.35, 0.33, 0.3)),
            VARIATION.spec("Variation", "Random variation of each tile's color", 0.1, (0.0, 1.0)).limited(0.0, 1.0),
        ];
        specs.extend(ridge_specs(0.04, 0.01, JointShape::Mortar));
        specs.push(projection_spec());
        Self { specs }
    }
}

impl Texture for CheckerTiles {
    texture_info!(
        "checker_tiles",
        "Checker tiles",
        "A checkerboard of tiles with ridged joints (mortar, grout, bevels)"
    );

    fn ridge_profile(&self, params: &ParamSet) -> Option<crate::bump::RidgeProfile> {
        Some(ridge(params, &self.specs))
    }

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        self.shader(Checker { size: self.specs_size(params) }, params)
    }

    fn prepare_tiled(&self, params: &ParamSet, tile: f32) -> (Box<dyn Shader>, Option<String>) {
        let size = self.specs_size(params);
        let figure = crate::pattern::checkers(size, tile);
        let note =
            format!("{0} × {0} squares per tile (size {size:.3} -> {1:.3})", figure.counts[0], figure.figure.size);
        (self.shader(figure, params), Some(note))
    }
}

impl CheckerTiles {
    fn specs_size(&self, params: &ParamSet) -> f32 {
        params.read(&self.specs, SIZE)
    }

    fn shader<F: Figure + Send + Sync + 'static>(&self, figure: F, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        let (a, b) = (params.read(s, COLOR_A), params.read(s, COLOR_B));
        let variation = params.read(s, VARIATION);
        Box::new(TileShader::from_params(
            figure,
            params.read(s, SIZE),
            params,
            s,
            Box::new(move |t| vary(if t.parity == 0 { a } else { b }, t.cell_id, variation)),
        ))
    }
}
