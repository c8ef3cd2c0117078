//! Baking: evaluating a material over every texel of a map, with
//! stratified antialiasing, and turning the surfaces into channel values.

use std::ops::Range;
use std::sync::Arc;

use rayon::prelude::*;
use texcore::glam::{Vec2, Vec3};
use texcore::{BumpMethod, PreparedMaterial, ShadingContext, Surface, jitter_from_seed, jitter_seed};

use crate::mesh::UvMesh;
use texcore::uv::{self as mapping, SurfacePoint};

/// What a map stores: one quantity of the surface, texcore's
/// [`MapChannel`](texcore::MapChannel), which the previewer's channel views
/// show too.
pub use texcore::MapChannel as Channel;

/// How texels map to the surface.
#[derive(Clone)]
pub enum Mapping {
    /// Equirectangular unit sphere.
    Sphere,
    /// Unit cylinder around Z.
    Cylinder,
    /// The square [−1, 1]² of the XY plane.
    Plane,
    /// The plane's square, made to repeat seamlessly (see [`texcore::tile`]).
    Tile,
    /// A mesh's own UVs.
    Mesh(Arc<UvMesh>),
}

/// The mappings by name, as the command line and the previewer list them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum MappingKind {
    /// Equirectangular sphere.
    #[default]
    Sphere,
    /// Cylinder around Z.
    Cylinder,
    /// The XY plane's [−1, 1]² square.
    Plane,
    /// The plane's square, repeating seamlessly edge to edge.
    Tile,
    /// A mesh's UVs (needs a mesh file).
    Mesh,
}

impl MappingKind {
    /// Every mapping, in menu order.
    pub const ALL: [MappingKind; 5] =
        [MappingKind::Sphere, MappingKind::Cylinder, MappingKind::Plane, MappingKind::Tile, MappingKind::Mesh];

    /// The name on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            MappingKind::Sphere => "sphere",
            MappingKind::Cylinder => "cylinder",
            MappingKind::Plane => "plane",
            MappingKind::Tile => "tile",
            MappingKind::Mesh => "mesh",
        }
    }

    /// The analytic mapping of this kind; None for [`MappingKind::Mesh`],
    /// which needs its mesh.
    #[must_use]
    pub fn analytic(self) -> Option<Mapping> {
        match self {
            MappingKind::Sphere => Some(Mapping::Sphere),
            MappingKind::Cylinder => Some(Mapping::Cylinder),
            MappingKind::Plane => Some(Mapping::Plane),
            MappingKind::Tile => Some(Mapping::Tile),
            MappingKind::Mesh => None,
        }
    }
}

impl Mapping {
    /// The kind of this mapping.
    #[must_use]
    pub fn kind(&self) -> MappingKind {
        match self {
            Mapping::Sphere => MappingKind::Sphere,
            Mapping::Cylinder => MappingKind::Cylinder,
            Mapping::Plane => MappingKind::Plane,
            Mapping::Tile => MappingKind::Tile,
            Mapping::Mesh(_) => MappingKind::Mesh,
        }
    }

    /// The surface point a map position shows, if any.
    #[must_use]
    pub fn point(&self, uv: Vec2) -> Option<SurfacePoint> {
        match self {
            Mapping::Sphere => Some(mapping::sphere(uv)),
            Mapping::Cylinder => Some(mapping::cylinder(uv)),
            Mapping::Plane | Mapping::Tile => Some(mapping::plane(uv)),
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
        let mut trig = Trig::default();
        self.trig_inline(u, v, &mut trig);
        found.extend(0..n as u32);
        self.extend_analytic(u, v, &trig, points, |sp| sp);
    }

    /// The sines and cosines the analytic mappings need at `(u[i], v[i])`
    /// (none for the plane and meshes), as arrays: one loop per array,
    /// which vectorizes.
    #[inline(always)]
    fn trig_inline(&self, u: &[f32], v: &[f32], trig: &mut Trig) {
        let [(sin_a, cos_a), (sin_b, cos_b)] = trig.pairs();
        let (first, second): (&[f32], &[f32]) = match self {
            Mapping::Sphere => (u, v),
            Mapping::Cylinder => (u, &[]),
            Mapping::Plane | Mapping::Tile | Mapping::Mesh(_) => (&[], &[]),
        };
        sin_cos_all(first, mapping::longitude, sin_a, cos_a);
        sin_cos_all(second, mapping::latitude, sin_b, cos_b);
    }

    /// Appends `f(frame)` to `out` for the analytic mapping's point and
    /// frame at every `(u[i]`, `v[i])` in order, from the arrays
    /// [`Mapping::trig_inline`] filled (meshes, not analytic, add none).
    /// Each arm is one `extend` over zipped arrays, which writes in place.
    #[inline(always)]
    fn extend_analytic<T>(
        &self,
        u: &[f32],
        v: &[f32],
        trig: &Trig,
        out: &mut Vec<T>,
        mut f: impl FnMut(SurfacePoint) -> T,
    ) {
        let [sin_a, cos_a, sin_b, cos_b] = &trig.0;
        match self {
            Mapping::Sphere => out.extend(
                sin_a
                    .iter()
                    .zip(cos_a)
                    .zip(sin_b.iter().zip(cos_b))
                    .map(|((&sl, &cl), (&sb, &cb))| f(mapping::sphere_frame(sl, cl, sb, cb))),
            ),
            Mapping::Cylinder => {
                out.extend(sin_a.iter().zip(cos_a).zip(v).map(|((&s, &c), &v)| f(mapping::cylinder_frame(s, c, v))));
            }
            Mapping::Plane | Mapping::Tile => {
                out.extend(u.iter().zip(v).map(|(&u, &v)| f(mapping::plane(Vec2::new(u, v)))))
            }
            Mapping::Mesh(_) => {}
        }
    }
}

/// `sin` and `cos` of `angle(x)` for every `x`, in one loop that
/// vectorizes.
#[inline(always)]
fn sin_cos_all(xs: &[f32], angle: impl Fn(f32) -> f32, sin: &mut Vec<f32>, cos: &mut Vec<f32>) {
    sin.clear();
    sin.resize(xs.len(), 0.0);
    cos.clear();
    cos.resize(xs.len(), 0.0);
    for ((&x, s), c) in xs.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
        (*s, *c) = mapping::sin_cos(angle(x));
    }
}

/// Adds `value` with weight `w` to a texel's weighted sum and weight total.
#[inline(always)]
fn add_weighted((sum, total): &mut ([f32; 4], f32), value: [f32; 4], w: f32) {
    for (acc, c) in sum.iter_mut().zip(value) {
        *acc += c * w;
    }
    *total += w;
}

/// Adds every texel's subsamples (runs of equal length in `surfaces`,
/// with their `weight`s) to its slot of one channel's `sums`;
/// `value` gives a subsample's value from its surface and index. Generic,
/// so each channel's loop is compiled for that channel.
#[inline(always)]
fn sum_channel(
    sums: &mut [([f32; 4], f32)],
    surfaces: &[Surface],
    weight: &[f32],
    value: impl Fn(&Surface, usize) -> [f32; 4],
) {
    let per_texel = weight.len() / sums.len().max(1);
    let runs = surfaces.chunks_exact(per_texel).zip(weight.chunks_exact(per_texel));
    for (t, (slot, (run, weights))) in sums.iter_mut().zip(runs).enumerate() {
        for (j, (s, &w)) in run.iter().zip(weights).enumerate() {
            add_weighted(slot, value(s, t * per_texel + j), w);
        }
    }
}

/// Every channel's weighted sums over one texel's subsamples
/// ([`BakeSpec::sum_set`]); opacity is color's fourth component, and the
/// constant 1 of height, emission, roughness, specular and the normal sums to the
/// weight total (`1 · w` is `w`, added in the same order).
#[derive(Default)]
struct SetSum {
    color: [f32; 4],
    normal: [f32; 3],
    emission: [f32; 3],
    height: f32,
    roughness: f32,
    specular: f32,
    total: f32,
}

impl SetSum {
    /// Adds the surface's components other than the normal (which needs
    /// the frame) with weight `w`.
    #[inline(always)]
    fn add(&mut self, s: &Surface, w: f32) {
        for (acc, c) in self.color.iter_mut().zip([s.color.x, s.color.y, s.color.z, s.opacity]) {
            *acc += c * w;
        }
        for (acc, c) in self.emission.iter_mut().zip([s.emission.x, s.emission.y, s.emission.z]) {
            *acc += c * w;
        }
        self.height += s.height * w;
        self.roughness += s.roughness * w;
        self.specular += s.specular * w;
        self.total += w;
    }

    /// The sum [`sum_channel`] gives for `channel`.
    fn of(&self, channel: Channel) -> [f32; 4] {
        let opacity = self.color[3];
        match channel {
            Channel::Color => self.color,
            Channel::Opacity => [opacity, 0.0, 0.0, self.total],
            Channel::Height => [self.height, 0.0, 0.0, self.total],
            Channel::Roughness => [self.roughness, 0.0, 0.0, self.total],
            Channel::Specular => [self.specular, 0.0, 0.0, self.total],
            Channel::Emission => [self.emission[0], self.emission[1], self.emission[2], self.total],
            Channel::Normal => [self.normal[0], self.normal[1], self.normal[2], self.total],
        }
    }
}

/// The texels of `channel` from each texel's [`SetSum`], the channel
/// matched once for the whole run: the same arithmetic as
/// [`BakeSpec::texel`] of [`SetSum::of`], so the same bits.
fn texels_of_set(channel: Channel, texels: &mut [Texel], sets: &[SetSum]) {
    #[inline(always)]
    fn fill(texels: &mut [Texel], sets: &[SetSum], normalize: bool, sum: impl Fn(&SetSum) -> [f32; 4]) {
        for (t, set) in texels.iter_mut().zip(sets) {
            *t = texel_of(sum(set), set.total, normalize);
        }
    }
    match channel {
        Channel::Color => fill(texels, sets, false, |s| s.of(Channel::Color)),
        Channel::Height => fill(texels, sets, false, |s| s.of(Channel::Height)),
        Channel::Normal => fill(texels, sets, true, |s| s.of(Channel::Normal)),
        Channel::Emission => fill(texels, sets, false, |s| s.of(Channel::Emission)),
        Channel::Opacity => fill(texels, sets, false, |s| s.of(Channel::Opacity)),
        Channel::Roughness => fill(texels, sets, false, |s| s.of(Channel::Roughness)),
        Channel::Specular => fill(texels, sets, false, |s| s.of(Channel::Specular)),
    }
}

/// A texel from its weighted subsample sum and weight total; normal maps'
/// (`normalize`) are made unit length.
#[inline(always)]
fn texel_of(sum: [f32; 4], weight: f32, normalize: bool) -> Texel {
    if weight > 0.0 {
        let mut v = sum.map(|c| c / weight);
        if normalize {
            let n = Vec3::new(v[0], v[1], v[2]).try_normalize().unwrap_or(Vec3::Z);
            v = [n.x, n.y, n.z, 1.0];
        }
        (v, true)
    } else {
        ([0.0, 0.0, 0.0, 0.0], false)
    }
}

/// Sines and cosines of the first and second angles of many map positions.
#[derive(Default)]
struct Trig([Vec<f32>; 4]);

impl Trig {
    /// (sine, cosine) of the first angle, then of the second.
    fn pairs(&mut self) -> [(&mut Vec<f32>, &mut Vec<f32>); 2] {
        let [a, b, c, d] = &mut self.0;
        [(a, b), (c, d)]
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

impl Default for BakeSpec {
    /// The command line's defaults: a 2048 × 1024 color map of the sphere,
    /// one sample per texel, box filter, tangent-space OpenGL normals.
    fn default() -> Self {
        Self {
            mapping: Mapping::Sphere,
            channel: Channel::Color,
            width: 2048,
            height: 1024,
            samples: 1,
            time: 0.0,
            filter: Filter::Box,
            normal_space: NormalSpace::Tangent,
            green: Green::Opengl,
        }
    }
}

/// Channel numbers for [`BakeSpec::value_of`].
const COLOR: u8 = 0;
const HEIGHT: u8 = 1;
const NORMAL: u8 = 2;
const EMISSION: u8 = 3;
const OPACITY: u8 = 4;
const ROUGHNESS: u8 = 5;
const SPECULAR: u8 = 6;

/// One texel's value (up to 4 components) and whether the surface covers it.
pub type Texel = ([f32; 4], bool);

/// Texels per shading batch: with 4 subsamples each, the block's contexts
/// and surfaces stay in the L1 cache (measured 2% faster than 128 texels,
/// 5% faster than 32).
const BLOCK_TEXELS: usize = 64;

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
    /// Jitter generator seeds.
    seeds: Vec<u64>,
    /// Each subsample's column and row in its texel's grid (and `texel`),
    /// for blocks of `grid.0` subsamples in `grid.1` × `grid.1` grids.
    grid: (usize, usize),
    cell_i: Vec<f32>,
    cell_j: Vec<f32>,
    /// The analytic mappings' sines and cosines.
    trig: Trig,
    /// The surface points the mapping found and the subsample of each.
    points: Vec<SurfacePoint>,
    /// Analytic mappings' normal-map values per subsample, from each
    /// surface and its point's frame (made as they are used, not kept).
    normals: Vec<[f32; 4]>,
    found: Vec<u32>,
    ctxs: Vec<ShadingContext>,
    surfaces: Vec<Surface>,
    /// Weighted value sums and weight totals per texel.
    sums: Vec<([f32; 4], f32)>,
    /// A material set's sums per texel, every channel's at once.
    set_sums: Vec<SetSum>,
    /// The surfaces' normals, gathered for the normal map's frames.
    shaded_normals: Vec<Vec3>,
}

impl BakeSpec {
    /// The v coordinate of texel row `y` is `(y + sy) * scale + offset` for
    /// a subsample offset `sy` in the row (0 to 1): `(scale, offset)`.
    /// Every mapping samples texel centres, equirectangular maps included
    /// (row y at latitude 90° − 180°·(y + ½)/H), as renderers read them.
    fn row_v(&self) -> (f32, f32) {
        (1.0 / self.height as f32, 0.0)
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
            // Filled by the caller, which knows the map position.
            uv: Vec2::ZERO,
            uv_scale: sp.scale,
            time: self.time,
            // One texel's world size: the mapping's stretch over the resolution.
            footprint: (sp.scale.x * inverse_size.x).max(sp.scale.y * inverse_size.y),
            curvature: sp.curvature,
            bump: BumpMethod::SurfaceGradient,
        }
    }

    /// The channel's value of a shaded surface; normal maps get the
    /// surface point's frame (without one, a tangent-space normal map
    /// stores the object-space normal).
    #[inline(always)]
    fn value(&self, channel: Channel, s: &Surface, sp: Option<&SurfacePoint>) -> [f32; 4] {
        match channel {
            Channel::Color => self.value_of::<COLOR>(s, sp),
            Channel::Height => self.value_of::<HEIGHT>(s, sp),
            Channel::Normal => self.value_of::<NORMAL>(s, sp),
            Channel::Emission => self.value_of::<EMISSION>(s, sp),
            Channel::Opacity => self.value_of::<OPACITY>(s, sp),
            Channel::Roughness => self.value_of::<ROUGHNESS>(s, sp),
            Channel::Specular => self.value_of::<SPECULAR>(s, sp),
        }
    }

    /// [`BakeSpec::value`] of the channel numbered `C` (the constants
    /// below), so a loop over one channel compiles to that channel alone.
    #[inline(always)]
    fn value_of<const C: u8>(&self, s: &Surface, sp: Option<&SurfacePoint>) -> [f32; 4] {
        match C {
            COLOR => [s.color.x, s.color.y, s.color.z, s.opacity],
            HEIGHT => [s.height, 0.0, 0.0, 1.0],
            EMISSION => [s.emission.x, s.emission.y, s.emission.z, 1.0],
            OPACITY => [s.opacity, 0.0, 0.0, 1.0],
            ROUGHNESS => [s.roughness, 0.0, 0.0, 1.0],
            SPECULAR => [s.specular, 0.0, 0.0, 1.0],
            _ => self.normal_value(s.normal, sp),
        }
    }

    /// The normal map's values of the shaded normals `shaded` at the
    /// analytic mapping's map positions (`u`, `v` and their sines and
    /// cosines), appended to `out`: compiled for AVX2 where the processor
    /// has it, with the same bits (Rust never fuses multiply-adds).
    fn frame_normals(&self, u: &[f32], v: &[f32], trig: &Trig, shaded: &[Vec3], out: &mut Vec<[f32; 4]>) {
        #[cfg(target_arch = "x86_64")]
        if matches!(texcore::simd_level(), texcore::SimdLevel::Avx2 | texcore::SimdLevel::Avx512) {
            // SAFETY: the level is reported only on processors with AVX2.
            unsafe { self.frame_normals_avx2(u, v, trig, shaded, out) };
            return;
        }
        self.frame_normals_inline(u, v, trig, shaded, out);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn frame_normals_avx2(&self, u: &[f32], v: &[f32], trig: &Trig, shaded: &[Vec3], out: &mut Vec<[f32; 4]>) {
        self.frame_normals_inline(u, v, trig, shaded, out);
    }

    /// Plain indexed loops over slices cut to one length, so that they
    /// compile to vector code inside [`BakeSpec::frame_normals_avx2`]
    /// (iterator chains were left as calls compiled for the baseline).
    #[inline(always)]
    fn frame_normals_inline(&self, u: &[f32], v: &[f32], trig: &Trig, shaded: &[Vec3], out: &mut Vec<[f32; 4]>) {
        let n = shaded.len();
        let start = out.len();
        out.resize(start + n, [0.0, 0.0, 1.0, 1.0]);
        let out = &mut out[start..];
        let [sin_a, cos_a, sin_b, cos_b] = &trig.0;
        match &self.mapping {
            Mapping::Sphere => {
                let (sin_a, cos_a, sin_b, cos_b) = (&sin_a[..n], &cos_a[..n], &sin_b[..n], &cos_b[..n]);
                for i in 0..n {
                    let frame = mapping::sphere_frame(sin_a[i], cos_a[i], sin_b[i], cos_b[i]);
                    out[i] = self.normal_value(shaded[i], Some(&frame));
                }
            }
            Mapping::Cylinder => {
                let (sin_a, cos_a, v) = (&sin_a[..n], &cos_a[..n], &v[..n]);
                for i in 0..n {
                    out[i] = self.normal_value(shaded[i], Some(&mapping::cylinder_frame(sin_a[i], cos_a[i], v[i])));
                }
            }
            Mapping::Plane | Mapping::Tile => {
                let (u, v) = (&u[..n], &v[..n]);
                for i in 0..n {
                    out[i] = self.normal_value(shaded[i], Some(&mapping::plane(Vec2::new(u[i], v[i]))));
                }
            }
            Mapping::Mesh(_) => {}
        }
    }

    /// The normal map's value of the shaded normal `normal` at `sp`.
    #[inline(always)]
    fn normal_value(&self, normal: Vec3, sp: Option<&SurfacePoint>) -> [f32; 4] {
        let n = match (self.normal_space, sp) {
            (NormalSpace::Object, _) | (NormalSpace::Tangent, None) => normal,
            (NormalSpace::Tangent, Some(sp)) => {
                let green = if self.green == Green::Directx { -1.0 } else { 1.0 };
                Vec3::new(normal.dot(sp.tangent), green * normal.dot(sp.bitangent), normal.dot(sp.n))
            }
        };
        [n.x, n.y, n.z, 1.0]
    }

    /// Bakes row `y` into `out`, a block of texels at a time: each block's subsamples
    /// shade as one batch, long enough for the vectorized fractal sums and
    /// small enough that its buffers stay in cache (a whole 2048-texel row
    /// of 4 subsamples would allocate and fault in megabytes per row).
    ///
    /// `out` holds the row's texels of every channel of `channels`, one
    /// row after another: all of them come from one evaluation of the
    /// material per subsample.
    fn row(
        &self,
        material: &PreparedMaterial,
        channels: &[Channel],
        y: usize,
        out: &mut [&mut [Texel]],
        block: &mut Block,
    ) {
        for start in (0..self.width).step_by(BLOCK_TEXELS) {
            let xs = start..(start + BLOCK_TEXELS).min(self.width);
            self.bake_block(material, channels, y, xs.clone(), block);
            let len = xs.len();
            for (c, &channel) in channels.iter().enumerate() {
                let texels = &mut out[c][xs.clone()];
                if block.set_sums.len() == len {
                    texels_of_set(channel, texels, &block.set_sums);
                    continue;
                }
                for (t, &(sum, weight)) in texels.iter_mut().zip(&block.sums[c * len..(c + 1) * len]) {
                    *t = self.texel(channel, sum, weight);
                }
            }
        }
    }

    /// Shades the subsamples of texels `xs` of row `y` into `block.sums`.
    fn bake_block(
        &self,
        material: &PreparedMaterial,
        channels: &[Channel],
        y: usize,
        xs: Range<usize>,
        block: &mut Block,
    ) {
        self.locate(y, xs.clone(), block);
        self.shade_located(material, channels, xs, block);
    }

    /// Shades the subsamples [`BakeSpec::locate`] placed and sums them per
    /// texel: `block.sums[c * xs.len() + t]` is texel `t`'s sum for
    /// `channels[c]`, or, for a set of channels on an analytic mapping,
    /// `block.set_sums[t]` holds every channel's sums (`sums` is empty).
    fn shade_located(&self, material: &PreparedMaterial, channels: &[Channel], xs: Range<usize>, block: &mut Block) {
        let Block {
            texel,
            weight,
            u,
            v,
            points,
            normals,
            shaded_normals,
            found,
            ctxs,
            surfaces,
            sums,
            set_sums,
            trig,
            ..
        } = block;
        let inverse_size = Vec2::new(1.0 / self.width as f32, 1.0 / self.height as f32);
        // Analytic mappings build each context straight from its sines and
        // cosines; normal maps rebuild the frames after shading.
        ctxs.clear();
        if matches!(self.mapping, Mapping::Mesh(_)) {
            ctxs.extend(points.iter().map(|sp| self.context(sp, inverse_size)));
            for (ctx, &i) in ctxs.iter_mut().zip(found.iter()) {
                ctx.uv = Vec2::new(u[i as usize], v[i as usize]);
            }
        } else {
            found.clear();
            found.extend(0..u.len() as u32);
            self.mapping.extend_analytic(u, v, trig, ctxs, |sp| self.context(&sp, inverse_size));
            for (ctx, (&u, &v)) in ctxs.iter_mut().zip(u.iter().zip(v.iter())) {
                ctx.uv = Vec2::new(u, v);
            }
            points.clear();
        }
        if matches!(self.mapping, Mapping::Tile) {
            material.shade_tiled_into(ctxs, surfaces);
        } else {
            material.shade_batch_into(ctxs, surfaces);
        }
        normals.clear();
        if channels.contains(&Channel::Normal) {
            if matches!(self.mapping, Mapping::Mesh(_)) {
                normals.extend(surfaces.iter().zip(points.iter()).map(|(s, sp)| self.value_of::<NORMAL>(s, Some(sp))));
            } else {
                // Each subsample's frame is rebuilt from its sines and
                // cosines and used at once (keeping whole surface points
                // cost more than the normals themselves), in one loop over
                // arrays that vectorizes, the shaded normals gathered out
                // of the surfaces first.
                shaded_normals.clear();
                shaded_normals.extend(surfaces.iter().map(|s| s.normal));
                self.frame_normals(u, v, trig, shaded_normals, normals);
            }
        }
        // Channel c's sums are sums[c * len..(c + 1) * len], one per texel.
        let len = xs.len();
        sums.clear();
        set_sums.clear();
        let per_texel = weight.len() / xs.len().max(1);
        if surfaces.len() == weight.len() && per_texel > 0 {
            // Every subsample found its surface (analytic mappings): texel
            // t's are the t-th run, summed in the same order as below, a
            // channel at a time, each with its own loop (the channel is
            // known inside it, so nothing is matched per sample).
            if channels.len() > 1 {
                self.sum_set(channels, set_sums, surfaces, weight, per_texel, normals);
                return;
            }
            sums.resize(len * channels.len(), ([0.0; 4], 0.0));
            for (c, &channel) in channels.iter().enumerate() {
                let (slots, normals) = (&mut sums[c * len..(c + 1) * len], &*normals);
                match channel {
                    Channel::Color => sum_channel(slots, surfaces, weight, |s, _| self.value_of::<COLOR>(s, None)),
                    Channel::Height => sum_channel(slots, surfaces, weight, |s, _| self.value_of::<HEIGHT>(s, None)),
                    Channel::Normal => {
                        sum_channel(slots, surfaces, weight, |_, k| normals[k]);
                    }
                    Channel::Emission => {
                        sum_channel(slots, surfaces, weight, |s, _| self.value_of::<EMISSION>(s, None))
                    }
                    Channel::Opacity => sum_channel(slots, surfaces, weight, |s, _| self.value_of::<OPACITY>(s, None)),
                    Channel::Roughness => {
                        sum_channel(slots, surfaces, weight, |s, _| self.value_of::<ROUGHNESS>(s, None));
                    }
                    Channel::Specular => {
                        sum_channel(slots, surfaces, weight, |s, _| self.value_of::<SPECULAR>(s, None));
                    }
                }
            }
        } else {
            sums.resize(len * channels.len(), ([0.0; 4], 0.0));
            for (k, (s, &i)) in surfaces.iter().zip(found.iter()).enumerate() {
                let t = texel[i as usize] as usize;
                for (c, &channel) in channels.iter().enumerate() {
                    add_weighted(&mut sums[c * len + t], self.value(channel, s, points.get(k)), weight[i as usize]);
                }
            }
        }
    }

    /// The sums of [`BakeSpec::shade_located`]'s analytic branch for a
    /// material set: one pass over each texel's subsamples adds up every
    /// channel's components at once (the surfaces are read once, not once
    /// per map, and the weight total once), in the same order as the
    /// per-channel loops, so each map's sums have the same bits as when it
    /// is baked alone (`all_channels_write_every_map_equal_to_single_bakes`).
    fn sum_set(
        &self,
        channels: &[Channel],
        sums: &mut Vec<SetSum>,
        surfaces: &[Surface],
        weight: &[f32],
        per_texel: usize,
        normals: &[[f32; 4]],
    ) {
        let with_normals = channels.contains(&Channel::Normal);
        let runs = surfaces.chunks_exact(per_texel).zip(weight.chunks_exact(per_texel));
        for (t, (run, weights)) in runs.enumerate() {
            let mut set = SetSum::default();
            for (j, (s, &w)) in run.iter().zip(weights).enumerate() {
                set.add(s, w);
                if with_normals {
                    let n = normals[t * per_texel + j];
                    for (acc, c) in set.normal.iter_mut().zip(n) {
                        *acc += c * w;
                    }
                }
            }
            sums.push(set);
        }
    }

    /// Places the subsamples of texels `xs` of row `y` (texel, weight, map
    /// position) and finds mesh points or the analytic mappings' sines and
    /// cosines, in simple loops compiled for AVX-512 where the processor
    /// has it. Rust never fuses multiply-adds, so every build gives the
    /// same bits (`every_instruction_set_bakes_the_same_texels`).
    fn locate(&self, y: usize, xs: Range<usize>, block: &mut Block) {
        #[cfg(target_arch = "x86_64")]
        if texcore::avx512_active() {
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
        let Block { texel, weight, u, v, seeds, grid, cell_i, cell_j, points, found, trig, .. } = block;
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
        // The jitters first (u and v hold them): seeds per subsample, then
        // the generator over all of them in one loop, which vectorizes.
        if n > 1 {
            seeds.clear();
            seeds.resize(count, 0);
            for (t, texel_seeds) in seeds.chunks_exact_mut(per_texel).enumerate() {
                for (s, seed) in texel_seeds.iter_mut().enumerate() {
                    *seed = jitter_seed(xs.start + t, y, s);
                }
            }
            for ((ju, jv), &seed) in u.iter_mut().zip(v.iter_mut()).zip(seeds.iter()) {
                (*ju, *jv) = jitter_from_seed(seed);
            }
        }
        let cell = 1.0 / n as f32;
        let inv_width = 1.0 / self.width as f32;
        let (v_scale, v_offset) = self.row_v();
        // Each subsample's cell (i, j) in its texel's n × n grid, repeated
        // per texel so the loops below are flat and vectorize, and each
        // subsample's texel in the block: the same for every block of a
        // row, so they are kept.
        if *grid != (count, n) {
            *grid = (count, n);
            for (buffer, of) in [(&mut *cell_i, 0), (&mut *cell_j, 1)] {
                buffer.clear();
                buffer.extend((0..count).map(|k| if of == 0 { k % n } else { k % per_texel / n } as f32));
            }
            texel.clear();
            texel.extend((0..count).map(|k| (k / per_texel) as u32));
        }
        // Offsets in the texel, then the filter weights from them, then map
        // positions: flat loops, which vectorize.
        for (((u, v), &i), &j) in u.iter_mut().zip(v.iter_mut()).zip(cell_i.iter()).zip(cell_j.iter()) {
            (*u, *v) = ((i + *u) * cell, (j + *v) * cell);
        }
        match self.filter {
            Filter::Box => weight.fill(1.0),
            Filter::Gaussian => {
                for ((w, &sx), &sy) in weight.iter_mut().zip(u.iter()).zip(v.iter()) {
                    *w = (-((sx - 0.5).powi(2) + (sy - 0.5).powi(2)) / (2.0 * 0.4 * 0.4)).exp();
                }
            }
        }
        let row = y as f32;
        let first = xs.start as u32;
        for ((u, v), &t) in u.iter_mut().zip(v.iter_mut()).zip(texel.iter()) {
            *u = ((first + t) as f32 + *u) * inv_width;
            *v = ((row + *v) * v_scale + v_offset).clamp(0.0, 1.0);
        }
        match &self.mapping {
            Mapping::Mesh(_) => {
                points.clear();
                found.clear();
                self.mapping.points_inline(u, v, points, found);
            }
            analytic => analytic.trig_inline(u, v, trig),
        }
    }

    /// A texel from its weighted subsample sum.
    fn texel(&self, channel: Channel, sum: [f32; 4], weight: f32) -> Texel {
        texel_of(sum, weight, channel == Channel::Normal)
    }

    /// Bakes the rows `rows` of the spec's channel, in parallel; texels
    /// row-major.
    #[must_use]
    pub fn rows(&self, material: &PreparedMaterial, rows: Range<usize>) -> Vec<Texel> {
        self.rows_of(material, &[self.channel], rows).pop().unwrap_or_default()
    }

    /// Bakes the rows `rows` of every channel of `channels` from one
    /// evaluation of the material per subsample, in parallel: one texel
    /// array (row-major) per channel.
    #[must_use]
    pub fn rows_of(&self, material: &PreparedMaterial, channels: &[Channel], rows: Range<usize>) -> Vec<Vec<Texel>> {
        self.rows_of_into(material, channels, rows, Vec::new())
    }

    /// [`BakeSpec::rows_of`] into the arrays `reuse` of an earlier band
    /// (one per channel, or none): every texel is written, so arrays of
    /// the band's size are used as they are, neither cleared nor
    /// allocated again, which a bake streaming band after band saves in
    /// zeroing and page faults (six maps' bands are 16 MB).
    #[must_use]
    pub fn rows_of_into(
        &self,
        material: &PreparedMaterial,
        channels: &[Channel],
        rows: Range<usize>,
        reuse: Vec<Vec<Texel>>,
    ) -> Vec<Vec<Texel>> {
        // One array per channel, each row of each written in place by the
        // worker that bakes the row (each worker reuses its block buffers).
        let len = rows.len() * self.width;
        let mut sets = reuse;
        sets.resize_with(channels.len(), Vec::new);
        for set in &mut sets {
            if set.len() != len {
                set.clear();
                set.resize(len, ([0.0; 4], false));
            }
        }
        let mut row_slices: Vec<Vec<&mut [Texel]>> =
            (0..rows.len()).map(|_| Vec::with_capacity(channels.len())).collect();
        for set in &mut sets {
            for (slices, row) in row_slices.iter_mut().zip(set.chunks_mut(self.width.max(1))) {
                slices.push(row);
            }
        }
        if self.width > 0 {
            row_slices.into_par_iter().zip(rows).for_each_init(Block::default, |block, (mut out, y)| {
                self.row(material, channels, y, &mut out, block);
            });
        }
        sets
    }

    /// The texels of every channel of `channels` showing the surface
    /// points `points` at map positions `uvs`, one sample each (margin
    /// texels, which only filtering reads): one array per channel, in the
    /// order of `points`.
    #[must_use]
    pub fn texels_at(
        &self,
        material: &PreparedMaterial,
        channels: &[Channel],
        points: &[SurfacePoint],
        uvs: &[Vec2],
    ) -> Vec<Vec<[f32; 4]>> {
        let inverse_size = Vec2::new(1.0 / self.width as f32, 1.0 / self.height as f32);
        let shaded: Vec<Vec<[f32; 4]>> = points
            .par_chunks(BLOCK_TEXELS)
            .zip(uvs.par_chunks(BLOCK_TEXELS))
            .map(|(chunk, uvs)| {
                let ctxs: Vec<ShadingContext> = chunk
                    .iter()
                    .zip(uvs)
                    .map(|(sp, &uv)| ShadingContext { uv, ..self.context(sp, inverse_size) })
                    .collect();
                let mut surfaces = Vec::new();
                material.shade_batch_into(&ctxs, &mut surfaces);
                let mut out = Vec::with_capacity(chunk.len() * channels.len());
                for &channel in channels {
                    out.extend(
                        surfaces
                            .iter()
                            .zip(chunk)
                            .map(|(s, sp)| self.texel(channel, self.value(channel, s, Some(sp)), 1.0).0),
                    );
                }
                out
            })
            .collect();
        (0..channels.len())
            .map(|c| {
                shaded
                    .iter()
                    .zip(points.chunks(BLOCK_TEXELS))
                    .flat_map(|(block, chunk)| &block[c * chunk.len()..(c + 1) * chunk.len()])
                    .copied()
                    .collect()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batch_points_equal_single_points() {
        let mut rng = texcore::SplitMix64::new(9);
        let n = 300;
        let u: Vec<f32> = (0..n).map(|_| rng.next_f32()).collect();
        let mut v: Vec<f32> = (0..n).map(|_| rng.next_f32()).collect();
        (v[0], v[1]) = (0.0, 1.0);
        for mapping in [Mapping::Sphere, Mapping::Cylinder, Mapping::Plane] {
            let (mut points, mut found) = (Vec::new(), Vec::new());
            mapping.points(&u, &v, &mut points, &mut found);
            assert_eq!(found, (0..n as u32).collect::<Vec<_>>());
            for i in 0..n {
                assert_eq!(Some(points[i]), mapping.point(Vec2::new(u[i], v[i])), "texel {i}");
            }
        }
    }

    #[test]
    fn every_instruction_set_gives_the_same_frame_normals() {
        // Normals of every direction at map positions all over each
        // analytic mapping: the AVX2 build gives the baseline's bits.
        let n = 1000;
        let u: Vec<f32> = (0..n).map(|i| (i as f32 * 0.618_034).fract()).collect();
        let v: Vec<f32> = (0..n).map(|i| (i as f32 * 0.414_213_56).fract()).collect();
        let shaded: Vec<Vec3> = (0..n)
            .map(|i| {
                let (a, b) = (i as f32 * 2.399_963, i as f32 * 0.731);
                Vec3::new(a.cos() * b.sin(), a.sin() * b.sin(), b.cos())
            })
            .collect();
        for mapping in [Mapping::Sphere, Mapping::Cylinder, Mapping::Plane] {
            for green in [Green::Opengl, Green::Directx] {
                let spec = BakeSpec { mapping: mapping.clone(), green, ..BakeSpec::default() };
                let mut trig = Trig::default();
                spec.mapping.trig_inline(&u, &v, &mut trig);
                let (mut fast, mut baseline) = (Vec::new(), Vec::new());
                spec.frame_normals(&u, &v, &trig, &shaded, &mut fast);
                spec.frame_normals_inline(&u, &v, &trig, &shaded, &mut baseline);
                assert_eq!(fast.len(), n);
                let bits = |ns: &[[f32; 4]]| ns.iter().map(|c| c.map(f32::to_bits)).collect::<Vec<_>>();
                assert_eq!(bits(&fast), bits(&baseline), "{}", mapping.kind().name());
                // And they are the frames' dot products.
                let sp = spec.mapping.point(Vec2::new(u[7], v[7])).expect("analytic");
                let expected = spec.normal_value(shaded[7], Some(&sp));
                for (a, b) in fast[7].iter().zip(expected) {
                    assert!((a - b).abs() < 1e-5, "{a} {b}");
                }
            }
        }
    }

    #[test]
    fn every_instruction_set_bakes_the_same_texels() {
        // The block loops run compiled for AVX-512 where the processor has
        // it; the baseline build must give the same bits.
        let mut material = texcore::Material::default();
        material.layers.push(texcore::Layer::new("noise_color").expect("registered"));
        let material = material.prepare();
        for (mapping, channel) in [(Mapping::Sphere, Channel::Color), (Mapping::Cylinder, Channel::Normal)] {
            let spec = BakeSpec {
                mapping,
                channel,
                width: 96,
                height: 40,
                samples: 3,
                time: 0.0,
                filter: Filter::Gaussian,
                normal_space: NormalSpace::Tangent,
                green: Green::Opengl,
            };
            let fast = spec.rows(&material, 0..40);
            // The same steps as `rows`, with `locate` in its baseline build.
            let mut block = Block::default();
            let mut baseline = vec![([0.0; 4], false); 96 * 40];
            for (y, row) in baseline.chunks_mut(96).enumerate() {
                for (k, texels) in row.chunks_mut(BLOCK_TEXELS).enumerate() {
                    let xs = k * BLOCK_TEXELS..k * BLOCK_TEXELS + texels.len();
                    spec.locate_inline(y, xs.clone(), &mut block);
                    spec.shade_located(&material, &[channel], xs, &mut block);
                    for (t, &(sum, weight)) in texels.iter_mut().zip(&block.sums) {
                        *t = spec.texel(channel, sum, weight);
                    }
                }
            }
            let bits = |t: &[Texel]| t.iter().map(|(v, c)| (v.map(f32::to_bits), *c)).collect::<Vec<_>>();
            assert_eq!(bits(&fast), bits(&baseline));
        }
    }
}
