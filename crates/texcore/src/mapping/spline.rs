//! Splines over any attribute vector: the chapter's color splines, which map
//! a scalar (an equalized noise percentage, a marble phase) to a color or to
//! any N surface attributes.

use glam::Vec3;

use crate::color::{linear_to_oklab, oklab_to_linear};

/// How a spline passes between its knots.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Interpolation {
    /// Hold each knot's value up to the next knot: bands.
    Constant,
    /// Straight lines between knots.
    Linear,
    /// Smooth cubic that never overshoots: between two knots every component
    /// stays between their values (Fritsch–Butland tangents).
    #[default]
    MonotoneCubic,
    /// Catmull-Rom cubic through the knots: smoothest, may overshoot.
    CatmullRom,
}

/// A knot: a position along the input and the value there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Knot<const N: usize> {
    /// Where along the input the knot sits.
    pub position: f32,
    /// The attribute vector at that position.
    pub value: [f32; N],
}

/// A spline through knots kept sorted by position. Inputs before the first
/// knot take its value, inputs after the last take the last's.
#[derive(Clone, Debug, PartialEq)]
pub struct Spline<const N: usize> {
    knots: Vec<Knot<N>>,
    /// How values pass between knots.
    pub interpolation: Interpolation,
}

impl<const N: usize> Spline<N> {
    /// A spline through `knots` (sorted here; non-finite positions are dropped).
    #[must_use]
    pub fn new(knots: Vec<Knot<N>>, interpolation: Interpolation) -> Self {
        let mut knots: Vec<Knot<N>> = knots.into_iter().filter(|k| k.position.is_finite()).collect();
        knots.sort_by(|a, b| a.position.total_cmp(&b.position));
        Self { knots, interpolation }
    }

    /// The knots, sorted by position.
    #[must_use]
    pub fn knots(&self) -> &[Knot<N>] {
        &self.knots
    }

    /// Adds a knot where it belongs in the order; returns its index. A
    /// non-finite position is placed at 0.
    pub fn insert(&mut self, mut knot: Knot<N>) -> usize {
        if !knot.position.is_finite() {
            knot.position = 0.0;
        }
        let i = self.knots.partition_point(|k| k.position <= knot.position);
        self.knots.insert(i, knot);
        i
    }

    /// Moves knot `index` to `position`, keeping the order; returns its new
    /// index (or `None` when there is no such knot).
    pub fn move_knot(&mut self, index: usize, position: f32) -> Option<usize> {
        let mut knot = self.remove(index)?;
        knot.position = position;
        Some(self.insert(knot))
    }

    /// Sets the value of knot `index`; false when there is no such knot.
    pub fn set_value(&mut self, index: usize, value: [f32; N]) -> bool {
        match self.knots.get_mut(index) {
            Some(k) => {
                k.value = value;
                true
            }
            None => false,
        }
    }

    /// Removes knot `index` and returns it.
    pub fn remove(&mut self, index: usize) -> Option<Knot<N>> {
        (index < self.knots.len()).then(|| self.knots.remove(index))
    }

    /// The spline's value at `x` (zeros when it has no knots).
    #[must_use]
    pub fn eval(&self, x: f32) -> [f32; N] {
        self.eval_with(x, |i| self.tangent(i))
    }

    /// [`Spline::eval`] with the knots' tangents given by `tangent` (the
    /// cubic interpolations ask for the two around `x`), so a spline
    /// evaluated many times can compute them once.
    #[inline]
    fn eval_with(&self, x: f32, tangent: impl Fn(usize) -> [f32; N]) -> [f32; N] {
        let k = &self.knots;
        match k.len() {
            0 => return [0.0; N],
            1 => return k[0].value,
            _ => {}
        }
        if x.is_nan() || x <= k[0].position {
            return k[0].value; // also NaN
        }
        let last = k.len() - 1;
        if x >= k[last].position {
            return k[last].value;
        }
        // k[i].position <= x < k[i + 1].position
        let i = k.partition_point(|kn| kn.position <= x) - 1;
        let (a, b) = (&k[i], &k[i + 1]);
        let span = b.position - a.position;
        let t = if span > 0.0 { (x - a.position) / span } else { 1.0 };
        match self.interpolation {
            Interpolation::Constant => a.value,
            Interpolation::Linear => std::array::from_fn(|c| a.value[c] + t * (b.value[c] - a.value[c])),
            Interpolation::MonotoneCubic | Interpolation::CatmullRom => {
                let (ma, mb) = (tangent(i), tangent(i + 1));
                let (t2, t3) = (t * t, t * t * t);
                let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
                let h10 = t3 - 2.0 * t2 + t;
                let h01 = -2.0 * t3 + 3.0 * t2;
                let h11 = t3 - t2;
                std::array::from_fn(|c| h00 * a.value[c] + h10 * span * ma[c] + h01 * b.value[c] + h11 * span * mb[c])
            }
        }
    }

    /// Slope of the secant from knot `i` to knot `i + 1`.
    fn secant(&self, i: usize) -> [f32; N] {
        let (a, b) = (&self.knots[i], &self.knots[i + 1]);
        let span = b.position - a.position;
        std::array::from_fn(|c| if span > 0.0 { (b.value[c] - a.value[c]) / span } else { 0.0 })
    }

    /// Every knot's [`Spline::tangent`] (none without two knots, where
    /// evaluation never asks).
    fn tangents(&self) -> Vec<[f32; N]> {
        if self.knots.len() < 2 {
            return Vec::new();
        }
        (0..self.knots.len()).map(|i| self.tangent(i)).collect()
    }

    /// Tangent (dvalue/dposition) at knot `i` for the cubic interpolations.
    fn tangent(&self, i: usize) -> [f32; N] {
        let last = self.knots.len() - 1;
        let before = (i > 0).then(|| self.secant(i - 1));
        let after = (i < last).then(|| self.secant(i));
        match (before, after) {
            (Some(d0), Some(d1)) => match self.interpolation {
                Interpolation::MonotoneCubic => std::array::from_fn(|c| {
                    // Harmonic mean of the secants, zero at extrema: never
                    // more than twice the smaller secant, so no overshoot.
                    if d0[c] * d1[c] > 0.0 { 2.0 * d0[c] * d1[c] / (d0[c] + d1[c]) } else { 0.0 }
                }),
                _ => {
                    let (p, n) = (&self.knots[i - 1], &self.knots[i + 1]);
                    let span = n.position - p.position;
                    std::array::from_fn(|c| if span > 0.0 { (n.value[c] - p.value[c]) / span } else { 0.0 })
                }
            },
            (None, Some(d)) | (Some(d), None) => d,
            (None, None) => [0.0; N],
        }
    }
}

/// Where a color spline blends its colors.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ColorSpace {
    /// Linear RGB: physically additive blends.
    LinearRgb,
    /// Oklab: perceptually even blends, no muddy midpoints.
    #[default]
    Oklab,
}

/// A color spline: knots hold linear RGB colors; blending happens in
/// `space`.
#[derive(Clone, Debug, PartialEq)]
pub struct ColorSpline {
    /// Knots with linear RGB values.
    pub spline: Spline<3>,
    /// Where colors are blended.
    pub space: ColorSpace,
}

impl ColorSpline {
    /// A color spline through `(position, linear RGB)` pairs.
    #[must_use]
    pub fn new(knots: &[(f32, Vec3)], interpolation: Interpolation, space: ColorSpace) -> Self {
        let knots = knots.iter().map(|&(position, c)| Knot { position, value: c.to_array() }).collect();
        Self { spline: Spline::new(knots, interpolation), space }
    }

    /// The spline converted once into its blending space, for evaluation.
    #[must_use]
    pub fn prepare(&self) -> PreparedColorSpline {
        let mut spline = self.spline.clone();
        if self.space == ColorSpace::Oklab {
            for k in &mut spline.knots {
                k.value = linear_to_oklab(Vec3::from_array(k.value)).to_array();
            }
        }
        PreparedColorSpline { tangents: spline.tangents(), spline, space: self.space }
    }
}

/// A [`ColorSpline`] with its knots in the blending space.
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedColorSpline {
    spline: Spline<3>,
    /// The knots' tangents in the blending space, computed once: per
    /// evaluation they cost more than the cubic itself.
    tangents: Vec<[f32; 3]>,
    space: ColorSpace,
}

impl PreparedColorSpline {
    /// The linear RGB color at `x`.
    #[must_use]
    pub fn eval(&self, x: f32) -> Vec3 {
        let v = Vec3::from_array(self.spline.eval_with(x, |i| self.tangents[i]));
        match self.space {
            ColorSpace::LinearRgb => v,
            // Blends in Oklab can leave the RGB gamut slightly; no negative light.
            ColorSpace::Oklab => oklab_to_linear(v).max(Vec3::ZERO),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hash::SplitMix64;

    fn random_spline(rng: &mut SplitMix64, n: usize, interpolation: Interpolation, monotone: bool) -> Spline<2> {
        let mut value = [0.0f32; 2];
        let knots = (0..n)
            .map(|_| {
                let position = rng.range(-1.0, 2.0);
                if monotone {
                    value = [value[0] + rng.range(0.0, 1.0), value[1] - rng.range(0.0, 1.0)];
                } else {
                    value = [rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)];
                }
                Knot { position, value }
            })
            .collect::<Vec<_>>();
        // Monotone data: values must increase with position, so assign after sorting.
        let mut s = Spline::new(knots, interpolation);
        if monotone {
            let mut acc = [0.0f32; 2];
            for k in &mut s.knots {
                acc = [acc[0] + rng.range(0.0, 1.0), acc[1] - rng.range(0.0, 1.0)];
                k.value = acc;
            }
        }
        s
    }

    #[test]
    fn splines_pass_through_their_knots() {
        let mut rng = SplitMix64::new(1);
        for interpolation in
            [Interpolation::Constant, Interpolation::Linear, Interpolation::MonotoneCubic, Interpolation::CatmullRom]
        {
            let s = random_spline(&mut rng, 7, interpolation, false);
            for k in s.knots() {
                let v = s.eval(k.position);
                assert!((v[0] - k.value[0]).abs() < 1e-5 && (v[1] - k.value[1]).abs() < 1e-5, "{interpolation:?}");
            }
        }
    }

    #[test]
    fn tangents_computed_once_give_the_same_bits() {
        let mut rng = SplitMix64::new(3);
        for n in 0..6 {
            for interpolation in [Interpolation::MonotoneCubic, Interpolation::CatmullRom, Interpolation::Linear] {
                let s = random_spline(&mut rng, n, interpolation, false);
                let tangents = s.tangents();
                for i in 0..200 {
                    let x = i as f32 / 50.0 - 1.5;
                    let once = s.eval_with(x, |k| tangents[k]);
                    assert_eq!(
                        once.map(f32::to_bits),
                        s.eval(x).map(f32::to_bits),
                        "{n} knots, {interpolation:?}, {x}"
                    );
                }
            }
        }
    }

    #[test]
    fn monotone_cubic_never_overshoots_on_monotone_data() {
        let mut rng = SplitMix64::new(2);
        for _ in 0..200 {
            let s = random_spline(&mut rng, 6, Interpolation::MonotoneCubic, true);
            let (lo, hi) = (s.knots()[0].position, s.knots()[5].position);
            let mut prev = s.eval(lo);
            for i in 1..=500 {
                let v = s.eval(lo + (hi - lo) * i as f32 / 500.0);
                assert!(v[0] >= prev[0] - 1e-5, "increasing component fell");
                assert!(v[1] <= prev[1] + 1e-5, "decreasing component rose");
                prev = v;
            }
        }
        // Catmull-Rom does overshoot on a step-like data set; monotone does not.
        let step = |interp| {
            Spline::new(
                vec![
                    Knot { position: 0.0, value: [0.0] },
                    Knot { position: 1.0, value: [0.0] },
                    Knot { position: 2.0, value: [1.0] },
                    Knot { position: 3.0, value: [1.0] },
                ],
                interp,
            )
        };
        let max = |s: &Spline<1>| (0..300).map(|i| s.eval(i as f32 / 100.0)[0]).fold(f32::MIN, f32::max);
        assert!(max(&step(Interpolation::CatmullRom)) > 1.0);
        assert!(max(&step(Interpolation::MonotoneCubic)) <= 1.0);
    }

    #[test]
    fn editing_keeps_knots_sorted() {
        let mut s = Spline::<1>::new(vec![], Interpolation::Linear);
        let mut rng = SplitMix64::new(3);
        for _ in 0..50 {
            match rng.next_u64() % 3 {
                0 => {
                    s.insert(Knot { position: rng.range(0.0, 1.0), value: [rng.next_f32()] });
                }
                1 if !s.knots().is_empty() => {
                    let i = (rng.next_u64() as usize) % s.knots().len();
                    let new = s.move_knot(i, rng.range(-0.5, 1.5)).unwrap();
                    assert!(new < s.knots().len());
                }
                _ if !s.knots().is_empty() => {
                    let i = (rng.next_u64() as usize) % s.knots().len();
                    assert!(s.remove(i).is_some());
                }
                _ => {}
            }
            assert!(s.knots().windows(2).all(|w| w[0].position <= w[1].position));
        }
        assert!(s.remove(999).is_none());
        assert!(s.move_knot(999, 0.0).is_none());
    }

    #[test]
    fn ends_clamp_and_empty_spline_is_zero() {
        let s = Spline::new(
            vec![Knot { position: 0.2, value: [1.0] }, Knot { position: 0.8, value: [3.0] }],
            Interpolation::CatmullRom,
        );
        assert_eq!(s.eval(-5.0), [1.0]);
        assert_eq!(s.eval(5.0), [3.0]);
        assert_eq!(s.eval(f32::NAN), [1.0]);
        assert_eq!(Spline::<2>::new(vec![], Interpolation::Linear).eval(0.5), [0.0, 0.0]);
    }

    #[test]
    fn oklab_color_spline_hits_knots_and_blends_perceptually() {
        let knots = [(0.0, Vec3::new(1.0, 0.0, 0.0)), (1.0, Vec3::new(0.0, 0.0, 1.0))];
        let lab = ColorSpline::new(&knots, Interpolation::Linear, ColorSpace::Oklab).prepare();
        let rgb = ColorSpline::new(&knots, Interpolation::Linear, ColorSpace::LinearRgb).prepare();
        assert!((lab.eval(0.0) - knots[0].1).abs().max_element() < 1e-4);
        assert!((lab.eval(1.0) - knots[1].1).abs().max_element() < 1e-4);
        // Blending in Oklab moves perceived lightness evenly from one knot to
        // the other; blending in linear RGB does not.
        let lightness = |c: Vec3| linear_to_oklab(c).x;
        let (l0, l1) = (lightness(knots[0].1), lightness(knots[1].1));
        let mut rgb_deviation = 0.0f32;
        for t in [0.25, 0.5, 0.75] {
            let even = l0 + t * (l1 - l0);
            assert!((lightness(lab.eval(t)) - even).abs() < 1e-3, "Oklab at {t}");
            rgb_deviation = rgb_deviation.max((lightness(rgb.eval(t)) - even).abs());
        }
        assert!(rgb_deviation > 0.01);
    }
}
