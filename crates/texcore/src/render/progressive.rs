//! Progressive, cancellable, parallel rendering of a preview scene.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use super::contrast::{needs_more_samples, visibly_differ};
use super::image::Image;
use super::light::{ColorLanes, LANES, Light, Pixels, RaysAndSurfaces, SurfaceLanes, get};
use super::scene::{Camera, Geometry, Hit, intersect, sphere_hit};
use super::view::{Channel, View, into_view, map_point};
use crate::bump::BumpMethod;
use crate::color::{linear_to_srgb8, srgb8_codes};
use crate::material::PreparedMaterial;
use crate::shading::{ShadingContext, Surface};
use crate::uv::SurfacePoint;

/// What to render, besides the material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scene {
    /// The shape.
    pub geometry: Geometry,
    /// The light.
    pub light: Light,
    /// Animation time in seconds.
    pub time: f32,
    /// How bump-mapping textures tilt normals.
    pub bump: BumpMethod,
    /// The shape in 3D, or the map the bake writes through its mapping.
    pub view: View,
    /// What the pixels show: the lit surface or one shaded channel.
    pub channel: Channel,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            geometry: Geometry::Sphere,
            light: Light::default(),
            time: 0.0,
            bump: BumpMethod::SurfaceGradient,
            view: View::Shape,
            channel: Channel::Lit,
        }
    }
}

/// Image size and refinement schedule.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderSettings {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Pass 0's step between evaluated pixels (rounded up to a power of two).
    pub first_step: usize,
    /// Jittered-subsample passes after pixel level (0 for none).
    pub antialias_passes: usize,
    /// Stop after this many passes (None: refine to the end).
    pub max_passes: Option<usize>,
    /// Whether the image of a coarse pass (step above 1) fills every pixel
    /// from its nearest sample, so it shows as blocks (true), or holds
    /// only the samples computed so far, at the multiples of the pass's
    /// step, the pixels between them left black (false). A caller that
    /// reads only the samples (the previewer shows a coarse pass as its
    /// samples, scaled up on screen) spares writing the whole image every
    /// pass: at 1024² that is 12 MB a pass.
    pub fill_coarse_passes: bool,
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            width: 512,
            height: 512,
            first_step: 32,
            antialias_passes: 0,
            max_passes: None,
            fill_coarse_passes: true,
        }
    }
}

/// One finished pass, as reported to the caller's sink.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PassReport {
    /// 0 for the coarsest pass.
    pub pass: usize,
    /// Pixels between evaluated samples in this pass (1 at pixel level and
    /// in antialiasing passes).
    pub step: usize,
    /// Samples evaluated in this pass.
    pub new_samples: usize,
    /// Time since the render started.
    pub elapsed: Duration,
    /// Whether this is the last pass.
    pub last: bool,
}

/// A shared generation counter: a request carries the generation it was
/// made for, and workers abandon it as soon as the counter moves on.
#[derive(Clone, Debug, Default)]
pub struct Generation(Arc<AtomicU64>);

impl Generation {
    /// A counter at 0.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The current generation.
    #[must_use]
    pub fn current(&self) -> u64 {
        self.0.load(Ordering::Acquire)
    }

    /// Starts a new generation (making every older request stale); returns it.
    pub fn advance(&self) -> u64 {
        self.0.fetch_add(1, Ordering::AcqRel) + 1
    }
}

/// The render was abandoned because its generation went stale.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cancelled;

/// Pixels per tile side: the unit of parallel work and of cancellation.
const TILE: usize = 16;

struct Frame<'a> {
    material: &'a PreparedMaterial,
    scene: &'a Scene,
    camera: Camera,
    /// The camera's right, up and toward-the-viewer directions.
    basis: [Vec3; 3],
    width: usize,
    height: usize,
}

/// Hits of a batch of samples: the contexts of those that hit, which
/// samples they are, and (only in the map view, one per hit) the
/// mapping's frames.
#[derive(Default)]
struct Contexts {
    ctxs: Vec<ShadingContext>,
    frames: Vec<SurfacePoint>,
    which: Vec<usize>,
}

/// What a frame's primary rays depend on, by value, for batch kernels.
#[derive(Clone, Copy)]
struct PrimaryRays {
    eye: Vec3,
    /// The camera's right, up and toward-the-viewer directions.
    basis: [Vec3; 3],
    tan_half_fov: f32,
    width: usize,
    height: usize,
}

impl PrimaryRays {
    /// The ray through (px, py) in pixel coordinates: `Camera::ray` with
    /// the basis computed once per frame (the same bits).
    #[inline(always)]
    fn through(&self, px: f32, py: f32) -> (Vec3, Vec3) {
        let s = self.width.min(self.height) as f32;
        let nx = (2.0 * px - self.width as f32) / s;
        let ny = (self.height as f32 - 2.0 * py) / s;
        let [right, up, toward] = self.basis;
        (self.eye, (-toward + (right * nx + up * ny) * self.tan_half_fov).normalize())
    }
}

/// [`LANES`] primary rays' hits on the sphere, lane-major, so the loop
/// that finds them vectorizes.
#[derive(Clone, Copy, Default)]
struct SphereLanes {
    /// 1 where the ray hits, 0 where it misses: a word per lane, since a
    /// `bool` store kept LLVM from vectorizing the loop that finds them
    /// (which, scalar, made a sphere preview's refinement a quarter
    /// slower).
    hits: [u32; LANES],
    dir: [[f32; LANES]; 3],
    p: [[f32; LANES]; 3],
    n: [[f32; LANES]; 3],
    uv: [[f32; LANES]; 2],
    uv_scale: [[f32; LANES]; 2],
    distance: [f32; LANES],
}

impl SphereLanes {
    /// Lane `k`'s hit of its ray from `eye`.
    fn hit(&self, k: usize, eye: Vec3) -> Hit {
        let v3 = |a: &[[f32; LANES]; 3]| Vec3::new(a[0][k], a[1][k], a[2][k]);
        let v2 = |a: &[[f32; LANES]; 2]| Vec2::new(a[0][k], a[1][k]);
        Hit {
            p: v3(&self.p),
            n: v3(&self.n),
            ray: (eye, v3(&self.dir)),
            distance: self.distance[k],
            uv: v2(&self.uv),
            curvature: 1.0,
            uv_scale: v2(&self.uv_scale),
        }
    }
}

crate::simd::multiversion! {
    /// The sphere hits of the rays through the points (`px[i]`, `py[i]`)
    /// into `out`, [`LANES`] to an element (a last short chunk padded with
    /// the image's corner, whose lanes the caller ignores).
    fn sphere_lanes<>(rays: PrimaryRays, px: &[f32], py: &[f32], out: &mut [SphereLanes]) {
        for (c, lanes) in out.iter_mut().enumerate() {
            let mut x = [0.0f32; LANES];
            let mut y = [0.0f32; LANES];
            for k in 0..LANES.min(px.len().saturating_sub(c * LANES)) {
                (x[k], y[k]) = (px[c * LANES + k], py[c * LANES + k]);
            }
            for k in 0..LANES {
                let (origin, dir) = rays.through(x[k], y[k]);
                let (hits, h) = sphere_hit(origin, dir);
                lanes.hits[k] = u32::from(hits);
                for a in 0..3 {
                    (lanes.dir[a][k], lanes.p[a][k], lanes.n[a][k]) = (dir[a], h.p[a], h.n[a]);
                }
                for a in 0..2 {
                    (lanes.uv[a][k], lanes.uv_scale[a][k]) = (h.uv[a], h.uv_scale[a]);
                }
                lanes.distance[k] = h.distance;
            }
        }
    }
}

/// The checkerboard behind transparent surfaces, linear RGB: its two
/// colors, dark and light.
const BACKGROUNDS: [Vec3; 2] = [Vec3::splat(0.05), Vec3::splat(0.1)];

/// Which of the [`BACKGROUNDS`] shows at pixel (x, y): 12-pixel squares.
fn background_square(x: usize, y: usize) -> usize {
    (x / CHECKER_SQUARE + y / CHECKER_SQUARE) % 2
}

/// The checkerboard's squares, in pixels.
const CHECKER_SQUARE: usize = 12;

/// The checkerboard behind transparent surfaces at pixel (x, y).
fn background(x: usize, y: usize) -> Vec3 {
    BACKGROUNDS[background_square(x, y)]
}

impl<'a> Frame<'a> {
    fn new(material: &'a PreparedMaterial, scene: &'a Scene, width: usize, height: usize) -> Self {
        let camera = Camera::framing(scene.geometry);
        let (right, up, forward) = camera.basis();
        Self { material, scene, camera, basis: [right, up, -forward], width, height }
    }

    /// The shading context of the point (px, py) in pixel coordinates
    /// (pixel centres at +0.5), or None where the ray misses the shape;
    /// in the map view, also the mapping's frame there.
    fn context(&self, px: f32, py: f32) -> Option<(ShadingContext, Option<SurfacePoint>)> {
        if let View::Map(map) = self.scene.view {
            // As the bake sees a texel: along the normal, with the map's
            // footprint.
            let (uv, size) = map.locate(self.scene.geometry, self.width, self.height, px, py)?;
            let sp = map_point(self.scene.geometry, uv);
            let ctx = ShadingContext {
                p: sp.p,
                n: sp.n,
                ray_origin: sp.p + sp.n * 4.0,
                ray_dir: -sp.n,
                uv,
                uv_scale: sp.scale,
                time: self.scene.time,
                footprint: (sp.scale.x * size.x).max(sp.scale.y * size.y),
                curvature: sp.curvature,
                bump: self.scene.bump,
            };
            return Some((ctx, Some(sp)));
        }
        let (origin, dir) = self.rays().through(px, py);
        let hit = intersect(self.scene.geometry, origin, dir)?;
        Some((self.shape_context(&hit), None))
    }

    /// What the primary rays depend on.
    fn rays(&self) -> PrimaryRays {
        PrimaryRays {
            eye: self.camera.eye,
            basis: self.basis,
            tan_half_fov: self.camera.tan_half_fov,
            width: self.width,
            height: self.height,
        }
    }

    /// The shading context of a primary ray's hit on the shape.
    #[inline(always)]
    fn shape_context(&self, hit: &Hit) -> ShadingContext {
        let s = self.width.min(self.height) as f32;
        ShadingContext {
            p: hit.p,
            n: hit.n,
            ray_origin: hit.ray.0,
            ray_dir: hit.ray.1,
            uv: hit.uv,
            uv_scale: hit.uv_scale,
            time: self.scene.time,
            // One pixel's size at the hit: the view's height at that
            // distance over the image's shorter side.
            footprint: hit.distance * self.camera.tan_half_fov * 2.0 / s,
            curvature: Some(hit.curvature),
            bump: self.scene.bump,
        }
    }

    /// The shading contexts of the samples' points (pixel coordinates)
    /// whose rays hit the shape, with those samples' indices and, in the
    /// map view, the mapping's frames. The sphere's hits are found
    /// [`LANES`] rays at a time (the same bits as one at a time).
    fn contexts(&self, points: impl ExactSizeIterator<Item = (f32, f32)>) -> Contexts {
        let mut found = Contexts { ctxs: Vec::with_capacity(points.len()), ..Contexts::default() };
        if self.scene.view == View::Shape && self.scene.geometry == Geometry::Sphere {
            let (px, py): (Vec<f32>, Vec<f32>) = points.unzip();
            let mut lanes = vec![SphereLanes::default(); px.len().div_ceil(LANES)];
            sphere_lanes(self.rays(), &px, &py, &mut lanes);
            for (c, chunk) in lanes.iter().enumerate() {
                for k in 0..LANES.min(px.len() - c * LANES) {
                    if chunk.hits[k] != 0 {
                        found.ctxs.push(self.shape_context(&chunk.hit(k, self.camera.eye)));
                        found.which.push(c * LANES + k);
                    }
                }
            }
            return found;
        }
        for (k, (px, py)) in points.enumerate() {
            if let Some((ctx, frame)) = self.context(px, py) {
                found.ctxs.push(ctx);
                found.frames.extend(frame);
                found.which.push(k);
            }
        }
        found
    }

    /// Shades a batch of samples: (pixel index, x, y, point in pixel
    /// coordinates), each shown as (pixel index, color, whether it shows
    /// the shape rather than the background). The material sees all hits
    /// at once, so textures can vectorize across them.
    fn shade_samples(&self, samples: &[(usize, usize, usize, f32, f32)]) -> Vec<Shown> {
        self.shade_samples_keeping(samples, None)
    }

    /// [`Frame::shade_samples`], also appending each hit's view direction
    /// and surface to `kept` when given (for relighting). The colors and
    /// the kept surfaces are separate arrays, so a render that keeps
    /// nothing moves 24 bytes a sample, not the 88 of a kept one.
    fn shade_samples_keeping(
        &self,
        samples: &[(usize, usize, usize, f32, f32)],
        mut kept: Option<&mut Vec<KeptLanes>>,
    ) -> Vec<Shown> {
        let mut out: Vec<Shown> = samples.iter().map(|&(i, x, y, _, _)| (i, background(x, y), false)).collect();
        let Contexts { ctxs, frames, which } = self.contexts(samples.iter().map(|&(_, _, _, px, py)| (px, py)));
        let mut surfaces = Vec::new();
        if self.scene.geometry == Geometry::Tile {
            self.material.shade_tiled_into(&ctxs, &mut surfaces);
        } else {
            self.material.shade_batch_into(&ctxs, &mut surfaces);
        }
        let mut rays: Vec<Vec3> = ctxs.iter().map(|c| c.ray_dir).collect();
        for ((surface, ray), sp) in surfaces.iter_mut().zip(&mut rays).zip(&frames) {
            // The map view shows each point facing the viewer.
            surface.normal = into_view(surface.normal, sp, self.basis);
            *ray = -self.basis[2];
        }
        let mut shown: Vec<Vec3> = which.iter().map(|&k| out[k].1).collect();
        show_batch(self.scene, self.basis, &RaysAndSurfaces { rays: &rays, surfaces: &surfaces }, &mut shown);
        for (j, &k) in which.iter().enumerate() {
            (out[k].1, out[k].2) = (shown[j], true);
            if let Some(kept) = kept.as_deref_mut() {
                let (_, x, y, _, _) = samples[k];
                KeptLanes::append(kept, out[k].0, background_square(x, y), rays[j], &surfaces[j]);
            }
        }
        out
    }
}

/// A shaded sample: its pixel's index, its color, and whether it shows
/// the shape (false: the background).
type Shown = (usize, Vec3, bool);

/// What `pixels` show over the backgrounds in `out` (replaced): the lit
/// surfaces, lit as a batch, or the scene's channel.
fn show_batch<P: Pixels>(scene: &Scene, basis: [Vec3; 3], pixels: &P, out: &mut [Vec3]) {
    match scene.channel {
        Channel::Lit => scene.light.lit_batch(pixels, out),
        channel => {
            for (i, px) in out.iter_mut().enumerate() {
                *px = channel.value(pixels.surface(i), basis);
            }
        }
    }
}

/// Up to [`LANES`] kept pixels of one tile, lane-major as the light
/// takes them: their row-major indices ([`KeptLanes::UNUSED`] in the
/// unused lanes of a tile's last chunk) and their surfaces: 64 bytes a
/// pixel, read once per relight.
#[derive(Clone, Copy, Debug, PartialEq)]
struct KeptLanes {
    index: [u32; LANES],
    /// Bit k: which of the [`BACKGROUNDS`] lies behind lane k (a
    /// transparent surface shows it).
    squares: u16,
    surfaces: SurfaceLanes,
}

impl KeptLanes {
    /// The index of a lane that holds no pixel.
    const UNUSED: u32 = u32::MAX;

    /// Appends pixel `index`, seen along `ray_dir` with `surface`, to the
    /// last chunk of `kept` (a new one when it is full).
    fn append(kept: &mut Vec<Self>, index: usize, square: usize, ray_dir: Vec3, surface: &Surface) {
        let full = kept.last().is_none_or(|c| c.index[LANES - 1] != Self::UNUSED);
        if full {
            kept.push(Self { index: [Self::UNUSED; LANES], squares: 0, surfaces: SurfaceLanes::default() });
        }
        if let Some(chunk) = kept.last_mut() {
            let k = chunk.index.iter().position(|&i| i == Self::UNUSED).unwrap_or(0);
            // Renders that keep surfaces have fewer than u32::MAX pixels
            // (render_keeping checks).
            chunk.index[k] = index as u32;
            chunk.squares |= u16::from(square == 1) << k;
            chunk.surfaces.set(k, ray_dir, surface);
        }
    }

    /// How many lanes hold a pixel.
    fn len(&self) -> usize {
        self.index.iter().filter(|&&i| i != Self::UNUSED).count()
    }
}

/// Where a band of relit pixels goes: linear colors ([`Image`]) or the
/// screen's sRGB bytes. The band holds its backgrounds before the kept
/// chunks are lit over them.
trait RelitBand {
    /// The band's `len` pixels from row-major image index `i` set to
    /// background `square` (an index into [`BACKGROUNDS`]).
    fn background(&mut self, i: usize, len: usize, square: usize);
    /// Lane `k` of `shown` stored at band pixel `i` for every lane `k`
    /// whose index `i` is not [`KeptLanes::UNUSED`].
    fn store(&mut self, index: &[u32; LANES], shown: &ColorLanes);
}

/// The image index of lane 0 when a chunk's sixteen lanes hold sixteen
/// consecutive pixels (a whole row of a tile).
#[inline(always)]
fn contiguous(index: &[u32; LANES]) -> Option<usize> {
    let first = index[0];
    let consecutive = index.iter().zip(0..).all(|(&i, k)| i == first.wrapping_add(k));
    (first != KeptLanes::UNUSED && consecutive).then_some(first as usize)
}

/// A band of a linear image, starting at row-major index `start`.
struct LinearBand<'a> {
    pixels: &'a mut [Vec3],
    start: usize,
}

impl RelitBand for LinearBand<'_> {
    #[inline(always)]
    fn background(&mut self, i: usize, len: usize, square: usize) {
        let at = i - self.start;
        self.pixels[at..at + len].fill(BACKGROUNDS[square]);
    }
    #[inline(always)]
    fn store(&mut self, index: &[u32; LANES], shown: &ColorLanes) {
        for (k, &i) in index.iter().enumerate() {
            if i != KeptLanes::UNUSED {
                self.pixels[i as usize - self.start] = get(shown, k);
            }
        }
    }
}

/// A band of opaque sRGB pixels (RGBA bytes), starting at row-major
/// index `start`: the lit colors encoded lane by lane as they come, so
/// no linear image is written and read again.
struct Srgba8Band<'a> {
    pixels: &'a mut [[u8; 4]],
    start: usize,
    tables: &'static crate::color::Srgb8Tables,
    /// The [`BACKGROUNDS`], encoded.
    backgrounds: [[u8; 4]; 2],
}

impl RelitBand for Srgba8Band<'_> {
    #[inline(always)]
    fn background(&mut self, i: usize, len: usize, square: usize) {
        let at = i - self.start;
        self.pixels[at..at + len].fill(self.backgrounds[square]);
    }
    #[inline(always)]
    fn store(&mut self, index: &[u32; LANES], shown: &ColorLanes) {
        let [r, g, b] = shown;
        let codes = [srgb8_codes(r, self.tables), srgb8_codes(g, self.tables), srgb8_codes(b, self.tables)];
        // Each pixel's four bytes packed in one word, lane by lane in
        // vector registers (codes are below 256), rather than byte by byte.
        let packed: [u32; LANES] =
            std::array::from_fn(|k| codes[0][k] | codes[1][k] << 8 | codes[2][k] << 16 | 0xff00_0000);
        // Most chunks are one whole row of a tile: sixteen neighbours,
        // written together rather than one lane at a time.
        if let Some(row) =
            contiguous(index).and_then(|at| self.pixels.get_mut(at - self.start..at - self.start + LANES))
        {
            for (px, word) in row.iter_mut().zip(packed) {
                *px = word.to_le_bytes();
            }
            return;
        }
        for (&i, word) in index.iter().zip(packed) {
            if i != KeptLanes::UNUSED {
                self.pixels[i as usize - self.start] = word.to_le_bytes();
            }
        }
    }
}

crate::simd::multiversion! {
    /// Lights the kept chunks of one band of rows into `band`, the pixels
    /// no chunk covers left as they are.
    fn relight_band<B: RelitBand>(light: &Light, chunks: &[&KeptLanes], band: &mut B) {
        // The kept chunks are read once per relight, straight from memory:
        // ask for the chunk PREFETCH_AHEAD on while this one is lit (the
        // hardware's prefetcher stops at page boundaries, and the batches
        // are separate allocations), the first ones before the loop.
        for &first in chunks.iter().take(PREFETCH_AHEAD) {
            prefetch(first);
        }
        for (c, &chunk) in chunks.iter().enumerate() {
            if let Some(&ahead) = chunks.get(c + PREFETCH_AHEAD) {
                prefetch(ahead);
            }
            // A select per channel between the two squares' values: indexing
            // BACKGROUNDS by each lane's bit built the lanes one by one.
            let backgrounds: ColorLanes = std::array::from_fn(|c| {
                let (even, odd) = (BACKGROUNDS[0][c], BACKGROUNDS[1][c]);
                std::array::from_fn(|k| if chunk.squares >> k & 1 == 0 { even } else { odd })
            });
            let shown = chunk.surfaces.lit(light, &backgrounds);
            band.store(&chunk.index, &shown);
        }
    }
}

/// How many chunks ahead of the one being lit the relight asks for
/// (about 9 KB). One chunk ahead left the lighting waiting on memory: a
/// chunk is lit in less time than memory takes to answer. From 6 to 10
/// ahead, a 1024² relight took a fifth less time.
const PREFETCH_AHEAD: usize = 8;

/// Asks the processor to bring `value`'s cache lines in, without waiting.
#[inline(always)]
fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        let start = std::ptr::from_ref(value).cast::<i8>();
        // Every line the value touches, from the one its first byte is in
        // (a value need not start on a line).
        let offset = start.addr() % 64;
        for line in (0..offset + size_of::<T>()).step_by(64) {
            // SAFETY: SSE is part of x86_64, and a prefetch never faults,
            // whatever the address.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(start.wrapping_sub(offset).wrapping_add(line)) };
        }
    }
}

/// The shaded surfaces of a finished pixel-level render (None where the
/// ray missed the shape): relighting them gives the image under another
/// light without evaluating the material again.
#[derive(Clone, Debug, PartialEq)]
pub struct Shaded {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// The scene they were rendered in (its light is replaced when
    /// relighting).
    pub scene: Scene,
    /// The view's right, up and toward-the-viewer directions.
    pub basis: [Vec3; 3],
    /// The covered pixels tile by tile (a batch is one tile's pixels, in
    /// the order the passes shaded them), each pixel once; the others
    /// show the background. Kept as they came: putting a 1024² render's
    /// surfaces in row order cost more than lighting them.
    batches: Vec<Vec<KeptLanes>>,
    /// For each band of [`TILE`] rows, the batches in it, so bands are
    /// relit in parallel, each in place.
    bands: Vec<Vec<usize>>,
}

impl Shaded {
    /// The kept surfaces of a `width` × `height` render in `scene`, as the
    /// passes shaded them: batches in any order, each pixel once.
    fn new(width: usize, height: usize, batches: Vec<Vec<KeptLanes>>, scene: Scene, basis: [Vec3; 3]) -> Self {
        let mut bands = vec![Vec::new(); height.div_ceil(TILE)];
        for (b, batch) in batches.iter().enumerate() {
            if let Some(chunk) = batch.first() {
                bands[chunk.index[0] as usize / width.max(1) / TILE].push(b);
            }
        }
        Self { width, height, scene, basis, batches, bands }
    }

    /// How many pixels the shape covers.
    #[must_use]
    pub fn covered(&self) -> usize {
        self.batches.iter().flatten().map(KeptLanes::len).sum()
    }

    /// For each pixel, row-major, whether its centre shows the shape.
    #[must_use]
    pub fn coverage(&self) -> Vec<bool> {
        let mut covered = vec![false; self.width * self.height];
        for chunk in self.batches.iter().flatten() {
            for &i in chunk.index.iter().filter(|&&i| i != KeptLanes::UNUSED) {
                covered[i as usize] = true;
            }
        }
        covered
    }

    /// The image under `light`: equal, bit for bit, to rendering the
    /// material with that light at pixel level (no antialiasing).
    #[must_use]
    pub fn relight(&self, light: &Light) -> Image {
        let mut image = Image::new(self.width, self.height);
        self.relight_into(light, &mut image);
        image
    }

    /// [`Shaded::relight`] into `image`, resized to fit: a caller that
    /// relights again and again (the light being dragged) reuses one
    /// buffer instead of touching fresh memory every time.
    pub fn relight_into(&self, light: &Light, image: &mut Image) {
        (image.width, image.height) = (self.width, self.height);
        image.pixels.resize(self.width * self.height, Vec3::ZERO);
        self.relight_bands(light, &mut image.pixels, |pixels, start| LinearBand { pixels, start });
    }

    /// The image under `light` as the screen shows it: opaque sRGB pixels
    /// (RGBA bytes, row-major) into `pixels`. Equal to [`Shaded::relight`]
    /// then [`Image::to_srgba8`], without the linear image between them,
    /// into the caller's buffer (a screen texture's, reused).
    ///
    /// # Panics
    /// When `pixels` does not hold `width × height` pixels.
    pub fn relight_srgba8_into(&self, light: &Light, pixels: &mut [[u8; 4]]) {
        assert_eq!(pixels.len(), self.width * self.height, "a {}×{} image", self.width, self.height);
        let tables = crate::color::srgb8_tables();
        let backgrounds = BACKGROUNDS.map(|c| {
            let [r, g, b] = c.to_array().map(linear_to_srgb8);
            [r, g, b, 255]
        });
        self.relight_bands(light, pixels, |pixels, start| Srgba8Band { pixels, start, tables, backgrounds });
    }

    /// Relights `pixels` band by band in parallel, `band` making each
    /// band's writer: the background, then each of the band's batches lit
    /// over it in place.
    fn relight_bands<'a, P: Send + 'a, B: RelitBand>(
        &self,
        light: &Light,
        pixels: &'a mut [P],
        band: impl Fn(&'a mut [P], usize) -> B + Sync,
    ) {
        let w = self.width.max(1);
        pixels.par_chunks_mut(TILE * w).zip(&self.bands).enumerate().for_each(|(b, (pixels, batches))| {
            let start = b * TILE * w;
            let rows = pixels.len() / w;
            let mut out = band(pixels, start);
            // Along a row, the checkerboard is runs of one square's width.
            for r in 0..rows {
                for x in (0..w).step_by(CHECKER_SQUARE) {
                    let run = CHECKER_SQUARE.min(w - x);
                    out.background(start + r * w + x, run, background_square(x, b * TILE + r));
                }
            }
            // One list of the band's chunks, so the kernel is entered once
            // a band and asks for the next chunk across batch boundaries.
            let chunks: Vec<&KeptLanes> = batches.iter().flat_map(|&batch| &self.batches[batch]).collect();
            relight_band(light, &chunks, &mut out);
        });
    }
}

/// Tiles covering the image.
fn tiles(width: usize, height: usize) -> Vec<(usize, usize)> {
    (0..height.div_ceil(TILE)).flat_map(|ty| (0..width.div_ceil(TILE)).map(move |tx| (tx * TILE, ty * TILE))).collect()
}

/// Whether pixel (x, y) is evaluated by the pass of `step` (first pass:
/// every multiple of `step`; later passes: the multiples of `step` that are
/// not multiples of `2 * step`).
/// `step` is a power of two, so multiples are masks, not divisions.
fn new_at(x: usize, y: usize, step: usize, first: bool) -> bool {
    debug_assert!(step.is_power_of_two());
    let (fine, coarse) = (step - 1, 2 * step - 1);
    (x | y) & fine == 0 && (first || (x | y) & coarse != 0)
}

/// Fills `display` from the samples computed so far (every multiple of
/// `step`): each pixel shows its nearest computed sample.
fn fill(display: &mut Image, samples: &[Vec3], step: usize) {
    let (w, h) = (display.width, display.height);
    // step is a power of two: rounding to its multiples is a mask.
    let snap = |v: usize, limit: usize| {
        let g = (v + step / 2) & !(step - 1);
        if g >= limit { g - step } else { g }
    };
    display.pixels.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        let gy = snap(y, h);
        for (x, px) in row.iter_mut().enumerate() {
            *px = samples[gy * w + snap(x, w)];
        }
    });
}

/// Renders `material` progressively, calling `sink` after every pass with
/// its report and the image so far (uncomputed pixels filled from their
/// nearest sample). When `cancel` is given as (counter, generation), the
/// render stops between tiles once the counter has moved past the
/// generation.
///
/// # Errors
/// [`Cancelled`] when the generation went stale.
pub fn render(
    material: &PreparedMaterial,
    scene: &Scene,
    settings: &RenderSettings,
    cancel: Option<(&Generation, u64)>,
    sink: &mut dyn FnMut(&PassReport, &Image),
) -> Result<Image, Cancelled> {
    render_keeping(material, scene, settings, cancel, sink, false).map(|(image, _)| image)
}

/// [`render`], also returning the shaded surfaces of every pixel when
/// `keep` is set, the scene shows the lit surface ([`Channel::Lit`]) and
/// the render reached pixel level (see [`Shaded`]).
///
/// # Errors
/// [`Cancelled`] when the generation went stale.
pub fn render_keeping(
    material: &PreparedMaterial,
    scene: &Scene,
    settings: &RenderSettings,
    cancel: Option<(&Generation, u64)>,
    sink: &mut dyn FnMut(&PassReport, &Image),
    keep: bool,
) -> Result<(Image, Option<Shaded>), Cancelled> {
    let start = Instant::now();
    let (w, h) = (settings.width.max(1), settings.height.max(1));
    let frame = Frame::new(material, scene, w, h);
    let stale = || cancel.is_some_and(|(g, mine)| g.current() != mine);
    let first_step = settings.first_step.max(1).next_power_of_two().min(w.max(h).next_power_of_two());
    let all_tiles = tiles(w, h);
    let shade_tiles =
        |stride: usize,
         pick: &(dyn Fn(usize, usize) -> Option<(f32, f32)> + Sync),
         kept: Option<&mut [Vec<KeptLanes>]>| { shade_tiles(&frame, &all_tiles, &stale, stride, pick, kept) };
    // Each computed sample at its pixel; at pixel level, the image.
    let mut samples = Image::new(w, h);
    // Which pixels' centres show the shape: where that changes, the
    // antialiasing passes find the silhouette.
    let mut covered = if settings.antialias_passes > 0 { vec![false; w * h] } else { Vec::new() };
    // Kept lanes index pixels by u32, and hold what the light needs, so
    // only a lit view keeps them (a channel view does not change with the
    // light).
    let keep = keep && scene.channel == Channel::Lit && u32::try_from(w * h).is_ok_and(|n| n < KeptLanes::UNUSED);
    // Kept surfaces stay with their tile, every pass's in one list per
    // tile, so a relight reads them nearly in memory order. A full-size
    // array made up front cost more than a 1024² first pass; one list
    // grown as they come copied them again and again; a list per tile
    // and pass scattered them in small pieces the relight waited for.
    let mut kept: Vec<Vec<KeptLanes>> = if keep { vec![Vec::new(); all_tiles.len()] } else { Vec::new() };
    // A coarse pass's image filled from its samples, made on first use.
    let mut filled: Option<Image> = None;
    let mut step = first_step;
    let mut pass = 0;
    loop {
        let first = pass == 0;
        let pick = |x, y| new_at(x, y, step, first).then_some((x as f32 + 0.5, y as f32 + 0.5));
        let results = shade_tiles(step, &pick, keep.then_some(&mut kept[..]))?;
        let mut new_samples = 0;
        for colors in results {
            new_samples += colors.len();
            for (i, c, hit) in colors {
                samples.pixels[i] = c;
                if let Some(covered) = covered.get_mut(i) {
                    *covered = hit;
                }
            }
        }
        let stop_here = settings.max_passes.is_some_and(|m| pass + 1 >= m);
        let last = (step == 1 && settings.antialias_passes == 0) || stop_here;
        let report = PassReport { pass, step, new_samples, elapsed: start.elapsed(), last };
        // At pixel level every pixel is its own sample.
        let fills = step > 1 && settings.fill_coarse_passes;
        if fills {
            let display = filled.get_or_insert_with(|| Image::new(w, h));
            fill(display, &samples.pixels, step);
            sink(&report, display);
        } else {
            sink(&report, &samples);
        }
        if stop_here {
            let shaded = (keep && step == 1).then(|| Shaded::new(w, h, std::mem::take(&mut kept), *scene, frame.basis));
            return Ok((if fills { filled.unwrap_or(samples) } else { samples }, shaded));
        }
        if step == 1 {
            break;
        }
        step /= 2;
        pass += 1;
    }
    let shaded = |kept| keep.then(|| Shaded::new(w, h, kept, *scene, frame.basis));
    if settings.antialias_passes == 0 {
        return Ok((samples, shaded(kept)));
    }
    let mut display = samples.clone();
    let pixel_level = PixelLevel { samples: &samples.pixels, covered: &covered };
    antialias_passes(
        &frame,
        &all_tiles,
        &stale,
        settings.antialias_passes,
        pixel_level,
        &mut display,
        pass,
        start,
        sink,
    )?;
    Ok((display, shaded(kept)))
}

/// Shades, tile by tile in parallel, the pixels `pick` places a sample in
/// (and where in the pixel), among those on a grid of `stride` (a power of
/// two: a pass at step S looks at multiples of S only): each tile's
/// samples as (pixel index, color). Appends their surfaces to the tile's
/// list in `kept` when given (one list per tile); stops between tiles
/// once `stale`.
fn shade_tiles(
    frame: &Frame,
    tiles: &[(usize, usize)],
    stale: &(dyn Fn() -> bool + Sync),
    stride: usize,
    pick: &(dyn Fn(usize, usize) -> Option<(f32, f32)> + Sync),
    kept: Option<&mut [Vec<KeptLanes>]>,
) -> Result<Vec<Vec<Shown>>, Cancelled> {
    let (w, h) = (frame.width, frame.height);
    let shade = |&(x0, y0): &(usize, usize), kept: Option<&mut Vec<KeptLanes>>| {
        if stale() {
            return Err(Cancelled);
        }
        let mut todo = Vec::new();
        let up = |v: usize| (v + stride - 1) & !(stride - 1);
        for y in (up(y0)..(y0 + TILE).min(h)).step_by(stride) {
            for x in (up(x0)..(x0 + TILE).min(w)).step_by(stride) {
                if let Some((px, py)) = pick(x, y) {
                    todo.push((y * w + x, x, y, px, py));
                }
            }
        }
        Ok(frame.shade_samples_keeping(&todo, kept))
    };
    match kept {
        Some(kept) => tiles.par_iter().zip(kept).map(|(tile, kept)| shade(tile, Some(kept))).collect(),
        None => tiles.par_iter().map(|tile| shade(tile, None)).collect(),
    }
}

/// A finished pixel-level image: each pixel's one sample, and whether it
/// shows the shape (empty when no antialiasing pass needs to know).
#[derive(Clone, Copy)]
struct PixelLevel<'a> {
    samples: &'a [Vec3],
    covered: &'a [bool],
}

/// For each pixel of a `width`-wide image that `needs` marks, whether the
/// silhouette may cross it: its centre and one of its eight neighbours'
/// disagree on whether they show the shape (`covered`). False for every
/// other pixel.
fn on_silhouette(covered: &[bool], needs: &[bool], width: usize) -> Vec<bool> {
    let w = width.max(1);
    let h = covered.len() / w;
    let mut crossed = vec![false; needs.len()];
    crossed.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        for (x, crossed) in row.iter_mut().enumerate().filter(|&(x, _)| needs[y * w + x]) {
            let here = covered[y * w + x];
            let rows = y.saturating_sub(1)..=(y + 1).min(h - 1);
            let columns = x.saturating_sub(1)..=(x + 1).min(w - 1);
            *crossed = rows.flat_map(|ny| columns.clone().map(move |nx| ny * w + nx)).any(|n| covered[n] != here);
        }
    });
    crossed
}

/// The antialiasing passes over the pixel-level image `samples`: after
/// pass k, `display` is the running mean of each pixel's samples, sent to
/// `sink` as pass `after + k`. Only the pixels [`needs_more_samples`]
/// marks are sampled again; the others keep their one sample, which
/// differs from every neighbour's by less than a visible step. A marked
/// pixel whose jittered sample agrees with its mean so far within a
/// visible step has converged (Mitchell's adaptive sampling: a pixel
/// beside an edge, not on it) and is not sampled again, unless the
/// silhouette crosses it.
#[allow(clippy::too_many_arguments)] // one caller's state, passed through
fn antialias_passes(
    frame: &Frame,
    tiles: &[(usize, usize)],
    stale: &(dyn Fn() -> bool + Sync),
    passes: usize,
    PixelLevel { samples, covered }: PixelLevel,
    display: &mut Image,
    after: usize,
    start: Instant,
    sink: &mut dyn FnMut(&PassReport, &Image),
) -> Result<(), Cancelled> {
    let (w, h) = (frame.width, frame.height);
    let mut needs = if passes > 0 { needs_more_samples(samples, w, h) } else { Vec::new() };
    let mut marked = needs.iter().filter(|&&n| n).count();
    // Two samples that agree on the background say nothing of how much of
    // the pixel the shape covers: the silhouette's pixels never converge.
    let crossed = if passes > 1 { on_silhouette(covered, &needs, w) } else { Vec::new() };
    let mut sums = samples.to_vec();
    let mut converged = Vec::new();
    for k in 1..=passes {
        let results = shade_tiles(
            frame,
            tiles,
            stale,
            1,
            // The jitter hashed only for the pixels sampled again.
            &|x, y| {
                needs[y * w + x].then(|| {
                    let (jx, jy) = crate::hash::pixel_jitter(x, y, k);
                    (x as f32 + jx, y as f32 + jy)
                })
            },
            None,
        )?;
        converged.clear();
        for colors in results {
            for (i, c, _) in colors {
                if k < passes && !crossed[i] && !visibly_differ(c, sums[i] / k as f32) {
                    converged.push(i);
                }
                sums[i] += c;
            }
        }
        let scale = 1.0 / (k + 1) as f32;
        display.pixels.par_iter_mut().zip(&sums).zip(&needs).for_each(|((d, s), &need)| {
            if need {
                *d = *s * scale;
            }
        });
        let report =
            PassReport { pass: after + k, step: 1, new_samples: marked, elapsed: start.elapsed(), last: k == passes };
        sink(&report, display);
        for &i in &converged {
            needs[i] = false;
        }
        marked -= converged.len();
    }
    Ok(())
}

/// The antialiasing passes of [`render`] over `shaded`, the kept surfaces
/// of `material`'s pixel-level render, relit under `scene`'s light: passes
/// 1 to `settings.antialias_passes`, timed from `start`, the last one
/// equal, bit for bit, to what [`render`] ends with. A relit preview is
/// antialiased this way once the light stops.
///
/// # Errors
/// [`Cancelled`] when the generation went stale.
pub fn antialias(
    material: &PreparedMaterial,
    scene: &Scene,
    settings: &RenderSettings,
    shaded: &Shaded,
    start: Instant,
    cancel: Option<(&Generation, u64)>,
    sink: &mut dyn FnMut(&PassReport, &Image),
) -> Result<Image, Cancelled> {
    let pixels = shaded.relight(&scene.light);
    let covered = shaded.coverage();
    let frame = Frame::new(material, scene, pixels.width.max(1), pixels.height.max(1));
    let stale = || cancel.is_some_and(|(g, mine)| g.current() != mine);
    let mut display = pixels.clone();
    let tiles = tiles(frame.width, frame.height);
    let pixel_level = PixelLevel { samples: &pixels.pixels, covered: &covered };
    antialias_passes(&frame, &tiles, &stale, settings.antialias_passes, pixel_level, &mut display, 0, start, sink)?;
    Ok(display)
}

/// Renders every pixel in one pass (no progressive schedule, no
/// antialiasing): the reference the progressive render must equal.
#[must_use]
pub fn render_once(material: &PreparedMaterial, scene: &Scene, width: usize, height: usize) -> Image {
    let (w, h) = (width.max(1), height.max(1));
    let frame = Frame::new(material, scene, w, h);
    let mut image = Image::new(w, h);
    image.pixels.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        let todo: Vec<_> = (0..w).map(|x| (x, x, y, x as f32 + 0.5, y as f32 + 0.5)).collect();
        for (x, c, _) in frame.shade_samples(&todo) {
            row[x] = c;
        }
    });
    image
}

/// Renders many small images at once (preset browser, evolution gallery),
/// in parallel.
#[must_use]
pub fn render_thumbnails(jobs: &[(&PreparedMaterial, Scene)], width: usize, height: usize) -> Vec<Image> {
    jobs.par_iter().map(|(m, scene)| render_once(m, scene, width, height)).collect()
}

#[cfg(test)]
mod tests;
