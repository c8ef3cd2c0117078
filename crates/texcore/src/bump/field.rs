//! Ridges driven by a scalar field instead of a figure's edge: the chapter's
//! "weird squiggly canyons" and "marble veins raised out of the surface".
//! The user's low and high levels turn the field's value into t; the field's
//! gradient gives the direction.

use glam::Vec3;

use super::ridge::RidgeProfile;
use crate::noise::Sample3;

/// A ridge profile applied to a scalar field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldRidge {
    /// Field level where the bevel leaves the floor (height 0 below).
    pub low: f32,
    /// Field level where the bevel reaches the top (height 1 above).
    pub high: f32,
    /// Slope where the bevel leaves the floor.
    pub bottom_slope: f32,
    /// Slope where it meets the top.
    pub top_slope: f32,
    /// Use |field| instead of the field: a V along the field's zero set,
    /// which is what cuts canyons and raises veins along noise contours.
    pub fold: bool,
}

impl Default for FieldRidge {
    fn default() -> Self {
        Self { low: 0.0, high: 0.15, bottom_slope: 0.0, top_slope: 0.0, fold: true }
    }
}

impl FieldRidge {
    /// Height in [0, 1] and its 3D gradient for the field `sample`.
    ///
    /// ```
    /// use texcore::{FieldRidge, Sample3, glam::Vec3};
    /// let canyon = FieldRidge { low: 0.0, high: 0.2, ..FieldRidge::default() };
    /// let floor = canyon.eval(Sample3 { value: 0.0, grad: Vec3::X });
    /// let rim = canyon.eval(Sample3 { value: 0.5, grad: Vec3::X });
    /// assert_eq!((floor.0, rim.0), (0.0, 1.0));
    /// ```
    #[must_use]
    pub fn eval(&self, sample: Sample3) -> (f32, Vec3) {
        let (v, g) = if self.fold {
            (sample.value.abs(), sample.grad * sample.value.signum())
        } else {
            (sample.value, sample.grad)
        };
        let (lo, hi) = if self.low <= self.high { (self.low, self.high) } else { (self.high, self.low) };
        let span = hi - lo;
        if v <= lo {
            return (0.0, Vec3::ZERO);
        }
        if v >= hi || span <= 0.0 {
            return (1.0, Vec3::ZERO);
        }
        let profile = RidgeProfile {
            ridge_width: 2.0,
            plateau_width: 0.0,
            bottom_slope: self.bottom_slope,
            top_slope: self.top_slope,
        };
        let (h, dh) = profile.curve((v - lo) / span);
        (h, g * (dh / span))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fractal::Fractal;
    use crate::hash::SplitMix64;

    #[test]
    fn gradient_matches_differences_of_a_noise_driven_ridge() {
        let f = Fractal { octaves: 4.0, ..Fractal::default() }.prepare();
        let ridge = FieldRidge { low: 0.05, high: 0.3, bottom_slope: 0.5, top_slope: 1.5, fold: true };
        let height = |p: Vec3| ridge.eval(f.sample3(p, 0.0)).0;
        let mut rng = SplitMix64::new(9);
        let mut checked = 0;
        for _ in 0..3000 {
            let p = Vec3::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
            let v = f.value3(p, 0.0).abs();
            // Away from the creases at the levels and at the fold.
            if (v - 0.05).abs() < 0.01 || (v - 0.3).abs() < 0.01 || v < 0.01 {
                continue;
            }
            let (_, g) = ridge.eval(f.sample3(p, 0.0));
            let h = 1e-3;
            let fd = Vec3::new(
                height(p + Vec3::X * h) - height(p - Vec3::X * h),
                height(p + Vec3::Y * h) - height(p - Vec3::Y * h),
                height(p + Vec3::Z * h) - height(p - Vec3::Z * h),
            ) / (2.0 * h);
            assert!((fd - g).length() < 3e-2 * (1.0 + g.length()), "{fd} vs {g} at {p}");
            checked += 1;
        }
        assert!(checked > 2000);
    }

    #[test]
    fn levels_give_floor_and_top() {
        let r = FieldRidge { low: 0.2, high: 0.6, fold: false, ..FieldRidge::default() };
        let at = |v: f32| r.eval(Sample3 { value: v, grad: Vec3::Y }).0;
        assert_eq!(at(0.1), 0.0);
        assert_eq!(at(0.7), 1.0);
        assert!((at(0.4) - 0.5).abs() < 1e-6); // slopes 0,0: the S curve's midpoint
        let folded = FieldRidge { fold: true, ..r };
        assert_eq!(folded.eval(Sample3 { value: -0.7, grad: Vec3::Y }).0, 1.0);
    }
}
