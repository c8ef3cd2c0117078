//! A mesh of regular hexagons.
//!
//! "The hardest part is probably determining the distance to the edge of a
//! figure like a hexagon": here it is exact. Hexagon centres form a
//! triangular lattice; the nearest centre is one of the four corners of the
//! lattice parallelogram containing the point (the lattice's triangles are
//! acute), the point lies in that centre's hexagon, and the hexagon being
//! convex, the distance to its boundary is the apothem minus the largest
//! projection of the offset on the six edge normals.

use glam::Vec2;

use super::{Figure, FigureSample, cell_hash};

/// Hexagons `size` across the flats (the distance between neighbouring
/// centres), with two vertical flats.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hexagon {
    /// Width across the flats.
    pub size: f32,
}

const SQRT3_2: f32 = 0.866_025_4;

/// Unit normals of the six edges, at 0°, 60°, …, 300°.
const NORMALS: [Vec2; 6] = [
    Vec2::new(1.0, 0.0),
    Vec2::new(0.5, SQRT3_2),
    Vec2::new(-0.5, SQRT3_2),
    Vec2::new(-1.0, 0.0),
    Vec2::new(-0.5, -SQRT3_2),
    Vec2::new(0.5, -SQRT3_2),
];

impl Hexagon {
    /// The centre of lattice cell (i, j): i·(W, 0) + j·(W/2, W√3/2).
    #[must_use]
    pub fn centre(&self, i: i32, j: i32) -> Vec2 {
        let w = self.size.abs().max(1e-6);
        Vec2::new(w * (i as f32 + 0.5 * j as f32), w * SQRT3_2 * j as f32)
    }
}

impl Figure for Hexagon {
    fn sample(&self, p: Vec2) -> FigureSample {
        let w = self.size.abs().max(1e-6);
        // Lattice coordinates of p.
        let fj = p.y / (w * SQRT3_2);
        let fi = p.x / w - 0.5 * fj;
        let (i0, j0) = (fi.floor() as i32, fj.floor() as i32);
        let mut best = (f32::INFINITY, [i0, j0], Vec2::ZERO);
        for (di, dj) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            let (i, j) = (i0 + di, j0 + dj);
            let offset = p - self.centre(i, j);
            let d2 = offset.length_squared();
            if d2 < best.0 {
                best = (d2, [i, j], offset);
            }
        }
        let [i, j] = best.1;
        let offset = best.2;
        let (k, reach) = NORMALS
            .iter()
            .map(|n| offset.dot(*n))
            .enumerate()
            .fold((0, f32::NEG_INFINITY), |b, (k, v)| if v > b.1 { (k, v) } else { b });
        FigureSample {
            distance: (0.5 * w - reach).max(0.0),
            to_edge: NORMALS[k],
            cell: [i, j],
            parity: (i - j).rem_euclid(3) as u32,
            cell_id: cell_hash(i, j),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hash::SplitMix64;
    use crate::pattern::polygon_distance;

    #[test]
    fn edge_distance_equals_brute_force() {
        let f = Hexagon { size: 0.8 };
        let circumradius = 0.4 / SQRT3_2;
        let mut rng = SplitMix64::new(3);
        for _ in 0..5000 {
            let p = Vec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0));
            let s = f.sample(p);
            let c = f.centre(s.cell[0], s.cell[1]);
            // Vertices at 30°, 90°, …: between the edge normals.
            let corners: Vec<Vec2> = (0..6)
                .map(|k| {
                    let a = (30.0 + 60.0 * k as f32).to_radians();
                    c + Vec2::new(a.cos(), a.sin()) * circumradius
                })
                .collect();
            let brute = polygon_distance(p, &corners);
            assert!((s.distance - brute).abs() < 1e-4, "{} vs {brute} at {p}", s.distance);
            // The point is in its own hexagon: nearer its centre than any neighbour's.
            for n in NORMALS {
                assert!((p - c).length() <= (p - (c + n * 0.8)).length() + 1e-4);
            }
        }
    }

    #[test]
    fn neighbours_never_share_a_color() {
        let f = Hexagon { size: 1.0 };
        for i in -3..3 {
            for j in -3..3 {
                let me = f.sample(f.centre(i, j)).parity;
                for n in NORMALS {
                    let other = f.sample(f.centre(i, j) + n).parity;
                    assert_ne!(me, other);
                }
            }
        }
    }
}
