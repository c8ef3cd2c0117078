//! Cellular stones and paving: Worley cells, each stone its own color
//! variation, with ridged gaps along the cell borders.

use glam::Vec3;

use super::common::BUMP;
use super::common::{JointShape, ridge, ridge_specs, vary};
use super::{Shader, Texture, texture_info};
use crate::bump::RidgeProfile;
use crate::handle::{Float, Int, Rgb};
use crate::noise::{CellSample3, CellularConfig, cellular3, cellular3_batch};
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const GAP_COLOR: Rgb = Rgb::new("gap_color");
const JITTER: Float = Float::new("jitter");
const SEED: Int = Int::new("seed");
const SIZE: Float = Float::new("size");
const STONE_COLOR: Rgb = Rgb::new("stone_color");
const VARIATION: Float = Float::new("variation");

pub(crate) struct CellularStones {
    specs: Vec<ParamSpec>,
}

impl CellularStones {
    pub(crate) fn new() -> Self {
        let mut specs = vec![
            SIZE.spec("Stone size", "Typical stone diameter", 0.4, (0.05, 2.0)).with_unit("world units"),
            JITTER.spec("Jitter", "0 a regular grid of stones, 1 fully random", 0.9, (0.0, 1.0)).limited(0.0, 1.0),
            STONE_COLOR.spec("Stone color", "Base color of the stones", Vec3::new(0.45, 0.43, 0.4)),
            GAP_COLOR.spec("Gap color", "Color in the gaps", Vec3::new(0.12, 0.1, 0.08)),
            VARIATION.spec("Variation", "Random variation of each stone's color", 0.4, (0.0, 1.0)).limited(0.0, 1.0),
            SEED.spec("Seed", "Different seeds give different stones", 0, (0, 1000)).limited(0.0, u32::MAX as f32),
        ];
        specs.extend(ridge_specs(0.06, 0.01, JointShape::CaulkBead));
        Self { specs }
    }
}

struct Prepared {
    size: f32,
    seed: u32,
    cells: CellularConfig,
    profile: RidgeProfile,
    stone: Vec3,
    gap: Vec3,
    variation: f32,
    bump: f32,
}

impl Texture for CellularStones {
    texture_info!("cellular_stones", "Stones", "Worley cells as stones or paving with per-stone color and ridged gaps");

    fn ridge_profile(&self, params: &ParamSet) -> Option<crate::bump::RidgeProfile> {
        Some(ridge(params, &self.specs))
    }

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        Box::new(Prepared {
            size: params.read(s, SIZE).abs().max(1e-4),
            seed: params.read(s, SEED) as u32,
            cells: CellularConfig { jitter: params.read(s, JITTER), ..CellularConfig::default() },
            profile: ridge(params, s),
            stone: params.read(s, STONE_COLOR),
            gap: params.read(s, GAP_COLOR),
            variation: params.read(s, VARIATION),
            bump: params.read(s, BUMP),
        })
    }
}

impl Prepared {
    /// The surface at `ctx` from its cell sample `c`.
    fn shade_cell(&self, ctx: &ShadingContext, c: &CellSample3, s: &mut Surface) {
        // Border distance in world units; its gradient is the nearest
        // border's normal (the cell scale cancels in the chain rule).
        let (h, slope) = self.profile.height(c.border * self.size);
        // The profile's dip and overshoot (a lipped joint) shape the height,
        // not the color.
        s.color = self.gap.lerp(vary(self.stone, c.cell_id, self.variation), h.clamp(0.0, 1.0));
        s.bump(ctx, h, c.border_grad * slope, self.bump);
    }
}

impl Shader for Prepared {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        self.shade_cell(ctx, &cellular3(ctx.p / self.size, self.seed, &self.cells), s);
    }

    /// The cells of the whole batch from one vectorized search.
    fn shade_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface]) {
        let cells = cells_batch(ctxs.iter().map(|c| c.p / self.size), self.seed, &self.cells);
        for ((ctx, s), c) in ctxs.iter().zip(surfaces).zip(&cells) {
            self.shade_cell(ctx, c, s);
        }
    }
}

/// [`cellular3_batch`] at `points`.
pub(crate) fn cells_batch(points: impl Iterator<Item = Vec3>, seed: u32, cfg: &CellularConfig) -> Vec<CellSample3> {
    let (mut x, mut y, mut z) = (Vec::new(), Vec::new(), Vec::new());
    for q in points {
        x.push(q.x);
        y.push(q.y);
        z.push(q.z);
    }
    let mut out = vec![cellular3(Vec3::ZERO, seed, cfg); x.len()];
    cellular3_batch([&x, &y, &z], seed, cfg, &mut out);
    out
}
