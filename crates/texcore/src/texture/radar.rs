//! A radar screen: a sweep line rotating with time, range rings, and blips
//! that flare when the beam passes and fade until it comes round again.
//! The screen lies in the XY plane, centred on the origin.

use glam::{Vec2, Vec3};

use super::{Shader, Texture, texture_info};
use crate::handle::{Float, Int, Rgb};
use crate::hash::SplitMix64;
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const BEZEL_COLOR: Rgb = Rgb::new("bezel_color");
const BLIP_FADE: Float = Float::new("blip_fade");
const BLIP_SIZE: Float = Float::new("blip_size");
const BLIPS: Int = Int::new("blips");
const PHOSPHOR: Rgb = Rgb::new("phosphor");
const RADIUS: Float = Float::new("radius");
const RINGS: Int = Int::new("rings");
const SCREEN_COLOR: Rgb = Rgb::new("screen_color");
const SEED: Int = Int::new("seed");
const SWEEP_SPEED: Float = Float::new("sweep_speed");
const TRAIL: Float = Float::new("trail");

pub(crate) struct Radar {
    specs: Vec<ParamSpec>,
}

impl Radar {
    pub(crate) fn new() -> Self {
        Self {
            specs: vec![
                RADIUS.spec("Screen radius", "Radius of the round screen", 1.0, (0.1, 4.0)).with_unit("world units"),
                SWEEP_SPEED.spec("Sweep speed", "Turns of the beam per second", 0.25, (0.0, 2.0)),
                TRAIL
                    .spec("Trail", "How far behind the beam its afterglow reaches (turns)", 0.12, (0.01, 1.0))
                    .limited(0.0, 1.0),
                BLIPS.spec("Blips", "Number of targets on the screen", 10, (0, 40)),
                BLIP_SIZE.spec("Blip size", "Radius of a blip, as a fraction of the screen", 0.025, (0.005, 0.1)),
                BLIP_FADE
                    .spec("Blip fade", "How long a blip glows after the sweep (turns)", 0.7, (0.05, 1.0))
                    .limited(0.0, 1.0),
                RINGS.spec("Range rings", "Circles marking range", 4, (0, 10)),
                SEED.spec("Seed", "Where the blips are", 1, (0, 1000)).limited(0.0, u32::MAX as f32),
                PHOSPHOR.spec("Phosphor", "Color of the glow", Vec3::new(0.2, 1.0, 0.3)),
                SCREEN_COLOR.spec("Screen color", "Color of the dark screen", Vec3::new(0.01, 0.03, 0.015)),
                BEZEL_COLOR.spec("Bezel color", "Color outside the screen", Vec3::new(0.05, 0.05, 0.05)),
            ],
        }
    }
}

struct Prepared {
    radius: f32,
    speed: f32,
    trail: f32,
    blips: Vec<Vec2>,
    blip_size: f32,
    blip_fade: f32,
    rings: u32,
    phosphor: Vec3,
    screen: Vec3,
    bezel: Vec3,
}

impl Texture for Radar {
    texture_info!("radar", "Radar", "A rotating radar sweep with fading blips");

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        let mut rng = SplitMix64::new(params.read(s, SEED) as u64);
        let blips = (0..params.read(s, BLIPS).clamp(0, 1000))
            .map(|_| {
                let (r, a) = (rng.range(0.15, 0.92), rng.range(0.0, std::f32::consts::TAU));
                Vec2::new(a.cos(), a.sin()) * r
            })
            .collect();
        Box::new(Prepared {
            radius: params.read(s, RADIUS).abs().max(1e-4),
            speed: params.read(s, SWEEP_SPEED),
            trail: params.read(s, TRAIL).max(1e-3),
            blips,
            blip_size: params.read(s, BLIP_SIZE).max(1e-4),
            blip_fade: params.read(s, BLIP_FADE).max(1e-3),
            rings: params.read(s, RINGS).clamp(0, 100) as u32,
            phosphor: params.read(s, PHOSPHOR),
            screen: params.read(s, SCREEN_COLOR),
            bezel: params.read(s, BEZEL_COLOR),
        })
    }

    fn animated(&self) -> bool {
        true
    }
}

/// The grid lines' width in screen radii.
const LINE: f32 = 0.004;

impl Prepared {
    /// How long ago (in turns, 0 to 1) the beam passed angle `theta`.
    fn behind(&self, theta: f32, time: f32) -> f32 {
        let beam = (self.speed * time).rem_euclid(1.0);
        (beam - theta / std::f32::consts::TAU).rem_euclid(1.0)
    }

    /// Glow of the blips at `q` (screen units) for a pixel `pixel` wide:
    /// each blip's Gaussian widened by the pixel and dimmed to keep its light.
    fn blip_glow(&self, q: Vec2, time: f32, pixel: f32) -> f32 {
        // A box of width w has variance w²/12; the Gaussian e^(−d²/b²) has
        // variance b²/2 per axis.
        let size2 = self.blip_size * self.blip_size + pixel * pixel / 6.0;
        let dim = self.blip_size * self.blip_size / size2;
        self.blips
            .iter()
            .map(|b| {
                let d2 = (q - *b).length_squared() / size2;
                if d2 > 9.0 {
                    return 0.0;
                }
                let ago = self.behind(b.y.atan2(b.x), time);
                dim * (-d2).exp() * (-ago / self.blip_fade * 3.0).exp()
            })
            .sum()
    }
}

impl Shader for Prepared {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        let q = ctx.p.truncate() / self.radius;
        let r = q.length();
        s.emission = Vec3::ZERO;
        if r > 1.0 {
            s.color = self.bezel;
            return;
        }
        let theta = q.y.atan2(q.x);
        let beam = (-self.behind(theta, ctx.time) / self.trail).exp();
        // Grid lines are LINE wide; a pixel wider than that shows them
        // wider and dimmer by the same factor, so they keep their light
        // (a thumbnail is as bright as the full screen).
        let pixel = ctx.footprint / self.radius;
        let line_width = pixel.max(LINE);
        let dim = LINE / line_width;
        let mut grid = 0.0f32;
        if self.rings > 0 {
            let ring = r * self.rings as f32;
            grid = grid.max((1.0 - (ring - ring.round()).abs() / (line_width * self.rings as f32)).clamp(0.0, 1.0));
        }
        grid = grid
            .max((1.0 - q.x.abs() / line_width).clamp(0.0, 1.0))
            .max((1.0 - q.y.abs() / line_width).clamp(0.0, 1.0));
        let glow = 0.5 * beam + self.blip_glow(q, ctx.time, pixel) + 0.15 * grid * dim;
        s.color = self.screen;
        s.emission = self.phosphor * glow;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::tests::params_with;

    #[test]
    fn blips_brighten_when_swept_and_fade_after() {
        let t = Radar::new();
        let p = params_with(&t.specs, "blips = 1");
        let shader = t.prepare(&p);
        let mut rng = SplitMix64::new(p.read(&t.specs, SEED) as u64);
        let (r, a) = (rng.range(0.15, 0.92), rng.range(0.0, std::f32::consts::TAU));
        let blip = Vec2::new(a.cos(), a.sin()) * r;
        let glow_at = |time: f32| {
            let mut ctx = ShadingContext::at(blip.extend(0.0), Vec3::Z);
            ctx.time = time;
            let mut s = Surface::base(&ctx);
            shader.shade(&ctx, &mut s);
            s.emission.y
        };
        // The beam reaches the blip's angle at a / (2π · speed) seconds.
        let swept = a / std::f32::consts::TAU / 0.25;
        let just_after = glow_at(swept + 0.05);
        let later = glow_at(swept + 2.0);
        let just_before = glow_at(swept - 0.05 + 4.0); // a full turn later, just before the next pass
        assert!(just_after > later && later > just_before, "{just_after} {later} {just_before}");
    }
}
