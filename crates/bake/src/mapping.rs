//! UV mappings: which surface point each texel of a map shows.
//!
//! Image row 0 is the top of the map: the north pole (+Z) for the sphere,
//! the top of the cylinder, +Y for the plane. u runs left to right, v top to
//! bottom, both 0 to 1. Sphere maps run pole to pole inclusive (the first
//! and last rows are the poles), the others sample texel centres.

use std::f32::consts::{PI, TAU};

use texcore::glam::{Vec2, Vec3};

/// A point of the surface a texel maps to, with its frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// Object-space position.
    pub p: Vec3,
    /// Unit normal.
    pub n: Vec3,
    /// Unit tangent along increasing u (texture x).
    pub tangent: Vec3,
    /// Unit bitangent toward decreasing v (texture "up", OpenGL's +Y).
    pub bitangent: Vec3,
    /// Mean curvature, where known.
    pub curvature: Option<f32>,
    /// World length of one unit of u and of v, for texel footprints.
    pub scale: Vec2,
}

/// Equirectangular sphere mapping: longitude = atan2(y, x), latitude =
/// asin(z / |p|), u = longitude / 2π + ½, v = ½ − latitude / π.
#[must_use]
pub fn sphere_uv(p: Vec3) -> Vec2 {
    let r = p.length().max(f32::MIN_POSITIVE);
    let longitude = p.y.atan2(p.x);
    let latitude = (p.z / r).clamp(-1.0, 1.0).asin();
    Vec2::new(longitude / TAU + 0.5, 0.5 - latitude / PI)
}

/// The inverse of [`sphere_uv`] on the unit sphere.
#[must_use]
pub fn sphere_point(uv: Vec2) -> Vec3 {
    let longitude = (uv.x - 0.5) * TAU;
    let latitude = (0.5 - uv.y) * PI;
    Vec3::new(latitude.cos() * longitude.cos(), latitude.cos() * longitude.sin(), latitude.sin())
}

/// The unit sphere's point and frame at `uv`.
#[must_use]
pub fn sphere(uv: Vec2) -> SurfacePoint {
    let p = sphere_point(uv);
    let longitude = (uv.x - 0.5) * TAU;
    let latitude = (0.5 - uv.y) * PI;
    let east = Vec3::new(-longitude.sin(), longitude.cos(), 0.0);
    let north = Vec3::new(-latitude.sin() * longitude.cos(), -latitude.sin() * longitude.sin(), latitude.cos());
    SurfacePoint {
        p,
        n: p,
        tangent: east,
        bitangent: north,
        curvature: Some(1.0),
        scale: Vec2::new(TAU * latitude.cos().max(1e-3), PI),
    }
}

/// Cylinder of radius 1 around Z from z = −1 (bottom row) to 1 (top row);
/// u is the angle, starting at −X like the sphere.
#[must_use]
pub fn cylinder(uv: Vec2) -> SurfacePoint {
    let angle = (uv.x - 0.5) * TAU;
    let n = Vec3::new(angle.cos(), angle.sin(), 0.0);
    SurfacePoint {
        p: n + Vec3::Z * (1.0 - 2.0 * uv.y),
        n,
        tangent: Vec3::new(-angle.sin(), angle.cos(), 0.0),
        bitangent: Vec3::Z,
        curvature: Some(0.5),
        scale: Vec2::new(TAU, 2.0),
    }
}

/// The square [−1, 1]² of the XY plane, facing +Z.
#[must_use]
pub fn plane(uv: Vec2) -> SurfacePoint {
    SurfacePoint {
        p: Vec3::new(2.0 * uv.x - 1.0, 1.0 - 2.0 * uv.y, 0.0),
        n: Vec3::Z,
        tangent: Vec3::X,
        bitangent: Vec3::Y,
        curvature: Some(0.0),
        scale: Vec2::new(2.0, 2.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_mapping_round_trips() {
        for i in 0..=40 {
            for j in 1..40 {
                let uv = Vec2::new(i as f32 / 40.0 * 0.999 + 0.0005, j as f32 / 40.0);
                let back = sphere_uv(sphere_point(uv));
                assert!((back - uv).length() < 1e-5, "{uv} -> {back}");
            }
        }
        for p in [Vec3::X, Vec3::Y, Vec3::new(0.3, -0.5, 0.8).normalize()] {
            assert!((sphere_point(sphere_uv(p)) - p).length() < 1e-5);
        }
        // Row 0 is the north pole.
        assert!((sphere_point(Vec2::new(0.3, 0.0)) - Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn frames_are_orthonormal() {
        for sp in [sphere(Vec2::new(0.3, 0.4)), cylinder(Vec2::new(0.7, 0.2)), plane(Vec2::new(0.1, 0.9))] {
            assert!((sp.n.length() - 1.0).abs() < 1e-5);
            assert!(sp.n.dot(sp.tangent).abs() < 1e-5 && sp.n.dot(sp.bitangent).abs() < 1e-5);
            assert!(sp.tangent.cross(sp.bitangent).dot(sp.n) > 0.99, "right-handed, normal outward");
        }
    }
}
