//! Random octave rotations, as the chapter prescribes: uniform random
//! rotations kept only when they take (1, 0, 0) into the all-positive octant,
//! and kept far apart from each other so no two octaves' lattices line up.
//!
//! Lattices that differ by one of the cube's 24 symmetries line up exactly,
//! so the separation of two rotations is measured modulo that group: the
//! smallest angle of R_a^T R_b S over the symmetries S.

use glam::{Mat3, Quat, Vec3};

use crate::hash::SplitMix64;

/// The smallest angle, in degrees, between any two rotations of a table
/// (modulo the cube's symmetries).
pub const MIN_SEPARATION_DEGREES: f32 = 20.0;

/// A table of octave rotations, fixed by its seed.
#[derive(Clone, Debug, PartialEq)]
pub struct RotationTable {
    rotations: Vec<Mat3>,
}

/// The 24 rotations that map the cube to itself.
fn cube_symmetries() -> Vec<Mat3> {
    let mut out = Vec::with_capacity(24);
    let perms = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
    for perm in perms {
        for signs in 0..8 {
            let mut cols = [Vec3::ZERO; 3];
            for (c, &axis) in perm.iter().enumerate() {
                let mut v = Vec3::ZERO;
                v[axis] = if signs >> c & 1 == 1 { -1.0 } else { 1.0 };
                cols[c] = v;
            }
            let m = Mat3::from_cols(cols[0], cols[1], cols[2]);
            if m.determinant() > 0.0 {
                out.push(m);
            }
        }
    }
    out
}

/// Rotation angle (radians) of the orthonormal matrix `m`.
fn rotation_angle(m: Mat3) -> f32 {
    let trace = m.x_axis.x + m.y_axis.y + m.z_axis.z;
    ((trace - 1.0) * 0.5).clamp(-1.0, 1.0).acos()
}

/// Angle between two rotations modulo the cube's symmetries, in degrees.
#[must_use]
pub fn lattice_separation_degrees(a: Mat3, b: Mat3) -> f32 {
    let rel = a.transpose() * b;
    cube_symmetries().into_iter().map(|s| rotation_angle(rel * s)).fold(f32::INFINITY, f32::min).to_degrees()
}

impl RotationTable {
    /// `count` rotations drawn from `seed`. Each maps (1, 0, 0) to a vector
    /// with all components positive, and every pair is at least
    /// [`MIN_SEPARATION_DEGREES`] apart.
    #[must_use]
    pub fn new(seed: u64, count: usize) -> Self {
        let mut rng = SplitMix64::new(seed ^ 0x6f63_7461_6e74_7321);
        let symmetries = cube_symmetries();
        let mut rotations: Vec<Mat3> = Vec::with_capacity(count);
        let min_angle = MIN_SEPARATION_DEGREES.to_radians();
        while rotations.len() < count {
            // Shoemake's uniform random unit quaternion (Graphics Gems III).
            let (u1, u2, u3) = (rng.next_f32(), rng.next_f32(), rng.next_f32());
            let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
            let tau = std::f32::consts::TAU;
            let q =
                Quat::from_xyzw(a * (tau * u2).sin(), a * (tau * u2).cos(), b * (tau * u3).sin(), b * (tau * u3).cos());
            let m = Mat3::from_quat(q.normalize());
            let image = m * Vec3::X;
            if image.min_element() <= 0.0 {
                continue;
            }
            let far_enough = rotations.iter().all(|&r| {
                let rel = r.transpose() * m;
                symmetries.iter().all(|&s| rotation_angle(rel * s) >= min_angle)
            });
            if far_enough {
                rotations.push(m);
            }
        }
        Self { rotations }
    }

    /// The rotations, one per octave.
    #[must_use]
    pub fn rotations(&self) -> &[Mat3] {
        &self.rotations
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotations_are_proper_in_the_octant_and_far_apart() {
        for seed in [0, 1, 99] {
            let table = RotationTable::new(seed, 16);
            let rs = table.rotations();
            assert_eq!(rs.len(), 16);
            for (i, &r) in rs.iter().enumerate() {
                let should_be_identity = r.transpose() * r;
                assert!(should_be_identity.abs_diff_eq(Mat3::IDENTITY, 1e-5), "not orthonormal");
                assert!((r.determinant() - 1.0).abs() < 1e-5, "determinant {}", r.determinant());
                let image = r * Vec3::X;
                assert!(image.min_element() > 0.0, "(1,0,0) maps to {image}");
                for &other in &rs[i + 1..] {
                    let sep = lattice_separation_degrees(r, other);
                    assert!(sep >= MIN_SEPARATION_DEGREES - 1e-3, "separation {sep}°");
                }
            }
        }
    }

    #[test]
    fn separation_ignores_cube_symmetries() {
        let r = RotationTable::new(5, 1).rotations()[0];
        let quarter_turn = Mat3::from_rotation_z(std::f32::consts::FRAC_PI_2);
        assert!(lattice_separation_degrees(r, r * quarter_turn) < 0.1);
        assert_eq!(cube_symmetries().len(), 24);
    }

    #[test]
    fn the_chapter_figure_6_1_matrices_pass_the_octant_test() {
        // Fig. 6.1: the first column is the image of (1, 0, 0).
        let a = Vec3::new(0.98860, 0.07958, 0.12780);
        let b = Vec3::new(0.85450, 0.48691, 0.18093);
        assert!(a.min_element() > 0.0 && b.min_element() > 0.0);
    }
}
