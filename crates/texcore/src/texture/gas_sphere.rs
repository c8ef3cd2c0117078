//! A gas sphere: the chapter's volume trick. Knowing the ray and assuming
//! the surface is a sphere, the texture integrates a 3D fractal density
//! along the ray's chord through the sphere and returns the result as
//! emission, a true volume seen from any angle.
//!
//! The density is bias + contrast · F with F centred (see
//! [`crate::FilteredEqualizer::centered`]), so its level is the bias whatever
//! the octaves, the kind of sum or the distance.

use glam::Vec3;

use super::common::{fractal, noise_specs};
use super::{Shader, Texture, batch, texture_info};
use crate::equalize::Space;
use crate::filtered::FilteredEqualizer;
use crate::fractal::PreparedFractal;
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

pub(crate) struct GasSphere {
    specs: Vec<ParamSpec>,
}

impl GasSphere {
    pub(crate) fn new() -> Self {
        let mut specs = noise_specs(0.6, 5.0);
        specs.extend([
            ParamSpec::float(
                "radius",
                "Sphere radius",
                "Radius of the sphere the gas fills (centred on the origin)",
                1.0,
                (0.1, 4.0),
            )
            .with_unit("world units"),
            ParamSpec::float("density", "Density", "Optical density per world unit", 1.5, (0.0, 8.0)),
            ParamSpec::float("contrast", "Contrast", "How much the noise varies the density", 1.5, (0.0, 4.0)),
            ParamSpec::float("bias", "Bias", "Density where the noise is 0", 0.4, (-1.0, 1.0)),
            ParamSpec::int("steps", "Steps", "Samples along each chord", 24, (4, 128)).limited(1.0, 512.0),
            ParamSpec::color("gas_color", "Gas color", "Color of the glowing gas", Vec3::new(1.0, 0.55, 0.2)),
            ParamSpec::float("intensity", "Intensity", "Brightness of the gas", 1.5, (0.0, 8.0)),
            ParamSpec::bool("see_through", "See-through", "Thin gas lets the background through", false),
        ]);
        Self { specs }
    }
}

struct Prepared {
    noise: PreparedFractal,
    table: FilteredEqualizer,
    radius: f32,
    density: f32,
    contrast: f32,
    bias: f32,
    steps: u32,
    color: Vec3,
    intensity: f32,
    see_through: bool,
}

impl Texture for GasSphere {
    texture_info!(
        "gas_sphere",
        "Gas sphere",
        "Integrates a fractal density along the ray's chord through a sphere, as emission"
    );

    fn fractal(&self, params: &ParamSet) -> Option<crate::fractal::Fractal> {
        Some(fractal(params, &self.specs))
    }

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        let f = fractal(params, s);
        Box::new(Prepared {
            noise: f.prepare(),
            table: FilteredEqualizer::new(&f, Space::Three),
            radius: params.float(s, "radius").abs().max(1e-4),
            density: params.float(s, "density").max(0.0),
            contrast: params.float(s, "contrast"),
            bias: params.float(s, "bias"),
            steps: params.int(s, "steps").clamp(1, 1024) as u32,
            color: params.color(s, "gas_color"),
            intensity: params.float(s, "intensity"),
            see_through: params.bool(s, "see_through"),
        })
    }
}

impl Prepared {
    /// The ray's entry and exit distances through the sphere, if it hits.
    fn chord(&self, origin: Vec3, dir: Vec3) -> Option<(f32, f32)> {
        let b = origin.dot(dir);
        let c = origin.length_squared() - self.radius * self.radius;
        let disc = b * b - c;
        if disc <= 0.0 {
            return None;
        }
        let root = disc.sqrt();
        let (t0, t1) = ((-b - root).max(0.0), -b + root);
        (t1 > t0).then_some((t0, t1))
    }

    /// The midpoint-rule sample points along the ray's chord, and the step.
    fn march(&self, ctx: &ShadingContext) -> Option<(Vec<Vec3>, f32)> {
        let dir = ctx.ray_dir.try_normalize().unwrap_or(-ctx.n);
        let (t0, t1) = self.chord(ctx.ray_origin, dir)?;
        let dt = (t1 - t0) / self.steps as f32;
        let points = (0..self.steps).map(|i| ctx.ray_origin + dir * (t0 + (i as f32 + 0.5) * dt)).collect();
        Some((points, dt))
    }

    /// Optical depth from the noise values along a chord: ∫ density ds by
    /// the midpoint rule, summed in march order.
    fn depth_from(&self, values: impl Iterator<Item = f32>, dt: f32, footprint: f32) -> f32 {
        values
            .map(|v| (self.bias + self.contrast * self.table.centered_at(&self.noise, v, footprint)).max(0.0) * dt)
            .sum::<f32>()
            * self.density
    }

    /// The gas's look for optical depth `tau`.
    fn apply(&self, s: &mut Surface, tau: f32) {
        let absorbed = 1.0 - (-tau).exp();
        s.color = Vec3::ZERO; // no shading: all the light is the gas's own
        if self.see_through {
            s.opacity = absorbed;
            s.emission = self.color * self.intensity;
        } else {
            s.emission = self.color * (self.intensity * absorbed);
        }
    }
}

impl Shader for Prepared {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        let tau = match self.march(ctx) {
            Some((points, dt)) => {
                self.depth_from(points.iter().map(|&p| self.noise.value3(p, ctx.footprint)), dt, ctx.footprint)
            }
            None => 0.0,
        };
        self.apply(s, tau);
    }

    fn shade_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface]) {
        // Every sample of every chord in one vectorized batch.
        let (mut points, mut footprints, mut spans) = (Vec::new(), Vec::new(), Vec::with_capacity(ctxs.len()));
        for ctx in ctxs {
            let start = points.len();
            let dt = match self.march(ctx) {
                Some((march, dt)) => {
                    points.extend(march);
                    dt
                }
                None => 0.0,
            };
            footprints.resize(points.len(), ctx.footprint);
            spans.push((start, points.len(), dt));
        }
        let values = batch::fractal3_at(&self.noise, &points, &footprints, false);
        for ((s, (start, end, dt)), ctx) in surfaces.iter_mut().zip(spans).zip(ctxs) {
            let tau = if end > start {
                self.depth_from(values[start..end].iter().map(|n| n.value), dt, ctx.footprint)
            } else {
                0.0
            };
            self.apply(s, tau);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::param::ParamValue;

    #[test]
    fn emission_grows_with_chord_length_for_a_constant_density() {
        let t = GasSphere::new();
        let mut p = ParamSet::defaults(&t.specs);
        p.set("contrast", ParamValue::Float(0.0));
        p.set("bias", ParamValue::Float(1.0));
        p.set("density", ParamValue::Float(0.5));
        let shader = t.prepare(&p);
        // Rays along -Y at increasing distance from the centre: shorter chords.
        let mut last = f32::INFINITY;
        for offset in [0.0, 0.3, 0.6, 0.9, 0.99] {
            let origin = Vec3::new(offset, 5.0, 0.0);
            let hit = Vec3::new(offset, (1.0f32 - offset * offset).sqrt(), 0.0);
            let mut ctx = ShadingContext::at(hit, hit.normalize());
            ctx.ray_origin = origin;
            ctx.ray_dir = Vec3::NEG_Y;
            let mut s = Surface::base(&ctx);
            shader.shade(&ctx, &mut s);
            let chord = 2.0 * (1.0f32 - offset * offset).sqrt();
            // Constant density: optical depth = density · chord exactly.
            let expected = 1.5 * (1.0 - (-0.5 * chord).exp());
            assert!((s.emission.x - expected).abs() < 1e-4, "offset {offset}: {} vs {expected}", s.emission.x);
            assert!(s.emission.x < last);
            last = s.emission.x;
        }
    }

    #[test]
    fn the_density_keeps_its_level_when_octaves_or_the_kind_of_sum_change() {
        // The mean emission over the disc, for fBm and a (positive)
        // turbulence sum at few and many octaves: F is centred, so the
        // density's level is the bias in each case.
        let t = GasSphere::new();
        let mean_emission = |fractal: usize, octaves: f32| {
            let mut p = ParamSet::defaults(&t.specs);
            p.set("fractal", ParamValue::Choice(fractal));
            p.set("octaves", ParamValue::Float(octaves));
            let shader = t.prepare(&p);
            let mut sum = 0.0;
            for i in 0..400 {
                let (x, z) = ((i % 20) as f32 / 20.0 - 0.475, (i / 20) as f32 / 20.0 - 0.475);
                let mut ctx = ShadingContext::at(Vec3::new(x, -1.0, z), -Vec3::Y);
                ctx.ray_origin = Vec3::new(x, -4.0, z);
                ctx.ray_dir = Vec3::Y;
                let mut s = Surface::base(&ctx);
                shader.shade(&ctx, &mut s);
                sum += s.emission.x;
            }
            sum / 400.0
        };
        let reference = mean_emission(0, 5.0);
        for (fractal, octaves) in [(0, 2.0), (0, 9.0), (1, 3.0), (1, 8.0)] {
            let m = mean_emission(fractal, octaves);
            assert!(
                (m - reference).abs() < 0.12 * reference,
                "fractal {fractal}, {octaves} octaves: {m} vs {reference}"
            );
        }
    }
}
