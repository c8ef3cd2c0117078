//! Filtering that keeps the look: equalization and means at every pixel
//! footprint.
//!
//! Octaves finer than a pixel fade out of a fractal sum (footprint
//! clamping, see [`crate::fractal::PreparedFractal::resolution`]). What remains, the
//! *resolved* part, is exactly `weight` times the normalized fractal of
//! fewer octaves, whose value distribution is narrower (and, for
//! turbulence, ridged and cellular sums, shifted) compared with the full
//! fractal's. Equalizing it with the full fractal's table would put the
//! wrong share of the surface above each level (a distant granite turns
//! uniformly dark); so the [`FilteredEqualizer`] keeps tables for octave
//! counts in steps of a quarter octave, measured lazily, and equalizes the
//! resolved part by its own distribution: the two tables that bracket its
//! octave count blended quantile by quantile, to 1/64 of an octave, so a
//! lookup reads one table.
//!
//! The percentile of the resolved part is uniform over the surface at every
//! footprint, so any mapping of it keeps its coverage; what the pixel no
//! longer resolves is reported as `unresolved`, the standard deviation of
//! the missing detail in Gaussian units (0: everything resolved; 1:
//! nothing). Color mappings use it to show the pixel's *expected* color
//! (see [`crate::mapping::Prefiltered`]), as a photograph of a distant
//! surface shows its average color.
//!
//! The same tables give the pixel's expected value: [`FilteredEqualizer::mean_at`].
//! Textures that use the raw value (weathering's 1 + αF, a gas density)
//! add back what the faded octaves would have contributed on average, so
//! the field's mean does not move with distance, or subtract the mean
//! altogether for a zero-mean field.

use std::sync::{Arc, OnceLock};

use crate::equalize::{EqualizationCache, Equalizer, SamplePoints, Space, provisional_mode};
use crate::fractal::{Fractal, MAX_OCTAVES, PreparedFractal, Resolution};

/// Tables per octave between whole octave counts.
pub const STEPS_PER_OCTAVE: usize = 4;

/// Samples behind each step table: about half a full table's, which keeps
/// each percentile within about 0.15% (coverage at a distance stays within
/// a percentage point; a quarter of the samples was not enough) and the
/// tables quick to measure.
pub const STEP_SAMPLES: usize = 131_072;

/// Blended tables between two neighbouring steps: resolutions are read
/// to 1/64 of an octave, finer than any visible change of coverage.
pub const BLENDS_PER_STEP: usize = 16;

/// A pixel's percentile and how much of the noise it misses.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Filtered {
    /// The resolved part's percentile, 0 to 1, uniform over the surface.
    pub percentile: f32,
    /// The missing detail's standard deviation in Gaussian units: 0 when
    /// the pixel resolves everything, 1 when it resolves nothing.
    pub unresolved: f32,
}

/// Equalization of one fractal at every footprint.
pub struct FilteredEqualizer {
    fractal: Fractal,
    space: Space,
    full: OnceLock<Arc<Equalizer>>,
    /// fBm of a basis symmetric about 0 has mean 0 at every footprint
    /// exactly: no table is consulted for its mean.
    zero_mean: bool,
    /// Tables of 1, 1.25, 1.5, … octaves below the full count.
    steps: Vec<OnceLock<Arc<Equalizer>>>,
    /// Blends between neighbouring steps, BLENDS_PER_STEP per step (made
    /// when first needed): a resolution reads the one nearest to it, so a
    /// lookup is a single table lookup.
    blends: Vec<OnceLock<Arc<Equalizer>>>,
    /// The un-normalized sums of the first k octaves at the step tables'
    /// sample points, k = 1, 2, …: every step table is a blend of two of
    /// them, so the octaves are evaluated once for all the tables.
    partial_sums: OnceLock<Vec<Vec<f32>>>,
    provisional: bool,
}

impl std::fmt::Debug for FilteredEqualizer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FilteredEqualizer").field("fractal", &self.fractal).field("space", &self.space).finish()
    }
}

/// √(Σ aᵢ²) over `octaves` octaves (the last weighted by its fraction): the
/// normalization `fractal.prepare()` divides by, with its amplitude ratio.
fn norm_of(fractal: &Fractal, octaves: f32) -> f32 {
    let d = Fractal::default();
    let a =
        if fractal.amplitude_ratio.is_finite() { fractal.amplitude_ratio } else { d.amplitude_ratio }.clamp(0.0, 4.0);
    let count = octaves.ceil().max(1.0) as usize;
    let partial = octaves - (count - 1) as f32;
    let sum: f32 = (0..count).map(|i| (a.powi(i as i32) * if i + 1 == count { partial } else { 1.0 }).powi(2)).sum();
    sum.sqrt().max(1e-12)
}

/// The octave count `fractal.prepare()` uses.
fn prepared_octaves(fractal: &Fractal) -> f32 {
    if fractal.octaves.is_finite() {
        fractal.octaves.clamp(1.0, MAX_OCTAVES as f32)
    } else {
        Fractal::default().octaves
    }
}

/// A footprint as equalization reads it: rounded down to a 32nd of an
/// octave (the float's exponent and top five mantissa bits), so the pixels
/// of a preview tile, whose footprints differ by a hair, fall into runs
/// that share one resolution and take the batch lookups. The error, under
/// 0.05 octave, is finer than the tables' own steps.
fn equalization_footprint(footprint: f32) -> f32 {
    if footprint.is_finite() && footprint > 0.0 {
        f32::from_bits(footprint.to_bits() & !((1 << 18) - 1))
    } else {
        footprint
    }
}

impl FilteredEqualizer {
    /// The equalizer of `fractal` evaluated in `space`. Tables come from
    /// the shared cache when first used (call [`FilteredEqualizer::full`]
    /// to measure the full one now); inside
    /// `with_provisional_tables` they are provisional.
    #[must_use]
    pub fn new(fractal: &Fractal, space: Space) -> Self {
        let n = prepared_octaves(fractal);
        let count = ((n - 1.0) * STEPS_PER_OCTAVE as f32).ceil().max(0.0) as usize;
        let symmetric = !matches!(fractal.basis, crate::noise::Basis::Cellular(_));
        Self {
            fractal: fractal.clone(),
            space,
            full: OnceLock::new(),
            zero_mean: symmetric && fractal.kind == crate::fractal::FractalKind::Fbm,
            steps: (0..count).map(|_| OnceLock::new()).collect(),
            blends: (0..count * BLENDS_PER_STEP).map(|_| OnceLock::new()).collect(),
            partial_sums: OnceLock::new(),
            provisional: provisional_mode(),
        }
    }

    /// The full fractal's table (measured on first use).
    pub fn full(&self) -> &Equalizer {
        self.full.get_or_init(|| {
            EqualizationCache::global().get_in(
                &self.fractal,
                self.space,
                crate::equalize::DEFAULT_SAMPLES,
                self.provisional,
            )
        })
    }

    /// Octave count of table `j` (the last index is the full table).
    fn octaves_of(&self, j: usize) -> f32 {
        if j >= self.steps.len() { prepared_octaves(&self.fractal) } else { 1.0 + j as f32 / STEPS_PER_OCTAVE as f32 }
    }

    /// Table `j`: a step table (measured on first use, or found in the
    /// shared cache) or the full one.
    fn table(&self, j: usize) -> &Equalizer {
        match self.steps.get(j) {
            None => self.full(),
            Some(slot) => slot.get_or_init(|| {
                let fractal = Fractal { octaves: self.octaves_of(j), ..self.fractal.clone() };
                let cache = EqualizationCache::global();
                if !self.provisional
                    && let Some(t) = cache.peek_in(&fractal, self.space, STEP_SAMPLES)
                {
                    return t;
                }
                let table = Equalizer::from_values(self.values_at(self.octaves_of(j)));
                if self.provisional {
                    Arc::new(table)
                } else {
                    cache.insert_in(&fractal, self.space, STEP_SAMPLES, table)
                }
            }),
        }
    }

    /// The normalized fractal of `octaves` octaves (1 up to the full count)
    /// at the step tables' sample points, from the partial sums: the k-th
    /// octave's share blends in by the fraction, exactly as
    /// [`Fractal::prepare`] weighs a fractional octave.
    fn values_at(&self, octaves: f32) -> Vec<f32> {
        let sums = self.partial_sums.get_or_init(|| {
            let samples = if self.provisional { crate::equalize::PROVISIONAL_SAMPLES } else { STEP_SAMPLES };
            let points = SamplePoints::new(self.space, samples, u64::from(self.fractal.seed));
            let whole = prepared_octaves(&self.fractal).ceil() as usize;
            (1..=whole)
                .map(|k| {
                    let f = Fractal { scale: 1.0, octaves: k as f32, ..self.fractal.clone() }.prepare();
                    let norm = norm_of(&self.fractal, k as f32);
                    points.values(&f).into_iter().map(|v| v * norm).collect()
                })
                .collect()
        });
        let k = (octaves.floor() as usize).clamp(1, sums.len());
        let fraction = octaves - k as f32;
        let norm = norm_of(&self.fractal, octaves);
        match sums.get(k) {
            Some(next) if fraction > 0.0 => {
                sums[k - 1].iter().zip(next).map(|(a, b)| (a + fraction * (b - a)) / norm).collect()
            }
            _ => sums[k - 1].iter().map(|a| a / norm).collect(),
        }
    }

    /// The tables that bracket `octaves` and the blend between them.
    fn bracket(&self, octaves: f32) -> (usize, usize, f32) {
        let x = (octaves.max(1.0) - 1.0) * STEPS_PER_OCTAVE as f32;
        let j0 = (x.floor() as usize).min(self.steps.len());
        let j1 = (j0 + 1).min(self.steps.len());
        let (o0, o1) = (self.octaves_of(j0), self.octaves_of(j1));
        let t = if o1 > o0 { ((octaves - o0) / (o1 - o0)).clamp(0.0, 1.0) } else { 0.0 };
        (j0, j1, t)
    }

    /// The table of the effective octave count `octaves`: the step or the
    /// blend of two steps nearest to it.
    fn table_at(&self, octaves: f32) -> &Equalizer {
        let (j0, j1, t) = self.bracket(octaves);
        let k = (t * BLENDS_PER_STEP as f32).round() as usize;
        if k == 0 || j1 == j0 {
            return self.table(j0);
        }
        if k >= BLENDS_PER_STEP {
            return self.table(j1);
        }
        self.blends[j0 * BLENDS_PER_STEP + k].get_or_init(|| {
            Arc::new(Equalizer::blend(self.table(j0), self.table(j1), k as f32 / BLENDS_PER_STEP as f32))
        })
    }

    /// The percentile of a pixel's sum `value` at resolution `res`, and
    /// what the pixel misses. With every octave resolved this is the full
    /// table's lookup, bit for bit.
    #[must_use]
    pub fn percentile(&self, value: f32, res: Resolution) -> Filtered {
        if res.complete {
            return Filtered { percentile: self.full().fraction_below(value), unresolved: 0.0 };
        }
        if res.weight <= 1e-6 {
            return Filtered { percentile: 0.5, unresolved: 1.0 };
        }
        let table = self.table_at(res.octaves);
        Filtered { percentile: table.fraction_below(value / res.weight), unresolved: self.unresolved(table, res) }
    }

    /// [`FilteredEqualizer::percentile`] of many pixels of `field`, pixel
    /// `i` of world size `footprints[i]`; equal to it bit for bit. Runs of
    /// equal footprints (every texel of a bake row, whole bakes of the
    /// equirectangular sphere) share one resolution and take the batch
    /// lookups, which vectorize.
    ///
    /// # Panics
    /// When the slices differ in length.
    pub fn percentiles_at(&self, field: &PreparedFractal, values: &[f32], footprints: &[f32], out: &mut [Filtered]) {
        assert!(values.len() == footprints.len() && values.len() == out.len(), "one footprint and output per value");
        let widest = footprints.iter().copied().fold(0.0, f32::max);
        if field.resolves_all(widest) {
            self.percentiles_uniform(values, field.resolution(0.0), out);
            return;
        }
        let mut start = 0;
        while start < values.len() {
            let footprint = equalization_footprint(footprints[start]);
            let run = footprints[start..]
                .iter()
                .position(|&f| equalization_footprint(f) != footprint)
                .unwrap_or(values.len() - start);
            let end = start + run;
            self.percentiles_uniform(&values[start..end], field.resolution(footprint), &mut out[start..end]);
            start = end;
        }
    }

    /// [`FilteredEqualizer::percentile`] of `value` of `field` at a pixel
    /// of world size `footprint`, as [`FilteredEqualizer::percentiles_at`]
    /// reads it.
    #[must_use]
    pub fn percentile_at(&self, field: &PreparedFractal, value: f32, footprint: f32) -> Filtered {
        self.percentile(value, field.resolution(equalization_footprint(footprint)))
    }

    /// [`FilteredEqualizer::percentile`] of many values at one resolution,
    /// in whole-slice loops and batch lookups (the same arithmetic in the
    /// same order, so the same bits).
    fn percentiles_uniform(&self, values: &[f32], res: Resolution, out: &mut [Filtered]) {
        let mut below = vec![0.0; values.len()];
        if res.complete {
            self.full().fractions_below(values, &mut below);
            for (o, p) in out.iter_mut().zip(below) {
                *o = Filtered { percentile: p, unresolved: 0.0 };
            }
            return;
        }
        if res.weight <= 1e-6 {
            out.fill(Filtered { percentile: 0.5, unresolved: 1.0 });
            return;
        }
        let xs: Vec<f32> = values.iter().map(|v| v / res.weight).collect();
        let table = self.table_at(res.octaves);
        table.fractions_below(&xs, &mut below);
        let unresolved = self.unresolved(table, res);
        for (o, percentile) in out.iter_mut().zip(below) {
            *o = Filtered { percentile, unresolved };
        }
    }

    /// The spread a pixel at `res` misses, from the share of the full
    /// noise's deviation its resolved octaves (`table`) carry.
    fn unresolved(&self, table: &Equalizer, res: Resolution) -> f32 {
        let resolved = (res.weight * table.std_dev() / self.full().std_dev().max(1e-12)).min(1.0);
        (1.0 - resolved * resolved).max(0.0).sqrt()
    }

    /// The expected value of a pixel's sum at resolution `res` (what its
    /// resolved octaves average to).
    #[must_use]
    pub fn mean_at(&self, res: Resolution) -> f32 {
        if self.zero_mean {
            return 0.0;
        }
        if res.complete {
            return self.full().mean();
        }
        res.weight * self.table_at(res.octaves).mean()
    }

    /// The mean-preserving value of a pixel's sum: the faded octaves add
    /// what they would have contributed on average, so the value's mean is
    /// the full fractal's at every footprint.
    #[must_use]
    pub fn mean_preserving(&self, value: f32, res: Resolution) -> f32 {
        if res.complete || self.zero_mean { value } else { value + (self.full().mean() - self.mean_at(res)) }
    }

    /// [`FilteredEqualizer::mean_preserving`] of `field`'s value at a pixel
    /// of world size `footprint` (`field` is this equalizer's fractal,
    /// prepared).
    #[must_use]
    pub fn mean_preserving_at(&self, field: &PreparedFractal, value: f32, footprint: f32) -> f32 {
        if self.zero_mean || field.resolves_all(footprint) {
            return value;
        }
        self.mean_preserving(value, field.resolution(footprint))
    }

    /// [`FilteredEqualizer::centered`] of `field`'s value at a pixel of
    /// world size `footprint`.
    #[must_use]
    pub fn centered_at(&self, field: &PreparedFractal, value: f32, footprint: f32) -> f32 {
        value - self.mean_at_footprint(field, footprint)
    }

    /// What [`FilteredEqualizer::centered_at`] subtracts at a pixel of
    /// world size `footprint`: the same for every value there, so the
    /// samples of one pixel look it up once.
    #[must_use]
    pub fn mean_at_footprint(&self, field: &PreparedFractal, footprint: f32) -> f32 {
        if self.zero_mean { 0.0 } else { self.mean_at(field.resolution(footprint)) }
    }

    /// The zero-mean value of a pixel's sum: its mean removed at every
    /// footprint (turbulence and ridged sums are positive, cellular
    /// distances too; centred, 1 + αF darkens as much as it brightens).
    #[must_use]
    pub fn centered(&self, value: f32, res: Resolution) -> f32 {
        value - self.mean_at(res)
    }
}

#[cfg(test)]
mod tests;
