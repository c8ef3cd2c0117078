//! HSV hue rotation: turns the incoming color's hue around the color wheel,
//! optionally over time (cheap color cycling).

use glam::Vec3;

use super::{Shader, Texture, texture_info};
use crate::color::{hsv_to_rgb, rgb_to_hsv};
use crate::handle::Float;
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const DEGREES: Float = Float::new("degrees");
const SPEED: Float = Float::new("speed");

pub(crate) struct HueRotate {
    specs: Vec<ParamSpec>,
}

impl HueRotate {
    pub(crate) fn new() -> Self {
        Self {
            specs: vec![
                DEGREES
                    .spec("Hue shift (degrees)", "How far the hue turns", 120.0, (0.0, 360.0))
                    .unlimited()
                    .with_unit("°"),
                SPEED.spec("Speed", "Further turn per second", 0.0, (-180.0, 180.0)).with_unit("°/s"),
            ],
        }
    }
}

struct Prepared {
    degrees: f32,
    speed: f32,
}

impl Texture for HueRotate {
    texture_info!("hue_rotate", "Hue rotation", "Rotates the incoming color's hue (HSV), optionally over time");

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        Box::new(Prepared { degrees: params.read(&self.specs, DEGREES), speed: params.read(&self.specs, SPEED) })
    }

    fn animated(&self) -> bool {
        true
    }
}

/// `rgb` with its hue turned by `degrees`.
pub(crate) fn rotate_hue(rgb: Vec3, degrees: f32) -> Vec3 {
    let hsv = rgb_to_hsv(rgb.max(Vec3::ZERO));
    hsv_to_rgb(Vec3::new(hsv.x + degrees / 360.0, hsv.y, hsv.z))
}

impl Shader for Prepared {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        s.color = rotate_hue(s.color, self.degrees + self.speed * ctx.time);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_turn_is_the_identity_and_thirds_cycle_primaries() {
        let mut rng = crate::hash::SplitMix64::new(5);
        for _ in 0..500 {
            let c = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
            assert!((rotate_hue(c, 360.0) - c).length() < 1e-5);
            assert!((rotate_hue(c, 0.0) - c).length() < 1e-5);
        }
        assert!((rotate_hue(Vec3::X, 120.0) - Vec3::Y).length() < 1e-5);
        assert!((rotate_hue(Vec3::X, 240.0) - Vec3::Z).length() < 1e-5);
    }
}
