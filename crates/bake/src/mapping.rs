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
    sphere(uv).p
}

/// The unit sphere's point and frame at `uv`.
#[must_use]
pub fn sphere(uv: Vec2) -> SurfacePoint {
    let (sin_lon, cos_lon) = sin_cos((uv.x - 0.5) * TAU);
    let (sin_lat, cos_lat) = sin_cos((0.5 - uv.y) * PI);
    sphere_frame(sin_lon, cos_lon, sin_lat, cos_lat)
}

/// The unit sphere's point and frame from the sines and cosines of its
/// longitude and latitude.
#[inline]
#[must_use]
pub fn sphere_frame(sin_lon: f32, cos_lon: f32, sin_lat: f32, cos_lat: f32) -> SurfacePoint {
    let p = Vec3::new(cos_lat * cos_lon, cos_lat * sin_lon, sin_lat);
    let east = Vec3::new(-sin_lon, cos_lon, 0.0);
    let north = Vec3::new(-sin_lat * cos_lon, -sin_lat * sin_lon, cos_lat);
    SurfacePoint {
        p,
        n: p,
        tangent: east,
        bitangent: north,
        curvature: Some(1.0),
        scale: Vec2::new(TAU * cos_lat.max(1e-3), PI),
    }
}

/// Sine and cosine of `x` (|x| up to a few turns) to within 2e-7, without a
/// libm call: a bake evaluates two per sample, and libm's `sincosf` cost as
/// much as a third of the fractal it feeds. Cody–Waite reduction to the
/// nearest quarter turn, then Cephes' minimax polynomials on [−π/4, π/4].
#[inline]
#[must_use]
pub fn sin_cos(x: f32) -> (f32, f32) {
    // Nearest quarter turn, rounded half away from zero by truncation
    // (`round` is a libm call on baseline x86-64). `as i32` saturates and
    // so compiles to compares and branches per value; clamping first
    // (f32::max drops NaN) makes the plain conversion sound and one vector
    // instruction.
    #[allow(clippy::manual_clamp)] // clamp would pass NaN through
    let turns = (x * std::f32::consts::FRAC_2_PI + 0.5f32.copysign(x)).max(-1.0e9).min(1.0e9);
    // SAFETY: `turns` is finite and within i32's range.
    let quadrant: i32 = unsafe { turns.to_int_unchecked() };
    let q = quadrant as f32;
    // π/2 split in three so that q × each part is exact in f32.
    let r = ((x - q * 1.570_312_5) - q * 4.837_513e-4) - q * 7.549_79e-8;
    let z = r * r;
    let sin = r + r * z * (-1.666_665_5e-1 + z * (8.332_161e-3 + z * -1.951_529_6e-4));
    let cos = 1.0 - 0.5 * z + z * z * (4.166_664_6e-2 + z * (-1.388_731_6e-3 + z * 2.443_315_7e-5));
    // Quadrant k turns (sin, cos) by k quarter turns: odd k swaps them,
    // k = 2, 3 negate the sine, k = 1, 2 the cosine. Selects and sign
    // flips rather than a match, whose branch mispredicts.
    let (s, c) = if quadrant & 1 == 0 { (sin, cos) } else { (cos, sin) };
    let sign = |v: f32, flip: bool| f32::from_bits(v.to_bits() ^ (u32::from(flip) << 31));
    (sign(s, quadrant & 2 != 0), sign(c, (quadrant + 1) & 2 != 0))
}

/// Cylinder of radius 1 around Z from z = −1 (bottom row) to 1 (top row);
/// u is the angle, starting at −X like the sphere.
#[must_use]
pub fn cylinder(uv: Vec2) -> SurfacePoint {
    let (sin, cos) = sin_cos((uv.x - 0.5) * TAU);
    cylinder_frame(sin, cos, uv.y)
}

/// The cylinder's point and frame from the sine and cosine of its angle and
/// the map's v.
#[inline]
#[must_use]
pub fn cylinder_frame(sin: f32, cos: f32, v: f32) -> SurfacePoint {
    let n = Vec3::new(cos, sin, 0.0);
    SurfacePoint {
        p: n + Vec3::Z * (1.0 - 2.0 * v),
        n,
        tangent: Vec3::new(-sin, cos, 0.0),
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
    fn sin_cos_matches_libm() {
        let mut worst = 0.0f32;
        for i in -20_000..=20_000 {
            let x = i as f32 * (3.0 * TAU / 40_000.0);
            let (s, c) = sin_cos(x);
            let (ds, dc) = f64::from(x).sin_cos();
            worst = worst.max((f64::from(s) - ds).abs().max((f64::from(c) - dc).abs()) as f32);
        }
        assert!(worst < 2e-7, "largest error {worst}");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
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
