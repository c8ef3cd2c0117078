//! Bricks in running bond with ridged mortar joints.

use glam::Vec3;

use super::common::{JointShape, ridge, ridge_specs, vary};
use super::tiles::{TileShader, projection_spec};
use super::{Shader, Texture, texture_info};
use crate::param::{ParamSet, ParamSpec};
use crate::pattern::{Brick, Figure};

pub(crate) struct BrickWall {
    specs: Vec<ParamSpec>,
}

impl BrickWall {
    pub(crate) fn new() -> Self {
        let mut specs = vec![
            ParamSpec::float("brick_width", "Brick width", "Length of a brick, joint to joint", 0.5, (0.05, 2.0))
                .with_unit("world units"),
            ParamSpec::float("brick_height", "Brick height", "Height of a course, joint to joint", 0.2, (0.02, 1.0))
                .with_unit("world units"),
            ParamSpec::color("brick_color", "Brick color", "Base color of the bricks", Vec3::new(0.45, 0.12, 0.07)),
            ParamSpec::color("joint_color", "Joint color", "Color of the mortar", Vec3::new(0.6, 0.58, 0.52)),
            ParamSpec::float("variation", "Variation", "Random variation of each brick's color", 0.35, (0.0, 1.0))
                .limited(0.0, 1.0),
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
        let figure = Brick { width: params.float(s, "brick_width"), height: params.float(s, "brick_height") };
        self.shader(figure, params)
    }

    fn prepare_tiled(&self, params: &ParamSet, tile: f32) -> (Box<dyn Shader>, Option<String>) {
        let s = &self.specs;
        let (width, height) = (params.float(s, "brick_width"), params.float(s, "brick_height"));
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
        let color = params.color(s, "brick_color");
        let variation = params.float(s, "variation");
        let feature = params.float(s, "brick_width").abs().min(params.float(s, "brick_height").abs());
        Box::new(TileShader::from_params(
            figure,
            feature,
            params,
            s,
            Box::new(move |t| vary(color, t.cell_id, variation)),
        ))
    }
}
