//! Color table equalization (the chapter's histogram equalization): users
//! set levels as percentages of the surface, and a table measured from the
//! noise itself turns them into noise values, whatever the octaves, ratios
//! or basis.
//!
//! A table is built by evaluating the fractal at 250,000 random points in a
//! large volume, sorting the values and keeping 4097 evenly spaced order
//! statistics: entry k is the value below which k/4096 of the samples lie.
//! Between entries the table interpolates linearly, both ways. The Gaussian
//! model of the chapter's footnote 6 (mean and standard deviation through
//! erf) is offered too, with its measured error.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use crate::fractal::Footprint;
use crate::fractal::Fractal;
use crate::hash::SplitMix64;
use crate::noise::Basis;

/// Samples a table is measured from by default.
pub const DEFAULT_SAMPLES: usize = 250_000;
/// Intervals of a table (it keeps one more entry than this).
pub const TABLE_INTERVALS: usize = 4096;
/// Half the side of the sampling cube, in units of the largest octave:
/// thousands of independent features per axis, while the finest octave's
/// lattice coordinates stay well inside f32 precision.
const VOLUME: f32 = 64.0;

/// A measured distribution of a noise configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Equalizer {
    /// `quantiles[k]` is the value below which k / TABLE_INTERVALS of the
    /// surface lies.
    quantiles: Vec<f32>,
    /// For `BUCKETS` equal slices of the value range, the first quantile at
    /// or above each slice's start: lookups start there instead of
    /// bisecting the whole table (a bisection mispredicts every step).
    /// Twice as many slices as intervals keep the walk from there to about
    /// one step where the quantiles are densest. u32 so that the batch
    /// lookups can gather them.
    buckets: Vec<u32>,
    /// Buckets per unit of value (a multiply instead of a divide per lookup).
    bucket_scale: f32,
    mean: f32,
    std_dev: f32,
}

/// Where a fractal is evaluated: 3D space, or 4D space and time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Space {
    /// Points in space.
    #[default]
    Three,
    /// Points in space and time.
    Four,
}

/// Slices of the value range in the lookup index.
const BUCKETS: usize = 2 * TABLE_INTERVALS;

/// Random points a table is measured at: uniform in a cube of
/// ±[`VOLUME`] largest-octave units (and time, in 4D), from a seed.
pub(crate) struct SamplePoints {
    axes: Vec<Vec<f32>>,
}

impl SamplePoints {
    /// `count` points (at least 2) in `space`.
    pub(crate) fn new(space: Space, count: usize, seed: u64) -> Self {
        let count = count.max(2);
        let mut rng = SplitMix64::new(seed ^ 0x6571_7561_6c69_7a65);
        let dims = match space {
            Space::Three => 3,
            Space::Four => 4,
        };
        let axes = (0..dims).map(|_| (0..count).map(|_| rng.range(-VOLUME, VOLUME)).collect()).collect();
        Self { axes }
    }

    /// The values of `fractal` (prepared at scale 1) at the points.
    pub(crate) fn values(&self, fractal: &crate::fractal::PreparedFractal) -> Vec<f32> {
        let a = &self.axes;
        let mut values = vec![0.0f32; a[0].len()];
        match a.len() {
            3 => fractal.values3_batch([&a[0], &a[1], &a[2]], Footprint::None, &mut values),
            _ => fractal.values4_batch([&a[0], &a[1], &a[2], &a[3]], Footprint::None, &mut values),
        }
        values
    }
}

impl Equalizer {
    /// Measures `fractal`'s distribution from `samples` random points
    /// (at least 2) drawn from `seed`. The fractal's scale does not matter:
    /// the distribution is the same at every scale.
    #[must_use]
    pub fn build(fractal: &Fractal, samples: usize, seed: u64) -> Self {
        Self::build_in(fractal, Space::Three, samples, seed)
    }

    /// [`Equalizer::build`] of the fractal in `space`: 4D noise (space and
    /// time) is distributed differently from 3D.
    #[must_use]
    pub fn build_in(fractal: &Fractal, space: Space, samples: usize, seed: u64) -> Self {
        let unit = Fractal { scale: 1.0, ..fractal.clone() }.prepare();
        let points = SamplePoints::new(space, samples, seed);
        Self::from_values(points.values(&unit))
    }

    /// The distribution of measured `values` (at least 2).
    #[must_use]
    pub fn from_values(mut values: Vec<f32>) -> Self {
        if values.len() < 2 {
            values.resize(2, values.first().copied().unwrap_or(0.0));
        }
        let samples = values.len();
        let n = samples as f64;
        let mean = values.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
        let var = values.iter().map(|&v| (f64::from(v) - mean).powi(2)).sum::<f64>() / n;
        values.sort_unstable_by(f32::total_cmp);
        let quantiles = (0..=TABLE_INTERVALS)
            .map(|k| {
                // Position k/K of the sorted samples, interpolated.
                let pos = k as f64 / TABLE_INTERVALS as f64 * (samples - 1) as f64;
                let i = (pos as usize).min(samples - 2);
                let t = (pos - i as f64) as f32;
                values[i] + t * (values[i + 1] - values[i])
            })
            .collect();
        Self::from_quantiles(quantiles, mean as f32, var.sqrt() as f32)
    }

    /// The distribution `t` of the way from `a` to `b` (0 to 1), blended
    /// quantile by quantile (each value moves toward its place in `b`, so a
    /// blend of two bell curves is a bell curve in between); mean and
    /// standard deviation blend alike.
    #[must_use]
    pub(crate) fn blend(a: &Equalizer, b: &Equalizer, t: f32) -> Self {
        let quantiles = a.quantiles.iter().zip(&b.quantiles).map(|(&x, &y)| x + t * (y - x)).collect();
        Self::from_quantiles(quantiles, a.mean + t * (b.mean - a.mean), a.std_dev + t * (b.std_dev - a.std_dev))
    }

    fn from_quantiles(quantiles: Vec<f32>, mean: f32, std_dev: f32) -> Self {
        let (lo, hi) = (quantiles[0], quantiles[TABLE_INTERVALS]);
        let width = (hi - lo) / BUCKETS as f32;
        let buckets = (0..BUCKETS)
            .map(|b| {
                let start = lo + width * b as f32;
                quantiles.partition_point(|&q| q < start) as u32
            })
            .collect();
        Self { quantiles, buckets, bucket_scale: BUCKETS as f32 / (hi - lo), mean, std_dev }
    }

    /// The mean of the measured values.
    #[must_use]
    pub fn mean(&self) -> f32 {
        self.mean
    }

    /// The standard deviation of the measured values.
    #[must_use]
    pub fn std_dev(&self) -> f32 {
        self.std_dev
    }

    /// The noise value below which `fraction` (0 to 1) of the surface lies.
    ///
    /// ```
    /// use texcore::{Equalizer, Fractal};
    /// let eq = Equalizer::build(&Fractal::default(), 20_000, 1);
    /// let level = eq.value_at(0.2); // 20% of the surface is below this
    /// assert!((eq.fraction_below(level) - 0.2).abs() < 1e-4);
    /// ```
    #[must_use]
    pub fn value_at(&self, fraction: f32) -> f32 {
        let f = if fraction.is_finite() { fraction.clamp(0.0, 1.0) } else { 0.5 };
        let pos = f * TABLE_INTERVALS as f32;
        let i = (pos as usize).min(TABLE_INTERVALS - 1);
        let t = pos - i as f32;
        self.quantiles[i] + t * (self.quantiles[i + 1] - self.quantiles[i])
    }

    /// The fraction of the surface below `value` (its percentile, 0 to 1).
    #[must_use]
    pub fn fraction_below(&self, value: f32) -> f32 {
        let q = &self.quantiles;
        if value.is_nan() || value <= q[0] {
            return 0.0; // also NaN
        }
        if value >= q[TABLE_INTERVALS] {
            return 1.0;
        }
        // q[i] < value <= q[i + 1]: start at the value's bucket (every
        // quantile before its first entry is below the bucket, so below the
        // value) and step to the first quantile not below the value.
        let b = (((value - q[0]) * self.bucket_scale) as usize).min(BUCKETS - 1);
        let mut j = (self.buckets[b] as usize).max(1);
        // Two branch-free steps cover nearly every bucket (a branch here
        // would mispredict half the time); the loops finish the rest, and
        // the backward one repairs a bucket index rounded up at its edge.
        j += usize::from(q[j] < value);
        j += usize::from(q[j] < value);
        while q[j] < value {
            j += 1;
        }
        while j > 1 && q[j - 1] >= value {
            j -= 1;
        }
        let i = j - 1;
        let span = q[i + 1] - q[i];
        let t = if span > 0.0 { (value - q[i]) / span } else { 1.0 };
        (i as f32 + t) / TABLE_INTERVALS as f32
    }

    /// [`Equalizer::fraction_below`] of every value into `out`, bit for bit,
    /// in one branch-free pass that vectorizes (16 lookups per gather with
    /// AVX-512); the rare values whose bucket needs a longer walk are
    /// finished one at a time.
    ///
    /// # Panics
    /// When the slices differ in length.
    pub fn fractions_below(&self, values: &[f32], out: &mut [f32]) {
        assert_eq!(values.len(), out.len(), "one output per value");
        let q: &[f32; TABLE_INTERVALS + 1] = self.quantiles[..].try_into().expect("table size");
        let buckets: &[u32; BUCKETS] = self.buckets[..].try_into().expect("index size");
        // AVX-512 processors take the leading multiple of 16 lanes.
        #[cfg(target_arch = "x86_64")]
        let done = if crate::simd::avx512_active() {
            // SAFETY: the level is only Avx512 when the processor has AVX-512F.
            unsafe { fractions_avx512(q, buckets, self.bucket_scale, values, out) }
        } else {
            0
        };
        #[cfg(not(target_arch = "x86_64"))]
        let done = 0;
        fractions_scalar(q, buckets, self.bucket_scale, &values[done..], &mut out[done..]);
        for (o, &v) in out.iter_mut().zip(values) {
            if o.is_nan() {
                *o = self.fraction_below(v);
            }
        }
    }

    /// The smallest and largest sampled values.
    #[must_use]
    pub fn range(&self) -> (f32, f32) {
        (self.quantiles[0], self.quantiles[TABLE_INTERVALS])
    }

    /// The Gaussian with the samples' mean and standard deviation.
    #[must_use]
    pub fn gaussian(&self) -> Gaussian {
        Gaussian { mean: self.mean, std_dev: self.std_dev }
    }

    /// Largest difference, in fraction of the surface, between the Gaussian
    /// model's percentiles and the measured ones (over 1001 levels).
    #[must_use]
    pub fn gaussian_error(&self) -> f32 {
        let g = self.gaussian();
        (0..=1000)
            .map(|i| {
                let f = i as f32 / 1000.0;
                (g.fraction_below(self.value_at(f)) - f).abs()
            })
            .fold(0.0, f32::max)
    }

    /// A histogram of `bins` bins over the sampled range (Fig. 6.6): each
    /// bin's share of the surface.
    #[must_use]
    pub fn histogram(&self, bins: usize) -> Vec<f32> {
        let bins = bins.max(1);
        let (lo, hi) = self.range();
        let width = (hi - lo) / bins as f32;
        (0..bins)
            .map(|b| {
                let a = lo + width * b as f32;
                self.fraction_below(a + width) - self.fraction_below(a)
            })
            .collect()
    }
}

/// The chapter's footnote 6: fractal sums are nearly normal, so a Gaussian
/// can stand in for the measured table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gaussian {
    /// Mean of the distribution.
    pub mean: f32,
    /// Standard deviation.
    pub std_dev: f32,
}

impl Gaussian {
    /// Fraction of the surface below `value`: ½(1 + erf((v − μ)/(σ√2))).
    #[must_use]
    pub fn fraction_below(&self, value: f32) -> f32 {
        let z = f64::from(value - self.mean) / (f64::from(self.std_dev.max(1e-12)) * std::f64::consts::SQRT_2);
        (0.5 * (1.0 + erf(z))) as f32
    }

    /// The value below which `fraction` of the surface lies.
    #[must_use]
    pub fn value_at(&self, fraction: f32) -> f32 {
        let f = f64::from(fraction.clamp(1e-7, 1.0 - 1e-7));
        self.mean + self.std_dev * (std::f64::consts::SQRT_2 * erf_inv(2.0 * f - 1.0)) as f32
    }
}

/// The branch-free part of [`Equalizer::fractions_below`]: the same steps
/// as `fraction_below`, with NaN where they did not settle. Compilers do
/// not vectorize it on their own (they avoid gathers when tuning for any
/// x86-64), so AVX-512 processors run [`fractions_avx512`], which performs
/// the same operations 16 lanes at a time.
fn fractions_scalar(
    q: &[f32; TABLE_INTERVALS + 1],
    buckets: &[u32; BUCKETS],
    bucket_scale: f32,
    values: &[f32],
    out: &mut [f32],
) {
    let (lo, hi) = (q[0], q[TABLE_INTERVALS]);
    for (o, &v) in out.iter_mut().zip(values) {
        let inside = v > lo && v < hi; // false for NaN
        let x = if inside { v } else { lo };
        let slot = ((x - lo) * bucket_scale).clamp(0.0, (BUCKETS - 1) as f32);
        let b = slot as usize;
        // Indices are clamped into the table: none of these loads can fail.
        let mut j = (buckets[b.min(BUCKETS - 1)] as usize).clamp(1, TABLE_INTERVALS);
        j = (j + usize::from(q[j] < x)).min(TABLE_INTERVALS);
        j = (j + usize::from(q[j] < x)).min(TABLE_INTERVALS);
        let (above, below) = (q[j], q[j - 1]);
        let settled = above >= x && below < x;
        let span = above - below;
        let t = if span > 0.0 { (x - below) / span } else { 1.0 };
        let fraction = ((j - 1) as f32 + t) / TABLE_INTERVALS as f32;
        *o = if !inside {
            if v >= hi { 1.0 } else { 0.0 }
        } else if settled {
            fraction
        } else {
            f32::NAN
        };
    }
}

/// [`fractions_scalar`] 16 lanes at a time with gathers, operation for
/// operation (so bit for bit); returns how many leading values it did (a
/// multiple of 16).
///
/// # Safety
/// The processor must support AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn fractions_avx512(
    q: &[f32; TABLE_INTERVALS + 1],
    buckets: &[u32; BUCKETS],
    bucket_scale: f32,
    values: &[f32],
    out: &mut [f32],
) -> usize {
    use std::arch::x86_64::*;
    let lanes = values.len().min(out.len()) / 16 * 16;
    let (lo, hi) = (_mm512_set1_ps(q[0]), _mm512_set1_ps(q[TABLE_INTERVALS]));
    let (zero, one) = (_mm512_setzero_ps(), _mm512_set1_ps(1.0));
    let last_bucket = _mm512_set1_ps((BUCKETS - 1) as f32);
    let (first, top) = (_mm512_set1_epi32(1), _mm512_set1_epi32(TABLE_INTERVALS as i32));
    let qp = q.as_ptr();
    let bp = buckets.as_ptr().cast::<i32>();
    for start in (0..lanes).step_by(16) {
        // SAFETY: start + 16 <= lanes <= both lengths; every gathered index
        // is clamped into its table below, as in the scalar loop.
        unsafe {
            let v = _mm512_loadu_ps(values.as_ptr().add(start));
            let inside = _mm512_cmp_ps_mask::<_CMP_GT_OQ>(v, lo) & _mm512_cmp_ps_mask::<_CMP_LT_OQ>(v, hi);
            let x = _mm512_mask_blend_ps(inside, lo, v);
            let slot = _mm512_min_ps(
                _mm512_max_ps(_mm512_mul_ps(_mm512_sub_ps(x, lo), _mm512_set1_ps(bucket_scale)), zero),
                last_bucket,
            );
            let b = _mm512_min_epu32(_mm512_cvttps_epu32(slot), _mm512_set1_epi32(BUCKETS as i32 - 1));
            let mut j = _mm512_i32gather_epi32::<4>(b, bp);
            j = _mm512_min_epu32(_mm512_max_epu32(j, first), top);
            for _ in 0..2 {
                let below_x = _mm512_cmp_ps_mask::<_CMP_LT_OQ>(_mm512_i32gather_ps::<4>(j, qp), x);
                j = _mm512_min_epu32(_mm512_mask_add_epi32(j, below_x, j, first), top);
            }
            let i = _mm512_sub_epi32(j, first);
            let above = _mm512_i32gather_ps::<4>(j, qp);
            let below = _mm512_i32gather_ps::<4>(i, qp);
            let settled = _mm512_cmp_ps_mask::<_CMP_GE_OQ>(above, x) & _mm512_cmp_ps_mask::<_CMP_LT_OQ>(below, x);
            let span = _mm512_sub_ps(above, below);
            let spread = _mm512_cmp_ps_mask::<_CMP_GT_OQ>(span, zero);
            let t = _mm512_mask_div_ps(one, spread, _mm512_sub_ps(x, below), span);
            let fraction =
                _mm512_div_ps(_mm512_add_ps(_mm512_cvtepi32_ps(i), t), _mm512_set1_ps(TABLE_INTERVALS as f32));
            let outside = _mm512_mask_blend_ps(_mm512_cmp_ps_mask::<_CMP_GE_OQ>(v, hi), zero, one);
            let unsettled = _mm512_mask_blend_ps(settled, _mm512_set1_ps(f32::NAN), fraction);
            _mm512_storeu_ps(out.as_mut_ptr().add(start), _mm512_mask_blend_ps(inside, outside, unsettled));
        }
    }
    lanes
}

/// The error function in f64, to about 1e-13: its Taylor series below
/// |x| = 2.5, the continued fraction of erfc above.
#[must_use]
pub fn erf(x: f64) -> f64 {
    let z = x.abs();
    let value = if z < 2.5 {
        // 2/√π Σ (−1)^n x^(2n+1) / (n! (2n+1))
        let (mut term, mut sum) = (z, z);
        for n in 1..60 {
            term *= -z * z / n as f64;
            let add = term / (2 * n + 1) as f64;
            sum += add;
            if add.abs() < 1e-17 * sum.abs() {
                break;
            }
        }
        sum * 2.0 / std::f64::consts::PI.sqrt()
    } else if z < 6.0 {
        // erfc(z) = e^(−z²)/√π · 1/(z + (1/2)/(z + 1/(z + (3/2)/(z + …)))),
        // evaluated from the tail.
        let mut frac = z;
        for k in (1..80).rev() {
            frac = z + (k as f64 * 0.5) / frac;
        }
        1.0 - (-z * z).exp() / (std::f64::consts::PI.sqrt() * frac)
    } else {
        1.0
    };
    value.copysign(x)
}

/// The inverse error function on (−1, 1): a rational first guess refined by
/// Newton steps on [`erf`].
#[must_use]
pub fn erf_inv(y: f64) -> f64 {
    if y <= -1.0 {
        return f64::NEG_INFINITY;
    }
    if y >= 1.0 {
        return f64::INFINITY;
    }
    // Winitzki's approximation as the first guess.
    let a = 0.147;
    let ln = (1.0 - y * y).ln();
    let b = 2.0 / (std::f64::consts::PI * a) + ln / 2.0;
    let mut x = y.signum() * ((b * b - ln / a).sqrt() - b).sqrt();
    for _ in 0..3 {
        let err = erf(x) - y;
        x -= err / (2.0 / std::f64::consts::PI.sqrt() * (-x * x).exp());
    }
    x
}

/// Everything about a fractal that shapes its value distribution, and
/// nothing else: not its scale, and nothing about colors or levels.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct DistributionKey {
    basis: Vec<u32>,
    kind: [u32; 3],
    octaves: u32,
    amplitude_ratio: u32,
    size_ratio: u32,
    rotate: bool,
    seed: u32,
}

impl DistributionKey {
    /// The key of `fractal`.
    #[must_use]
    pub fn of(fractal: &Fractal) -> Self {
        use crate::fractal::FractalKind;
        let basis = match &fractal.basis {
            Basis::Gradient => vec![0],
            Basis::Value => vec![1],
            Basis::Simplex => vec![2],
            Basis::Cellular(c) => vec![3, c.metric as u32, c.output as u32, c.jitter.to_bits()],
            Basis::Wave(t) => std::iter::once(4).chain(t.samples().iter().map(|s| s.to_bits())).collect(),
        };
        let kind = match fractal.kind {
            FractalKind::Fbm => [0, 0, 0],
            FractalKind::Turbulence => [1, 0, 0],
            FractalKind::Ridged { offset, gain } => [2, offset.to_bits(), gain.to_bits()],
        };
        Self {
            basis,
            kind,
            octaves: fractal.octaves.to_bits(),
            amplitude_ratio: fractal.amplitude_ratio.to_bits(),
            size_ratio: fractal.size_ratio.to_bits(),
            rotate: fractal.rotate,
            seed: fractal.seed,
        }
    }
}

/// A cache of equalization tables keyed by [`DistributionKey`], so a color
/// or level change reuses the table and only a change to the noise itself
/// measures a new one.
#[derive(Debug, Default)]
pub struct EqualizationCache {
    tables: Mutex<HashMap<TableKey, Arc<Equalizer>>>,
}

/// A table's identity in the cache: the distribution, the space, the
/// sample count.
type TableKey = (DistributionKey, Space, usize);

/// Whether the current thread is preparing inside
/// [`with_provisional_tables`].
#[must_use]
pub(crate) fn provisional_mode() -> bool {
    PROVISIONAL.with(std::cell::Cell::get)
}

/// Samples of a provisional table: enough for a first coarse pass, fast
/// enough (well under a millisecond for fBm) not to delay it.
pub const PROVISIONAL_SAMPLES: usize = 2048;

thread_local! {
    static PROVISIONAL: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    static PROVISIONAL_USED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `job` (typically preparing a material) with provisional tables for
/// every noise configuration not measured yet; returns its result and
/// whether any provisional table was used. A renderer shows a first pass
/// from them at once while the real tables are measured, then renders from
/// the real ones: the final image never depends on a provisional table.
pub fn with_provisional_tables<R>(job: impl FnOnce() -> R) -> (R, bool) {
    PROVISIONAL.with(|p| p.set(true));
    PROVISIONAL_USED.with(|u| u.set(false));
    let r = job();
    PROVISIONAL.with(|p| p.set(false));
    (r, PROVISIONAL_USED.with(std::cell::Cell::get))
}

/// Tables kept before the cache starts over (each is 16 KiB).
const CACHE_CAPACITY: usize = 256;

impl EqualizationCache {
    /// An empty cache.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The process-wide cache the textures share.
    pub fn global() -> &'static Self {
        static GLOBAL: OnceLock<EqualizationCache> = OnceLock::new();
        GLOBAL.get_or_init(Self::new)
    }

    /// The table for `fractal`, measured on first use. Inside
    /// `with_provisional_tables`, a configuration not measured yet gets a
    /// quick table from a few thousand samples instead, which is not kept.
    pub fn get(&self, fractal: &Fractal) -> Arc<Equalizer> {
        self.get_in(fractal, Space::Three, DEFAULT_SAMPLES, provisional_mode())
    }

    /// The table for `fractal` in `space` measured from `samples` points
    /// (kept apart from tables of other sample counts); with `provisional`,
    /// a configuration not measured yet gets a quick table of
    /// [`PROVISIONAL_SAMPLES`] that is not kept.
    pub fn get_in(&self, fractal: &Fractal, space: Space, samples: usize, provisional: bool) -> Arc<Equalizer> {
        let key = (DistributionKey::of(fractal), space, samples);
        if let Some(t) = self.lock().get(&key) {
            return Arc::clone(t);
        }
        if provisional {
            PROVISIONAL_USED.with(|u| u.set(true));
            return Arc::new(Equalizer::build_in(
                fractal,
                space,
                PROVISIONAL_SAMPLES.min(samples),
                u64::from(fractal.seed),
            ));
        }
        // Measured outside the lock so other configurations are not held up.
        let table = Arc::new(Equalizer::build_in(fractal, space, samples, u64::from(fractal.seed)));
        let mut tables = self.lock();
        if tables.len() >= CACHE_CAPACITY {
            tables.clear();
        }
        Arc::clone(tables.entry(key).or_insert(table))
    }

    /// The table for `fractal` in `space` of `samples` if it was measured
    /// already.
    pub(crate) fn peek_in(&self, fractal: &Fractal, space: Space, samples: usize) -> Option<Arc<Equalizer>> {
        self.lock().get(&(DistributionKey::of(fractal), space, samples)).cloned()
    }

    /// Keeps `table` as the table of `fractal` in `space` of `samples`
    /// (unless one is kept already); returns the one kept.
    pub(crate) fn insert_in(
        &self,
        fractal: &Fractal,
        space: Space,
        samples: usize,
        table: Equalizer,
    ) -> Arc<Equalizer> {
        let mut tables = self.lock();
        if tables.len() >= CACHE_CAPACITY {
            tables.clear();
        }
        Arc::clone(tables.entry((DistributionKey::of(fractal), space, samples)).or_insert_with(|| Arc::new(table)))
    }

    /// The table for `fractal` if it was measured already (never measures:
    /// for UIs that must not wait).
    #[must_use]
    pub fn peek(&self, fractal: &Fractal) -> Option<Arc<Equalizer>> {
        self.lock().get(&(DistributionKey::of(fractal), Space::Three, DEFAULT_SAMPLES)).cloned()
    }

    /// Tables held.
    #[must_use]
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    /// Whether no table is held.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<TableKey, Arc<Equalizer>>> {
        // A panic while holding the lock cannot leave the map inconsistent.
        self.tables.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fractal::FractalKind;
    use crate::noise::CellularConfig;
    use glam::Vec3;

    #[test]
    fn batch_lookups_equal_single_ones_at_every_simd_level() {
        let table = Equalizer::build(&Fractal { octaves: 5.0, ..Fractal::default() }, 20_000, 3);
        let (lo, hi) = table.range();
        let mut rng = SplitMix64::new(5);
        // Spread over and past the range, the quantiles themselves, the
        // points between them, and the values no table can place.
        let mut values: Vec<f32> = (0..5000).map(|_| rng.range(lo - 0.1, hi + 0.1)).collect();
        values.extend(table.quantiles.iter().copied());
        values.extend(table.quantiles.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        values.extend([f32::NAN, f32::INFINITY, f32::NEG_INFINITY, lo, hi, 0.0]);
        let expected: Vec<u32> = values.iter().map(|&v| table.fraction_below(v).to_bits()).collect();
        for level in crate::simd::available_levels() {
            let mut out = vec![0.0; values.len()];
            crate::simd::with_forced_level(level, || table.fractions_below(&values, &mut out));
            let got: Vec<u32> = out.iter().map(|f| f.to_bits()).collect();
            assert!(got == expected, "{level:?}");
        }
    }

    #[test]
    fn erf_and_its_inverse() {
        // Reference values of erf.
        for (x, e) in [
            (0.0, 0.0),
            (0.5, 0.520_499_877_8),
            (1.0, 0.842_700_792_9),
            (2.0, 0.995_322_265_0),
            (-1.5, -0.966_105_146_5),
        ] {
            assert!((erf(x) - e).abs() < 1e-9, "erf({x}) = {}", erf(x));
        }
        for i in -99..=99 {
            let y = i as f64 / 100.0;
            assert!((erf(erf_inv(y)) - y).abs() < 1e-12, "round trip at {y}");
        }
    }

    fn configurations() -> Vec<Fractal> {
        let mut out = vec![];
        for octaves in [3.0, 10.0] {
            for basis in [Basis::Gradient, Basis::Cellular(CellularConfig::default())] {
                out.push(Fractal { basis, octaves, scale: 0.7, seed: 5, ..Fractal::default() });
            }
        }
        out.push(Fractal { kind: FractalKind::RIDGED, octaves: 6.0, ..Fractal::default() });
        out
    }

    #[test]
    fn coverage_on_independent_points_is_within_one_point() {
        for fractal in configurations() {
            let eq = Equalizer::build(&fractal, DEFAULT_SAMPLES, 1);
            // Independent points: another generator, at the fractal's own scale.
            let f = fractal.prepare();
            let mut rng = SplitMix64::new(777);
            let n = 40_000;
            let values: Vec<f32> = (0..n)
                .map(|_| {
                    let s = 64.0 * fractal.scale;
                    f.value3(Vec3::new(rng.range(-s, s), rng.range(-s, s), rng.range(-s, s)), 0.0)
                })
                .collect();
            for p in [0.05, 0.10, 0.20, 0.50, 0.80, 0.95] {
                let level = eq.value_at(p);
                let below = values.iter().filter(|&&v| v < level).count() as f32 / n as f32;
                assert!(
                    (below - p).abs() < 0.01,
                    "{:?} n={}: {:.1}% below the {:.0}% level",
                    fractal.basis.name(),
                    fractal.octaves,
                    below * 100.0,
                    p * 100.0
                );
            }
        }
    }

    #[test]
    fn table_round_trips_and_is_monotone() {
        let eq = Equalizer::build(&Fractal::default(), 50_000, 2);
        assert!(eq.quantiles.windows(2).all(|w| w[0] <= w[1]));
        for i in 1..100 {
            let f = i as f32 / 100.0;
            assert!((eq.fraction_below(eq.value_at(f)) - f).abs() < 1e-3);
        }
        assert_eq!(eq.fraction_below(-100.0), 0.0);
        assert_eq!(eq.fraction_below(100.0), 1.0);
        assert_eq!(eq.fraction_below(f32::NAN), 0.0);
        // The bucket index finds exactly what bisecting the table finds.
        let mut rng = SplitMix64::new(9);
        let (lo, hi) = eq.range();
        for _ in 0..20_000 {
            let v = rng.range(lo - 0.1, hi + 0.1);
            let expected = if v <= lo {
                0.0
            } else if v >= hi {
                1.0
            } else {
                let q = &eq.quantiles;
                let i = q.partition_point(|&x| x < v) - 1;
                let span = q[i + 1] - q[i];
                (i as f32 + if span > 0.0 { (v - q[i]) / span } else { 1.0 }) / TABLE_INTERVALS as f32
            };
            assert_eq!(eq.fraction_below(v).to_bits(), expected.to_bits(), "at {v}");
        }
        for &q in eq.quantiles.iter().step_by(97) {
            let _ = eq.fraction_below(q);
        }
        let hist = eq.histogram(32);
        assert!((hist.iter().sum::<f32>() - 1.0).abs() < 1e-4);
    }

    #[test]
    fn gaussian_model_error_is_measured_and_small_for_fbm() {
        let fbm = Equalizer::build(&Fractal { octaves: 8.0, ..Fractal::default() }, DEFAULT_SAMPLES, 3);
        let err = fbm.gaussian_error();
        // fBm of gradient noise is close to normal but its tails die faster.
        assert!(err < 0.03, "Gaussian model off by {:.2}% for fBm", err * 100.0);
        let cells = Equalizer::build(
            &Fractal { basis: Basis::Cellular(CellularConfig::default()), octaves: 2.0, ..Fractal::default() },
            DEFAULT_SAMPLES,
            3,
        );
        // Skewed distributions are where the measured table earns its keep.
        assert!(cells.gaussian_error() > err);
        let g = fbm.gaussian();
        assert!((g.fraction_below(g.value_at(0.3)) - 0.3).abs() < 1e-5);
    }

    #[test]
    fn provisional_tables_are_quick_and_never_kept() {
        let cache = EqualizationCache::new();
        let f = Fractal { octaves: 5.0, seed: 77, ..Fractal::default() };
        let (quick, used) = with_provisional_tables(|| cache.get(&f));
        assert!(used);
        assert!(cache.peek(&f).is_none(), "a provisional table is not cached");
        // It is already a fair approximation of the measured one.
        let full = cache.get(&f);
        assert!((quick.value_at(0.2) - full.value_at(0.2)).abs() < 0.05);
        let (again, used) = with_provisional_tables(|| cache.get(&f));
        assert!(!used && Arc::ptr_eq(&again, &full), "measured tables are used once they exist");
    }

    #[test]
    fn cache_keys_on_the_distribution_only() {
        let cache = EqualizationCache::new();
        let base = Fractal { octaves: 4.0, seed: 9, ..Fractal::default() };
        let a = cache.get(&base);
        // The scale (like colors and levels, which a fractal does not hold)
        // leaves the distribution alone: the same table comes back.
        let b = cache.get(&Fractal { scale: 3.0, ..base.clone() });
        assert!(Arc::ptr_eq(&a, &b));
        assert_eq!(cache.len(), 1);
        // An octave change measures a new table.
        let c = cache.get(&Fractal { octaves: 5.0, ..base.clone() });
        assert!(!Arc::ptr_eq(&a, &c));
        assert_eq!(cache.len(), 2);
        for other in [
            Fractal { amplitude_ratio: 0.6, ..base.clone() },
            Fractal { size_ratio: 0.45, ..base.clone() },
            Fractal { seed: 10, ..base.clone() },
            Fractal { rotate: false, ..base.clone() },
            Fractal { kind: FractalKind::Turbulence, ..base.clone() },
            Fractal { basis: Basis::Simplex, ..base.clone() },
        ] {
            assert_ne!(DistributionKey::of(&other), DistributionKey::of(&base));
        }
    }
}
