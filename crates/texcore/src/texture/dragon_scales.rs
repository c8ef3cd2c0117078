//! Dragon scales that look at the geometry, one of the chapter's open
//! problems ("intelligent textures"): cellular scales that shrink where the
//! skin bends sharply, so high-curvature areas stay flexible.
//!
//! Scales cannot change size continuously without breaking cells apart, so
//! the size is chosen in octaves like a mip-map: the curvature picks a
//! fractional level ℓ = log2(1 + k·|κ|·size); scales of size·2^−⌊ℓ⌋ and half
//! that are both shaded and blended by the fraction of ℓ. Without curvature
//! from the geometry (a plane, a mesh without it) the scales keep their size.

use glam::Vec3;

use super::cellular_stones::cells_batch;
use super::common::vary;
use super::{Shader, Texture, texture_info};
use crate::bump::RidgeProfile;
use crate::noise::{CellSample3, CellularConfig, CellularOutput, Metric, cellular3};
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

pub(crate) struct DragonScales {
    specs: Vec<ParamSpec>,
}

impl DragonScales {
    pub(crate) fn new() -> Self {
        Self {
            specs: vec![
                ParamSpec::float("size", "Scale size", "Size of a scale where the skin is flat", 0.25, (0.02, 1.0))
                    .with_unit("world units"),
                ParamSpec::float(
                    "curvature_response",
                    "Curvature response",
                    "How strongly curvature shrinks the scales (0: not at all)",
                    2.0,
                    (0.0, 8.0),
                ),
                ParamSpec::color("scale_color", "Scale color", "Color of a scale's centre", Vec3::new(0.1, 0.35, 0.15)),
                ParamSpec::color("edge_color", "Edge color", "Color at a scale's rim", Vec3::new(0.02, 0.06, 0.03)),
                ParamSpec::float("variation", "Variation", "Random variation between scales", 0.3, (0.0, 1.0))
                    .limited(0.0, 1.0),
                ParamSpec::float("bump", "Bump height", "How far each scale bulges", 0.01, (-0.05, 0.05))
                    .with_unit("world units"),
                ParamSpec::int("seed", "Seed", "Layout of the scales", 0, (0, 1000)).limited(0.0, u32::MAX as f32),
            ],
        }
    }
}

/// The fractional size level for curvature κ: 0 where flat.
#[must_use]
pub(crate) fn size_level(size: f32, response: f32, curvature: Option<f32>) -> f32 {
    let k = curvature.unwrap_or(0.0).abs();
    (1.0 + response.max(0.0) * k * size).log2().clamp(0.0, 8.0)
}

struct Prepared {
    size: f32,
    response: f32,
    center: Vec3,
    edge: Vec3,
    variation: f32,
    bump: f32,
    seed: u32,
}

impl Texture for DragonScales {
    texture_info!("dragon_scales", "Dragon scales", "Cellular scales that shrink where the surface curves sharply");

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        Box::new(Prepared {
            size: params.float(s, "size").abs().max(1e-4),
            response: params.float(s, "curvature_response"),
            center: params.color(s, "scale_color"),
            edge: params.color(s, "edge_color"),
            variation: params.float(s, "variation"),
            bump: params.float(s, "bump"),
            seed: params.int(s, "seed") as u32,
        })
    }
}

impl Prepared {
    /// Color, height and height gradient of the scales of one size level.
    fn scales_at(&self, p: Vec3, level: u32) -> (Vec3, f32, Vec3, u32) {
        let size = self.level_size(level);
        self.scales_of(&cellular3(p / size, self.seed.wrapping_add(level), &CELLS), size)
    }

    /// The scale size at `level`.
    fn level_size(&self, level: u32) -> f32 {
        self.size / (1u32 << level.min(16)) as f32
    }

    /// [`Prepared::scales_at`] from the point's cell sample at its level.
    fn scales_of(&self, c: &CellSample3, size: f32) -> (Vec3, f32, Vec3, u32) {
        // Each scale a convex bead from its rim inward.
        let bead = RidgeProfile { ridge_width: 1.0, plateau_width: 0.0, ..RidgeProfile::BEAD };
        let (h, slope) = bead.height(c.border);
        let color = self.edge.lerp(vary(self.center, c.cell_id, self.variation), h);
        (color, h, c.border_grad * (slope / size), c.cell_id)
    }

    /// The id of the scale under `p` at the level its curvature picks.
    #[cfg(test)]
    fn scale_id(&self, p: Vec3, curvature: Option<f32>) -> u32 {
        let level = size_level(self.size, self.response, curvature).round() as u32;
        self.scales_at(p, level).3
    }
}

/// The cells scales are cut from.
const CELLS: CellularConfig = CellularConfig { jitter: 0.8, metric: Metric::Euclidean, output: CellularOutput::F1 };

/// The two size levels' scales blended by the fraction `t` of the way to
/// the finer one.
fn blend_levels(
    (c0, h0, g0, _): (Vec3, f32, Vec3, u32),
    finer: impl FnOnce() -> (Vec3, f32, Vec3, u32),
    t: f32,
) -> (Vec3, f32, Vec3) {
    if t > 0.0 {
        let (c1, h1, g1, _) = finer();
        (c0.lerp(c1, t), h0 + t * (h1 - h0), g0.lerp(g1, t))
    } else {
        (c0, h0, g0)
    }
}

impl Shader for Prepared {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        let level = size_level(self.size, self.response, ctx.curvature);
        let base = level.floor();
        let coarse = self.scales_at(ctx.p, base as u32);
        let (color, h, g) = blend_levels(coarse, || self.scales_at(ctx.p, base as u32 + 1), level - base);
        s.color = color;
        s.bump(ctx, h, g, self.bump);
    }

    /// Where the whole batch is at one size level (any surface of even
    /// curvature), its cells come from one vectorized search per level.
    fn shade_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface]) {
        let levels: Vec<f32> = ctxs.iter().map(|c| size_level(self.size, self.response, c.curvature)).collect();
        let base = levels.first().map_or(0.0, |l| l.floor());
        if levels.iter().any(|l| l.floor() != base) {
            for (ctx, s) in ctxs.iter().zip(surfaces) {
                self.shade(ctx, s);
            }
            return;
        }
        let cells_at = |level: u32| {
            let size = self.level_size(level);
            (cells_batch(ctxs.iter().map(|c| c.p / size), self.seed.wrapping_add(level), &CELLS), size)
        };
        let (coarse, coarse_size) = cells_at(base as u32);
        let finer = levels.iter().any(|&l| l - base > 0.0).then(|| cells_at(base as u32 + 1));
        for (k, (ctx, s)) in ctxs.iter().zip(surfaces).enumerate() {
            let finer_scales = || {
                let (cells, size) = finer.as_ref().expect("a finer level where t > 0");
                self.scales_of(&cells[k], *size)
            };
            let (color, h, g) = blend_levels(self.scales_of(&coarse[k], coarse_size), finer_scales, levels[k] - base);
            s.color = color;
            s.bump(ctx, h, g, self.bump);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scales_shrink_where_curvature_is_high() {
        let t = DragonScales::new();
        let p = ParamSet::defaults(&t.specs);
        let s = &t.specs;
        let shader = Prepared {
            size: p.float(s, "size"),
            response: p.float(s, "curvature_response"),
            center: Vec3::ONE,
            edge: Vec3::ZERO,
            variation: 0.0,
            bump: 0.0,
            seed: 0,
        };
        // Count scale changes along a line: more (smaller scales) when curved.
        let changes = |curvature: Option<f32>| {
            let ids: Vec<u32> =
                (0..2000).map(|i| shader.scale_id(Vec3::new(i as f32 * 0.002, 0.1, 0.0), curvature)).collect();
            ids.windows(2).filter(|w| w[0] != w[1]).count()
        };
        let flat = changes(None);
        let gentle = changes(Some(2.0));
        let sharp = changes(Some(30.0));
        assert!(flat < gentle && gentle < sharp, "{flat} {gentle} {sharp}");
        assert!(sharp as f32 > 3.0 * flat as f32);
        assert_eq!(size_level(0.25, 2.0, None), 0.0);
        assert!(size_level(0.25, 2.0, Some(10.0)) > size_level(0.25, 2.0, Some(1.0)));
    }
}
