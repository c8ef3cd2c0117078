//! Marble: a sine of the position along an axis (the grain: x stands the
//! veins pole to pole on the sphere, z lays them down as strata or growth
//! rings seen from the side), perturbed by turbulence,
//! through a color spline; the veins (where the sine crosses zero) are
//! raised out of the stone by a ridge on that scalar field.
//!
//! The noise is not equalized: it shifts the sine's phase rather than
//! picking colors by share of the surface. Its faded octaves add their
//! mean (see [`crate::FilteredEqualizer::mean_preserving`]), so a
//! turbulence sum does not move the veins with distance.

use glam::Vec3;

use super::batch::FieldShader;
use super::common::{equalized_fractal, noise_specs};
use super::palettes::palette;
use super::{Shader, Texture, texture_info};
use crate::bump::FieldRidge;
use crate::choice::choice;
use crate::equalize::Space;
use crate::filtered::FilteredEqualizer;
use crate::fractal::PreparedFractal;
use crate::handle::{Choose, Float, Spline};
use crate::mapping::PreparedColorSpline;
use crate::noise::Sample3;
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const BUMP: Float = Float::new("bump");
const COLORS: Spline = Spline::new("colors");
const GRAIN: Choose<Grain> = Choose::new("grain");
const TURBULENCE: Float = Float::new("turbulence");
const VEIN_FREQUENCY: Float = Float::new("vein_frequency");
const VEIN_WIDTH: Float = Float::new("vein_width");

pub(crate) struct Marble {
    specs: Vec<ParamSpec>,
}

choice! {
    /// The axis the veins cross.
    enum Grain {
        /// Veins stand pole to pole on the sphere.
        X = "x",
        /// Veins stand across the other meridian.
        Y = "y",
        /// Veins lie down as strata.
        Z = "z",
    }
}

impl Grain {
    fn axis(self) -> Vec3 {
        match self {
            Grain::X => Vec3::X,
            Grain::Y => Vec3::Y,
            Grain::Z => Vec3::Z,
        }
    }
}

impl Marble {
    pub(crate) fn new() -> Self {
        let mut specs = noise_specs(0.8, 6.0);
        specs.extend([
            VEIN_FREQUENCY.spec("Vein frequency", "Veins per world unit along the grain", 2.0, (0.2, 8.0)),
            GRAIN.spec(
                "Grain axis",
                "The axis the veins cross: x stands them pole to pole on the sphere, z lays them down as strata",
                Grain::X,
            ),
            TURBULENCE.spec("Turbulence", "How far the noise bends the veins", 1.5, (0.0, 4.0)),
            VEIN_WIDTH.spec("Vein width", "Width of the raised veins, in the sine's units", 0.25, (0.02, 1.0)),
            COLORS.spec(
                "Stone colors",
                "Color by |sine|: 0 at a vein's heart, 1 midway between veins",
                palette("marble", COLORS),
            ),
            BUMP.spec(
                "Vein bump height",
                "How far the veins stand out; 0 off, negative carves them",
                0.01,
                (-0.05, 0.05),
            )
            .with_unit("world units"),
        ]);
        Self { specs }
    }
}

struct Prepared {
    noise: PreparedFractal,
    table: FilteredEqualizer,
    frequency: f32,
    /// The unit vector along the grain.
    grain: Vec3,
    turbulence: f32,
    ridge: FieldRidge,
    colors: PreparedColorSpline,
    bump: f32,
}

impl Texture for Marble {
    texture_info!("marble", "Marble", "Turbulence-perturbed sine veins through a color spline, with raised veins", with fractal);

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        let (noise, table) = equalized_fractal(params, s, Space::Three);
        Box::new(Prepared {
            noise,
            table,
            frequency: params.read(s, VEIN_FREQUENCY),
            grain: params.read(s, GRAIN).axis(),
            turbulence: params.read(s, TURBULENCE),
            ridge: FieldRidge {
                low: 0.0,
                high: params.read(s, VEIN_WIDTH).max(1e-3),
                fold: true,
                ..FieldRidge::default()
            },
            colors: params.read(s, COLORS).prepare(),
            bump: params.read(s, BUMP),
        })
    }
}

impl FieldShader for Prepared {
    fn field(&self) -> &PreparedFractal {
        &self.noise
    }

    /// The veins from the noise sample `n`.
    fn apply(&self, ctx: &ShadingContext, s: &mut Surface, n: Sample3) {
        let tau = std::f32::consts::TAU;
        let value = self.table.mean_preserving_at(&self.noise, n.value, ctx.footprint);
        let phase = tau * self.frequency * ctx.p.dot(self.grain) + self.turbulence * tau * value;
        let phase_grad = self.grain * (tau * self.frequency) + n.grad * (self.turbulence * tau);
        let (sin, cos) = crate::uv::sin_cos(phase);
        let field = Sample3 { value: sin, grad: phase_grad * cos };
        // |sin| runs from 0 in a vein to 1 between veins; the spline sets
        // how wide and dark the veins look.
        s.color = self.colors.eval(field.value.abs());
        // The ridge lifts a band of vein_width around each vein.
        let (h, grad) = self.ridge.eval(field);
        // Raised veins: the height is high where the ridge is low.
        s.bump(ctx, 1.0 - h, -grad, self.bump);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::param::ParamValue;

    /// The color of marble without turbulence at `p`, veins crossing `grain`.
    fn color_at(grain: Grain, p: Vec3) -> Vec3 {
        let marble = Marble::new();
        let mut params = ParamSet::defaults(&marble.specs);
        params.set("grain", ParamValue::of_choice(grain));
        params.set("turbulence", ParamValue::Float(0.0));
        let shader = marble.prepare(&params);
        let ctx = ShadingContext::at(p, Vec3::Z);
        let mut s = Surface::base(&ctx);
        shader.shade(&ctx, &mut s);
        s.color
    }

    #[test]
    fn the_grain_axis_is_the_one_the_veins_cross() {
        // Unperturbed, the color changes only along the grain: z strata
        // are the same color at every x and y of one height.
        for axis in [Grain::X, Grain::Y, Grain::Z] {
            let along = axis.axis();
            let base = Vec3::new(0.13, -0.21, 0.37);
            for across in [Vec3::X, Vec3::Y, Vec3::Z].into_iter().filter(|&a| a != along) {
                let moved = color_at(axis, base + across * 0.4);
                assert!((moved - color_at(axis, base)).abs().max_element() < 1e-5, "axis {axis:?}: {moved}");
            }
            let quarter_vein = along * (0.25 / 2.0);
            assert!(
                (color_at(axis, base + quarter_vein) - color_at(axis, base)).abs().max_element() > 0.05,
                "axis {axis:?}"
            );
        }
    }
}
