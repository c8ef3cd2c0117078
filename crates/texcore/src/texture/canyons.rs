//! Canyons: fractal noise cut into squiggly canyons. A ridge on the field
//! F − level (folded, so canyons run along the level's contour) carves the
//! floor; the walls cut through rock strata, colored by height from a
//! palette of layers as a canyon's walls show them.
//!
//! The noise is not equalized: the walls are a ridge profile on its value
//! (level, floor and wall widths are in its units, its gradient gives the
//! walls' slope). Its faded octaves add their mean (see
//! [`crate::FilteredEqualizer::mean_preserving`]), so the canyons stay
//! where they are with distance.

use glam::Vec3;

use super::batch::FieldShader;
use super::common::{equalized_fractal, noise_specs};
use super::palettes::palette;
use super::{Shader, Texture, texture_info};
use crate::bump::FieldRidge;
use crate::equalize::Space;
use crate::filtered::FilteredEqualizer;
use crate::fractal::PreparedFractal;
use crate::handle::{Float, Rgb, Spline};
use crate::mapping::PreparedColorSpline;
use crate::noise::Sample3;
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const BOTTOM_SLOPE: Float = Float::new("bottom_slope");
const DEPTH: Float = Float::new("depth");
const FLOOR_COLOR: Rgb = Rgb::new("floor_color");
const FLOOR_WIDTH: Float = Float::new("floor_width");
const LEVEL: Float = Float::new("level");
const ROCK_COLOR: Rgb = Rgb::new("rock_color");
const STRATA: Float = Float::new("strata");
const STRATA_COLORS: Spline = Spline::new("strata_colors");
const TOP_SLOPE: Float = Float::new("top_slope");
const WALL_WIDTH: Float = Float::new("wall_width");

pub(crate) struct Canyons {
    specs: Vec<ParamSpec>,
}

impl Canyons {
    pub(crate) fn new() -> Self {
        let mut specs = noise_specs(1.5, 5.0);
        specs.extend([
            LEVEL.spec("Canyon level", "Noise value the canyons follow", 0.0, (-0.5, 0.5)),
            FLOOR_WIDTH.spec("Floor width", "Flat canyon floor, in noise units", 0.03, (0.0, 0.3)),
            WALL_WIDTH.spec("Wall width", "How far the walls climb, in noise units", 0.12, (0.01, 0.5)),
            BOTTOM_SLOPE.spec("Bottom slope", "Wall slope at the floor", 0.5, (0.0, 3.0)).unlimited(),
            TOP_SLOPE.spec("Top slope", "Wall slope at the rim", 2.0, (0.0, 3.0)).unlimited(),
            ROCK_COLOR.spec("Rock color", "Color of the plateau rock", Vec3::new(0.55, 0.3, 0.18)),
            FLOOR_COLOR.spec("Floor color", "Color of the canyon floor", Vec3::new(0.25, 0.2, 0.12)),
            STRATA.spec("Strata", "How much the walls show the strata colors", 0.3, (0.0, 1.0)).limited(0.0, 1.0),
            STRATA_COLORS.spec(
                "Strata colors",
                "Rock layers up the canyon walls, from the floor (0) to the rim (1)",
                palette("canyons", STRATA_COLORS),
            ),
            DEPTH
                .spec("Depth", "Bump depth of the canyons; negative raises ridges", 0.04, (-0.2, 0.2))
                .with_unit("world units"),
        ]);
        Self { specs }
    }
}

struct Prepared {
    noise: PreparedFractal,
    table: FilteredEqualizer,
    level: f32,
    ridge: FieldRidge,
    rock: Vec3,
    floor: Vec3,
    strata: f32,
    strata_colors: PreparedColorSpline,
    depth: f32,
}

impl Texture for Canyons {
    texture_info!("canyons", "Canyons", "Fractal noise cut into squiggly canyons by a ridge on the noise field", with fractal);

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        let floor = params.read(s, FLOOR_WIDTH).max(0.0);
        let (noise, table) = equalized_fractal(params, s, Space::Three);
        Box::new(Prepared {
            noise,
            table,
            level: params.read(s, LEVEL),
            ridge: FieldRidge {
                low: floor,
                high: floor + params.read(s, WALL_WIDTH).max(1e-3),
                bottom_slope: params.read(s, BOTTOM_SLOPE),
                top_slope: params.read(s, TOP_SLOPE),
                fold: true,
            },
            rock: params.read(s, ROCK_COLOR),
            floor: params.read(s, FLOOR_COLOR),
            strata: params.read(s, STRATA),
            strata_colors: params.read(s, STRATA_COLORS).prepare(),
            depth: params.read(s, DEPTH),
        })
    }
}

/// How much of the strata palette shows at wall height `h` (0 floor, 1
/// rim): all of it up the walls, fading out onto the floor and plateau.
fn strata_share(h: f32) -> f32 {
    (8.0 * h * (1.0 - h)).min(1.0)
}

impl FieldShader for Prepared {
    fn field(&self) -> &PreparedFractal {
        &self.noise
    }

    /// The canyon from the noise sample `n`.
    fn apply(&self, ctx: &ShadingContext, s: &mut Surface, n: Sample3) {
        let value = self.table.mean_preserving_at(&self.noise, n.value, ctx.footprint);
        let (h, grad) = self.ridge.eval(Sample3 { value: value - self.level, grad: n.grad });
        s.color = self.floor.lerp(self.rock, h).lerp(self.strata_colors.eval(h), self.strata * strata_share(h));
        s.bump(ctx, h, grad, self.depth);
    }
}
