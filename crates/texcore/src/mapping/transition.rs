//! The chapter's four-level transition mapping (Fig. 6.2): a scalar becomes
//! 0 below T1, rises across T1, stays 1 between the transitions and falls
//! across T2. Setting begin = end gives a step; moving the levels gives
//! gradients, steps and band-pass shapes.

crate::choice::choice! {
    /// The shape of each rise and fall.
    #[derive(Default)]
    pub enum Ramp {
        /// Smoothstep ramps, 3t² − 2t³: no kinks at the levels.
        #[default]
        Smooth = "smooth",
        /// Straight ramps.
        Linear = "linear",
    }
}

/// Four levels, in the units of the mapped scalar (equalized percentages in
/// the noise textures). Levels out of order are taken in order: each level
/// is raised to at least the one before it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    /// Where the first rise begins (output still 0).
    pub t1_begin: f32,
    /// Where the first rise ends (output 1).
    pub t1_end: f32,
    /// Where the fall begins (output still 1).
    pub t2_begin: f32,
    /// Where the fall ends (output 0).
    pub t2_end: f32,
    /// Shape of the ramps.
    pub ramp: Ramp,
}

impl Default for Transition {
    /// A single rise across the middle, no fall: 0.3 → 0.7.
    fn default() -> Self {
        Self { t1_begin: 0.3, t1_end: 0.7, t2_begin: 2.0, t2_end: 2.0, ramp: Ramp::Smooth }
    }
}

/// 0 below `lo`, 1 from `hi` on, the ramp between; with its derivative.
/// Everything is computed and then selected, so loops over it have no
/// branches (a zero span divides to inf or NaN, which is never selected).
#[inline(always)]
fn ramp_at(ramp: Ramp, x: f32, lo: f32, hi: f32) -> (f32, f32) {
    let span = hi - lo;
    let t = (x - lo) / span;
    let inside = match ramp {
        Ramp::Linear => (t, 1.0 / span),
        Ramp::Smooth => (t * t * (3.0 - 2.0 * t), 6.0 * t * (1.0 - t) / span),
    };
    let below = x < lo;
    let above = x >= hi;
    let value = if below {
        0.0
    } else if above {
        1.0
    } else {
        inside.0
    };
    let slope = if below || above { 0.0 } else { inside.1 };
    (value, slope)
}

impl Transition {
    /// The levels in order (each at least the previous).
    #[must_use]
    pub fn ordered_levels(&self) -> [f32; 4] {
        let a = self.t1_begin;
        let b = self.t1_end.max(a);
        let c = self.t2_begin.max(b);
        let d = self.t2_end.max(c);
        [a, b, c, d]
    }

    /// Output (0 to 1) at `x`, and its derivative with respect to `x` (for
    /// bump mapping through the mapping). At a step the derivative is 0.
    ///
    /// ```
    /// use texcore::{Ramp, Transition};
    /// let band = Transition { t1_begin: 0.2, t1_end: 0.2, t2_begin: 0.8, t2_end: 0.8, ramp: Ramp::Linear };
    /// assert_eq!(band.eval(0.1).0, 0.0);
    /// assert_eq!(band.eval(0.5).0, 1.0);
    /// assert_eq!(band.eval(0.9).0, 0.0);
    /// ```
    #[must_use]
    pub fn eval(&self, x: f32) -> (f32, f32) {
        let [a, b, c, d] = self.ordered_levels();
        let rise = ramp_at(self.ramp, x, a, b);
        let fall = ramp_at(self.ramp, x, c, d);
        (rise.0 - fall.0, rise.1 - fall.1)
    }

    /// [`Transition::eval`]'s output (not its derivative) at every `x[i]`
    /// into `out[i]`, the same bits, in one branch-free loop (noise makes
    /// the branches of per-value calls unpredictable).
    ///
    /// # Panics
    /// When the slices differ in length.
    pub fn eval_batch(&self, x: &[f32], out: &mut [f32]) {
        assert_eq!(x.len(), out.len(), "one output per value");
        let [a, b, c, d] = self.ordered_levels();
        // One loop per ramp shape, so the loop body has no match.
        match self.ramp {
            Ramp::Linear => {
                for (o, &x) in out.iter_mut().zip(x) {
                    *o = ramp_at(Ramp::Linear, x, a, b).0 - ramp_at(Ramp::Linear, x, c, d).0;
                }
            }
            Ramp::Smooth => {
                for (o, &x) in out.iter_mut().zip(x) {
                    *o = ramp_at(Ramp::Smooth, x, a, b).0 - ramp_at(Ramp::Smooth, x, c, d).0;
                }
            }
        }
    }

    /// The curve as `points` (x, y) pairs over [x_min, x_max], with the
    /// levels themselves included so steps plot as vertical edges.
    #[must_use]
    pub fn curve(&self, x_min: f32, x_max: f32, points: usize) -> Vec<[f32; 2]> {
        let n = points.max(2);
        let mut xs: Vec<f32> = (0..n).map(|i| x_min + (x_max - x_min) * i as f32 / (n - 1) as f32).collect();
        for level in self.ordered_levels() {
            if level > x_min && level < x_max {
                // Just before and at each level, so a step shows as an edge.
                xs.push(level - (x_max - x_min) * 1e-5);
                xs.push(level);
            }
        }
        xs.sort_by(f32::total_cmp);
        xs.into_iter().map(|x| [x, self.eval(x).0]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn levels(a: f32, b: f32, c: f32, d: f32, ramp: Ramp) -> Transition {
        Transition { t1_begin: a, t1_end: b, t2_begin: c, t2_end: d, ramp }
    }

    #[test]
    fn values_at_and_between_the_four_levels() {
        for ramp in [Ramp::Linear, Ramp::Smooth] {
            let t = levels(0.2, 0.4, 0.6, 0.9, ramp);
            let v = |x: f32| t.eval(x).0;
            assert_eq!(v(0.0), 0.0);
            assert_eq!(v(0.2), 0.0);
            assert!((v(0.3) - 0.5).abs() < 1e-6, "midpoint of the rise");
            assert_eq!(v(0.4), 1.0);
            assert_eq!(v(0.5), 1.0);
            assert_eq!(v(0.6), 1.0);
            assert!((v(0.75) - 0.5).abs() < 1e-6, "midpoint of the fall");
            assert_eq!(v(0.9), 0.0);
            assert_eq!(v(1.0), 0.0);
        }
        let lin = levels(0.0, 1.0, 2.0, 3.0, Ramp::Linear);
        assert!((lin.eval(0.25).0 - 0.25).abs() < 1e-6);
        let smooth = levels(0.0, 1.0, 2.0, 3.0, Ramp::Smooth);
        assert!((smooth.eval(0.25).0 - 0.15625).abs() < 1e-6);
    }

    #[test]
    fn batch_gives_the_per_value_bits() {
        let xs: Vec<f32> = (-10..=110).map(|i| i as f32 / 100.0).chain([f32::NAN, 0.5, 0.25, 0.75]).collect();
        for ramp in [Ramp::Linear, Ramp::Smooth] {
            // Ordinary levels, steps (zero spans) and levels out of order.
            for t in [
                levels(0.2, 0.4, 0.6, 0.9, ramp),
                levels(0.5, 0.5, 0.75, 0.75, ramp),
                levels(0.7, 0.3, 0.25, 1.0, ramp),
            ] {
                let mut out = vec![0.0; xs.len()];
                t.eval_batch(&xs, &mut out);
                for (&x, o) in xs.iter().zip(out) {
                    assert_eq!(o.to_bits(), t.eval(x).0.to_bits(), "{t:?} at {x}");
                }
            }
        }
    }

    #[test]
    fn begin_equal_to_end_is_a_step() {
        let t = levels(0.5, 0.5, 2.0, 2.0, Ramp::Smooth);
        assert_eq!(t.eval(0.499_99).0, 0.0);
        assert_eq!(t.eval(0.5).0, 1.0);
        assert_eq!(t.eval(0.5).1, 0.0);
    }

    #[test]
    fn derivative_matches_differences_and_levels_are_ordered() {
        let t = levels(0.1, 0.35, 0.6, 0.95, Ramp::Smooth);
        for i in 1..100 {
            let x = i as f32 / 100.0 + 0.0031;
            let h = 1e-3;
            let fd = (t.eval(x + h).0 - t.eval(x - h).0) / (2.0 * h);
            assert!((fd - t.eval(x).1).abs() < 0.05, "x = {x}");
        }
        let messy = levels(0.8, 0.2, 0.1, 0.9, Ramp::Linear);
        assert_eq!(messy.ordered_levels(), [0.8, 0.8, 0.8, 0.9]);
    }

    #[test]
    fn curve_shows_steps_as_edges() {
        let t = levels(0.5, 0.5, 2.0, 2.0, Ramp::Linear);
        let c = t.curve(0.0, 1.0, 11);
        assert!(c.windows(2).all(|w| w[0][0] <= w[1][0]));
        let i = c.iter().position(|p| p[0] == 0.5).unwrap();
        assert_eq!(c[i - 1][1], 0.0);
        assert_eq!(c[i][1], 1.0);
    }
}
