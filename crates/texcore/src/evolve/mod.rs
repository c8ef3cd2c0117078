//! Texture evolution, the chapter's "most important tool" for texture
//! users: instead of juggling thirty sliders, the user looks at a gallery of
//! variants and picks what they like; the next gallery is drawn from what
//! the picks taught. Every generation is kept, and evolution can branch
//! from any earlier variant.

mod genome;
mod search;
#[cfg(test)]
mod tests;

use std::collections::BTreeSet;

pub use genome::Genome;
pub use search::{Search, SymMatrix};

use crate::material::Material;
use glam::Vec3;

use crate::hash::SplitMix64;
use crate::shading::ShadingContext;
use crate::shape::Geometry;

/// One variant in a gallery.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    /// Its genes.
    pub genes: Vec<f64>,
    /// Its material.
    pub material: Material,
}

/// One gallery and what the user picked from it.
#[derive(Clone, Debug, PartialEq)]
pub struct Generation {
    /// The (generation, variant) it was branched from, if not the previous one.
    pub branched_from: Option<(usize, usize)>,
    /// The variants shown.
    pub variants: Vec<Variant>,
    /// The picks, best first.
    pub picks: Vec<usize>,
}

/// What a judge says of a candidate: None for a degenerate one (say, a
/// constant image), else a fingerprint (a thumbnail's pixels) to compare
/// with the others.
pub type Judgement = Option<Vec<f32>>;

/// Mean absolute difference below which two fingerprints count as the same.
pub const SAME: f32 = 0.01;

/// A judge that shades `size` × `size` points of the material's preview
/// shape (unlit, so a highlight cannot hide a blank surface): degenerate
/// when color and emission are nearly constant, else those colors are the
/// fingerprint.
pub fn thumbnail_judge(size: usize) -> impl FnMut(&Material) -> Judgement {
    move |m: &Material| {
        let n = size.max(2);
        let plane = m.preview == Some(Geometry::Plane);
        let ctxs: Vec<ShadingContext> = (0..n * n)
            .map(|i| {
                let (u, v) = ((i % n) as f32 + 0.5, (i / n) as f32 + 0.5);
                let (x, y) = (2.0 * u / n as f32 - 1.0, 2.0 * v / n as f32 - 1.0);
                if plane {
                    ShadingContext::at(Vec3::new(x, y, 0.0), Vec3::Z)
                } else {
                    // Points over the front of the unit sphere, as the preview sees it.
                    let p = Vec3::new(x * 0.9, -(1.0 - (0.81 * (x * x + y * y)).min(1.0)).sqrt(), y * 0.9).normalize();
                    ShadingContext::at(p, p)
                }
            })
            .collect();
        // Provisional equalization tables: judging must not wait for 250,000
        // samples per candidate.
        let (prepared, _) = crate::equalize::with_provisional_tables(|| m.prepare());
        let colors: Vec<Vec3> = prepared.shade_batch(&ctxs).iter().map(|s| s.color + s.emission).collect();
        let lum: Vec<f32> = colors.iter().map(|c| c.dot(Vec3::new(0.2126, 0.7152, 0.0722))).collect();
        let mean = lum.iter().sum::<f32>() / lum.len() as f32;
        let spread = (lum.iter().map(|l| (l - mean).powi(2)).sum::<f32>() / lum.len() as f32).sqrt();
        (spread > 0.005).then(|| colors.iter().flat_map(|c| c.to_array()).collect())
    }
}

/// Evolution of a material through galleries.
pub struct Evolution {
    genome: Genome,
    /// The search (public so UIs can show its step size).
    pub search: Search,
    rng: SplitMix64,
    generations: Vec<Generation>,
    gallery: usize,
}

/// Draws per gallery slot before giving the slot up.
const TRIES: usize = 24;

impl Evolution {
    /// Starts from `material` with `gallery` variants per generation;
    /// parameters in `locks` never change.
    pub fn new(
        material: &Material,
        locks: &BTreeSet<(usize, String)>,
        gallery: usize,
        seed: u64,
        judge: &mut dyn FnMut(&Material) -> Judgement,
    ) -> Self {
        let genome = Genome::new(material, locks);
        let mean = genome.encode(material);
        let mut e = Self {
            genome,
            search: Search::new(mean, 0.25),
            rng: SplitMix64::new(seed),
            generations: Vec::new(),
            gallery: gallery.max(2),
        };
        let variants = e.draw(judge);
        e.generations.push(Generation { branched_from: None, variants, picks: Vec::new() });
        e
    }

    /// Every generation so far.
    #[must_use]
    pub fn generations(&self) -> &[Generation] {
        &self.generations
    }

    /// The gallery on screen.
    #[must_use]
    pub fn current(&self) -> &Generation {
        &self.generations[self.generations.len() - 1]
    }

    /// The genome (for decoding genes).
    #[must_use]
    pub fn genome(&self) -> &Genome {
        &self.genome
    }

    /// A gallery of distinct, non-degenerate candidates.
    fn draw(&mut self, judge: &mut dyn FnMut(&Material) -> Judgement) -> Vec<Variant> {
        let mut variants: Vec<Variant> = Vec::with_capacity(self.gallery);
        let mut prints: Vec<Vec<f32>> = Vec::with_capacity(self.gallery);
        for _ in 0..self.gallery {
            for _ in 0..TRIES {
                let genes = self.search.sample(&mut self.rng);
                let material = self.genome.decode(&genes);
                let Some(print) = judge(&material) else { continue };
                let distinct = prints.iter().all(|p| {
                    let n = p.len().min(print.len()).max(1);
                    p.iter().zip(&print).map(|(a, b)| (a - b).abs()).sum::<f32>() / n as f32 >= SAME
                });
                if distinct {
                    variants.push(Variant { genes, material });
                    prints.push(print);
                    break;
                }
            }
        }
        variants
    }

    /// Learns from `picks` (indices into the current gallery, best first)
    /// and draws the next gallery.
    pub fn advance(&mut self, picks: &[usize], judge: &mut dyn FnMut(&Material) -> Judgement) {
        let current = self.generations.len() - 1;
        let chosen: Vec<Vec<f64>> =
            picks.iter().filter_map(|&i| self.generations[current].variants.get(i).map(|v| v.genes.clone())).collect();
        self.generations[current].picks = picks.to_vec();
        self.search.update(&chosen);
        let variants = self.draw(judge);
        self.generations.push(Generation { branched_from: None, variants, picks: Vec::new() });
    }

    /// Starts a new gallery around variant `variant` of generation
    /// `generation` (an earlier one, to explore another branch).
    pub fn branch(&mut self, generation: usize, variant: usize, judge: &mut dyn FnMut(&Material) -> Judgement) -> bool {
        let Some(v) = self.generations.get(generation).and_then(|g| g.variants.get(variant)) else { return false };
        self.search.recentre(v.genes.clone());
        let variants = self.draw(judge);
        self.generations.push(Generation { branched_from: Some((generation, variant)), variants, picks: Vec::new() });
        true
    }
}
