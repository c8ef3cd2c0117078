//! Fractal noise for a whole batch of shading contexts at once, through the
//! vectorized fractal sums; the textures built on noise use it in their
//! `shade_batch`.

use glam::{Vec3, Vec4};

use crate::fractal::{Footprint, PreparedFractal};
use crate::noise::{Sample3, Sample4};
use crate::shading::{ShadingContext, Surface};
use crate::texture::Shader;

/// The fractal at every context's point and footprint: values and, when
/// `gradients`, gradients (zero otherwise). Equal to the per-point calls.
pub(crate) fn fractal3(noise: &PreparedFractal, ctxs: &[ShadingContext], gradients: bool) -> Vec<Sample3> {
    let (p, footprints) = points_of(ctxs);
    fractal3_soa(noise, p, &footprints, gradients)
}

/// The fractal's values alone at every context (no gradients, no
/// per-sample structs). Equal to the per-point calls.
pub(crate) fn fractal3_values(noise: &PreparedFractal, ctxs: &[ShadingContext]) -> Vec<f32> {
    // The coordinates and footprints as four runs of one buffer (one
    // allocation per batch rather than four).
    let n = ctxs.len();
    let mut columns = Vec::with_capacity(4 * n);
    for k in 0..3 {
        columns.extend(ctxs.iter().map(|c| c.p[k]));
    }
    columns.extend(ctxs.iter().map(|c| c.footprint));
    let (x, rest) = columns.split_at(n);
    let (y, rest) = rest.split_at(n);
    let (z, footprints) = rest.split_at(n);
    let mut value = vec![0.0; n];
    noise.values3_batch([x, y, z], Footprint::PerPoint(footprints), &mut value);
    value
}

/// The contexts' points as coordinate arrays, and their footprints.
fn points_of(ctxs: &[ShadingContext]) -> ([Vec<f32>; 3], Vec<f32>) {
    // Collected from exact-size iterators: written once, never zeroed first.
    let axis = |k: usize| ctxs.iter().map(|c| c.p[k]).collect::<Vec<f32>>();
    ([axis(0), axis(1), axis(2)], ctxs.iter().map(|c| c.footprint).collect())
}

/// The fractal's values alone at arbitrary points with their footprints
/// (no per-sample structs: the gas sphere's chords sum values only).
pub(crate) fn fractal3_values_at(noise: &PreparedFractal, points: &[Vec3], footprints: &[f32]) -> Vec<f32> {
    // Collected from exact-size iterators: written once, never zeroed first.
    let x: Vec<f32> = points.iter().map(|p| p.x).collect();
    let y: Vec<f32> = points.iter().map(|p| p.y).collect();
    let z: Vec<f32> = points.iter().map(|p| p.z).collect();
    let mut values = vec![0.0; points.len()];
    noise.values3_batch([&x, &y, &z], Footprint::PerPoint(footprints), &mut values);
    values
}

/// The fractal at points given as coordinate arrays.
fn fractal3_soa(
    noise: &PreparedFractal,
    [x, y, z]: [Vec<f32>; 3],
    footprints: &[f32],
    gradients: bool,
) -> Vec<Sample3> {
    let n = x.len();
    let mut value = vec![0.0; n];
    if gradients {
        let (mut gx, mut gy, mut gz) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        noise.samples3_batch([&x, &y, &z], Footprint::PerPoint(footprints), &mut value, [&mut gx, &mut gy, &mut gz]);
        (0..n).map(|i| Sample3 { value: value[i], grad: Vec3::new(gx[i], gy[i], gz[i]) }).collect()
    } else {
        noise.values3_batch([&x, &y, &z], Footprint::PerPoint(footprints), &mut value);
        value.into_iter().map(|value| Sample3 { value, grad: Vec3::ZERO }).collect()
    }
}

/// The fractal at every context's point extended by `w(ctx)` as the fourth
/// coordinate (time), with gradients when asked.
pub(crate) fn fractal4(
    noise: &PreparedFractal,
    ctxs: &[ShadingContext],
    w: impl Fn(&ShadingContext) -> f32,
    gradients: bool,
) -> Vec<Sample4> {
    let n = ctxs.len();
    let axis = |k: usize| ctxs.iter().map(|c| c.p[k]).collect::<Vec<f32>>();
    let (x, y, z) = (axis(0), axis(1), axis(2));
    let t: Vec<f32> = ctxs.iter().map(&w).collect();
    let footprints: Vec<f32> = ctxs.iter().map(|c| c.footprint).collect();
    let fp = Footprint::PerPoint(&footprints);
    let mut value = vec![0.0; n];
    if gradients {
        let mut g = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let [gx, gy, gz, gw] = &mut g;
        noise.samples4_batch([&x, &y, &z, &t], fp, &mut value, [gx, gy, gz, gw]);
        (0..n).map(|i| Sample4 { value: value[i], grad: Vec4::new(g[0][i], g[1][i], g[2][i], g[3][i]) }).collect()
    } else {
        noise.values4_batch([&x, &y, &z, &t], fp, &mut value);
        value.into_iter().map(|value| Sample4 { value, grad: Vec4::ZERO }).collect()
    }
}

/// A shader whose work after one fractal sample is per point: the
/// per-point and batch paths share [`FieldShader::apply`] and differ only in
/// how the noise is evaluated, so they agree bit for bit.
pub(crate) trait FieldShader: Send + Sync {
    /// The fractal sampled at each shading point.
    fn field(&self) -> &PreparedFractal;
    /// Whether `apply` needs the gradient: by default it does (the field
    /// bends the surface); a shader that can do without says when.
    fn needs_gradient(&self) -> bool {
        true
    }
    /// Everything after the noise.
    fn apply(&self, ctx: &ShadingContext, s: &mut Surface, n: Sample3);
    /// [`FieldShader::apply`] at every point of a batch; shaders with a
    /// batch form of part of it (equalization lookups) override it, with
    /// the same results.
    fn apply_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface], noise: &[Sample3]) {
        for ((ctx, s), n) in ctxs.iter().zip(surfaces).zip(noise) {
            self.apply(ctx, s, *n);
        }
    }
    /// [`FieldShader::apply_batch`] when the shader needs no gradient, from
    /// the noise values alone; shaders override it to skip building the
    /// samples, with the same results.
    fn apply_values_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface], values: Vec<f32>) {
        let noise: Vec<Sample3> = values.into_iter().map(|value| Sample3 { value, grad: Vec3::ZERO }).collect();
        self.apply_batch(ctxs, surfaces, &noise);
    }
}

impl<T: FieldShader> Shader for T {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        let n = if self.needs_gradient() {
            self.field().sample3(ctx.p, ctx.footprint)
        } else {
            Sample3 { value: self.field().value3(ctx.p, ctx.footprint), grad: Vec3::ZERO }
        };
        self.apply(ctx, s, n);
    }

    fn shade_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface]) {
        if self.needs_gradient() {
            let noise = fractal3(self.field(), ctxs, true);
            self.apply_batch(ctxs, surfaces, &noise);
        } else {
            self.apply_values_batch(ctxs, surfaces, fractal3_values(self.field(), ctxs));
        }
    }
}
