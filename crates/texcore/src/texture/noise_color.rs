//! Noise color: the chapter's workhorse. A fractal noise, equalized so its
//! levels are percentages of the surface, mapped through the four-level
//! transition or a color spline and blended over the incoming color, with an
//! optional bump from the same field.

use std::sync::Arc;

use glam::Vec3;

use super::batch::FieldShader;
use super::common::{fractal, noise_specs};
use super::{Shader, Texture, texture_info};
use crate::Sample3;
use crate::equalize::{EqualizationCache, Equalizer};
use crate::fractal::PreparedFractal;
use crate::mapping::{ColorSpace, ColorSpline, Interpolation, PreparedColorSpline, Ramp, Transition};
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

pub(crate) struct NoiseColor {
    specs: Vec<ParamSpec>,
}

const MAPPINGS: &[&str] = &["levels", "spline"];
const RAMPS: &[&str] = &["smooth", "linear"];

impl NoiseColor {
    pub(crate) fn new() -> Self {
        let mut specs = noise_specs(1.0, 6.0);
        specs.extend([
            ParamSpec::choice(
                "mapping",
                "Mapping",
                "levels: one color through the transition levels; spline: a color per percentile",
                MAPPINGS,
                0,
            ),
            ParamSpec::color("color", "Color", "The color the levels apply", Vec3::new(0.9, 0.9, 0.92))
                .only_when("mapping", &["levels"]),
            ParamSpec::levels(
                "levels",
                "Levels",
                "Percent of the surface where the color begins, is full, fades and ends",
                [0.5, 0.7, 1.0, 1.0],
            )
            .only_when("mapping", &["levels"]),
            ParamSpec::choice("ramp", "Ramp", "Shape of the transitions", RAMPS, 0).only_when("mapping", &["levels"]),
            ParamSpec::spline(
                "colors",
                "Color spline",
                "Color by percentile of the surface (spline mapping)",
                ColorSpline::new(
                    &[
                        (0.0, Vec3::new(0.05, 0.05, 0.06)),
                        (0.5, Vec3::new(0.35, 0.3, 0.28)),
                        (1.0, Vec3::new(0.9, 0.88, 0.85)),
                    ],
                    Interpolation::MonotoneCubic,
                    ColorSpace::Oklab,
                ),
            )
            .only_when("mapping", &["spline"]),
            ParamSpec::float("blend", "Blend", "How much the result covers the incoming color", 1.0, (0.0, 1.0))
                .limited(0.0, 1.0),
            ParamSpec::float(
                "bump",
                "Bump height",
                "Bump from the same field; 0 off, negative inverts",
                0.0,
                (-0.2, 0.2),
            )
            .with_unit("world units"),
        ]);
        Self { specs }
    }
}

struct Prepared {
    noise: PreparedFractal,
    table: Arc<Equalizer>,
    spline: Option<PreparedColorSpline>,
    transition: Transition,
    color: Vec3,
    blend: f32,
    bump: f32,
}

impl Texture for NoiseColor {
    texture_info!(
        "noise_color",
        "Noise color",
        "Fractal noise mapped to color by equalized percentage levels or a color spline"
    );

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        let f = fractal(params, s);
        let [a, b, c, d] = params.levels(s, "levels");
        let ramp = if params.choice(s, "ramp") == 1 { Ramp::Linear } else { Ramp::Smooth };
        Box::new(Prepared {
            noise: f.prepare(),
            table: EqualizationCache::global().get(&f),
            spline: (params.choice(s, "mapping") == 1).then(|| params.spline(s, "colors").prepare()),
            transition: Transition { t1_begin: a, t1_end: b, t2_begin: c, t2_end: d, ramp },
            color: params.color(s, "color"),
            blend: params.float(s, "blend"),
            bump: params.float(s, "bump"),
        })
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
        self.finish(ctx, s, n, self.table.fraction_below(n.value));
    }

    /// The equalization lookups of a batch run as one vectorized pass.
    fn apply_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface], noise: &[Sample3]) {
        let values: Vec<f32> = noise.iter().map(|n| n.value).collect();
        let percents = self.percents(&values);
        for (((ctx, s), n), percent) in ctxs.iter().zip(surfaces).zip(noise).zip(percents) {
            self.finish(ctx, s, *n, percent);
        }
    }

    /// Without a bump: the lookups and, for the levels mapping, the
    /// coverage in whole-batch loops, then the blends (`finish`'s
    /// arithmetic; its bump would be a no-op).
    fn apply_values_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface], values: Vec<f32>) {
        let percents = self.percents(&values);
        if self.spline.is_some() {
            for (((ctx, s), value), percent) in ctxs.iter().zip(surfaces).zip(values).zip(percents) {
                self.finish(ctx, s, Sample3 { value, grad: Vec3::ZERO }, percent);
            }
            return;
        }
        let mut cover = values;
        self.transition.eval_batch(&percents, &mut cover);
        for (s, cover) in surfaces.iter_mut().zip(cover) {
            s.color = s.color.lerp(self.color, cover * self.blend);
        }
    }
}

impl Prepared {
    /// The percentile of every noise value (one batch of lookups).
    fn percents(&self, values: &[f32]) -> Vec<f32> {
        let mut percents = vec![0.0; values.len()];
        self.table.fractions_below(values, &mut percents);
        percents
    }

    /// Mapping, blend and bump, given the noise and its percentile.
    fn finish(&self, ctx: &ShadingContext, s: &mut Surface, n: Sample3, percent: f32) {
        s.color = match &self.spline {
            Some(spline) => s.color.lerp(spline.eval(percent), self.blend),
            None => s.color.lerp(self.color, self.transition.eval(percent).0 * self.blend),
        };
        s.bump(ctx, n.value, n.grad, self.bump);
    }
}
