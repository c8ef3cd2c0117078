//! Noise color: the chapter's workhorse. A fractal noise, equalized so its
//! levels are percentages of the surface, mapped through the four-level
//! transition or a color spline and blended over the incoming color, with an
//! optional bump from the same field.

use glam::Vec3;

use super::batch::FieldShader;
use super::common::{equalized_fractal, noise_specs};
use super::palettes::palette;
use super::{Shader, Texture, texture_info};
use crate::choice::choice;
use crate::equalize::Space;
use crate::filtered::{Filtered, FilteredEqualizer};
use crate::fractal::PreparedFractal;
use crate::handle::{Choose, Float, Levels, Rgb, Spline};
use crate::mapping::{Prefiltered, PreparedColorSpline, Ramp, Transition};
use crate::noise::Sample3;
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const BLEND: Float = Float::new("blend");
const BUMP: Float = Float::new("bump");
const COLOR: Rgb = Rgb::new("color");
const COLORS: Spline = Spline::new("colors");
const LEVELS: Levels = Levels::new("levels");
const MAPPING: Choose<MappingChoice> = Choose::new("mapping");
const RAMP: Choose<Ramp> = Choose::new("ramp");

pub(crate) struct NoiseColor {
    specs: Vec<ParamSpec>,
}

choice! {
    /// What the percentile drives.
    enum MappingChoice {
        /// One color through the transition levels.
        Levels = "levels",
        /// A color per percentile.
        Spline = "spline",
    }
}

impl NoiseColor {
    pub(crate) fn new() -> Self {
        let mut specs = noise_specs(1.0, 6.0);
        specs.extend([
            MAPPING.spec(
                "Mapping",
                "levels: one color through the transition levels; spline: a color per percentile",
                MappingChoice::Levels,
            ),
            COLOR
                .spec("Color", "The color the levels apply", Vec3::new(0.9, 0.9, 0.92))
                .only_when(MAPPING, &[MappingChoice::Levels]),
            LEVELS
                .spec(
                    "Levels",
                    "Percent of the surface where the color begins, is full, fades and ends",
                    [0.5, 0.7, 1.0, 1.0],
                )
                .only_when(MAPPING, &[MappingChoice::Levels]),
            RAMP.spec("Ramp", "Shape of the transitions", Ramp::Smooth).only_when(MAPPING, &[MappingChoice::Levels]),
            COLORS
                .spec(
                    "Colors (spline)",
                    "Color by percentile of the surface (spline mapping)",
                    palette("noise_color", COLORS),
                )
                .only_when(MAPPING, &[MappingChoice::Spline]),
            BLEND.spec("Blend", "How much the result covers the incoming color", 1.0, (0.0, 1.0)).limited(0.0, 1.0),
            BUMP.spec("Bump height", "Bump from the same field; 0 off, negative inverts", 0.0, (-0.2, 0.2))
                .with_unit("world units"),
        ]);
        Self { specs }
    }
}

struct Prepared {
    noise: PreparedFractal,
    table: FilteredEqualizer,
    mapping: Mapping,
    blend: f32,
    bump: f32,
}

/// What the percentile drives, with its prefiltered table for pixels that
/// miss part of the noise.
enum Mapping {
    /// A color per percentile.
    Spline(PreparedColorSpline, Prefiltered<Vec3>),
    /// One color, as strong as the transition levels say.
    Levels { transition: Transition, color: Vec3, strength: Prefiltered<f32> },
}

impl Texture for NoiseColor {
    texture_info!(
        "noise_color",
        "Noise color",
        "Fractal noise mapped to color by equalized percentage levels or a color spline"
    , with fractal);

    fn transition(&self, params: &ParamSet) -> Option<Transition> {
        let s = &self.specs;
        let [t1_begin, t1_end, t2_begin, t2_end] = params.read(s, LEVELS);
        (params.read(s, MAPPING) == MappingChoice::Levels).then(|| Transition {
            t1_begin,
            t1_end,
            t2_begin,
            t2_end,
            ramp: params.read(s, RAMP),
        })
    }

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        let (noise, table) = equalized_fractal(params, s, Space::Three);
        let mapping = match self.transition(params) {
            None => {
                let spline = params.read(s, COLORS).prepare();
                let table = Prefiltered::new(|p| spline.eval(p));
                Mapping::Spline(spline, table)
            }
            Some(transition) => {
                let strength = Prefiltered::new(|p| transition.eval(p).0);
                Mapping::Levels { transition, color: params.read(s, COLOR), strength }
            }
        };
        table.full(); // measured now, not in the first pass
        Box::new(Prepared { noise, table, mapping, blend: params.read(s, BLEND), bump: params.read(s, BUMP) })
    }
}

impl FieldShader for Prepared {
    fn field(&self) -> &PreparedFractal {
        &self.noise
    }

    fn needs_gradient(&self) -> bool {
        self.bump != 0.0
    }

    /// Everything after the noise: equalization, mapping, blend and bump.
    fn apply(&self, ctx: &ShadingContext, s: &mut Surface, n: Sample3) {
        let filtered = self.table.percentile_at(&self.noise, n.value, ctx.footprint);
        self.finish(ctx, s, n, filtered);
    }

    /// The equalization lookups of a batch run as one vectorized pass.
    fn apply_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface], noise: &[Sample3]) {
        let values: Vec<f32> = noise.iter().map(|n| n.value).collect();
        let filtered = self.filtered(ctxs, &values);
        for (((ctx, s), n), f) in ctxs.iter().zip(surfaces).zip(noise).zip(filtered) {
            self.finish(ctx, s, *n, f);
        }
    }

    /// Without a bump: the lookups and, for the levels mapping of pixels
    /// that resolve everything, the coverage in whole-batch loops, then the
    /// blends (`finish`'s arithmetic; its bump would be a no-op).
    fn apply_values_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface], values: Vec<f32>) {
        let filtered = self.filtered(ctxs, &values);
        match &self.mapping {
            Mapping::Levels { transition, color, strength } => {
                let percents: Vec<f32> = filtered.iter().map(|f| f.percentile).collect();
                let mut cover = values;
                transition.eval_batch(&percents, &mut cover);
                // Prefiltered a run of equal spreads at a time (a bake row
                // is one run; resolved pixels need nothing more).
                let mut start = 0;
                while start < filtered.len() {
                    let s = filtered[start].unresolved;
                    let run =
                        filtered[start..].iter().position(|f| f.unresolved != s).unwrap_or(filtered.len() - start);
                    let range = start..start + run;
                    strength.eval_batch(&percents[range.clone()], s, &mut cover[range]);
                    start += run;
                }
                for (s, cover) in surfaces.iter_mut().zip(cover) {
                    s.color = s.color.lerp(*color, cover * self.blend);
                }
            }
            Mapping::Spline(..) => {
                for (((ctx, s), value), f) in ctxs.iter().zip(surfaces).zip(values).zip(filtered) {
                    self.finish(ctx, s, Sample3 { value, grad: Vec3::ZERO }, f);
                }
            }
        }
    }
}

impl Prepared {
    /// The filtered percentile of every noise value of a batch.
    fn filtered(&self, ctxs: &[ShadingContext], values: &[f32]) -> Vec<Filtered> {
        let footprints: Vec<f32> = ctxs.iter().map(|c| c.footprint).collect();
        let mut out = vec![Filtered::default(); values.len()];
        self.table.percentiles_at(&self.noise, values, &footprints, &mut out);
        out
    }

    /// Mapping, blend and bump, given the noise and its filtered percentile.
    fn finish(&self, ctx: &ShadingContext, s: &mut Surface, n: Sample3, f: Filtered) {
        s.color = match &self.mapping {
            Mapping::Spline(spline, table) => {
                s.color.lerp(table.eval(f.percentile, f.unresolved, |p| spline.eval(p)), self.blend)
            }
            Mapping::Levels { transition, color, strength } => {
                let cover = strength.eval(f.percentile, f.unresolved, |p| transition.eval(p).0);
                s.color.lerp(*color, cover * self.blend)
            }
        };
        s.bump(ctx, n.value, n.grad, self.bump);
    }
}
