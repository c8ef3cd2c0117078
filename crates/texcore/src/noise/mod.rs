//! Noise bases: gradient, value, simplex, cellular and lattice-table (wave)
//! noise, in 3D and 4D, each returning its analytic gradient with its value.
//!
//! | basis | value range | character |
//! |---|---|---|
//! | [`Basis::Gradient`] | [-1, 1], zero on lattice points | Perlin's improved noise |
//! | [`Basis::Value`] | [-1, 1] | softer, blockier blobs |
//! | [`Basis::Simplex`] | [-1, 1] | isotropic, no lattice alignment |
//! | [`Basis::Cellular`] | F1 in [0, ≈1.2], F2 in [0, ≈1.5] | Worley cells |
//! | [`Basis::Wave`] | within the table's range | ripples of a tabulated function |
//!
//! Lattice spacing is 1: features are about one unit across. Fractal sums
//! ([`crate::fractal::Fractal`]) scale, rotate and add octaves of any basis.

mod cellular;
mod gradient;
#[cfg(target_arch = "x86_64")]
pub(crate) mod gradient_avx512;
pub(crate) mod lattice;
mod simplex;
#[cfg(target_arch = "x86_64")]
mod simplex_avx512;
mod value;
mod wave;

pub(crate) use cellular::site as cell_site;
pub use cellular::{
    CellSample3, CellSample4, CellularConfig, CellularOutput, Metric, cellular3, cellular3_batch, cellular4,
};
pub use wave::{WaveTable, WaveTableError};

use glam::{Vec3, Vec4};
use lattice::Dual;

use crate::hash::spread_seed;
use crate::simd::multiversion;

/// A scalar field's value and gradient at a 3D point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample3 {
    /// The field's value.
    pub value: f32,
    /// Its gradient (∂/∂x, ∂/∂y, ∂/∂z).
    pub grad: Vec3,
}

/// A scalar field's value and gradient at a 4D point (x, y, z, time).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample4 {
    /// The field's value.
    pub value: f32,
    /// Its gradient (∂/∂x, ∂/∂y, ∂/∂z, ∂/∂w).
    pub grad: Vec4,
}

/// The basis function a [`Noise`] or [`crate::fractal::Fractal`] sums.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Basis {
    /// Improved Perlin gradient noise (the default).
    #[default]
    Gradient,
    /// Value noise.
    Value,
    /// Simplex noise.
    Simplex,
    /// Cellular (Worley) noise.
    Cellular(CellularConfig),
    /// Lattice-table noise of a tabulated function (sine by default).
    Wave(WaveTable),
}

impl Basis {
    /// A short name for the basis kind (for UIs and cache keys).
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Basis::Gradient => "gradient",
            Basis::Value => "value",
            Basis::Simplex => "simplex",
            Basis::Cellular(_) => "cellular",
            Basis::Wave(_) => "wave",
        }
    }
}

/// One octave of a basis function at a given seed.
///
/// ```
/// use texcore::{Basis, Noise};
/// use glam::Vec3;
/// let noise = Noise::new(Basis::Gradient, 42);
/// let s = noise.sample3(Vec3::new(0.5, 1.25, -3.0));
/// assert!(s.value.abs() <= 1.0);
/// assert_eq!(noise.value3(Vec3::new(0.5, 1.25, -3.0)), s.value);
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Noise {
    /// The basis function.
    pub basis: Basis,
    /// Different seeds give unrelated noises.
    pub seed: u32,
}

/// A basis bound to a hashed seed, evaluated per point; the batch loops and
/// fractal sums are generic over it so each basis gets its own vectorized loop.
pub(crate) trait Kernel: Sync {
    /// This kernel at another (hashed) seed.
    fn reseed(&self, seed: i32) -> Self;
    fn eval3<const G: bool>(&self, p: [f32; 3]) -> Dual<3>;
    fn eval4<const G: bool>(&self, p: [f32; 4]) -> Dual<4>;

    /// [`Kernel::eval3`] or [`Kernel::eval4`], for D = 3 or 4, so one
    /// fractal loop serves both (the branch is resolved at compile time).
    #[inline(always)]
    fn eval_d<const D: usize, const G: bool>(&self, p: [f32; D]) -> Dual<D> {
        if D == 3 {
            let d = self.eval3::<G>([p[0], p[1], p[2]]);
            Dual::new(d.value, std::array::from_fn(|a| d.grad[a.min(2)]))
        } else {
            let d = self.eval4::<G>([p[0], p[1], p[2], p[D - 1]]);
            Dual::new(d.value, std::array::from_fn(|a| d.grad[a.min(3)]))
        }
    }

    /// [`Kernel::eval_d`] at every lane `l` of `q` into `value[l]` and, when
    /// `G`, `back(gradient)` into `grad[..][l]`: whole blocks of [`LANES`]
    /// points first, then any lanes left one at a time (the block loop
    /// vectorizes when the kernel is branch-free). Kernels whose per-point
    /// work is itself a loop (cellular) override it to loop over lanes
    /// innermost.
    #[inline(always)]
    fn eval_lanes<const D: usize, const G: bool>(
        &self,
        q: [&[f32]; D],
        value: &mut [f32],
        grad: [&mut [f32]; D],
        back: impl Fn([f32; D]) -> [f32; D],
    ) {
        eval_lanes_portable::<Self, D, G>(self, q, value, grad, back);
    }
}

/// Points per block in the lane loops: one AVX-512 register of f32. A loop
/// over fixed-size blocks vectorizes completely; a loop over a slice's whole
/// length kept a scalar epilogue of up to 16 lanes, a quarter of its time.
pub(crate) const LANES: usize = 16;

/// The portable [`Kernel::eval_lanes`]: whole blocks of [`LANES`] points
/// first, then any lanes left one at a time.
#[inline(always)]
fn eval_lanes_portable<K: Kernel + ?Sized, const D: usize, const G: bool>(
    k: &K,
    q: [&[f32]; D],
    value: &mut [f32],
    grad: [&mut [f32]; D],
    back: impl Fn([f32; D]) -> [f32; D],
) {
    let m = value.len();
    let full = m - m % LANES;
    let (q_blocks, q_rest) = (q.map(|c| &c[..full]), q.map(|c| &c[full..m]));
    let (value_blocks, value_rest) = value.split_at_mut(full);
    // Without gradients the grad slices are empty and stay so.
    let (grad_blocks, grad_rest) =
        if G { split_each(grad, full) } else { (grad, std::array::from_fn(|_| &mut [][..])) };
    eval_blocks::<K, D, G, LANES>(k, q_blocks, value_blocks, grad_blocks, &back);
    eval_blocks::<K, D, G, 1>(k, q_rest, value_rest, grad_rest, &back);
}

/// Each slice split at `at`: the first parts and the second parts.
#[inline(always)]
fn split_each<const D: usize>(slices: [&mut [f32]; D], at: usize) -> ([&mut [f32]; D], [&mut [f32]; D]) {
    let mut first: [&mut [f32]; D] = std::array::from_fn(|_| &mut [][..]);
    let mut second: [&mut [f32]; D] = std::array::from_fn(|_| &mut [][..]);
    for (a, slice) in slices.into_iter().enumerate() {
        (first[a], second[a]) = slice.split_at_mut(at);
    }
    (first, second)
}

/// The lane loop of [`Kernel::eval_lanes`] over blocks of `B` points; every
/// slice's length is a multiple of `B` (the rest is ignored).
#[inline(always)]
fn eval_blocks<K: Kernel + ?Sized, const D: usize, const G: bool, const B: usize>(
    k: &K,
    q: [&[f32]; D],
    value: &mut [f32],
    grad: [&mut [f32]; D],
    back: &impl Fn([f32; D]) -> [f32; D],
) {
    let q = q.map(|c| c.as_chunks::<B>().0);
    let mut grad = grad.map(|g| g.as_chunks_mut::<B>().0);
    for (b, out) in value.as_chunks_mut::<B>().0.iter_mut().enumerate() {
        let qb: [&[f32]; D] = q.map(|c| &c[b][..]);
        let mut gb: [&mut [f32]; D] = std::array::from_fn(|_| &mut [][..]);
        if G {
            gb = grad.each_mut().map(|g| &mut g[b][..]);
        }
        for j in 0..B {
            let d = k.eval_d::<D, G>(lane(&qb, j));
            out[j] = d.value;
            if G {
                let g = back(d.grad);
                for (a, component) in g.into_iter().enumerate() {
                    gb[a][j] = component;
                }
            }
        }
    }
}

/// Point `l` of a chunk, gathered without a loop (a loop here would stop
/// the lane loop from vectorizing).
#[inline(always)]
pub(crate) fn lane<const D: usize>(p: &[&[f32]; D], l: usize) -> [f32; D] {
    let mut q = [0.0; D];
    q[0] = p[0][l];
    q[1] = p[1][l];
    q[2] = p[2][l];
    if D == 4 {
        q[D - 1] = p[D - 1][l];
    }
    q
}

/// A hand-written AVX-512 batch of a 3D basis: values, and with gradients
/// the lattice gradients too, for every whole vector of lanes; returns how
/// many lanes it did. Without gradients the gradient slices are empty.
#[cfg(target_arch = "x86_64")]
type Avx512Lanes3 = unsafe fn(i32, [&[f32]; 3], &mut [f32], [&mut [f32]; 3]) -> usize;

/// [`Kernel::eval_lanes`] for a kernel with AVX-512 batches (`fast`:
/// values, samples): 3D points run them where the processor has AVX-512 (same
/// bits as the portable loop, which does the lanes left over and every
/// other case).
#[inline(always)]
fn eval_lanes_with_avx512<K: Kernel, const D: usize, const G: bool>(
    k: &K,
    #[cfg(target_arch = "x86_64")] fast: Option<[Avx512Lanes3; 2]>,
    #[cfg(target_arch = "x86_64")] seed: i32,
    q: [&[f32]; D],
    value: &mut [f32],
    grad: [&mut [f32]; D],
    back: impl Fn([f32; D]) -> [f32; D],
) {
    #[cfg(target_arch = "x86_64")]
    if let Some([values, samples]) = fast
        && D == 3
        && value.len() >= gradient_avx512::WIDTH
        && crate::simd::avx512_active()
    {
        let mut grad = grad;
        let p = [q[0], q[1], q[2]];
        let done = if G {
            let (gx, others) = grad.split_first_mut().expect("three axes");
            let (gy, others) = others.split_first_mut().expect("three axes");
            // SAFETY: AVX-512 is active only where the processor has it.
            unsafe { samples(seed, p, value, [gx, gy, &mut others[0]]) }
        } else {
            // SAFETY: as above.
            unsafe { values(seed, p, value, [&mut [], &mut [], &mut []]) }
        };
        if G {
            // The kernels leave lattice gradients; bring them back.
            bring_back(&mut grad, done, &back);
        }
        let rest = value.len().min(q[0].len());
        // Without gradients the slices are empty and stay so.
        let grad = if G { grad.map(|g| &mut g[done..rest]) } else { grad };
        eval_lanes_portable::<K, D, G>(k, q.map(|c| &c[done..rest]), &mut value[done..rest], grad, back);
        return;
    }
    eval_lanes_portable::<K, D, G>(k, q, value, grad, back);
}

/// Applies `back` to the first `n` gradients of `grad` in place. Each slice
/// is cut to exactly `n` first, so the loop has no bounds checks and
/// vectorizes (and an identity `back` compiles to nothing).
#[inline(always)]
fn bring_back<const D: usize>(grad: &mut [&mut [f32]; D], n: usize, back: &impl Fn([f32; D]) -> [f32; D]) {
    let mut grad = grad.each_mut().map(|g| &mut g[..n]);
    for l in 0..n {
        let g = back(std::array::from_fn(|a| grad[a][l]));
        for (axis, value) in grad.iter_mut().zip(g) {
            axis[l] = value;
        }
    }
}

/// A lattice kernel `$name` of `$module`'s per-point functions; `$fast`
/// is `Some([values, samples])` ([`Avx512Lanes3`]) for one whose 3D
/// batches run AVX-512 lanes where the processor has them.
macro_rules! lattice_kernel {
    ($name:ident, $module:ident, $f3:ident, $f4:ident, $fast:expr) => {
        #[derive(Clone, Copy)]
        pub(crate) struct $name(pub i32);
        impl Kernel for $name {
            #[inline(always)]
            fn reseed(&self, seed: i32) -> Self {
                Self(seed)
            }
            #[inline(always)]
            fn eval3<const G: bool>(&self, p: [f32; 3]) -> Dual<3> {
                $module::$f3::<G>(self.0, p[0], p[1], p[2])
            }
            #[inline(always)]
            fn eval4<const G: bool>(&self, p: [f32; 4]) -> Dual<4> {
                $module::$f4::<G>(self.0, p[0], p[1], p[2], p[3])
            }
            #[inline(always)]
            fn eval_lanes<const D: usize, const G: bool>(
                &self,
                q: [&[f32]; D],
                value: &mut [f32],
                grad: [&mut [f32]; D],
                back: impl Fn([f32; D]) -> [f32; D],
            ) {
                eval_lanes_with_avx512::<Self, D, G>(
                    self,
                    #[cfg(target_arch = "x86_64")]
                    $fast,
                    #[cfg(target_arch = "x86_64")]
                    self.0,
                    q,
                    value,
                    grad,
                    back,
                );
            }
        }
    };
}

/// [`gradient_avx512::values3`] as an [`Avx512Lanes3`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn gradient_values3(seed: i32, p: [&[f32]; 3], value: &mut [f32], _: [&mut [f32]; 3]) -> usize {
    // SAFETY: the caller's.
    unsafe { gradient_avx512::values3(seed, p, value) }
}

lattice_kernel!(GradientKernel, gradient, gradient3, gradient4, Some([gradient_values3, gradient_avx512::samples3]));
lattice_kernel!(
    SimplexKernel,
    simplex,
    simplex3,
    simplex4,
    Some([simplex_avx512::samples3::<false>, simplex_avx512::samples3::<true>])
);
lattice_kernel!(ValueKernel, value, value3, value4, None);

#[derive(Clone, Copy)]
pub(crate) struct CellularKernel(pub i32, pub CellularConfig);

impl Kernel for CellularKernel {
    #[inline(always)]
    fn reseed(&self, seed: i32) -> Self {
        Self(seed, self.1)
    }
    #[inline(always)]
    fn eval3<const G: bool>(&self, p: [f32; 3]) -> Dual<3> {
        let (v, g) = cellular::cellular_basis3(self.0, p, &self.1);
        Dual::new(v, g)
    }
    #[inline(always)]
    fn eval4<const G: bool>(&self, p: [f32; 4]) -> Dual<4> {
        let (v, g) = cellular::cellular_basis4(self.0, p, &self.1);
        Dual::new(v, g)
    }
    #[inline(always)]
    fn eval_lanes<const D: usize, const G: bool>(
        &self,
        q: [&[f32]; D],
        value: &mut [f32],
        grad: [&mut [f32]; D],
        back: impl Fn([f32; D]) -> [f32; D],
    ) {
        // 3^D neighbour cells.
        if D == 3 {
            cellular::cellular_lanes::<D, 27, G>(self.0, &self.1, q, value, grad, back);
        } else {
            cellular::cellular_lanes::<D, 81, G>(self.0, &self.1, q, value, grad, back);
        }
    }
}

#[derive(Clone, Copy)]
pub(crate) struct WaveKernel<'a>(pub i32, pub &'a WaveTable);

impl Kernel for WaveKernel<'_> {
    #[inline(always)]
    fn reseed(&self, seed: i32) -> Self {
        Self(seed, self.1)
    }
    #[inline(always)]
    fn eval3<const G: bool>(&self, p: [f32; 3]) -> Dual<3> {
        wave::wave3::<G>(self.0, self.1, p[0], p[1], p[2])
    }
    #[inline(always)]
    fn eval4<const G: bool>(&self, p: [f32; 4]) -> Dual<4> {
        wave::wave4::<G>(self.0, self.1, p[0], p[1], p[2], p[3])
    }
}

/// Runs `$body` with `$k` bound to the kernel of `$basis` at hashed seed
/// `$seed`; the match happens once, outside any loop in the body.
macro_rules! with_kernel {
    ($basis:expr, $seed:expr, |$k:ident| $body:expr) => {
        match $basis {
            $crate::noise::Basis::Gradient => {
                let $k = $crate::noise::GradientKernel($seed);
                $body
            }
            $crate::noise::Basis::Value => {
                let $k = $crate::noise::ValueKernel($seed);
                $body
            }
            $crate::noise::Basis::Simplex => {
                let $k = $crate::noise::SimplexKernel($seed);
                $body
            }
            $crate::noise::Basis::Cellular(cfg) => {
                let $k = $crate::noise::CellularKernel($seed, *cfg);
                $body
            }
            $crate::noise::Basis::Wave(table) => {
                let $k = $crate::noise::WaveKernel($seed, table);
                $body
            }
        }
    };
}
pub(crate) use with_kernel;

/// Checks that every slice of a batch call has the output's length.
fn check_lengths(inputs: &[usize], outputs: &[usize]) {
    let n = outputs[0];
    assert!(
        inputs.iter().chain(outputs).all(|&len| len == n),
        "batch slices must all have the same length (inputs {inputs:?}, outputs {outputs:?})"
    );
}

impl Noise {
    /// A noise of `basis` at `seed`.
    #[must_use]
    pub const fn new(basis: Basis, seed: u32) -> Self {
        Self { basis, seed }
    }

    fn hashed_seed(&self) -> i32 {
        spread_seed(self.seed)
    }

    /// Value and analytic gradient at a 3D point.
    #[must_use]
    pub fn sample3(&self, p: Vec3) -> Sample3 {
        let d = with_kernel!(&self.basis, self.hashed_seed(), |k| k.eval3::<true>(p.to_array()));
        Sample3 { value: d.value, grad: Vec3::from_array(d.grad) }
    }

    /// Value alone at a 3D point (cheaper than [`Noise::sample3`]).
    #[must_use]
    pub fn value3(&self, p: Vec3) -> f32 {
        with_kernel!(&self.basis, self.hashed_seed(), |k| k.eval3::<false>(p.to_array()).value)
    }

    /// Value and analytic gradient at a 4D point.
    #[must_use]
    pub fn sample4(&self, p: Vec4) -> Sample4 {
        let d = with_kernel!(&self.basis, self.hashed_seed(), |k| k.eval4::<true>(p.to_array()));
        Sample4 { value: d.value, grad: Vec4::from_array(d.grad) }
    }

    /// Value alone at a 4D point.
    #[must_use]
    pub fn value4(&self, p: Vec4) -> f32 {
        with_kernel!(&self.basis, self.hashed_seed(), |k| k.eval4::<false>(p.to_array()).value)
    }

    /// Values at many 3D points given as separate coordinate slices
    /// (structure of arrays), vectorized for the processor at hand. Results
    /// equal [`Noise::value3`] at each point, bit for bit.
    ///
    /// # Panics
    /// When the slices differ in length.
    pub fn values3_batch(&self, x: &[f32], y: &[f32], z: &[f32], out: &mut [f32]) {
        check_lengths(&[x.len(), y.len(), z.len()], &[out.len()]);
        with_kernel!(&self.basis, self.hashed_seed(), |k| values3_kernel(&k, [x, y, z], out))
    }

    /// Values and gradients at many 3D points (structure of arrays); `grad`
    /// receives ∂/∂x, ∂/∂y and ∂/∂z. Equals [`Noise::sample3`] per point.
    ///
    /// # Panics
    /// When the slices differ in length.
    pub fn samples3_batch(&self, x: &[f32], y: &[f32], z: &[f32], value: &mut [f32], grad: [&mut [f32]; 3]) {
        let lens = grad.each_ref().map(|g| g.len());
        check_lengths(&[x.len(), y.len(), z.len()], &[value.len(), lens[0], lens[1], lens[2]]);
        with_kernel!(&self.basis, self.hashed_seed(), |k| samples3_kernel(&k, [x, y, z], value, grad))
    }

    /// Values at many 4D points (structure of arrays). Equals
    /// [`Noise::value4`] per point.
    ///
    /// # Panics
    /// When the slices differ in length.
    pub fn values4_batch(&self, x: &[f32], y: &[f32], z: &[f32], w: &[f32], out: &mut [f32]) {
        check_lengths(&[x.len(), y.len(), z.len(), w.len()], &[out.len()]);
        with_kernel!(&self.basis, self.hashed_seed(), |k| values4_kernel(&k, [x, y, z, w], out))
    }

    /// Values and gradients at many 4D points (structure of arrays).
    ///
    /// # Panics
    /// When the slices differ in length.
    pub fn samples4_batch(&self, p: [&[f32]; 4], value: &mut [f32], grad: [&mut [f32]; 4]) {
        let lens = grad.each_ref().map(|g| g.len());
        check_lengths(&p.map(<[f32]>::len), &[value.len(), lens[0], lens[1], lens[2], lens[3]]);
        with_kernel!(&self.basis, self.hashed_seed(), |k| samples4_kernel(&k, p, value, grad))
    }
}

// Each batch is the kernel's lane loop (vectorized blocks, and the kernels
// that have one use their own: AVX-512 gradient values, cellular searches).
multiversion! {
    fn values3_kernel<K: Kernel>(k: &K, p: [&[f32]; 3], out: &mut [f32]) {
        k.eval_lanes::<3, false>(p, out, [&mut [], &mut [], &mut []], |g| g);
    }
}

multiversion! {
    fn samples3_kernel<K: Kernel>(k: &K, p: [&[f32]; 3], value: &mut [f32], grad: [&mut [f32]; 3]) {
        k.eval_lanes::<3, true>(p, value, grad, |g| g);
    }
}

multiversion! {
    fn values4_kernel<K: Kernel>(k: &K, p: [&[f32]; 4], out: &mut [f32]) {
        k.eval_lanes::<4, false>(p, out, [&mut [], &mut [], &mut [], &mut []], |g| g);
    }
}

multiversion! {
    fn samples4_kernel<K: Kernel>(k: &K, p: [&[f32]; 4], value: &mut [f32], grad: [&mut [f32]; 4]) {
        k.eval_lanes::<4, true>(p, value, grad, |g| g);
    }
}

/// Runs `job` with batch calls pinned to `level` (tests compare the paths).
#[cfg(test)]
pub(crate) fn batch_at<R>(level: crate::simd::SimdLevel, job: impl FnOnce() -> R) -> R {
    crate::simd::with_forced_level(level, job)
}

/// Points every batch kernel must agree with its per-point kernel on: `n`
/// (at least 410) random points within ±`range`, with lattice points,
/// lattice planes, cell and simplex borders, far, huge and non-finite
/// coordinates written over some of them.
#[cfg(test)]
pub(crate) fn hard_points(seed: u64, n: usize, range: f32) -> [Vec<f32>; 3] {
    let mut rng = crate::hash::SplitMix64::new(seed);
    let mut p: [Vec<f32>; 3] = std::array::from_fn(|_| (0..n).map(|_| rng.range(-range, range)).collect());
    let specials = [0.0, -0.0, 1.0, -3.0, 0.5, 1.0e9, -1.0e12, f32::INFINITY, f32::NEG_INFINITY, f32::NAN];
    for (i, &s) in specials.iter().enumerate() {
        let x = i as f32;
        p[i % 3][i * 7] = s;
        (p[0][100 + i], p[1][100 + i], p[2][100 + i]) = (0.5 * x, 0.5, -x);
        (p[0][200 + i], p[1][200 + i], p[2][200 + i]) = (x, -x, 2.0);
        (p[0][300 + i], p[1][300 + i], p[2][300 + i]) = (x, x, -x);
        (p[0][400 + i], p[1][400 + i], p[2][400 + i]) = (0.25 * x, 0.25 * x, 0.25 * x);
    }
    p
}

#[cfg(test)]
mod tests;
