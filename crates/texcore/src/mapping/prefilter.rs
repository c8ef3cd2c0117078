//! Prefiltered mappings: the expected output of a percentile → color (or
//! strength) mapping when part of the noise is below the pixel size.
//!
//! A pixel's resolved percentile `p` and the spread `s` of what it misses
//! (both from [`crate::FilteredEqualizer`]) are read in Gaussian units: the
//! full noise is z = ρ·Φ⁻¹(p) + s·ε with ρ = √(1 − s²) and ε standard
//! normal (the classic Gaussian model of unresolved detail; Heitz,
//! Nowrouzezahrai, Poulin and Neyret, *Filtering Color Mapped Textures and
//! Surfaces*, 2013), and the pixel shows the mapping's mean over it:
//!
//! C(p, s) = E[c(Φ(ρ·Φ⁻¹(p) + s·ε))].
//!
//! Since z is standard normal whatever s, Φ(z) is uniform, so the mean of C
//! over the surface is the mean of c at every footprint: coverage and
//! average color never move with distance. At s = 0 the mapping is c
//! itself (evaluated exactly); at s = 1 every pixel shows the average of c.
//! C is tabulated once per mapping on a grid of p × s and read bilinearly;
//! the Gaussian weights of each grid point are computed once per process.

use std::ops::{Add, Mul};
use std::sync::OnceLock;

use crate::equalize::{erf, erf_inv};

/// Percentile nodes per row.
const NODES: usize = 128;
/// Bins the mapping is averaged over.
const BINS: usize = 128;
/// Rows of unresolved spread s = 1/ROWS, 2/ROWS, … 1 (s = 0 is exact).
const ROWS: usize = 16;
/// Samples per bin when averaging the mapping.
const PER_BIN: usize = 8;

/// Φ, the standard normal distribution function.
fn phi(x: f64) -> f64 {
    0.5 * (1.0 + erf(x / std::f64::consts::SQRT_2))
}

/// Φ⁻¹.
fn phi_inv(p: f64) -> f64 {
    std::f64::consts::SQRT_2 * erf_inv(2.0 * p - 1.0)
}

/// The percentile of node `i`.
fn node(i: usize) -> f64 {
    (i as f64 + 0.5) / NODES as f64
}

/// weights[row][node][bin]: the probability that a pixel at that node and
/// spread shows a percentile in that bin.
fn weights() -> &'static [f32] {
    static WEIGHTS: OnceLock<Vec<f32>> = OnceLock::new();
    WEIGHTS.get_or_init(|| {
        let bounds: Vec<f64> = (0..=BINS).map(|k| phi_inv(k as f64 / BINS as f64)).collect();
        let mut w = Vec::with_capacity(ROWS * NODES * BINS);
        for row in 1..=ROWS {
            let s = row as f64 / ROWS as f64;
            let rho = (1.0 - s * s).max(0.0).sqrt();
            for i in 0..NODES {
                let centre = rho * phi_inv(node(i));
                let mut below = 0.0;
                for k in 0..BINS {
                    // P(z < bound) for z ~ N(centre, s²); the last bound is +∞.
                    let cdf = if k + 1 == BINS { 1.0 } else { phi((bounds[k + 1] - centre) / s) };
                    w.push((cdf - below) as f32);
                    below = cdf;
                }
            }
        }
        w
    })
}

/// A mapping from percentile to `T` (a color, a strength) with its
/// prefiltered table.
#[derive(Clone, Debug, PartialEq)]
pub struct Prefiltered<T> {
    /// rows[row][node], rows for s = 1/ROWS … 1.
    rows: Vec<T>,
}

impl<T: Copy + Default + Add<Output = T> + Mul<f32, Output = T>> Prefiltered<T> {
    /// The table of `mapping` (percentile 0 to 1 → T).
    #[must_use]
    pub fn new(mapping: impl Fn(f32) -> T) -> Self {
        let bins: Vec<T> = (0..BINS)
            .map(|k| {
                let sum = (0..PER_BIN).fold(T::default(), |acc, j| {
                    acc + mapping(((k * PER_BIN + j) as f32 + 0.5) / (BINS * PER_BIN) as f32)
                });
                sum * (1.0 / PER_BIN as f32)
            })
            .collect();
        let w = weights();
        let rows = w
            .chunks_exact(BINS)
            .map(|weights| weights.iter().zip(&bins).fold(T::default(), |acc, (&wk, &c)| acc + c * wk))
            .collect();
        Self { rows }
    }

    /// Row `r` (0-based, s = (r + 1) / ROWS) at percentile `p`, linear
    /// between nodes.
    fn row_at(&self, r: usize, p: f32) -> T {
        let x = (p * NODES as f32 - 0.5).clamp(0.0, (NODES - 1) as f32);
        let i = (x as usize).min(NODES - 2);
        let t = x - i as f32;
        let row = &self.rows[r * NODES..(r + 1) * NODES];
        row[i] * (1.0 - t) + row[i + 1] * t
    }

    /// The expected output at percentile `p` when the pixel misses detail of
    /// spread `unresolved` (0 to 1); `exact` is the mapping itself, used
    /// as it is when nothing is missed.
    #[must_use]
    pub fn eval(&self, p: f32, unresolved: f32, exact: impl Fn(f32) -> T) -> T {
        if unresolved.is_nan() || unresolved <= 0.0 {
            return exact(p);
        }
        let x = unresolved.min(1.0) * ROWS as f32;
        let r = (x.ceil() as usize).clamp(1, ROWS);
        let t = x - (r - 1) as f32;
        let upper = self.row_at(r - 1, p);
        let lower = if r == 1 { exact(p) } else { self.row_at(r - 2, p) };
        lower * (1.0 - t) + upper * t
    }
}

impl<T: Copy + Default + Add<Output = T> + Mul<f32, Output = T>> Prefiltered<T> {
    /// [`Prefiltered::eval`] of many percentiles at one spread, bit for
    /// bit: `values` holds the exact mapping of each of `ps` and is
    /// replaced by its prefiltered value (untouched when `unresolved` is 0).
    pub fn eval_batch(&self, ps: &[f32], unresolved: f32, values: &mut [T]) {
        if unresolved.is_nan() || unresolved <= 0.0 {
            return;
        }
        let x = unresolved.min(1.0) * ROWS as f32;
        let r = (x.ceil() as usize).clamp(1, ROWS);
        let t = x - (r - 1) as f32;
        for (v, &p) in values.iter_mut().zip(ps) {
            let upper = self.row_at(r - 1, p);
            let lower = if r == 1 { *v } else { self.row_at(r - 2, p) };
            *v = lower * (1.0 - t) + upper * t;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn step(p: f32) -> f32 {
        if p >= 0.2 { 1.0 } else { 0.0 }
    }

    #[test]
    fn batches_equal_single_lookups() {
        let map = |p: f32| p * p * (3.0 - 2.0 * p);
        let table = Prefiltered::new(map);
        let ps: Vec<f32> = (0..300).map(|i| i as f32 / 299.0).collect();
        for s in [0.0, 0.01, 0.0625, 0.2, 0.7, 1.0] {
            let mut batch: Vec<f32> = ps.iter().map(|&p| map(p)).collect();
            table.eval_batch(&ps, s, &mut batch);
            for (&p, &b) in ps.iter().zip(&batch) {
                assert_eq!(b.to_bits(), table.eval(p, s, map).to_bits(), "p {p} s {s}");
            }
        }
    }

    #[test]
    fn the_mean_over_the_surface_is_kept_at_every_spread() {
        let table = Prefiltered::new(step);
        for s in [0.0, 0.03, 0.2, 0.5, 0.8, 1.0] {
            let n = 20_000;
            let mean = (0..n).map(|i| table.eval((i as f32 + 0.5) / n as f32, s, step)).sum::<f32>() / n as f32;
            assert!((mean - 0.8).abs() < 0.003, "spread {s}: mean {mean}");
        }
    }

    #[test]
    fn it_is_the_mapping_when_resolved_and_its_average_when_not() {
        let table = Prefiltered::new(|p: f32| p * p);
        assert_eq!(table.eval(0.3, 0.0, |p| p * p), 0.09);
        for p in [0.01, 0.5, 0.99] {
            assert!((table.eval(p, 1.0, |p| p * p) - 1.0 / 3.0).abs() < 2e-3, "{}", table.eval(p, 1.0, |p| p * p));
        }
        // Continuous in the spread near 0, and monotone in p for a monotone map.
        let near = table.eval(0.7, 1e-4, |p| p * p);
        assert!((near - 0.49).abs() < 1e-3, "{near}");
        let row: Vec<f32> = (0..50).map(|i| table.eval(i as f32 / 49.0, 0.5, |p| p * p)).collect();
        assert!(row.windows(2).all(|w| w[1] >= w[0] - 1e-6));
    }

    #[test]
    fn the_blur_matches_a_direct_average_over_the_gaussian_model() {
        let table = Prefiltered::new(step);
        let (p, s) = (0.3f64, 0.4f64);
        let rho = (1.0 - s * s).sqrt();
        // E[step(Φ(ρ Φ⁻¹(p) + s ε))] = P(ρ Φ⁻¹(p) + s ε ≥ Φ⁻¹(0.2)).
        let expected = 1.0 - phi((phi_inv(0.2) - rho * phi_inv(p)) / s);
        let got = f64::from(table.eval(p as f32, s as f32, step));
        assert!((got - expected).abs() < 0.01, "{got} vs {expected}");
    }
}
