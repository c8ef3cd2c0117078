//! Running-bond brick: rows of bricks, each row shifted by half a brick.

use glam::Vec2;

use super::checker::nearest;
use super::{Figure, FigureSample, cell_hash};

/// Bricks `width` long and `height` tall (the mortar joints are the cell
/// edges; a ridge gives them their width).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Brick {
    /// Length of one brick along X, joint centre to joint centre.
    pub width: f32,
    /// Height of one course along Y.
    pub height: f32,
}

impl Figure for Brick {
    fn sample(&self, p: Vec2) -> FigureSample {
        let (w, h) = (self.width.abs().max(1e-6), self.height.abs().max(1e-6));
        let row = (p.y / h).floor();
        let r = row as i32;
        let shift = if r & 1 == 1 { 0.5 * w } else { 0.0 };
        let col = ((p.x - shift) / w).floor();
        let local = Vec2::new(p.x - shift - col * w, p.y - row * h);
        let (distance, to_edge) =
            nearest([(local.x, Vec2::NEG_X), (w - local.x, Vec2::X), (local.y, Vec2::NEG_Y), (h - local.y, Vec2::Y)]);
        let c = col as i32;
        FigureSample { distance, to_edge, cell: [c, r], parity: (r & 1) as u32, cell_id: cell_hash(c, r) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hash::SplitMix64;
    use crate::pattern::polygon_distance;

    #[test]
    fn edge_distance_equals_brute_force() {
        let f = Brick { width: 1.2, height: 0.5 };
        let mut rng = SplitMix64::new(2);
        for _ in 0..5000 {
            let p = Vec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0));
            let s = f.sample(p);
            let shift = if s.cell[1] & 1 == 1 { 0.6 } else { 0.0 };
            let origin = Vec2::new(s.cell[0] as f32 * 1.2 + shift, s.cell[1] as f32 * 0.5);
            let size = Vec2::new(1.2, 0.5);
            let corners = [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y].map(|c| origin + c * size);
            let brute = polygon_distance(p, &corners);
            assert!((s.distance - brute).abs() < 1e-5, "{} vs {brute}", s.distance);
        }
    }

    #[test]
    fn rows_are_offset_by_half_a_brick() {
        let f = Brick { width: 1.0, height: 0.5 };
        // The vertical joint at x = 1 in row 0 is mid-brick in row 1.
        assert!(f.sample(Vec2::new(1.0, 0.25)).distance < 1e-6);
        assert!((f.sample(Vec2::new(1.0, 0.75)).distance - 0.25).abs() < 1e-6);
    }
}
