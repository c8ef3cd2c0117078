//! Gamma correction of the incoming color, "on demand" after the layers
//! below: c^(1/γ), so γ > 1 brightens the midtones.

use super::{Shader, Texture, texture_info};
use crate::handle::Float;
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const GAMMA: Float = Float::new("gamma");

pub(crate) struct Gamma {
    specs: Vec<ParamSpec>,
}

impl Gamma {
    pub(crate) fn new() -> Self {
        Self {
            specs: vec![GAMMA.spec("Gamma", "Above 1 brightens the midtones, below 1 darkens them", 1.5, (0.2, 4.0))],
        }
    }
}

struct Prepared {
    inverse: f32,
}

impl Texture for Gamma {
    texture_info!("gamma", "Gamma", "Gamma-corrects the incoming color: c^(1/γ)");

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let g = params.read(&self.specs, GAMMA).max(1e-3);
        Box::new(Prepared { inverse: 1.0 / g })
    }
}

impl Shader for Prepared {
    fn shade(&self, _ctx: &ShadingContext, s: &mut Surface) {
        s.color = s.color.max(glam::Vec3::ZERO).powf(self.inverse);
    }
}
