//! Baking: evaluating a material over every texel of a map, with
//! stratified antialiasing, and turning the surfaces into channel values.

use std::ops::Range;
use std::sync::Arc;

use rayon::prelude::*;
use texcore::glam::{Vec2, Vec3};
use texcore::{BumpMethod, PreparedMaterial, ShadingContext, Surface, pixel_jitter};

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

    /// The surface points of many map positions `(u[i], v[i])`: each point
    /// found is pushed to `points` with its index `i` to `found`. Equal to
    /// [`Mapping::point`] at each; the analytic mappings run as simple loops
    /// over the arrays, which the compiler vectorizes.
    pub fn points(&self, u: &[f32], v: &[f32], points: &mut Vec<SurfacePoint>, found: &mut Vec<u32>) {
        self.points_inline(u, v, points, found);
    }

    /// [`Mapping::points`], inlined into the caller so it is compiled for the
    /// caller's instruction set.
    #[inline(always)]
    fn points_inline(&self, u: &[f32], v: &[f32], points: &mut Vec<SurfacePoint>, found: &mut Vec<u32>) {
        let n = u.len().min(v.len());
        let (u, v) = (&u[..n], &v[..n]);
        if let Mapping::Mesh(m) = self {
            for i in 0..n {
                if let Some(sp) = m.point(Vec2::new(u[i], v[i])) {
                    points.push(sp);
                    found.push(i as u32);
                }
            }
            return;
        }
        found.extend(0..n as u32);
        // Sines and cosines a short run at a time, in buffers on the stack.
        const RUN: usize = 64;
        for (us, vs) in u.chunks(RUN).zip(v.chunks(RUN)) {
            let k = us.len();
            match self {
                Mapping::Sphere => {
                    let (sin_lon, cos_lon) = sin_cos_run::<RUN>(us, |u| (u - 0.5) * std::f32::consts::TAU);
                    let (sin_lat, cos_lat) = sin_cos_run::<RUN>(vs, |v| (0.5 - v) * std::f32::consts::PI);
                    points
                        .extend((0..k).map(|i| mapping::sphere_frame(sin_lon[i], cos_lon[i], sin_lat[i], cos_lat[i])));
                }
                Mapping::Cylinder => {
                    let (sin, cos) = sin_cos_run::<RUN>(us, |u| (u - 0.5) * std::f32::consts::TAU);
                    points.extend((0..k).map(|i| mapping::cylinder_frame(sin[i], cos[i], vs[i])));
                }
                Mapping::Plane => points.extend((0..k).map(|i| mapping::plane(Vec2::new(us[i], vs[i])))),
                Mapping::Mesh(_) => {} // returned above
            }
        }
    }
}

/// Sines and cosines of `angle(x)` for up to `N` values, in one
/// vectorizable loop.
#[inline(always)]
fn sin_cos_run<const N: usize>(xs: &[f32], angle: impl Fn(f32) -> f32) -> ([f32; N], [f32; N]) {
    let (mut sin, mut cos) = ([0.0; N], [0.0; N]);
    for ((&x, s), c) in xs.iter().zip(&mut sin).zip(&mut cos) {
        (*s, *c) = mapping::sin_cos(angle(x));
    }
    (sin, cos)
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

/// Texels per shading batch.
const BLOCK_TEXELS: usize = 128;

/// Buffers of one block of texels, reused across the blocks of a row.
/// Subsamples are kept as arrays (structure of arrays) so each step is one
/// simple loop.
#[derive(Default)]
struct Block {
    /// Per subsample: its texel within the block, filter weight and map position.
    texel: Vec<u32>,
    weight: Vec<f32>,
    u: Vec<f32>,
    v: Vec<f32>,
    /// The surface points the mapping found and the subsample of each.
    points: Vec<SurfacePoint>,
    found: Vec<u32>,
    ctxs: Vec<ShadingContext>,
    /// Weighted value sums and weight totals per texel.
    sums: Vec<([f32; 4], f32)>,
}

impl BakeSpec {
    /// The v coordinate of texel row `y` is `(y + sy) * scale + offset` for
    /// a subsample offset `sy` in the row (0 to 1): `(scale, offset)`.
    /// Equirectangular maps run pole to pole inclusive: row y sits at
    /// v = y / (H − 1), so the first and last rows are the poles themselves
    /// and come out constant; other mappings use texel centres.
    fn row_v(&self) -> (f32, f32) {
        match self.mapping {
            Mapping::Sphere if self.height > 1 => {
                let scale = 1.0 / (self.height - 1) as f32;
                (scale, -0.5 * scale)
            }
            _ => (1.0 / self.height as f32, 0.0),
        }
    }

    /// The shading context of a surface point, seen along its normal (every
    /// mapping's normal is already unit length); `inverse_size` is
    /// (1 / width, 1 / height).
    #[inline(always)]
    fn context(&self, sp: &SurfacePoint, inverse_size: Vec2) -> ShadingContext {
        ShadingContext {
            p: sp.p,
            n: sp.n,
            ray_origin: sp.p + sp.n * 4.0,
            ray_dir: -sp.n,
            uv: Vec2::ZERO,
            time: self.time,
            // One texel's world size: the mapping's stretch over the resolution.
            footprint: (sp.scale.x * inverse_size.x).max(sp.scale.y * inverse_size.y),
            curvature: sp.curvature,
            bump: BumpMethod::SurfaceGradient,
        }
    }

    /// The channel's value of a shaded surface.
    #[inline(always)]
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

    /// Bakes row `y` into `out`, a block of texels at a time: each block's subsamples
    /// shade as one batch, long enough for the vectorized fractal sums and
    /// small enough that its buffers stay in cache (a whole 2048-texel row
    /// of 4 subsamples would allocate and fault in megabytes per row).
    fn row(&self, material: &PreparedMaterial, y: usize, out: &mut [Texel], block: &mut Block) {
        for (k, texels) in out.chunks_mut(BLOCK_TEXELS).enumerate() {
            let start = k * BLOCK_TEXELS;
            self.bake_block(material, y, start..start + texels.len(), block);
            for (t, &(sum, weight)) in texels.iter_mut().zip(&block.sums) {
                *t = self.texel(sum, weight);
            }
        }
    }

    /// Shades the subsamples of texels `xs` of row `y` into `block.sums`.
    fn bake_block(&self, material: &PreparedMaterial, y: usize, xs: Range<usize>, block: &mut Block) {
        self.locate(y, xs.clone(), block);
        let Block { texel, weight, points, found, ctxs, sums, .. } = block;
        let inverse_size = Vec2::new(1.0 / self.width as f32, 1.0 / self.height as f32);
        ctxs.clear();
        ctxs.extend(points.iter().map(|sp| self.context(sp, inverse_size)));
        let surfaces = material.shade_batch(ctxs);
        sums.clear();
        sums.resize(xs.len(), ([0.0; 4], 0.0));
        for ((s, sp), &i) in surfaces.iter().zip(points.iter()).zip(found.iter()) {
            let (value, w) = (self.value(s, sp), weight[i as usize]);
            let (sum, total) = &mut sums[texel[i as usize] as usize];
            for (acc, c) in sum.iter_mut().zip(value) {
                *acc += c * w;
            }
            *total += w;
        }
    }

    /// Places the subsamples of texels `xs` of row `y` (texel, weight, map
    /// position) and finds their surface points, in simple loops compiled
    /// for AVX-512 where the processor has it. Rust never fuses
    /// multiply-adds, so every build gives the same bits.
    fn locate(&self, y: usize, xs: Range<usize>, block: &mut Block) {
        #[cfg(target_arch = "x86_64")]
        if texcore::simd_level() == texcore::SimdLevel::Avx512 {
            // SAFETY: simd_level reports Avx512 only on processors with these features.
            unsafe { self.locate_avx512(y, xs, block) };
            return;
        }
        self.locate_inline(y, xs, block);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512vl,avx512bw,avx512dq,avx2,fma,bmi1,bmi2")]
    fn locate_avx512(&self, y: usize, xs: Range<usize>, block: &mut Block) {
        self.locate_inline(y, xs, block);
    }

    #[inline(always)]
    fn locate_inline(&self, y: usize, xs: Range<usize>, block: &mut Block) {
        let Block { texel, weight, u, v, points, found, .. } = block;
        // Stratified: subsample (i, j) of an n × n grid jitters within its
        // cell. The arrays are sized first and written by index, and
        // reciprocals replace divides.
        let n = self.samples.max(1);
        let per_texel = n * n;
        let count = xs.len() * per_texel;
        for buffer in [&mut *weight, &mut *u, &mut *v] {
            buffer.clear();
            buffer.resize(count, 0.5);
        }
        texel.clear();
        texel.extend((0..xs.len() as u32).flat_map(|t| std::iter::repeat_n(t, per_texel)));
        // The jitters first, in a loop of their own (u and v hold them).
        if n > 1 {
            for (t, (ju, jv)) in u.chunks_exact_mut(per_texel).zip(v.chunks_exact_mut(per_texel)).enumerate() {
                for (s, (ju, jv)) in ju.iter_mut().zip(jv.iter_mut()).enumerate() {
                    (*ju, *jv) = pixel_jitter(xs.start + t, y, s);
                }
            }
        }
        let cell = 1.0 / n as f32;
        let inv_width = 1.0 / self.width as f32;
        let (v_scale, v_offset) = self.row_v();
        // Each subsample's cell in the texel's n × n grid, worked out once
        // (a division per subsample would stop the loop vectorizing).
        let grid: Vec<(f32, f32)> = (0..per_texel).map(|s| ((s % n) as f32, (s / n) as f32)).collect();
        let row = y as f32;
        for (t, ((us, vs), ws)) in u
            .chunks_exact_mut(per_texel)
            .zip(v.chunks_exact_mut(per_texel))
            .zip(weight.chunks_exact_mut(per_texel))
            .enumerate()
        {
            let x = (xs.start + t) as f32;
            for (((u, v), w), &(i, j)) in us.iter_mut().zip(vs.iter_mut()).zip(ws.iter_mut()).zip(&grid) {
                let (sx, sy) = ((i + *u) * cell, (j + *v) * cell);
                *u = (x + sx) * inv_width;
                *v = ((row + sy) * v_scale + v_offset).clamp(0.0, 1.0);
                *w = match self.filter {
                    Filter::Box => 1.0,
                    Filter::Gaussian => (-((sx - 0.5).powi(2) + (sy - 0.5).powi(2)) / (2.0 * 0.4 * 0.4)).exp(),
                };
            }
        }
        points.clear();
        found.clear();
        self.mapping.points_inline(u, v, points, found);
    }

    /// A texel from its weighted subsample sum.
    fn texel(&self, sum: [f32; 4], weight: f32) -> Texel {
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
    }

    /// Bakes the rows `rows`, in parallel; texels row-major.
    #[must_use]
    pub fn rows(&self, material: &PreparedMaterial, rows: Range<usize>) -> Vec<Texel> {
        // One allocation for the band, filled in place row by row; each
        // worker reuses its block buffers.
        let mut texels = vec![([0.0; 4], false); rows.len() * self.width];
        texels.par_chunks_mut(self.width.max(1)).zip(rows).for_each_init(Block::default, |block, (out, y)| {
            self.row(material, y, out, block);
        });
        texels
    }
}
