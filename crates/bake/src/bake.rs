//! Baking: evaluating a material over every texel of a map, with
//! stratified antialiasing, and turning the surfaces into channel values.

use std::ops::Range;
use std::sync::Arc;

use rayon::prelude::*;
use texcore::glam::{Vec2, Vec3};
use texcore::{PreparedMaterial, ShadingContext, SplitMix64, Surface};

use crate::mapping::{self, SurfacePoint};
use crate::mesh::UvMesh;

/// How texels map to the surface.
#[derive(Clone)]
pub enum Mapping {
    /// Equirectangular unit sphere.
    Sphere,
    /// Unit cylinder around Z.
    Cylinder,
    /// The square [−1, 1]² of the XY plane.
    Plane,
    /// A mesh's own UVs.
    Mesh(Arc<UvMesh>),
}

impl Mapping {
    /// The surface point a map position shows, if any.
    #[must_use]
    pub fn point(&self, uv: Vec2) -> Option<SurfacePoint> {
        match self {
            Mapping::Sphere => Some(mapping::sphere(uv)),
            Mapping::Cylinder => Some(mapping::cylinder(uv)),
            Mapping::Plane => Some(mapping::plane(uv)),
            Mapping::Mesh(m) => m.point(uv),
        }
    }
}

/// What a map stores.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Channel {
    /// Diffuse color (linear RGB; sRGB in PNG) and opacity.
    Color,
    /// The bump height field, world units.
    Height,
    /// The shading normal (object or tangent space).
    Normal,
    /// Emitted light.
    Emission,
    /// Opacity.
    Opacity,
}

impl Channel {
    /// Values per texel in the output (1 gray, 3 RGB).
    #[must_use]
    pub fn components(self) -> usize {
        match self {
            Channel::Height | Channel::Opacity => 1,
            _ => 3,
        }
    }
}

/// The space normal maps are expressed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum NormalSpace {
    /// Object-space normals.
    Object,
    /// Relative to the surface's tangent frame (u, v, normal).
    Tangent,
}

/// The green channel convention of tangent-space normal maps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Green {
    /// +Y up (OpenGL, Blender).
    Opengl,
    /// +Y down (DirectX, Unreal).
    Directx,
}

/// How subsamples combine into a texel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Filter {
    /// Plain mean.
    Box,
    /// Gaussian weights (σ = 0.4 texel) around the texel centre.
    Gaussian,
}

/// Everything a bake needs besides the material.
#[derive(Clone)]
pub struct BakeSpec {
    /// The mapping.
    pub mapping: Mapping,
    /// The channel.
    pub channel: Channel,
    /// Map width in texels.
    pub width: usize,
    /// Map height in texels.
    pub height: usize,
    /// Subsamples per axis (N × N per texel).
    pub samples: usize,
    /// Animation time.
    pub time: f32,
    /// Subsample filter.
    pub filter: Filter,
    /// Normal map space.
    pub normal_space: NormalSpace,
    /// Normal map green convention.
    pub green: Green,
}

/// One texel's value (up to 4 components) and whether the surface covers it.
pub type Texel = ([f32; 4], bool);

fn jitter(x: usize, y: usize, s: usize) -> (f32, f32) {
    let mut rng = SplitMix64::new((y as u64) << 32 ^ x as u64 ^ (s as u64).wrapping_mul(0xa076_1d64_78bd_642f));
    (rng.next_f32(), rng.next_f32())
}

impl BakeSpec {
    /// Subsample positions of texel (x, y) in texel units, stratified.
    fn subsamples(&self, x: usize, y: usize) -> impl Iterator<Item = (f32, f32)> + '_ {
        let n = self.samples.max(1);
        (0..n * n).map(move |s| {
            if n == 1 {
                return (0.5, 0.5);
            }
            let (jx, jy) = jitter(x, y, s);
            (((s % n) as f32 + jx) / n as f32, ((s / n) as f32 + jy) / n as f32)
        })
    }

    /// The v coordinate of subsample row offset `sy` in texel row `y`.
    /// Equirectangular maps run pole to pole inclusive: row y sits at
    /// v = y / (H − 1), so the first and last rows are the poles themselves
    /// and come out constant; other mappings use texel centres.
    fn row_v(&self, y: usize, sy: f32) -> f32 {
        match self.mapping {
            Mapping::Sphere if self.height > 1 => ((y as f32 + sy - 0.5) / (self.height - 1) as f32).clamp(0.0, 1.0),
            _ => (y as f32 + sy) / self.height as f32,
        }
    }

    /// The shading context of a surface point, seen along its normal.
    fn context(&self, sp: &SurfacePoint) -> ShadingContext {
        let mut ctx = ShadingContext::at(sp.p, sp.n);
        ctx.time = self.time;
        // One texel's world size: the mapping's stretch over the resolution.
        ctx.footprint = (sp.scale.x / self.width as f32).max(sp.scale.y / self.height as f32);
        ctx.curvature = sp.curvature;
        ctx
    }

    /// The channel's value of a shaded surface.
    fn value(&self, s: &Surface, sp: &SurfacePoint) -> [f32; 4] {
        match self.channel {
            Channel::Color => [s.color.x, s.color.y, s.color.z, s.opacity],
            Channel::Height => [s.height, 0.0, 0.0, 1.0],
            Channel::Emission => [s.emission.x, s.emission.y, s.emission.z, 1.0],
            Channel::Opacity => [s.opacity, 0.0, 0.0, 1.0],
            Channel::Normal => {
                let n = match self.normal_space {
                    NormalSpace::Object => s.normal,
                    NormalSpace::Tangent => {
                        let green = if self.green == Green::Directx { -1.0 } else { 1.0 };
                        Vec3::new(s.normal.dot(sp.tangent), green * s.normal.dot(sp.bitangent), s.normal.dot(sp.n))
                    }
                };
                [n.x, n.y, n.z, 1.0]
            }
        }
    }

    /// Bakes one row.
    fn row(&self, material: &PreparedMaterial, y: usize) -> Vec<Texel> {
        let mut points = Vec::with_capacity(self.width * self.samples * self.samples);
        let mut owners = Vec::with_capacity(points.capacity());
        for x in 0..self.width {
            for (sx, sy) in self.subsamples(x, y) {
                let uv = Vec2::new((x as f32 + sx) / self.width as f32, self.row_v(y, sy));
                if let Some(sp) = self.mapping.point(uv) {
                    let d2 = (sx - 0.5).powi(2) + (sy - 0.5).powi(2);
                    let weight = match self.filter {
                        Filter::Box => 1.0,
                        Filter::Gaussian => (-d2 / (2.0 * 0.4 * 0.4)).exp(),
                    };
                    points.push(sp);
                    owners.push((x, weight));
                }
            }
        }
        let ctxs: Vec<ShadingContext> = points.iter().map(|sp| self.context(sp)).collect();
        let surfaces = material.shade_batch(&ctxs);
        let mut sums = vec![([0.0f32; 4], 0.0f32); self.width];
        for ((s, sp), (x, w)) in surfaces.iter().zip(&points).zip(owners) {
            let v = self.value(s, sp);
            for (acc, c) in sums[x].0.iter_mut().zip(v) {
                *acc += c * w;
            }
            sums[x].1 += w;
        }
        sums.into_iter()
            .map(|(sum, weight)| {
                if weight > 0.0 {
                    let mut v = sum.map(|c| c / weight);
                    if self.channel == Channel::Normal {
                        let n = Vec3::new(v[0], v[1], v[2]).try_normalize().unwrap_or(Vec3::Z);
                        v = [n.x, n.y, n.z, 1.0];
                    }
                    (v, true)
                } else {
                    ([0.0, 0.0, 0.0, 0.0], false)
                }
            })
            .collect()
    }

    /// Bakes the rows `rows`, in parallel; texels row-major.
    #[must_use]
    pub fn rows(&self, material: &PreparedMaterial, rows: Range<usize>) -> Vec<Texel> {
        rows.into_par_iter().flat_map_iter(|y| self.row(material, y)).collect()
    }
}
