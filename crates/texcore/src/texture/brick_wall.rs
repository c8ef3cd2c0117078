//! Bricks in running bond with ridged mortar joints.

use glam::Vec3;

use super::common::{JointShape, ridge, ridge_specs, vary};
use super::tiles::{JOINT_COLOR, TileShader, projection_spec};
use super::{Shader, Texture, texture_info};
use crate::handle::{Float, Rgb};
use crate::param::{ParamSet, ParamSpec};
use crate::pattern::{Brick, Figure};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const BRICK_COLOR: Rgb = Rgb::new("brick_color");
const BRICK_HEIGHT: Float = Float::new("brick_height");
const BRICK_WIDTH: Float = Float::new("brick_width");
const VARIATION: Float = Float::new("variation");

pub(crate) struct BrickWall {
    specs: Vec<ParamSpec>,
}

impl BrickWall {
    pub(crate) fn new() -> Self {
        let mut specs = vec![
            BRICK_WIDTH
                .spec("Brick width", "Length of a brick, joint to joint", 0.5, (0.05, 2.0))
                .with_unit("world units"),
            BRICK_HEIGHT
                .spec("Brick height", "Height of a course, joint to joint", 0.2, (0.02, 1.0))
                .with_unit("world units"),
            BRICK_COLOR.spec("Brick color", "Base color of the bricks", Vec3::new(0.45, 0.12, 0.07)),
            JOINT_COLOR.spec("Joint color", "Color of the mortar", Vec3::new(0.6, 0.58, 0.52)),
            VARIATION.spec("Variation", "Random variation of each brick's color", 0.35, (0.0, 1.0)).limited(0.0, 1.0),
        ];
        specs.extend(ridge_specs(0.03, 0.01, JointShape::Mortar));
        specs.push(projection_spec());
        Self { specs }
    }
}

impl Texture for BrickWall {
    texture_info!("bricks", "Bricks", "Running-bond bricks with ridged mortar");

    fn ridge_profile(&self, params: &ParamSet) -> Option<crate::bump::RidgeProfile> {
        Some(ridge(params, &self.specs))
    }

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        let figure = Brick { width: params.read(s, BRICK_WIDTH), height: params.read(s, BRICK_HEIGHT) };
        self.shader(figure, params)
    }

    fn prepare_tiled(&self, params: &ParamSet, tile: f32) -> (Box<dyn Shader>, Option<String>) {
        let s = &self.specs;
        let (width, height) = (params.read(s, BRICK_WIDTH), params.read(s, BRICK_HEIGHT));
        let figure = crate::pattern::bricks(width, height, tile);
        let note = format!(
            "{} per course, {} courses per tile (brick length {width:.3} -> {:.3}, course height {height:.3} -> {:.3})",
            figure.counts[0], figure.counts[1], figure.figure.width, figure.figure.height
        );
        (self.shader(figure, params), Some(note))
    }
}

impl BrickWall {
    fn shader<F: Figure + Send + Sync + 'static>(&self, figure: F, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        let color = params.read(s, BRICK_COLOR);
        let variation = params.read(s, VARIATION);
        let feature = params.read(s, BRICK_WIDTH).abs().min(params.read(s, BRICK_HEIGHT).abs());
        Box::new(TileShader::from_params(
            figure,
            feature,
            params,
            s,
            Box::new(move |t| vary(color, t.cell_id, variation)),
        ))
    }
}
