//! Weathering: fractal noise F scales the incoming color by 1 + αF, so a
//! perfect hue gets random variation (the chapter's ocean-liner hull).
//!
//! F is used raw (the chapter's formula), but centred: turbulence, ridged
//! and cellular sums are positive, and uncentred they would only ever
//! brighten; centred at every footprint (see
//! [`crate::FilteredEqualizer::centered`]), the weathering darkens as much
//! as it brightens, near and far.

use glam::Vec3;

use super::common::{equalized_fractal, noise_specs};
use super::{Shader, Texture, batch, texture_info};
use crate::equalize::Space;
use crate::filtered::FilteredEqualizer;
use crate::fractal::PreparedFractal;
use crate::handle::Float;
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const ALPHA: Float = Float::new("alpha");

pub(crate) struct Weathering {
    specs: Vec<ParamSpec>,
}

impl Weathering {
    pub(crate) fn new() -> Self {
        let mut specs = noise_specs(0.5, 6.0);
        specs.push(ALPHA.spec(
            "Strength (alpha)",
            "α in 1 + αF: how strongly the noise varies the color",
            0.4,
            (-1.0, 1.0),
        ));
        Self { specs }
    }
}

struct Prepared {
    noise: PreparedFractal,
    table: FilteredEqualizer,
    alpha: f32,
}

impl Texture for Weathering {
    texture_info!("weathering", "Weathering", "Scales the incoming color by 1 + αF for a fractal noise F", with fractal);

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let (noise, table) = equalized_fractal(params, &self.specs, Space::Three);
        Box::new(Prepared { noise, table, alpha: params.read(&self.specs, ALPHA) })
    }
}

impl Prepared {
    /// The factor 1 + αF at `ctx`.
    fn factor(&self, ctx: &ShadingContext) -> f32 {
        self.factor_of(self.noise.value3(ctx.p, ctx.footprint), ctx.footprint)
    }

    /// 1 + αF for the noise value `value` at a pixel of `footprint`, F centred.
    fn factor_of(&self, value: f32, footprint: f32) -> f32 {
        1.0 + self.alpha * self.table.centered_at(&self.noise, value, footprint)
    }
}

impl Shader for Prepared {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        s.color = (s.color * self.factor(ctx)).max(Vec3::ZERO);
    }

    fn shade_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface]) {
        for ((s, n), ctx) in surfaces.iter_mut().zip(batch::fractal3(&self.noise, ctxs, false)).zip(ctxs) {
            s.color = (s.color * self.factor_of(n.value, ctx.footprint)).max(Vec3::ZERO);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::common::fractal;
    use crate::texture::tests::params_with;

    #[test]
    fn scales_the_color_by_one_plus_alpha_f() {
        let w = Weathering::new();
        let params = params_with(&w.specs, "alpha = 0.3");
        let shader = w.prepare(&params);
        let noise = fractal(&params, &w.specs).prepare();
        let mut rng = crate::hash::SplitMix64::new(1);
        for _ in 0..200 {
            let p = Vec3::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
            let ctx = ShadingContext::at(p, Vec3::Z);
            let base = Vec3::new(0.2, 0.4, 0.6);
            let mut s = Surface { color: base, ..Surface::base(&ctx) };
            shader.shade(&ctx, &mut s);
            let f = noise.value3(p, 0.0);
            assert!((s.color - base * (1.0 + 0.3 * f)).length() < 1e-5);
        }
    }
}
