//! A checkerboard of squares.

use glam::Vec2;

use super::{Figure, FigureSample, cell_hash};

/// Squares of side `size`, alternating parity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checker {
    /// Side of one square (world units).
    pub size: f32,
}

impl Figure for Checker {
    fn sample(&self, p: Vec2) -> FigureSample {
        let size = self.size.abs().max(1e-6);
        let cell = (p / size).floor();
        let local = p - cell * size;
        let (i, j) = (cell.x as i32, cell.y as i32);
        // Distances to the left, right, bottom and top edges.
        let candidates =
            [(local.x, Vec2::NEG_X), (size - local.x, Vec2::X), (local.y, Vec2::NEG_Y), (size - local.y, Vec2::Y)];
        let (distance, to_edge) = nearest(candidates);
        FigureSample {
            distance,
            to_edge,
            cell: [i, j],
            parity: (i.wrapping_add(j) & 1) as u32,
            cell_id: cell_hash(i, j),
        }
    }
}

/// The smallest (distance, direction) pair; ties go to the first.
pub(crate) fn nearest<const N: usize>(candidates: [(f32, Vec2); N]) -> (f32, Vec2) {
    candidates.into_iter().fold((f32::INFINITY, Vec2::X), |best, c| if c.0 < best.0 { c } else { best })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hash::SplitMix64;
    use crate::pattern::polygon_distance;

    #[test]
    fn edge_distance_equals_brute_force() {
        let f = Checker { size: 0.7 };
        let mut rng = SplitMix64::new(1);
        for _ in 0..5000 {
            let p = Vec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0));
            let s = f.sample(p);
            let origin = Vec2::new(s.cell[0] as f32, s.cell[1] as f32) * 0.7;
            let corners = [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y].map(|c| origin + c * 0.7);
            let brute = polygon_distance(p, &corners);
            assert!((s.distance - brute).abs() < 1e-5, "{} vs {brute}", s.distance);
            // Walking the distance toward the edge lands on it.
            let on_edge = p + s.to_edge * s.distance;
            let brute_on = polygon_distance(on_edge, &corners);
            assert!(brute_on < 1e-5);
        }
    }

    #[test]
    fn neighbours_alternate_parity() {
        let f = Checker { size: 1.0 };
        let a = f.sample(Vec2::new(0.5, 0.5));
        let b = f.sample(Vec2::new(1.5, 0.5));
        let c = f.sample(Vec2::new(1.5, 1.5));
        assert_ne!(a.parity, b.parity);
        assert_eq!(a.parity, c.parity);
        assert_ne!(a.cell_id, b.cell_id);
    }
}
