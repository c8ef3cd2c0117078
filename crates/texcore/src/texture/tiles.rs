//! Shading shared by the tiled figures (checker, hexagon, brick): the
//! figure projected onto the surface, tile colors, a joint color, and a
//! ridge along every edge for the bump.

use glam::{Vec2, Vec3};

use crate::bump::RidgeProfile;
use crate::param::ParamSpec;
use crate::pattern::{Figure, FigureSample};
use crate::shading::{ShadingContext, Surface};

/// How a plane figure is laid on a solid: box mapping picks, per point, the
/// coordinate plane facing the normal most; the others use one plane.
pub(crate) const PROJECTIONS: &[&str] = &["box", "xy", "xz", "yz"];

/// The projection parameter (box mapping by default).
pub(crate) fn projection_spec() -> ParamSpec {
    ParamSpec::choice(
        "projection",
        "Projection",
        "How the flat pattern is laid on the shape: box picks the plane facing each point",
        PROJECTIONS,
        0,
    )
}

/// Plane coordinates of `p` and the world axes they run along.
pub(crate) fn project(p: Vec3, n: Vec3, projection: usize) -> (Vec2, Vec3, Vec3) {
    let plane = match projection {
        1 => 2,
        2 => 1,
        3 => 0,
        _ => {
            let a = n.abs();
            if a.z >= a.x && a.z >= a.y {
                2
            } else if a.y >= a.x {
                1
            } else {
                0
            }
        }
    };
    match plane {
        2 => (Vec2::new(p.x, p.y), Vec3::X, Vec3::Y),
        1 => (Vec2::new(p.x, p.z), Vec3::X, Vec3::Z),
        _ => (Vec2::new(p.y, p.z), Vec3::Y, Vec3::Z),
    }
}

/// A figure with its joint profile, its bump amplitude and its colors.
pub(crate) struct TileShader<F: Figure> {
    pub figure: F,
    pub projection: usize,
    pub profile: RidgeProfile,
    pub bump: f32,
    pub joint_color: Vec3,
    /// Color of a tile from its sample.
    pub tile_color: Box<dyn Fn(&FigureSample) -> Vec3 + Send + Sync>,
}

impl<F: Figure + Send + Sync> super::Shader for TileShader<F> {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        let (q, u_axis, v_axis) = project(ctx.p, ctx.n, self.projection);
        let sample = self.figure.sample(q);
        let (height, slope) = self.profile.height(sample.distance);
        // Distance grows away from the edge, against `to_edge`.
        let g = -sample.to_edge * slope;
        let tile = (self.tile_color)(&sample);
        // The joint's color follows the bevel: all joint on the floor, all
        // tile on top.
        s.color = self.joint_color.lerp(tile, height);
        s.bump(ctx, height, u_axis * g.x + v_axis * g.y, self.bump);
    }
}
