use std::collections::BTreeSet;

use super::*;
use crate::material::{Edit, Layer};
use crate::param::ParamValue;

const DIM: usize = 6;
const GALLERY: usize = 9;
const PICKS: usize = 3;

/// The simulated user's taste: a hidden target with correlated
/// parameters. Moving genes 0 and 1 together costs little (they are
/// correlated: the user only cares about their difference and the rest);
/// every other direction costs a lot.
struct User {
    target: Vec<f64>,
}

fn flat_axis() -> Vec<f64> {
    let mut f = vec![0.0; DIM];
    f[0] = std::f64::consts::FRAC_1_SQRT_2;
    f[1] = std::f64::consts::FRAC_1_SQRT_2;
    f
}

impl User {
    fn new(rng: &mut SplitMix64) -> Self {
        Self { target: (0..DIM).map(|_| 0.25 + 0.5 * rng.next_f64()).collect() }
    }

    /// Distance to the target under the user's metric A = 40 (I − f fᵀ) + f fᵀ.
    fn distance(&self, x: &[f64]) -> f64 {
        let d: Vec<f64> = x.iter().zip(&self.target).map(|(a, b)| a - b).collect();
        let f = flat_axis();
        let along: f64 = d.iter().zip(&f).map(|(a, b)| a * b).sum();
        let all: f64 = d.iter().map(|a| a * a).sum();
        (40.0 * (all - along * along) + along * along).sqrt()
    }

    /// Picks the best few of a gallery, best first.
    fn pick(&self, gallery: &[Vec<f64>]) -> Vec<usize> {
        let mut order: Vec<usize> = (0..gallery.len()).collect();
        order.sort_by(|&a, &b| self.distance(&gallery[a]).total_cmp(&self.distance(&gallery[b])));
        order.truncate(PICKS);
        order
    }
}

/// Generations until the search mean is within `goal` of the target.
fn evolution_generations(seed: u64, goal: f64) -> (usize, Search) {
    let mut rng = SplitMix64::new(seed);
    let user = User::new(&mut rng);
    let mut search = Search::new(vec![0.5; DIM], 0.25);
    for generation in 1..=300 {
        let gallery: Vec<Vec<f64>> = (0..GALLERY).map(|_| search.sample(&mut rng)).collect();
        let picks: Vec<Vec<f64>> = user.pick(&gallery).into_iter().map(|i| gallery[i].clone()).collect();
        search.update(&picks);
        if user.distance(&search.mean) < goal {
            return (generation, search);
        }
    }
    (300, search)
}

/// Generations until random search (uniform galleries) has shown a variant
/// within `goal`.
fn random_generations(seed: u64, goal: f64) -> usize {
    let mut rng = SplitMix64::new(seed);
    let user = User::new(&mut rng);
    for generation in 1..=300 {
        for _ in 0..GALLERY {
            let x: Vec<f64> = (0..DIM).map(|_| rng.next_f64()).collect();
            if user.distance(&x) < goal {
                return generation;
            }
        }
    }
    300
}

#[test]
fn the_mean_approaches_the_target_much_faster_than_random_search() {
    let goal = 0.25;
    let (mut ours, mut theirs) = (0, 0);
    for seed in 1..=6 {
        ours += evolution_generations(seed, goal).0;
        theirs += random_generations(seed, goal);
    }
    assert!(ours * 3 < theirs, "evolution {ours} generations vs random search {theirs} over 6 seeds");
}

#[test]
fn the_learned_covariance_aligns_with_the_correlation() {
    let mut aligned = 0;
    for seed in 1..=5 {
        let mut rng = SplitMix64::new(100 + seed);
        let user = User::new(&mut rng);
        let mut search = Search::new(vec![0.5; DIM], 0.25);
        for _ in 0..60 {
            let gallery: Vec<Vec<f64>> = (0..GALLERY).map(|_| search.sample(&mut rng)).collect();
            let picks: Vec<Vec<f64>> = user.pick(&gallery).into_iter().map(|i| gallery[i].clone()).collect();
            search.update(&picks);
        }
        let axis = search.covariance.principal_axis();
        let cos: f64 = axis.iter().zip(flat_axis()).map(|(a, b)| a * b).sum::<f64>().abs();
        if cos > 0.8 {
            aligned += 1;
        }
    }
    assert!(aligned >= 4, "the covariance's long axis follows the correlated direction in {aligned} of 5 runs");
}

#[test]
fn the_step_size_adapts() {
    let mut rng = SplitMix64::new(7);
    // Picks consistently far out in one direction widen the step.
    let mut s = Search::new(vec![0.5; DIM], 0.1);
    for _ in 0..10 {
        let far: Vec<Vec<f64>> = (0..PICKS).map(|_| s.mean.iter().map(|m| m + 0.3).collect()).collect();
        s.update(&far);
    }
    assert!(s.sigma > 0.1, "sigma {}", s.sigma);
    // Picks that agree with the mean (random, no direction) narrow it.
    let mut s = Search::new(vec![0.5; DIM], 0.3);
    for _ in 0..30 {
        let near: Vec<Vec<f64>> =
            (0..PICKS).map(|_| s.mean.iter().map(|m| m + 0.01 * rng.next_gaussian()).collect()).collect();
        s.update(&near);
    }
    assert!(s.sigma < 0.3, "sigma {}", s.sigma);
}

fn material() -> Material {
    Material {
        layers: vec![Layer::new("noise_color").unwrap(), Layer::new("weathering").unwrap()],
        ..Material::default()
    }
}

/// A cheap judge: the genes' material's params as the fingerprint;
/// "degenerate" when the noise color's blend is below 0.3.
fn judge(m: &Material) -> Judgement {
    let blend = match m.layers[0].params.get("blend") {
        Some(ParamValue::Float(b)) => *b,
        _ => 1.0,
    };
    if blend < 0.3 {
        return None;
    }
    let genome = Genome::new(m, &BTreeSet::new());
    Some(genome.encode(m).into_iter().map(|g| g as f32).collect())
}

#[test]
fn locked_parameters_never_change_and_degenerate_candidates_are_never_shown() {
    let base = material();
    let locks: BTreeSet<(usize, String)> =
        [(0, "scale".to_string()), (1, "alpha".to_string()), (0, "color".to_string())].into();
    let mut e = Evolution::new(&base, &locks, GALLERY, 3, &mut judge);
    for round in 0..8 {
        if round == 5 {
            assert!(e.branch(1, 0, &mut judge), "branching from an earlier variant");
        } else {
            e.advance(&[0, 2, 1], &mut judge);
        }
    }
    assert_eq!(e.generations().len(), 9, "every generation is kept");
    assert_eq!(e.generations()[6].branched_from, Some((1, 0)));
    for g in e.generations() {
        assert!(!g.variants.is_empty());
        for v in &g.variants {
            for (layer, param) in &locks {
                assert_eq!(
                    v.material.layers[*layer].params.get(param),
                    base.layers[*layer].params.get(param),
                    "{param} is locked"
                );
            }
            assert!(judge(&v.material).is_some(), "a degenerate variant was shown");
        }
        // Variants in one gallery are distinct.
        for (i, a) in g.variants.iter().enumerate() {
            for b in &g.variants[i + 1..] {
                assert_ne!(judge(&a.material), judge(&b.material));
            }
        }
    }
}

#[test]
fn color_spline_knots_are_genes() {
    let m = material();
    let spline = |m: &Material| match m.layers[0].params.get("colors") {
        Some(ParamValue::Spline(c)) => c.clone(),
        other => panic!("colors is {other:?}"),
    };
    let knots = spline(&m).spline.knots().len();
    let genome = Genome::new(&m, &BTreeSet::new());
    let locked = Genome::new(&m, &[(0, "colors".to_string())].into());
    assert_eq!(genome.len() - locked.len(), 3 * knots, "three Oklab genes per knot");
    // Moving every gene moves every knot's color; positions and count stay.
    let genes: Vec<f64> = genome.encode(&m).iter().map(|g| (g + 0.1).min(1.0)).collect();
    let (before, after) = (spline(&m), spline(&genome.decode(&genes)));
    assert_eq!(after.spline.knots().len(), knots);
    for (a, b) in before.spline.knots().iter().zip(after.spline.knots()) {
        assert_eq!(a.position, b.position);
        assert_ne!(a.value, b.value);
    }
}

#[test]
fn genomes_round_trip() {
    let m = material();
    let genome = Genome::new(&m, &BTreeSet::new());
    let genes = genome.encode(&m);
    assert_eq!(genes.len(), genome.len());
    let back = genome.decode(&genes);
    assert_eq!(genome.encode(&back).iter().zip(&genes).filter(|(a, b)| (*a - *b).abs() > 1e-3).count(), 0);
}

#[test]
fn thumbnails_judge_constant_images_degenerate() {
    let mut judge = thumbnail_judge(12);
    let mut black = Material { layers: vec![Layer::new("solid_fade").unwrap()], ..Material::default() };
    black.layers[0].params.set("color", ParamValue::Color(glam::Vec3::ZERO));
    black.preview = Some(crate::shape::Geometry::Plane);
    assert!(judge(&black).is_none());
    assert!(judge(&Material { layers: vec![Layer::new("checker_tiles").unwrap()], ..Material::default() }).is_some());
}

#[test]
fn every_variant_keeps_every_value_inside_its_range_and_limits() {
    // Every parameter of every texture free, many generations: no value may
    // leave its hard limits or even its suggested range (the preset check
    // would flag it when saved).
    let base = Material {
        layers: crate::texture::registry().iter().filter_map(|t| Layer::new(t.id())).collect(),
        ..Material::default()
    };
    let mut accept_all = |m: &Material| {
        let genome = Genome::new(m, &BTreeSet::new());
        Some(genome.encode(m).into_iter().map(|g| g as f32).collect())
    };
    let mut e = Evolution::new(&base, &BTreeSet::new(), GALLERY, 11, &mut accept_all);
    for _ in 0..6 {
        e.advance(&[2, 0], &mut accept_all);
    }
    for g in e.generations() {
        for v in &g.variants {
            for layer in &v.material.layers {
                let t = crate::texture::find_texture(&layer.texture).unwrap();
                for spec in t.params() {
                    let value = layer.params.get(spec.id).unwrap();
                    assert_eq!(spec.check(value), Ok(None), "{}.{} = {value}", t.id(), spec.id);
                }
            }
        }
    }
}

#[test]
fn keyed_parameters_are_not_genes() {
    // An animated parameter follows its keys: a gene for it would change
    // nothing on screen, so evolution leaves it out like a locked one.
    let mut m = material();
    let genome = Genome::new(&m, &BTreeSet::new());
    m.layers[0].params.key("scale", 0.0, ParamValue::Float(0.5));
    let keyed = Genome::new(&m, &BTreeSet::new());
    let locked = Genome::new(&material(), &[(0, "scale".to_string())].into());
    assert_eq!(genome.len() - keyed.len(), 1);
    assert_eq!(keyed.len(), locked.len());
}

#[test]
fn genes_set_values_as_drawn_so_a_joint_shape_never_moves_the_slopes_beside_it() {
    // Each gene is its own value: decoding the shape must not reset the
    // slopes to the shape's, nor a slope turn the shape to "custom".
    let mut m = Material { layers: vec![Layer::new("checker_tiles").unwrap()], ..Material::default() };
    let lipped = ParamValue::Choice(4);
    m.layers[0].set_param("profile", lipped.clone(), Edit::Replace).unwrap();
    m.layers[0].set_param("top_slope", ParamValue::Float(0.5), Edit::Drawn).unwrap();
    let genome = Genome::new(&m, &BTreeSet::new());
    let back = genome.decode(&genome.encode(&m));
    assert_eq!(back.layers[0].params.get("profile"), Some(&lipped));
    match back.layers[0].params.get("top_slope") {
        Some(&ParamValue::Float(v)) => assert!((v - 0.5).abs() < 1e-4, "top slope {v}"),
        other => panic!("top slope {other:?}"),
    }
}
