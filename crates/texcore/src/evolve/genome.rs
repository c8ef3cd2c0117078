//! A material's unlocked parameters as a vector of genes in the normalized
//! space: each number's suggested range maps to [0, 1]; choices and
//! switches are discrete genes (the index by which band of [0, 1] the gene
//! falls in); colors are three genes in Oklab, a perceptual space, so equal
//! steps look equally different; levels are four genes; a color spline is
//! three Oklab genes per knot (the knots keep their positions and count).

use std::collections::BTreeSet;

use glam::Vec3;

use crate::color::{linear_to_oklab, oklab_to_linear};
use crate::material::{Edit, Material};
use crate::param::{ParamKind, ParamValue};
use crate::texture::find_texture;

#[derive(Clone, Debug, PartialEq)]
enum Kind {
    Number,
    Discrete(usize),
    Color,
    Levels,
    /// A color spline with this many knots.
    Spline(usize),
}

#[derive(Clone, Debug, PartialEq)]
struct Gene {
    layer: usize,
    param: &'static str,
    kind: Kind,
}

/// The map between a material and its gene vector.
#[derive(Clone, Debug, PartialEq)]
pub struct Genome {
    genes: Vec<Gene>,
    base: Material,
    len: usize,
}

/// Oklab a and b span about ±0.4 for displayable colors.
const AB: f64 = 0.4;

impl Genome {
    /// The genome of `material`'s parameters, leaving out every (layer,
    /// parameter) in `locks`.
    #[must_use]
    pub fn new(material: &Material, locks: &BTreeSet<(usize, String)>) -> Self {
        let mut genes = Vec::new();
        let mut len = 0;
        for (i, spec) in material.free_params(locks) {
            let layer = &material.layers[i];
            let kind = match spec.kind {
                ParamKind::Float | ParamKind::Int => Kind::Number,
                ParamKind::Bool => Kind::Discrete(2),
                ParamKind::Choice(o) => Kind::Discrete(o.len().max(1)),
                ParamKind::Color => Kind::Color,
                ParamKind::Levels => Kind::Levels,
                ParamKind::ColorSpline => match layer.params.get(spec.id).unwrap_or(&spec.default) {
                    ParamValue::Spline(c) if !c.spline.knots().is_empty() => Kind::Spline(c.spline.knots().len()),
                    _ => continue,
                },
                // Not free (see Material::free_params).
                ParamKind::File => continue,
            };
            len += match kind {
                Kind::Color => 3,
                Kind::Levels => 4,
                Kind::Spline(knots) => 3 * knots,
                _ => 1,
            };
            genes.push(Gene { layer: i, param: spec.id, kind });
        }
        Self { genes, base: material.clone(), len }
    }

    /// Number of genes.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is nothing to evolve.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    fn spec(&self, g: &Gene) -> Option<&'static crate::param::ParamSpec> {
        find_texture(&self.base.layers[g.layer].texture)?.params().iter().find(|s| s.id == g.param)
    }

    /// The genes of `material` (which must have the base's layers).
    #[must_use]
    pub fn encode(&self, material: &Material) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.len);
        for g in &self.genes {
            let Some(spec) = self.spec(g) else { continue };
            let v = material.layers[g.layer].params.get(g.param).cloned().unwrap_or_else(|| spec.default.clone());
            match (&g.kind, v) {
                (Kind::Number, v) => out.push(f64::from(spec.to_unit(&v).unwrap_or(0.5))),
                (Kind::Discrete(n), ParamValue::Choice(i)) => out.push((i as f64 + 0.5) / *n as f64),
                (Kind::Discrete(_), ParamValue::Bool(b)) => out.push(if b { 0.75 } else { 0.25 }),
                (Kind::Color, ParamValue::Color(c)) => out.extend(color_genes(c)),
                (Kind::Levels, ParamValue::Levels(l)) => out.extend(l.map(f64::from)),
                (Kind::Spline(knots), ParamValue::Spline(c)) => {
                    let colors = c.spline.knots().iter().map(|k| color_genes(Vec3::from_array(k.value)));
                    // A spline edited to another knot count pads or drops.
                    out.extend(colors.chain(std::iter::repeat([0.5; 3])).take(*knots).flatten());
                }
                (Kind::Color, _) => out.extend([0.5; 3]),
                (Kind::Levels, _) => out.extend([0.25, 0.5, 0.75, 1.0]),
                (Kind::Spline(knots), _) => out.extend(std::iter::repeat_n(0.5, 3 * knots)),
                _ => out.push(0.5),
            }
        }
        out
    }

    /// The material with these genes (locked parameters as in the base).
    #[must_use]
    pub fn decode(&self, genes: &[f64]) -> Material {
        let mut m = self.base.clone();
        let mut k = 0;
        let mut next = |count: usize| {
            let s = &genes[k.min(genes.len())..(k + count).min(genes.len())];
            k += count;
            s.to_vec()
        };
        for g in &self.genes {
            let Some(spec) = self.spec(g) else { continue };
            let value = match &g.kind {
                // Inside the suggested range: a variant is a proposal, and a
                // proposal the preset check would flag is not a good one.
                Kind::Number => next(1).first().and_then(|&u| spec.from_unit(u.clamp(0.0, 1.0) as f32)),
                Kind::Discrete(n) => next(1).first().map(|&u| {
                    let i = ((u * *n as f64).floor().max(0.0) as usize).min(n - 1);
                    if spec.kind == ParamKind::Bool { ParamValue::Bool(i == 1) } else { ParamValue::Choice(i) }
                }),
                Kind::Color => {
                    let v = next(3);
                    (v.len() == 3).then(|| ParamValue::Color(genes_color(&v)))
                }
                Kind::Spline(knots) => {
                    let v = next(3 * knots);
                    match m.layers[g.layer].params.get(g.param).unwrap_or(&spec.default) {
                        ParamValue::Spline(c) if v.len() == 3 * knots => {
                            let mut c = c.clone();
                            for (i, genes) in v.chunks(3).enumerate() {
                                c.spline.set_value(i, genes_color(genes).to_array());
                            }
                            Some(ParamValue::Spline(c))
                        }
                        _ => None,
                    }
                }
                Kind::Levels => {
                    let v = next(4);
                    (v.len() == 4).then(|| {
                        let mut l = [v[0], v[1], v[2], v[3]].map(|x| x.clamp(0.0, 1.0) as f32);
                        l.sort_by(f32::total_cmp);
                        ParamValue::Levels(l)
                    })
                }
            };
            // A value the parameter cannot take (none should come from
            // genes, which stay in the unit interval) leaves it as it was.
            if let Some(v) = value {
                let _ = m.layers[g.layer].set_param(g.param, v, Edit::Drawn);
            }
        }
        m
    }
}

/// A color's three genes: Oklab lightness, and a and b spread over [0, 1].
fn color_genes(c: Vec3) -> [f64; 3] {
    let lab = linear_to_oklab(c.max(Vec3::ZERO));
    [f64::from(lab.x), (f64::from(lab.y) + AB) / (2.0 * AB), (f64::from(lab.z) + AB) / (2.0 * AB)]
}

/// The displayable color of three genes.
fn genes_color(v: &[f64]) -> Vec3 {
    let lab = Vec3::new(v[0].clamp(0.0, 1.0) as f32, (v[1] * 2.0 * AB - AB) as f32, (v[2] * 2.0 * AB - AB) as f32);
    oklab_to_linear(lab).clamp(Vec3::ZERO, Vec3::ONE)
}
