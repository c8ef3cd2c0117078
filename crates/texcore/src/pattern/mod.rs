//! Geometric figures tiling the XY plane (solid textures, constant along Z):
//! checkerboard, hexagon mesh and running-bond brick. Each reports the exact
//! distance from a point to the nearest edge of its cell, the direction
//! toward that edge and the cell's id, which is everything a ridge needs.

mod brick;
mod checker;
mod hexagon;
mod periodic;

pub use brick::Brick;
pub use checker::Checker;
pub use hexagon::Hexagon;
pub use periodic::{Periodic, Representative, bricks, checkers, hexagons};

use glam::{Vec2, Vec3};

use crate::bump::RidgeProfile;
use crate::noise::Sample3;

/// What a figure knows at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FigureSample {
    /// Distance to the nearest edge of the cell containing the point (≥ 0).
    pub distance: f32,
    /// Unit direction from the point toward that edge, in the XY plane.
    pub to_edge: Vec2,
    /// Integer coordinates of the cell.
    pub cell: [i32; 2],
    /// A small color index: 0/1 for checkers, 0..3 for hexagons (no two
    /// neighbours share one), the row's parity for bricks.
    pub parity: u32,
    /// A random id of the cell, stable per cell.
    pub cell_id: u32,
}

/// A figure tiling the plane.
pub trait Figure {
    /// The figure at the XY position `p`.
    fn sample(&self, p: Vec2) -> FigureSample;

    /// The ridge of `profile` along the cell edges at the 3D point `p`: its
    /// height (0 in the seam, 1 on the tile) and the height's 3D gradient.
    fn ridge(&self, p: Vec3, profile: &RidgeProfile) -> (FigureSample, Sample3) {
        let s = self.sample(p.truncate());
        let (height, slope) = profile.height(s.distance);
        // Distance grows away from the edge, against `to_edge`.
        let grad = (-s.to_edge * slope).extend(0.0);
        (s, Sample3 { value: height, grad })
    }
}

/// A random id for an integer cell.
pub(crate) fn cell_hash(i: i32, j: i32) -> u32 {
    use crate::hash::{PRIME_X, PRIME_Y, mix};
    mix(0x1234_5678, i.wrapping_mul(PRIME_X) ^ j.wrapping_mul(PRIME_Y)) as u32
}

/// Brute-force distance from `p` to the closed polygon through `corners`:
/// the nearest of its edge segments (for tests).
#[cfg(test)]
pub(crate) fn polygon_distance(p: Vec2, corners: &[Vec2]) -> f32 {
    let segment = |a: Vec2, b: Vec2| {
        let ab = b - a;
        let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
        (a + ab * t - p).length()
    };
    (0..corners.len()).map(|k| segment(corners[k], corners[(k + 1) % corners.len()])).fold(f32::INFINITY, f32::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hash::SplitMix64;

    /// The ridge's gradient against central differences of its height, for
    /// every figure, away from cell corners where the nearest edge switches.
    #[test]
    fn ridge_gradients_match_differences() {
        let figures: [Box<dyn Figure>; 3] = [
            Box::new(Checker { size: 1.0 }),
            Box::new(Hexagon { size: 1.0 }),
            Box::new(Brick { width: 1.0, height: 0.45 }),
        ];
        let profile = RidgeProfile { ridge_width: 0.2, plateau_width: 0.04, bottom_slope: 0.5, top_slope: 1.5 };
        let mut rng = SplitMix64::new(4);
        for f in &figures {
            for _ in 0..2000 {
                let p = Vec3::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0), 0.0);
                let (s, h) = f.ridge(p, &profile);
                let d = s.distance;
                let h_eps = 1e-4;
                // Skip points near the bevel's ends and where two edges tie.
                let second = |q: Vec3| f.sample(q.truncate()).to_edge;
                if (d - 0.02).abs() < 1e-3
                    || (d - 0.1).abs() < 1e-3
                    || second(p + Vec3::X * h_eps) != s.to_edge
                    || second(p - Vec3::X * h_eps) != s.to_edge
                    || second(p + Vec3::Y * h_eps) != s.to_edge
                    || second(p - Vec3::Y * h_eps) != s.to_edge
                {
                    continue;
                }
                let height = |q: Vec3| f.ridge(q, &profile).1.value;
                let fd = Vec3::new(
                    height(p + Vec3::X * h_eps) - height(p - Vec3::X * h_eps),
                    height(p + Vec3::Y * h_eps) - height(p - Vec3::Y * h_eps),
                    0.0,
                ) / (2.0 * h_eps);
                assert!((fd - h.grad).length() < 1e-2 * (1.0 + h.grad.length()), "{fd} vs {}", h.grad);
            }
        }
    }
}
