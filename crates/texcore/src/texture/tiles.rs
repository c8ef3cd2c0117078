//! Shading shared by the tiled figures (checker, hexagon, brick): tile
//! colors, a joint color, and a ridge along every edge for the bump.

use glam::Vec3;

use crate::bump::RidgeProfile;
use crate::pattern::{Figure, FigureSample};
use crate::shading::{ShadingContext, Surface};

/// A figure with its joint profile, its bump amplitude and its colors.
pub(crate) struct TileShader<F: Figure> {
    pub figure: F,
    pub profile: RidgeProfile,
    pub bump: f32,
    pub joint_color: Vec3,
    /// Color of a tile from its sample.
    pub tile_color: Box<dyn Fn(&FigureSample) -> Vec3 + Send + Sync>,
}

impl<F: Figure + Send + Sync> super::Shader for TileShader<F> {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        let (sample, height) = self.figure.ridge(ctx.p, &self.profile);
        let tile = (self.tile_color)(&sample);
        // The joint's color follows the bevel: all joint on the floor, all
        // tile on top.
        s.color = self.joint_color.lerp(tile, height.value);
        s.bump(ctx, height.value, height.grad, self.bump);
    }
}
