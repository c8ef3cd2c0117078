//! Animated noise with time as the fourth coordinate: boiling clouds,
//! churning lava. The 4D fractal is equalized (by tables measured in 4D, at
//! every footprint), so its percentile runs through the whole color spline
//! whatever the kind of sum; it can glow (emission) and bump.

use glam::Vec3;

use super::common::{equalized_fractal, noise_specs};
use super::palettes::palette;
use super::{Shader, Texture, batch, texture_info};
use crate::equalize::Space;
use crate::filtered::FilteredEqualizer;
use crate::fractal::PreparedFractal;
use crate::handle::{Float, Spline};
use crate::mapping::{Prefiltered, PreparedColorSpline};
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const BUMP: Float = Float::new("bump");
const COLORS: Spline = Spline::new("colors");
const CONTRAST: Float = Float::new("contrast");
const GLOW: Float = Float::new("glow");
const SPEED: Float = Float::new("speed");

pub(crate) struct TimeNoise {
    specs: Vec<ParamSpec>,
}

impl TimeNoise {
    pub(crate) fn new() -> Self {
        let mut specs = noise_specs(0.8, 6.0);
        specs.extend([
            SPEED.spec("Speed", "How fast the pattern churns (time units per second)", 0.3, (0.0, 3.0)),
            CONTRAST.spec(
                "Contrast",
                "1 uses every color of the spline equally; higher favors its ends, lower its middle",
                1.0,
                (0.2, 5.0),
            ),
            COLORS.spec("Colors", "Color from the noise's low to high values", palette("time_noise", COLORS)),
            GLOW.spec("Glow", "Emission strength of the color (lava glows, clouds do not)", 0.0, (0.0, 4.0)),
            BUMP.spec("Bump height", "Bump from the noise; 0 off", 0.0, (-0.1, 0.1)).with_unit("world units"),
        ]);
        Self { specs }
    }
}

struct Prepared {
    noise: PreparedFractal,
    table: FilteredEqualizer,
    speed: f32,
    contrast: f32,
    colors: PreparedColorSpline,
    /// The colors by percentile, prefiltered.
    mapped: Prefiltered<Vec3>,
    glow: f32,
    bump: f32,
}

impl Texture for TimeNoise {
    texture_info!("time_noise", "4D animated noise", "Fractal noise in space and time: lava, boiling clouds", with fractal);

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        let (noise, table) = equalized_fractal(params, s, Space::Four);
        table.full(); // measured now, not in the first pass
        let colors = params.read(s, COLORS).prepare();
        let contrast = params.read(s, CONTRAST).max(1e-3);
        let mapped = Prefiltered::new(|p| colors.eval(contrast_curve(p, contrast)));
        Box::new(Prepared {
            noise,
            table,
            speed: params.read(s, SPEED),
            contrast,
            colors,
            mapped,
            glow: params.read(s, GLOW),
            bump: params.read(s, BUMP),
        })
    }

    fn animated(&self) -> bool {
        true
    }
}

impl Shader for Prepared {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        let q = ctx.p.extend(ctx.time * self.speed);
        // Gradients only for the bump: without it the value alone is half the work.
        let n = if self.bump != 0.0 {
            self.noise.sample4(q, ctx.footprint)
        } else {
            crate::noise::Sample4 { value: self.noise.value4(q, ctx.footprint), grad: glam::Vec4::ZERO }
        };
        self.apply(ctx, s, n);
    }

    fn shade_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface]) {
        let noise = batch::fractal4(&self.noise, ctxs, |c| c.time * self.speed, self.bump != 0.0);
        for ((ctx, s), n) in ctxs.iter().zip(surfaces).zip(noise) {
            self.apply(ctx, s, n);
        }
    }
}

/// The spline position of percentile `p` at `contrast`: the identity at 1,
/// pushed toward the ends above it and toward the middle below.
fn contrast_curve(p: f32, contrast: f32) -> f32 {
    let x = 2.0 * p - 1.0;
    (0.5 + 0.5 * x.signum() * x.abs().powf(1.0 / contrast)).clamp(0.0, 1.0)
}

impl Prepared {
    /// Colors, glow and bump from the noise sample `n`.
    fn apply(&self, ctx: &ShadingContext, s: &mut Surface, n: crate::noise::Sample4) {
        let f = self.table.percentile_at(&self.noise, n.value, ctx.footprint);
        let color =
            self.mapped.eval(f.percentile, f.unresolved, |p| self.colors.eval(contrast_curve(p, self.contrast)));
        s.color = color;
        s.emission += color * self.glow;
        s.bump(ctx, n.value, n.grad.truncate(), self.bump);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pattern_changes_with_time_and_repeats_for_equal_times() {
        let t = TimeNoise::new();
        let shader = t.prepare(&ParamSet::defaults(&t.specs));
        let at = |time: f32| {
            let mut ctx = ShadingContext::at(Vec3::new(0.3, 0.2, 0.1), Vec3::Z);
            ctx.time = time;
            let mut s = Surface::base(&ctx);
            shader.shade(&ctx, &mut s);
            s.color
        };
        assert_eq!(at(1.0), at(1.0));
        assert_ne!(at(0.0), at(2.0));
    }
}
