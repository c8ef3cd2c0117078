//! Fractal sums of any basis: fBm, turbulence and ridged multifractal, with
//! the chapter's normalization, rotated octaves and footprint clamping.
//!
//! F(x) = Σ a^i N(R_i x / (L s^i) + o_i) / sqrt(Σ a^(2i)), with L the largest
//! scale, s the size ratio, a the amplitude ratio, R_i a random rotation and
//! o_i a random offset per octave. A fractional octave count n blends the
//! last octave in by its fractional part, and the normalization counts it
//! with that weight, so F changes continuously with n.

use std::cell::Cell;

use glam::{Vec3, Vec4};

use crate::noise::lattice::Dual;
use crate::noise::{Basis, Kernel, LANES, Sample3, Sample4, lane, with_kernel};
use crate::rotation::RotationTable;
use crate::simd::multiversion;

/// Most octaves a fractal sums.
pub const MAX_OCTAVES: usize = 16;

/// The chapter's size ratio: close to 1/2 but not a simple fraction, so
/// successive octaves' lattices never register.
pub const DEFAULT_SIZE_RATIO: f32 = 0.485_743;

/// How octaves are combined.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FractalKind {
    /// Fractional Brownian motion: the plain sum.
    Fbm,
    /// Sum of |N|: billowy, with creases where N crosses zero.
    Turbulence,
    /// Musgrave's ridged multifractal: (offset − |N|)² per octave, each
    /// octave weighted by the previous one's signal times `gain` (clamped
    /// to [0, 1]), so detail gathers on the ridges.
    Ridged {
        /// Lifts the ridges; 1 is the classic value.
        offset: f32,
        /// How strongly a ridge lets finer octaves through; 2 is classic.
        gain: f32,
    },
}

impl FractalKind {
    /// The ridged multifractal with its classic offset 1 and gain 2.
    pub const RIDGED: Self = Self::Ridged { offset: 1.0, gain: 2.0 };
}

/// A fractal noise configuration: everything that fixes its pattern.
///
/// ```
/// use texcore::{Fractal, glam::Vec3};
/// let f = Fractal { octaves: 8.0, ..Fractal::default() }.prepare();
/// let s = f.sample3(Vec3::new(0.1, 0.2, 0.3), 0.0);
/// assert!(s.value.is_finite() && s.grad.is_finite());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Fractal {
    /// The basis summed in every octave.
    pub basis: Basis,
    /// How octaves combine.
    pub kind: FractalKind,
    /// L: the size of the largest octave's features, in world units.
    pub scale: f32,
    /// s: each octave's size relative to the previous one.
    pub size_ratio: f32,
    /// a: each octave's amplitude relative to the previous one.
    pub amplitude_ratio: f32,
    /// n: octaves summed, 1 to [`MAX_OCTAVES`]; a fraction blends the last in.
    pub octaves: f32,
    /// Different seeds give unrelated patterns.
    pub seed: u32,
    /// Rotate each octave by its own random rotation (hides lattice artifacts).
    pub rotate: bool,
}

impl Default for Fractal {
    fn default() -> Self {
        Self {
            basis: Basis::Gradient,
            kind: FractalKind::Fbm,
            scale: 1.0,
            size_ratio: DEFAULT_SIZE_RATIO,
            amplitude_ratio: 0.5,
            octaves: 6.0,
            seed: 0,
            rotate: true,
        }
    }
}

/// Where a batch's pixels are sized, for octave clamping.
#[derive(Clone, Copy, Debug)]
pub enum Footprint<'a> {
    /// No clamping: every octave is summed.
    None,
    /// Every point has the same footprint (world size of one pixel).
    Uniform(f32),
    /// One footprint per point.
    PerPoint(&'a [f32]),
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Octave {
    /// Row-major rotation divided by the wavelength: q = m p + offset.
    m: [[f32; 3]; 3],
    inv_wavelength: f32,
    wavelength: f32,
    offset: [f32; 4],
    /// a^i, the fractional-octave weight and the normalization, together.
    weight: f32,
    /// The octave's share of a whole octave: 1, or the fractional part of
    /// the octave count for the last one.
    fraction: f32,
    seed: i32,
}

/// How much of a fractal one pixel resolves: octaves finer than the pixel
/// fade out (see [`PreparedFractal::octaves_at`]), and what remains is
/// `weight` times the normalized fractal of `octaves` octaves (the same
/// rotations, offsets and seeds), exactly, for every kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resolution {
    /// The octave count of the resolved part (fractional; 0 when nothing is
    /// resolved).
    pub octaves: f32,
    /// The resolved part's share of the normalization: √(Σ (wᵢ φᵢ)²) for
    /// octave weights wᵢ and fades φᵢ; 1 when every octave is resolved.
    pub weight: f32,
    /// Every octave is resolved whole (the pixel sums the full fractal).
    pub complete: bool,
}

/// A [`Fractal`] with its per-octave rotations, offsets and weights worked
/// out once; evaluate many points from it.
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedFractal {
    basis: Basis,
    kind: FractalKind,
    octaves: Vec<Octave>,
}

impl Fractal {
    /// Works out rotations, offsets and weights for evaluation. Out-of-range
    /// settings are clamped: octaves to [1, 16], scale and size ratio to
    /// positive values, and a non-finite value falls back to the default.
    #[must_use]
    pub fn prepare(&self) -> PreparedFractal {
        let d = Fractal::default();
        let finite_or = |v: f32, fallback: f32| if v.is_finite() { v } else { fallback };
        let n = finite_or(self.octaves, d.octaves).clamp(1.0, MAX_OCTAVES as f32);
        let scale = finite_or(self.scale, d.scale).max(1e-6);
        let s = finite_or(self.size_ratio, d.size_ratio).clamp(0.01, 0.99);
        let a = finite_or(self.amplitude_ratio, d.amplitude_ratio).clamp(0.0, 4.0);
        let count = n.ceil() as usize;
        let partial = n - (count - 1) as f32;
        let amplitudes: Vec<f32> =
            (0..count).map(|i| a.powi(i as i32) * if i + 1 == count { partial } else { 1.0 }).collect();
        let norm = amplitudes.iter().map(|w| w * w).sum::<f32>().sqrt().max(1e-12);
        let table = RotationTable::new(u64::from(self.seed), count);
        let mut rng = crate::hash::SplitMix64::new(u64::from(self.seed).wrapping_add(0x000f_f5e7));
        let octaves = (0..count)
            .map(|i| {
                let wavelength = scale * s.powi(i as i32);
                let inv = 1.0 / wavelength;
                let r = if self.rotate { table.rotations()[i] } else { glam::Mat3::IDENTITY };
                // glam is column-major: row k of R is (x_axis[k], y_axis[k], z_axis[k]).
                let m = [0, 1, 2].map(|k| [r.x_axis[k] * inv, r.y_axis[k] * inv, r.z_axis[k] * inv]);
                Octave {
                    m,
                    inv_wavelength: inv,
                    wavelength,
                    // Small offsets: they only need to separate the octaves at the
                    // origin, and f32 lattice coordinates lose precision far out.
                    offset: [0; 4].map(|_| rng.range(-16.0, 16.0)),
                    weight: amplitudes[i] / norm,
                    fraction: if i + 1 == count { partial } else { 1.0 },
                    seed: crate::hash::spread_seed(self.seed.wrapping_add((i as u32).wrapping_mul(0x3c6e_f372))),
                }
            })
            .collect();
        PreparedFractal { basis: self.basis.clone(), kind: self.kind, octaves }
    }
}

/// How much of an octave of `wavelength` survives at pixel size
/// `footprint`: all of it down to two pixels per feature, fading to nothing
/// at one. A zero footprint keeps every octave.
#[inline(always)]
fn footprint_fade(wavelength: f32, footprint: f32) -> f32 {
    fade_per_inverse(wavelength, inverse_footprint(footprint))
}

/// 1 / footprint, taken once per point so the octave loops multiply rather
/// than divide; footprint 0 (and NaN, which counts as 0) gives +inf, which
/// keeps every octave.
#[inline(always)]
fn inverse_footprint(footprint: f32) -> f32 {
    1.0 / footprint.max(0.0)
}

/// [`footprint_fade`] from the inverse footprint.
#[inline(always)]
fn fade_per_inverse(wavelength: f32, inverse_footprint: f32) -> f32 {
    (wavelength * inverse_footprint - 1.0).clamp(0.0, 1.0)
}

impl Octave {
    /// The octave's lattice coordinates of world point `p`.
    #[inline(always)]
    fn transform<const D: usize>(&self, p: [f32; D]) -> [f32; D] {
        let m = &self.m;
        let mut q = [0.0; D];
        q[0] = m[0][0] * p[0] + m[0][1] * p[1] + m[0][2] * p[2] + self.offset[0];
        q[1] = m[1][0] * p[0] + m[1][1] * p[1] + m[1][2] * p[2] + self.offset[1];
        q[2] = m[2][0] * p[0] + m[2][1] * p[1] + m[2][2] * p[2] + self.offset[2];
        if D == 4 {
            q[3] = p[3] * self.inv_wavelength + self.offset[3];
        }
        q
    }

    /// A lattice-space gradient brought back to world space: through the
    /// transpose of the rotation, and the chain rule of the scale.
    #[inline(always)]
    fn back<const D: usize>(&self, g: [f32; D]) -> [f32; D] {
        let m = &self.m;
        let mut out = [0.0; D];
        // Fused, as the AVX-512 fBm kernel fuses them (see `fbm_step`).
        for a in 0..3 {
            out[a] = m[2][a].mul_add(g[2], m[1][a].mul_add(g[1], m[0][a] * g[0]));
        }
        if D == 4 {
            out[3] = g[3] * self.inv_wavelength;
        }
        out
    }
}

/// Points of one chunk, coordinates per axis.
struct Chunk<'a, const D: usize> {
    p: [&'a [f32]; D],
    footprint: Footprint<'a>,
}

impl<const D: usize> Chunk<'_, D> {
    #[inline(always)]
    fn footprint(&self, l: usize) -> f32 {
        match self.footprint {
            Footprint::None => 0.0,
            Footprint::Uniform(f) => f,
            Footprint::PerPoint(fp) => fp[l],
        }
    }
}

/// Sums the octaves for up to `C` points, in blocks of `B` lanes (`C` a
/// multiple of `B`): the chunk is padded to whole blocks so every lane loop
/// runs over fixed-size blocks, which vectorize without a scalar epilogue.
/// The loops are branch-free; the octave loop stops at the last octave any
/// point's footprint lets through.
#[inline(always)]
fn sum_chunk<K: Kernel, const D: usize, const G: bool, const C: usize, const B: usize>(
    k: &K,
    f: &PreparedFractal,
    chunk: &Chunk<'_, D>,
    value: &mut [f32],
    grad: &mut [&mut [f32]; D],
) {
    const { assert!(C.is_multiple_of(B)) };
    let m = value.len().min(C);
    let padded = m.next_multiple_of(B);
    // The chunk's buffers: this thread's, kept from its last chunk, so only
    // what is read before it is written gets a value here (a nested sum, if
    // a basis ever made one, finds none and makes its own).
    let mut buffers = CHUNK_BUFFERS.with(Cell::take);
    // Grown, never shrunk: a render that mixes 3D and 4D sums would
    // otherwise zero the difference at every switch.
    let needed = (5 * D + 4) * C;
    if buffers.len() < needed {
        buffers.resize(needed, 0.0);
    }
    let (axes, singles) = buffers[..needed].split_at_mut(5 * D * C);
    let [mut p_store, mut acc_g_store, mut weight_g_store, mut q_store, mut ng_store] =
        split_runs::<5>(axes, D * C).map(|run| split_runs::<D>(run, C));
    let [inverse_footprints, acc_store, weight_store, n_store] = split_runs::<4>(singles, C);
    // Padding lanes sit at the origin with an infinite footprint (inverse
    // 0): they keep no octave, so they never hold the octave loop open.
    for (store, c) in p_store.iter_mut().zip(chunk.p) {
        store[..m].copy_from_slice(&c[..m]);
        store[m..padded].fill(0.0);
    }
    for (l, slot) in inverse_footprints[..m].iter_mut().enumerate() {
        *slot = inverse_footprint(chunk.footprint(l));
    }
    inverse_footprints[m..padded].fill(0.0);
    let fp = inverse_footprints[..padded].as_chunks::<B>().0;
    // The finest detail any point of the chunk keeps.
    let largest_inverse = inverse_footprints[..m].iter().copied().fold(0.0, f32::max);
    let p = p_store.each_ref().map(|c| c[..padded].as_chunks::<B>().0);
    // The sums start at 0 and, ridged, the weight the previous octave
    // passes to the next at 1 (the gradients' only when they are summed).
    acc_store[..padded].fill(0.0);
    weight_store[..padded].fill(1.0);
    if G {
        for store in acc_g_store.iter_mut().chain(&mut weight_g_store) {
            store[..padded].fill(0.0);
        }
    }
    let acc = acc_store[..padded].as_chunks_mut::<B>().0;
    let mut acc_g = acc_g_store.each_mut().map(|c| c[..padded].as_chunks_mut::<B>().0);
    let weight = weight_store[..padded].as_chunks_mut::<B>().0;
    let mut weight_g = weight_g_store.each_mut().map(|c| c[..padded].as_chunks_mut::<B>().0);
    // Per octave, three simple loops rather than one fused one: LLVM
    // vectorizes each fully (the fused loop defeated its cost model). The
    // octave's points, noise and gradients are written before they are read.
    for &o in &f.octaves {
        // `o` is a local copy: stores to the buffers cannot alias it, so its
        // fields stay in registers across the lane loops.
        if fade_per_inverse(o.wavelength, largest_inverse) <= 0.0 {
            break; // this and every finer octave is below the pixel size
        }
        let ko = k.reseed(o.seed);
        {
            let mut q = q_store.each_mut().map(|c| c[..padded].as_chunks_mut::<B>().0);
            for b in 0..padded / B {
                let pb: [&[f32]; D] = p.map(|c| &c[b][..]);
                let qb: [&mut [f32; B]; D] = q.each_mut().map(|c| &mut c[b]);
                for j in 0..B {
                    let t = o.transform(lane(&pb, j));
                    for a in 0..D {
                        qb[a][j] = t[a];
                    }
                }
            }
        }
        {
            let q = q_store.each_ref().map(|c| &c[..padded]);
            let ng = ng_store.each_mut().map(|c| &mut c[..padded]);
            ko.eval_lanes::<D, G>(q, &mut n_store[..padded], ng, |g| o.back(g));
        }
        let nv = n_store[..padded].as_chunks::<B>().0;
        let ng = ng_store.each_ref().map(|c| c[..padded].as_chunks::<B>().0);
        for b in 0..padded / B {
            let (acc, weight, fp, nv) = (&mut acc[b], &mut weight[b], &fp[b], &nv[b]);
            let mut acc_g: [&mut [f32; B]; D] = acc_g.each_mut().map(|c| &mut c[b]);
            let mut weight_g: [&mut [f32; B]; D] = weight_g.each_mut().map(|c| &mut c[b]);
            let ng: [&[f32; B]; D] = ng.map(|c| &c[b]);
            // One loop per kind, so the lane loop has no match.
            match f.kind {
                FractalKind::Fbm => sum_lanes::<B, D, G>(&o, fp, nv, &ng, acc, &mut acc_g, fbm_step::<D, G>),
                FractalKind::Turbulence => {
                    sum_lanes::<B, D, G>(&o, fp, nv, &ng, acc, &mut acc_g, turbulence_step::<D, G>);
                }
                FractalKind::Ridged { offset, gain } => {
                    for l in 0..B {
                        let w = o.weight * fade_per_inverse(o.wavelength, fp[l]);
                        let (mut g, mut wg) = ([0.0; D], [0.0; D]);
                        if G {
                            (g, wg) = (lane_of(&acc_g, l), lane_of(&weight_g, l));
                        }
                        let ridge = Ridge { offset, gain };
                        ridge.step::<D, G>(w, nv[l], lane_of(&ng, l), &mut acc[l], &mut g, &mut weight[l], &mut wg);
                        if G {
                            set_lane(&mut acc_g, l, g);
                            set_lane(&mut weight_g, l, wg);
                        }
                    }
                }
            }
        }
    }
    value[..m].copy_from_slice(&acc_store[..m]);
    if G {
        for a in 0..D {
            grad[a][..m].copy_from_slice(&acc_g_store[a][..m]);
        }
    }
    CHUNK_BUFFERS.with(|kept| kept.set(buffers));
}

thread_local! {
    /// Each thread's buffers for [`sum_chunk`], kept between chunks.
    /// Zeroing fresh arrays for a whole chunk (38 KB in 3D) at every batch
    /// took 4% of a granite render in the profile, though a tile of a
    /// coarse pass holds only a few points.
    static CHUNK_BUFFERS: Cell<Vec<f32>> = const { Cell::new(Vec::new()) };
}

/// `buffer` cut into `N` consecutive runs of `len` (empty past its end).
#[inline(always)]
fn split_runs<const N: usize>(buffer: &mut [f32], len: usize) -> [&mut [f32]; N] {
    let mut runs = buffer.chunks_exact_mut(len);
    std::array::from_fn(|_| runs.next().unwrap_or_default())
}

/// Sums octave `o` into a block's lanes through `step` (fBm's or
/// turbulence's), with the fade of each lane's footprint `fp`; the
/// accumulated gradient is read and written only when `G`.
#[inline(always)]
fn sum_lanes<const B: usize, const D: usize, const G: bool>(
    o: &Octave,
    fp: &[f32; B],
    nv: &[f32; B],
    ng: &[&[f32; B]; D],
    acc: &mut [f32; B],
    acc_g: &mut [&mut [f32; B]; D],
    step: impl Fn(f32, f32, [f32; D], &mut f32, &mut [f32; D]),
) {
    for l in 0..B {
        let w = o.weight * fade_per_inverse(o.wavelength, fp[l]);
        let mut g = [0.0; D];
        if G {
            g = lane_of(acc_g, l);
        }
        step(w, nv[l], lane_of(ng, l), &mut acc[l], &mut g);
        if G {
            set_lane(acc_g, l, g);
        }
    }
}

/// Lane `l` of per-axis blocks.
#[inline(always)]
fn lane_of<T: std::borrow::Borrow<[f32; B]>, const D: usize, const B: usize>(blocks: &[T; D], l: usize) -> [f32; D] {
    let mut out = [0.0; D];
    for a in 0..D {
        out[a] = blocks[a].borrow()[l];
    }
    out
}

/// Sets lane `l` of per-axis blocks.
#[inline(always)]
fn set_lane<const D: usize, const B: usize>(blocks: &mut [&mut [f32; B]; D], l: usize, values: [f32; D]) {
    for a in 0..D {
        blocks[a][l] = values[a];
    }
}

/// One octave of fBm at one point: the noise `n` (gradient `ng`) weighted
/// by `w` into the sums.
#[inline(always)]
fn fbm_step<const D: usize, const G: bool>(w: f32, n: f32, ng: [f32; D], acc: &mut f32, acc_g: &mut [f32; D]) {
    *acc += w * n;
    if G {
        // The gradient's sums (here and in `Octave::back`) are fused
        // multiply-adds on every path, so every level keeps the same bits.
        // Measured with the fastnoise2-workload example: 8-octave fBm with
        // gradients 27.9 → 25.7 ns per point with AVX-512, unchanged with
        // AVX2, but 126 → 251 ns on the scalar level, which calls `fmaf`.
        // The value's sum stays unfused: values are the same bits with or
        // without gradients.
        for a in 0..D {
            acc_g[a] = w.mul_add(ng[a], acc_g[a]);
        }
    }
}

/// One octave of turbulence (Σ |N|) at one point.
#[inline(always)]
fn turbulence_step<const D: usize, const G: bool>(w: f32, n: f32, ng: [f32; D], acc: &mut f32, acc_g: &mut [f32; D]) {
    *acc += w * n.abs();
    if G {
        let ws = w * n.signum();
        for a in 0..D {
            acc_g[a] += ws * ng[a];
        }
    }
}

/// The ridged multifractal's parameters.
#[derive(Clone, Copy)]
struct Ridge {
    offset: f32,
    gain: f32,
}

impl Ridge {
    /// One octave at one point: (offset − |N|)² times the weight the
    /// previous octave passed on, which this octave then updates.
    #[allow(clippy::too_many_arguments)] // the point's whole state, by reference
    #[inline(always)]
    fn step<const D: usize, const G: bool>(
        self,
        w: f32,
        n: f32,
        ng: [f32; D],
        acc: &mut f32,
        acc_g: &mut [f32; D],
        weight: &mut f32,
        weight_g: &mut [f32; D],
    ) {
        let ridge = self.offset - n.abs();
        let raw = ridge * ridge;
        let signal = raw * *weight;
        *acc += w * signal;
        let next = signal * self.gain;
        if G {
            let passes = next > 0.0 && next < 1.0;
            let k_raw = -2.0 * ridge * n.signum();
            for a in 0..D {
                let signal_g = k_raw * ng[a] * *weight + raw * weight_g[a];
                acc_g[a] += w * signal_g;
                weight_g[a] = if passes { self.gain * signal_g } else { 0.0 };
            }
        }
        *weight = next.clamp(0.0, 1.0);
    }
}

/// Points per chunk in batch calls. Measured: 64 costs 11 ns per octave and
/// point, 512 costs 4 (the vectorized loops' set-up is paid per chunk and
/// octave), while the chunk's buffers (32 KiB) still fit in L1.
const CHUNK: usize = 512;

#[inline(always)]
fn batch<K: Kernel, const D: usize, const G: bool>(
    k: &K,
    f: &PreparedFractal,
    p: [&[f32]; D],
    footprint: Footprint<'_>,
    value: &mut [f32],
    grad: &mut [&mut [f32]; D],
) {
    let n = value.len();
    let mut start = 0;
    while start < n {
        let end = (start + CHUNK).min(n);
        let chunk = Chunk {
            p: p.map(|c| &c[start..end]),
            footprint: match footprint {
                Footprint::PerPoint(fp) => Footprint::PerPoint(&fp[start..end]),
                other => other,
            },
        };
        if G {
            let mut parts = grad.each_mut().map(|g| &mut g[start..end]);
            sum_chunk::<K, D, G, CHUNK, LANES>(k, f, &chunk, &mut value[start..end], &mut parts);
        } else {
            let mut none: [&mut [f32]; D] = std::array::from_fn(|_| &mut [][..]);
            sum_chunk::<K, D, G, CHUNK, LANES>(k, f, &chunk, &mut value[start..end], &mut none);
        }
        start = end;
    }
}

multiversion! {
    fn values3_kernel<K: Kernel>(k: &K, f: &PreparedFractal, p: [&[f32]; 3], fp: Footprint<'_>, out: &mut [f32]) {
        batch::<K, 3, false>(k, f, p, fp, out, &mut [&mut [], &mut [], &mut []]);
    }
}

multiversion! {
    fn samples3_kernel<K: Kernel>(k: &K, f: &PreparedFractal, p: [&[f32]; 3], fp: Footprint<'_>, value: &mut [f32], grad: [&mut [f32]; 3]) {
        let mut grad = grad;
        batch::<K, 3, true>(k, f, p, fp, value, &mut grad);
    }
}

multiversion! {
    fn values4_kernel<K: Kernel>(k: &K, f: &PreparedFractal, p: [&[f32]; 4], fp: Footprint<'_>, out: &mut [f32]) {
        batch::<K, 4, false>(k, f, p, fp, out, &mut [&mut [], &mut [], &mut [], &mut []]);
    }
}

multiversion! {
    fn samples4_kernel<K: Kernel>(k: &K, f: &PreparedFractal, p: [&[f32]; 4], fp: Footprint<'_>, value: &mut [f32], grad: [&mut [f32]; 4]) {
        let mut grad = grad;
        batch::<K, 4, true>(k, f, p, fp, value, &mut grad);
    }
}

fn check_batch(inputs: &[usize], footprint: Footprint<'_>, outputs: &[usize]) {
    let n = outputs[0];
    let fp_ok = match footprint {
        Footprint::PerPoint(fp) => fp.len() == n,
        _ => true,
    };
    assert!(
        fp_ok && inputs.iter().chain(outputs).all(|&len| len == n),
        "batch slices must all have the same length (inputs {inputs:?}, outputs {outputs:?})"
    );
}

impl PreparedFractal {
    /// Octaves this fractal sums when nothing clamps them.
    #[must_use]
    pub fn octave_count(&self) -> usize {
        self.octaves.len()
    }

    /// Octaves actually evaluated for a pixel of world size `footprint`.
    #[must_use]
    pub fn octaves_at(&self, footprint: f32) -> usize {
        self.octaves.iter().take_while(|o| footprint_fade(o.wavelength, footprint) > 0.0).count()
    }

    /// The octave count, as prepared (fractional counts kept).
    #[must_use]
    pub fn octaves(&self) -> f32 {
        self.octaves.iter().map(|o| o.fraction).sum()
    }

    /// The basis summed.
    #[must_use]
    pub fn basis(&self) -> &Basis {
        &self.basis
    }

    /// The kind of sum.
    #[must_use]
    pub fn kind(&self) -> FractalKind {
        self.kind
    }

    /// How much of the fractal a pixel of world size `footprint` resolves.
    ///
    /// ```
    /// use texcore::Fractal;
    /// let f = Fractal { scale: 1.0, octaves: 8.0, ..Fractal::default() }.prepare();
    /// assert!(f.resolution(0.0).complete);
    /// let far = f.resolution(0.1); // 1, 0.49, 0.24 and 0.11 resolved, a fade at 0.11
    /// assert!(far.octaves > 3.0 && far.octaves < 4.0 && far.weight < 1.0);
    /// ```
    #[must_use]
    pub fn resolution(&self, footprint: f32) -> Resolution {
        let inverse = inverse_footprint(footprint);
        let (mut octaves, mut squares, mut complete) = (0.0f32, 0.0f32, true);
        for o in &self.octaves {
            let fade = fade_per_inverse(o.wavelength, inverse);
            if fade <= 0.0 {
                complete = false;
                break;
            }
            complete &= fade >= 1.0;
            octaves += o.fraction * fade;
            squares += (o.weight * fade) * (o.weight * fade);
        }
        if complete {
            return Resolution { octaves: self.octaves(), weight: 1.0, complete };
        }
        Resolution { octaves, weight: squares.sqrt(), complete }
    }

    /// Whether a pixel of world size `footprint` (or any smaller) resolves
    /// every octave: then [`PreparedFractal::resolution`] is complete.
    #[must_use]
    pub fn resolves_all(&self, footprint: f32) -> bool {
        self.octaves.last().is_none_or(|o| fade_per_inverse(o.wavelength, inverse_footprint(footprint)) >= 1.0)
    }

    fn point3<const G: bool>(&self, p: Vec3, footprint: f32) -> Dual<3> {
        with_kernel!(&self.basis, 0, |k| one_point::<_, 3, G>(&k, self, p.to_array(), footprint))
    }

    fn point4<const G: bool>(&self, p: Vec4, footprint: f32) -> Dual<4> {
        with_kernel!(&self.basis, 0, |k| one_point::<_, 4, G>(&k, self, p.to_array(), footprint))
    }

    /// Value and gradient at a 3D point; `footprint` is the world size of
    /// one pixel there (0 sums every octave).
    #[must_use]
    pub fn sample3(&self, p: Vec3, footprint: f32) -> Sample3 {
        let d = self.point3::<true>(p, footprint);
        Sample3 { value: d.value, grad: Vec3::from_array(d.grad) }
    }

    /// Value alone at a 3D point.
    #[must_use]
    pub fn value3(&self, p: Vec3, footprint: f32) -> f32 {
        self.point3::<false>(p, footprint).value
    }

    /// Value and gradient at a 4D point (x, y, z, time).
    #[must_use]
    pub fn sample4(&self, p: Vec4, footprint: f32) -> Sample4 {
        let d = self.point4::<true>(p, footprint);
        Sample4 { value: d.value, grad: Vec4::from_array(d.grad) }
    }

    /// Value alone at a 4D point (x, y, z, time).
    #[must_use]
    pub fn value4(&self, p: Vec4, footprint: f32) -> f32 {
        self.point4::<false>(p, footprint).value
    }

    /// Values at many 3D points (structure of arrays), vectorized; equal to
    /// [`PreparedFractal::value3`] per point.
    ///
    /// # Panics
    /// When the slices differ in length.
    pub fn values3_batch(&self, p: [&[f32]; 3], footprint: Footprint<'_>, out: &mut [f32]) {
        check_batch(&p.map(<[f32]>::len), footprint, &[out.len()]);
        #[cfg(target_arch = "x86_64")]
        if self.basis == Basis::Gradient && self.kind == FractalKind::Fbm && crate::simd::avx512_active() {
            self.gradient_fbm3_avx512::<false>(p, footprint, out, [&mut [], &mut [], &mut []]);
            return;
        }
        with_kernel!(&self.basis, 0, |k| values3_kernel(&k, self, p, footprint, out));
    }

    /// Values and gradients at many 3D points (structure of arrays).
    ///
    /// # Panics
    /// When the slices differ in length.
    pub fn samples3_batch(&self, p: [&[f32]; 3], footprint: Footprint<'_>, value: &mut [f32], grad: [&mut [f32]; 3]) {
        let lens = grad.each_ref().map(|g| g.len());
        check_batch(&p.map(<[f32]>::len), footprint, &[value.len(), lens[0], lens[1], lens[2]]);
        #[cfg(target_arch = "x86_64")]
        if self.basis == Basis::Gradient && self.kind == FractalKind::Fbm && crate::simd::avx512_active() {
            self.gradient_fbm3_avx512::<true>(p, footprint, value, grad);
            return;
        }
        with_kernel!(&self.basis, 0, |k| samples3_kernel(&k, self, p, footprint, value, grad));
    }

    /// Values at many 4D points (structure of arrays).
    ///
    /// # Panics
    /// When the slices differ in length.
    pub fn values4_batch(&self, p: [&[f32]; 4], footprint: Footprint<'_>, out: &mut [f32]) {
        check_batch(&p.map(<[f32]>::len), footprint, &[out.len()]);
        with_kernel!(&self.basis, 0, |k| values4_kernel(&k, self, p, footprint, out));
    }

    /// Values and gradients at many 4D points (structure of arrays).
    ///
    /// # Panics
    /// When the slices differ in length.
    pub fn samples4_batch(&self, p: [&[f32]; 4], footprint: Footprint<'_>, value: &mut [f32], grad: [&mut [f32]; 4]) {
        let lens = grad.each_ref().map(|g| g.len());
        check_batch(&p.map(<[f32]>::len), footprint, &[value.len(), lens[0], lens[1], lens[2], lens[3]]);
        with_kernel!(&self.basis, 0, |k| samples4_kernel(&k, self, p, footprint, value, grad));
    }
}

#[cfg(target_arch = "x86_64")]
impl PreparedFractal {
    /// [`PreparedFractal::values3_batch`] (or, with `G`,
    /// [`PreparedFractal::samples3_batch`]) of gradient-noise fBm, the
    /// commonest fractal, with the whole octave sum in AVX-512 registers.
    /// Chunks and octave counts as in [`sum_chunk`] (a short chunk is padded
    /// to a whole vector), so the results are its bits.
    fn gradient_fbm3_avx512<const G: bool>(
        &self,
        p: [&[f32]; 3],
        footprint: Footprint<'_>,
        value: &mut [f32],
        mut grad: [&mut [f32]; 3],
    ) {
        use crate::noise::gradient_avx512::{FbmOctave, WIDTH, fbm3};
        let mut octaves = [FbmOctave::default(); MAX_OCTAVES];
        for (slot, o) in octaves.iter_mut().zip(&self.octaves) {
            let offset = [o.offset[0], o.offset[1], o.offset[2]];
            *slot = FbmOctave {
                m: o.m,
                offset,
                seed: o.seed,
                weight: o.weight,
                wavelength: o.wavelength,
                unclamped_reach: FbmOctave::unclamped_reach(o.m, offset),
            };
        }
        let n = value.len();
        let mut start = 0;
        while start < n {
            let end = (start + CHUNK).min(n);
            let m = end - start;
            let mut inverse = [0.0f32; CHUNK];
            match footprint {
                Footprint::None => inverse[..m].fill(inverse_footprint(0.0)),
                Footprint::Uniform(f) => inverse[..m].fill(inverse_footprint(f)),
                Footprint::PerPoint(fp) => {
                    for (slot, &f) in inverse[..m].iter_mut().zip(&fp[start..end]) {
                        *slot = inverse_footprint(f);
                    }
                }
            }
            let largest = inverse[..m].iter().copied().fold(0.0, f32::max);
            let count = self.octaves.iter().take_while(|o| fade_per_inverse(o.wavelength, largest) > 0.0).count();
            let octaves = &octaves[..count];
            // Whole vectors in place; the last few lanes, if any, padded to
            // one (at the origin, inverse footprint 0: they keep nothing).
            let full = m - m % WIDTH;
            let in_place = start..start + full;
            let no_grad = || -> [&mut [f32]; 3] { [&mut [], &mut [], &mut []] };
            // SAFETY: the level is only Avx512 when the processor has AVX-512F.
            unsafe {
                let grad_in_place = if G { grad.each_mut().map(|g| &mut g[in_place.clone()]) } else { no_grad() };
                let points = p.map(|c| &c[in_place.clone()]);
                fbm3::<G>(octaves, points, &inverse[..full], &mut value[in_place.clone()], grad_in_place);
            }
            if full == m {
                start = end;
                continue;
            }
            let mut padded = [[0.0f32; WIDTH]; 3];
            for (pad, c) in padded.iter_mut().zip(p) {
                pad[..m - full].copy_from_slice(&c[start + full..end]);
            }
            let mut padded_inverse = [0.0f32; WIDTH];
            padded_inverse[..m - full].copy_from_slice(&inverse[full..m]);
            let (mut padded_value, mut padded_grad) = ([0.0f32; WIDTH], [[0.0f32; WIDTH]; 3]);
            // SAFETY: as above.
            unsafe {
                let points = padded.each_ref().map(|c| &c[..]);
                let grad_padded = if G { padded_grad.each_mut().map(|g| &mut g[..]) } else { no_grad() };
                fbm3::<G>(octaves, points, &padded_inverse, &mut padded_value, grad_padded);
            }
            let tail = start + full..end;
            value[tail.clone()].copy_from_slice(&padded_value[..m - full]);
            if G {
                for (g, pad) in grad.iter_mut().zip(&padded_grad) {
                    g[tail.clone()].copy_from_slice(&pad[..m - full]);
                }
            }
            start = end;
        }
    }
}

/// One point through the same kernels and octave steps as the batches, so
/// results agree bit for bit, without the batch loops' buffers.
#[inline(always)]
fn one_point<K: Kernel, const D: usize, const G: bool>(
    k: &K,
    f: &PreparedFractal,
    p: [f32; D],
    footprint: f32,
) -> Dual<D> {
    let inverse = inverse_footprint(footprint);
    let (mut acc, mut acc_g) = (0.0, [0.0; D]);
    let (mut weight, mut weight_g) = (1.0, [0.0; D]);
    for &o in &f.octaves {
        if fade_per_inverse(o.wavelength, inverse) <= 0.0 {
            break;
        }
        let q = o.transform(p).map(|c| [c]);
        let (mut n, mut ng) = ([0.0f32], [[0.0f32]; D]);
        k.reseed(o.seed).eval_lanes::<D, G>(
            q.each_ref().map(|c| &c[..]),
            &mut n,
            ng.each_mut().map(|c| &mut c[..]),
            |g| o.back(g),
        );
        let (n, ng) = (n[0], ng.map(|c| c[0]));
        let w = o.weight * fade_per_inverse(o.wavelength, inverse);
        match f.kind {
            FractalKind::Fbm => fbm_step::<D, G>(w, n, ng, &mut acc, &mut acc_g),
            FractalKind::Turbulence => turbulence_step::<D, G>(w, n, ng, &mut acc, &mut acc_g),
            FractalKind::Ridged { offset, gain } => {
                Ridge { offset, gain }.step::<D, G>(w, n, ng, &mut acc, &mut acc_g, &mut weight, &mut weight_g);
            }
        }
    }
    Dual::new(acc, acc_g)
}

#[cfg(test)]
mod tests;
