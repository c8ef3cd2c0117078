//! Shading shared by the tiled figures (checker, hexagon, brick): the
//! figure projected onto the surface, tile colors, a joint color, and a
//! ridge along every edge for the bump.

use glam::{Vec2, Vec3};

use super::common::BUMP;
use crate::bump::RidgeProfile;
use crate::handle::{Choose, Rgb};
use crate::param::{ParamSet, ParamSpec};
use crate::pattern::{Figure, FigureSample};
use crate::shading::{ShadingContext, Surface};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const PROJECTION: Choose<Projection> = Choose::new("projection");
/// The color of the joints between tiles, which every tile texture declares.
pub(crate) const JOINT_COLOR: Rgb = Rgb::new("joint_color");

crate::choice::choice! {
    /// How a plane figure is laid on a solid: box mapping picks, per point,
    /// the coordinate plane facing the normal most; the others use one plane.
    pub(crate) enum Projection {
        /// The plane facing each point.
        Box = "box",
        /// The XY plane.
        Xy = "xy",
        /// The XZ plane.
        Xz = "xz",
        /// The YZ plane.
        Yz = "yz",
    }
}

/// The coordinate planes, by the axis they face.
enum Plane {
    Xy,
    Xz,
    Yz,
}

/// The projection parameter (box mapping by default).
pub(crate) fn projection_spec() -> ParamSpec {
    PROJECTION.spec(
        "Projection",
        "How the flat pattern is laid on the shape: box picks the plane facing each point",
        Projection::Box,
    )
}

/// Plane coordinates of `p` and the world axes they run along.
pub(crate) fn project(p: Vec3, n: Vec3, projection: Projection) -> (Vec2, Vec3, Vec3) {
    let plane = match projection {
        Projection::Xy => Plane::Xy,
        Projection::Xz => Plane::Xz,
        Projection::Yz => Plane::Yz,
        Projection::Box => {
            let a = n.abs();
            if a.z >= a.x && a.z >= a.y {
                Plane::Xy
            } else if a.y >= a.x {
                Plane::Xz
            } else {
                Plane::Yz
            }
        }
    };
    match plane {
        Plane::Xy => (Vec2::new(p.x, p.y), Vec3::X, Vec3::Y),
        Plane::Xz => (Vec2::new(p.x, p.z), Vec3::X, Vec3::Z),
        Plane::Yz => (Vec2::new(p.y, p.z), Vec3::Y, Vec3::Z),
    }
}

/// A figure with its joint profile, its bump amplitude and its colors.
///
/// Filtered by the pixel footprint: the joint's height (and so its color) is
/// the profile averaged over the pixel ([`RidgeProfile::filtered`]), and a
/// pixel wider than the tiles shows their average (measured once from the
/// figure), so a distant wall has the color of its bricks and mortar
/// together rather than whatever a sample point happens to hit.
pub(crate) struct TileShader<F: Figure> {
    figure: F,
    projection: Projection,
    profile: RidgeProfile,
    bump: f32,
    joint_color: Vec3,
    /// Color of a tile from its sample.
    tile_color: Box<dyn Fn(&FigureSample) -> Vec3 + Send + Sync>,
    /// The smallest tile dimension.
    feature: f32,
    /// The surface's average color and height over many tiles.
    far_color: Vec3,
    far_height: f32,
}

/// Tiles per side of the square averaged for the far look, and samples per
/// tile side.
const FAR_TILES: usize = 16;
const FAR_SAMPLES: usize = 8;

impl<F: Figure> TileShader<F> {
    /// The shader of `figure` (whose smallest tile dimension is `feature`).
    pub(crate) fn new(
        figure: F,
        feature: f32,
        projection: Projection,
        profile: RidgeProfile,
        bump: f32,
        joint_color: Vec3,
        tile_color: Box<dyn Fn(&FigureSample) -> Vec3 + Send + Sync>,
    ) -> Self {
        let feature = feature.abs().max(1e-6);
        let n = FAR_TILES * FAR_SAMPLES;
        let step = feature / FAR_SAMPLES as f32;
        let (mut color, mut height) = (Vec3::ZERO, 0.0f32);
        for j in 0..n {
            for i in 0..n {
                let sample = figure.sample(Vec2::new((i as f32 + 0.37) * step, (j as f32 + 0.61) * step));
                let h = profile.height(sample.distance).0;
                color += joint_color.lerp(tile_color(&sample), h.clamp(0.0, 1.0));
                height += h;
            }
        }
        let count = (n * n) as f32;
        Self {
            figure,
            projection,
            profile,
            bump,
            joint_color,
            tile_color,
            feature,
            far_color: color / count,
            far_height: height / count,
        }
    }
}

impl<F: Figure> TileShader<F> {
    /// The shader of `figure` with the joint parameters every tile texture
    /// shares (`projection`, the ridge profile, `bump`, `joint_color`) read
    /// from `params`.
    pub(crate) fn from_params(
        figure: F,
        feature: f32,
        params: &ParamSet,
        specs: &[ParamSpec],
        tile_color: Box<dyn Fn(&FigureSample) -> Vec3 + Send + Sync>,
    ) -> Self {
        Self::new(
            figure,
            feature,
            params.read(specs, PROJECTION),
            super::common::ridge(params, specs),
            params.read(specs, BUMP),
            params.read(specs, JOINT_COLOR),
            tile_color,
        )
    }
}

/// How far a pixel of `footprint` is toward seeing only the tiles' average:
/// 0 up to half a tile, 1 from two tiles on.
fn far_blend(footprint: f32, feature: f32) -> f32 {
    let t = ((footprint / feature - 0.5) / 1.5).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

impl<F: Figure + Send + Sync> super::Shader for TileShader<F> {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        let (q, u_axis, v_axis) = project(ctx.p, ctx.n, self.projection);
        let sample = self.figure.sample(q);
        let (height, slope) = self.profile.filtered(sample.distance, ctx.footprint);
        // The joint's color follows the bevel: all joint on the floor, all
        // tile on top (a lipped profile's dip and overshoot shape the
        // height, not the color, which would leave the two colors' range).
        let near = self.joint_color.lerp((self.tile_color)(&sample), height.clamp(0.0, 1.0));
        let far = far_blend(ctx.footprint, self.feature);
        s.color = near.lerp(self.far_color, far);
        // Distance grows away from the edge, against `to_edge`.
        let g = -sample.to_edge * (slope * (1.0 - far));
        let height = height + (self.far_height - height) * far;
        s.bump(ctx, height, u_axis * g.x + v_axis * g.y, self.bump);
    }
}
