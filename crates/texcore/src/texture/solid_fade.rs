//! Solid color with fade: covers what is below with one color; the fade
//! sets how much (animate it to fade an image in, or use 10% to tint). A
//! separate surface opacity makes the surface itself see-through: it
//! scales the opacity of what is below, so a tint over a see-through layer
//! (the gas sphere) keeps it see-through.

use glam::Vec3;

use super::{Shader, Texture, texture_info};
use crate::handle::{Float, Rgb};
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const COLOR: Rgb = Rgb::new("color");
const FADE: Float = Float::new("fade");
const FADE_SPEED: Float = Float::new("fade_speed");
const OPACITY: Float = Float::new("opacity");

pub(crate) struct SolidFade {
    specs: Vec<ParamSpec>,
}

impl SolidFade {
    pub(crate) fn new() -> Self {
        Self {
            specs: vec![
                COLOR.spec("Color", "The covering color", Vec3::new(0.8, 0.1, 0.1)),
                FADE.spec("Fade", "0 leaves the surface as it was, 1 covers it completely", 1.0, (0.0, 1.0))
                    .limited(0.0, 1.0),
                FADE_SPEED.spec(
                    "Fade speed",
                    "Change of fade per second (animates a fade in or out)",
                    0.0,
                    (-1.0, 1.0),
                ),
                OPACITY
                    .spec(
                        "Surface opacity",
                        "Scales the opacity of the layers below: 1 keeps it, 0 makes the surface fully transparent",
                        1.0,
                        (0.0, 1.0),
                    )
                    .limited(0.0, 1.0),
            ],
        }
    }
}

struct Prepared {
    color: Vec3,
    fade: f32,
    speed: f32,
    opacity: f32,
}

impl Texture for SolidFade {
    texture_info!("solid_fade", "Solid color", "Covers the surface with a color by a fade amount; sets its opacity");

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        Box::new(Prepared {
            color: params.read(s, COLOR),
            fade: params.read(s, FADE),
            speed: params.read(s, FADE_SPEED),
            opacity: params.read(s, OPACITY),
        })
    }

    fn animated(&self) -> bool {
        true
    }
}

impl Shader for Prepared {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        let fade = (self.fade + self.speed * ctx.time).clamp(0.0, 1.0);
        s.color = s.color.lerp(self.color, fade);
        s.opacity *= self.opacity.clamp(0.0, 1.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::param::ParamValue;

    #[test]
    fn a_tint_keeps_the_opacity_below_unless_its_own_is_set() {
        let t = SolidFade::new();
        let ctx = ShadingContext::at(Vec3::ZERO, Vec3::Z);
        let shade = |opacity: f32| {
            let mut params = ParamSet::defaults(&t.specs);
            params.set("fade", ParamValue::Float(0.1));
            params.set("opacity", ParamValue::Float(opacity));
            let mut s = Surface { opacity: 0.4, ..Surface::base(&ctx) };
            t.prepare(&params).shade(&ctx, &mut s);
            s.opacity
        };
        assert_eq!(shade(1.0), 0.4, "a tint over a see-through layer stays see-through");
        assert!((shade(0.5) - 0.2).abs() < 1e-6, "its own opacity scales it");
        assert_eq!(shade(0.0), 0.0);
    }

    #[test]
    fn fade_zero_keeps_and_one_covers() {
        let t = SolidFade::new();
        let ctx = ShadingContext::at(Vec3::ZERO, Vec3::Z);
        let under = Vec3::new(0.1, 0.5, 0.9);
        for (fade, expected) in [(0.0, under), (1.0, Vec3::new(0.8, 0.1, 0.1))] {
            let mut params = ParamSet::defaults(&t.specs);
            params.set("fade", ParamValue::Float(fade));
            let mut s = Surface { color: under, ..Surface::base(&ctx) };
            t.prepare(&params).shade(&ctx, &mut s);
            assert!((s.color - expected).length() < 1e-6, "fade {fade}");
        }
    }
}
