//! A hexagon mesh with ridged joints (the chapter's Fig. 6.3).

use glam::Vec3;

use super::common::{JointShape, ridge, ridge_specs, vary};
use super::tiles::{JOINT_COLOR, TileShader, projection_spec};
use super::{Shader, Texture, texture_info};
use crate::handle::{Float, Rgb};
use crate::param::{ParamSet, ParamSpec};
use crate::pattern::{Figure, Hexagon};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const COLOR_A: Rgb = Rgb::new("color_a");
const COLOR_B: Rgb = Rgb::new("color_b");
const COLOR_C: Rgb = Rgb::new("color_c");
const SIZE: Float = Float::new("size");
const VARIATION: Float = Float::new("variation");

pub(crate) struct HexTiles {
    specs: Vec<ParamSpec>,
}

impl HexTiles {
    pub(crate) fn new() -> Self {
        let mut specs = vec![
            SIZE.spec("Hexagon size", "Width across the flats", 0.4, (0.05, 2.0)).with_unit("world units"),
            COLOR_A.spec("Color A", "First of three tile colors (no two neighbours match)", Vec3::new(0.7, 0.55, 0.3)),
            COLOR_B.spec("Color B", "Second tile color", Vec3::new(0.6, 0.45, 0.25)),
            COLOR_C.spec("Color C", "Third tile color", Vec3::new(0.75, 0.62, 0.4)),
            JOINT_COLOR.spec("Joint color", "Color of the joints", Vec3::new(0.15, 0.12, 0.1)),
            VARIATION.spec("Variation", "Random variation of each tile's color", 0.1, (0.0, 1.0)).limited(0.0, 1.0),
        ];
        specs.extend(ridge_specs(0.04, 0.0, JointShape::StraightBevel));
        specs.push(projection_spec());
        Self { specs }
    }
}

impl Texture for HexTiles {
    texture_info!("hex_tiles", "Hexagon mesh", "Hexagonal tiles with ridged joints");

    fn ridge_profile(&self, params: &ParamSet) -> Option<crate::bump::RidgeProfile> {
        Some(ridge(params, &self.specs))
    }

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        self.shader(Hexagon { size: params.read(&self.specs, SIZE) }, params)
    }

    fn prepare_tiled(&self, params: &ParamSet, tile: f32) -> (Box<dyn Shader>, Option<String>) {
        let size = params.read(&self.specs, SIZE);
        let figure = crate::pattern::hexagons(size, tile);
        let note = format!(
            "{} across, {} rows per tile (size {size:.3} -> {:.3}, rows stretched {:.3}x)",
            figure.counts[0], figure.counts[1], figure.figure.size, figure.stretch
        );
        (self.shader(figure, params), Some(note))
    }
}

impl HexTiles {
    fn shader<F: Figure + Send + Sync + 'static>(&self, figure: F, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        let colors = [params.read(s, COLOR_A), params.read(s, COLOR_B), params.read(s, COLOR_C)];
        let variation = params.read(s, VARIATION);
        Box::new(TileShader::from_params(
            figure,
            params.read(s, SIZE),
            params,
            s,
            Box::new(move |t| vary(colors[t.parity as usize % 3], t.cell_id, variation)),
        ))
    }
}
