//! Lattice-table ("wave") noise, the chapter's variant of Perlin noise in
//! which each lattice point's random gradient is replaced by a lookup table of
//! a function: every corner contributes f(d·r + φ), a wave of the tabulated
//! function along a random edge direction d with a random phase φ, and the
//! corners are blended with the quintic fade as in gradient noise. With the
//! default sine table the result is a field of wandering ripples; any user
//! table (one period, evenly sampled) gives its own pattern through the same
//! fractal machinery.

use std::sync::Arc;

use super::gradient::{corner3, corner4};
use super::lattice::{Cell3, Cell4, Dual, quintic};
use crate::hash::{bits_to_unit, mix};

/// Why samples make no [`WaveTable`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum WaveTableError {
    /// Fewer than the 4 samples the spline needs.
    #[error("a wave table needs at least 4 samples, got {count}")]
    TooFewSamples {
        /// How many there were.
        count: usize,
    },
    /// A NaN or infinite sample.
    #[error("wave table sample {index} is not a finite number")]
    NotFinite {
        /// The sample's index.
        index: usize,
    },
}

/// One period of a function, evenly sampled, interpolated periodically with
/// Catmull-Rom splines (C1, so bump mapping stays smooth).
#[derive(Clone, Debug, PartialEq)]
pub struct WaveTable {
    samples: Arc<[f32]>,
}

impl WaveTable {
    /// A table from samples of one period; needs at least 4 finite samples.
    ///
    /// # Errors
    /// When there are fewer than 4 samples or one is not finite.
    pub fn try_new(samples: Vec<f32>) -> Result<Self, WaveTableError> {
        if samples.len() < 4 {
            return Err(WaveTableError::TooFewSamples { count: samples.len() });
        }
        if let Some(index) = samples.iter().position(|s| !s.is_finite()) {
            return Err(WaveTableError::NotFinite { index });
        }
        Ok(Self { samples: samples.into() })
    }

    /// One period of sin(2πx), 64 samples.
    #[must_use]
    pub fn sine() -> Self {
        Self::sine_periods(1)
    }

    /// `periods` periods of a sine in one table period, 64 samples each
    /// (at least one): waves with that many crests per lattice cell.
    ///
    /// ```
    /// let t = texcore::WaveTable::sine_periods(3);
    /// assert!((t.eval(0.25 / 3.0).0 - 1.0).abs() < 1e-3);
    /// ```
    #[must_use]
    pub fn sine_periods(periods: u32) -> Self {
        let n = 64 * periods.max(1) as usize;
        let samples = (0..n).map(|i| (std::f32::consts::TAU * (i % 64) as f32 / 64.0).sin()).collect();
        Self { samples }
    }

    /// The samples of one period.
    #[must_use]
    pub fn samples(&self) -> &[f32] {
        &self.samples
    }

    /// The tabulated function at `x` (period 1) and its derivative.
    #[inline(always)]
    #[must_use]
    pub fn eval(&self, x: f32) -> (f32, f32) {
        let n = self.samples.len();
        let pos = (x - x.floor()) * n as f32;
        let i = (pos as usize).min(n - 1);
        let t = pos - i as f32;
        let at = |k: usize| self.samples[k % n];
        let (p0, p1, p2, p3) = (at(i + n - 1), at(i), at(i + 1), at(i + 2));
        // Catmull-Rom: tangents (p2 - p0)/2 and (p3 - p1)/2.
        let a = -0.5 * p0 + 1.5 * p1 - 1.5 * p2 + 0.5 * p3;
        let b = p0 - 2.5 * p1 + 2.0 * p2 - 0.5 * p3;
        let c = 0.5 * (p2 - p0);
        let value = ((a * t + b) * t + c) * t + p1;
        let slope = ((3.0 * a * t + 2.0 * b) * t + c) * n as f32;
        (value, slope)
    }
}

impl Default for WaveTable {
    fn default() -> Self {
        Self::sine()
    }
}

/// Edge directions have length √2; the wave runs at one period per cell.
const INV_SQRT2: f32 = std::f32::consts::FRAC_1_SQRT_2;

#[inline(always)]
pub(crate) fn wave3<const G: bool>(seed: i32, table: &WaveTable, x: f32, y: f32, z: f32) -> Dual<3> {
    Cell3::locate(x, y, z).blend::<G>(quintic, |hashed, d| {
        let h = mix(seed, hashed);
        let dir = corner3::<true>(h, d[0], d[1], d[2]);
        let (f, df) = table.eval(dir.value * INV_SQRT2 + bits_to_unit(h, 8));
        Dual::new(f, dir.grad.map(|g| g * INV_SQRT2 * df))
    })
}

/// 4D gradients have length √3.
const INV_SQRT3: f32 = 0.577_350_26;

#[inline(always)]
pub(crate) fn wave4<const G: bool>(seed: i32, table: &WaveTable, x: f32, y: f32, z: f32, w: f32) -> Dual<4> {
    Cell4::locate([x, y, z, w]).blend::<G>(|hashed, d| {
        let h = mix(seed, hashed);
        let dir = corner4::<true>(h, d[0], d[1], d[2], d[3]);
        let (f, df) = table.eval(dir.value * INV_SQRT3 + bits_to_unit(h, 8));
        Dual::new(f, dir.grad.map(|g| g * INV_SQRT3 * df))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_passes_through_samples_and_slope_matches() {
        let t = WaveTable::sine();
        for i in 0..64 {
            let x = i as f32 / 64.0;
            assert!((t.eval(x).0 - t.samples()[i]).abs() < 1e-5);
        }
        for i in 0..200 {
            let x = i as f32 / 200.0 + 0.0013;
            let h = 1e-3;
            let fd = (t.eval(x + h).0 - t.eval(x - h).0) / (2.0 * h);
            assert!((fd - t.eval(x).1).abs() < 0.05, "x = {x}: {fd} vs {}", t.eval(x).1);
            // close to the true sine
            assert!((t.eval(x).0 - (std::f32::consts::TAU * x).sin()).abs() < 1e-3);
        }
    }

    #[test]
    fn bad_tables_are_rejected() {
        assert_eq!(WaveTable::try_new(vec![0.0, 1.0]), Err(WaveTableError::TooFewSamples { count: 2 }));
        assert_eq!(WaveTable::try_new(vec![0.0, 1.0, f32::NAN, 2.0]), Err(WaveTableError::NotFinite { index: 2 }));
        assert!(WaveTable::try_new(vec![0.0, 1.0, 0.0, -1.0]).is_ok());
    }
}
