//! Surface parameterizations: which point of a shape each position of a
//! map shows, and back. The bake writes maps through them, the preview's
//! map view shows them, and the preview's shapes report their hits in them.
//!
//! One convention everywhere: u runs left to right and v top to bottom,
//! both 0 to 1, so image row 0 is v = 0 — the north pole (+Z) for the
//! sphere, the top (z = 1) of the cylinder, +Y for the plane. Texel
//! (x, y) of a W × H map is sampled at its centre, ((x + ½)/W, (y + ½)/H).
//!
//! ```
//! use texcore::glam::{Vec2, Vec3};
//! use texcore::uv;
//! // Row 0 of an equirectangular map is the north pole...
//! assert!((uv::sphere(Vec2::new(0.3, 0.0)).p - Vec3::Z).length() < 1e-6);
//! // ...and every mapping inverts.
//! let p = uv::cylinder(Vec2::new(0.25, 0.75)).p;
//! assert!((uv::cylinder_uv(p) - Vec2::new(0.25, 0.75)).length() < 1e-6);
//! ```

use std::f32::consts::{PI, TAU};

use glam::{Vec2, Vec3};

/// A point of the surface a map position shows, with its frame.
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
#[inline(always)]
#[must_use]
pub fn sphere_uv(p: Vec3) -> Vec2 {
    // asin(z / r) as the angle of (√(x² + y²), z): the same latitude,
    // accurate at the poles, and branch-free for batches.
    let longitude = crate::fastmath::atan2(p.y, p.x);
    let latitude = crate::fastmath::atan2(p.z, p.truncate().length());
    Vec2::new(longitude / TAU + 0.5, 0.5 - latitude / PI)
}

/// The inverse of [`sphere_uv`] on the unit sphere.
#[must_use]
pub fn sphere_point(uv: Vec2) -> Vec3 {
    sphere(uv).p
}

/// The longitude (and cylinder angle) of map coordinate u; both start at
/// −X, so the map's left and right edges meet on the −X side.
#[inline(always)]
#[must_use]
pub fn longitude(u: f32) -> f32 {
    (u - 0.5) * TAU
}

/// The latitude of map coordinate v (v = 0 is the north pole).
#[inline(always)]
#[must_use]
pub fn latitude(v: f32) -> f32 {
    (0.5 - v) * PI
}

/// The unit sphere's point and frame at `uv`.
#[must_use]
pub fn sphere(uv: Vec2) -> SurfacePoint {
    let (sin_lon, cos_lon) = sin_cos(longitude(uv.x));
    let (sin_lat, cos_lat) = sin_cos(latitude(uv.y));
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

/// Cylinder of radius 1 around Z from z = 1 (v = 0, the top row) to
/// z = −1 (v = 1); u is the angle, starting at −X like the sphere.
#[must_use]
pub fn cylinder(uv: Vec2) -> SurfacePoint {
    let (sin, cos) = sin_cos(longitude(uv.x));
    cylinder_frame(sin, cos, uv.y)
}

/// The inverse of [`cylinder`]: the map position of a point on (or
/// projected radially onto) the cylinder, at any radius.
#[must_use]
pub fn cylinder_uv(p: Vec3) -> Vec2 {
    Vec2::new(p.y.atan2(p.x) / TAU + 0.5, (1.0 - p.z) * 0.5)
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

/// The square [−1, 1]² of the XY plane, facing +Z; v = 0 is y = 1.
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

/// The inverse of [`plane`]: the map position of a point of the XY plane.
#[must_use]
pub fn plane_uv(p: Vec3) -> Vec2 {
    Vec2::new((p.x + 1.0) * 0.5, (1.0 - p.y) * 0.5)
}

/// The preview torus's ring radius (around Z).
pub const TORUS_RING: f32 = 0.7;
/// The preview torus's tube radius.
pub const TORUS_TUBE: f32 = 0.3;

/// The preview torus (ring [`TORUS_RING`] around Z, tube [`TORUS_TUBE`]):
/// u is the angle around the ring from −X like the sphere, v the angle
/// around the tube: 0 on top, ¼ at the outer equator, ½ underneath, ¾ at
/// the inner equator.
#[must_use]
pub fn torus(uv: Vec2) -> SurfacePoint {
    let (sin_u, cos_u) = sin_cos(longitude(uv.x));
    // Tube angle θ measured from the outer equator, up positive: v = 0 is
    // θ = π/2 (the top), increasing v goes outward and down.
    let (sin_t, cos_t) = sin_cos(latitude(uv.y) * 2.0 - PI * 0.5);
    let radial = Vec3::new(cos_u, sin_u, 0.0);
    let n = radial * cos_t + Vec3::Z * sin_t;
    let tangent = Vec3::new(-sin_u, cos_u, 0.0);
    let around = TORUS_RING + TORUS_TUBE * cos_t;
    SurfacePoint {
        p: radial * TORUS_RING + n * TORUS_TUBE,
        n,
        tangent,
        // Texture up (decreasing v) turns the tube angle up.
        bitangent: n.cross(tangent),
        curvature: Some((TORUS_RING + 2.0 * TORUS_TUBE * cos_t) / (2.0 * TORUS_TUBE * around)),
        scale: Vec2::new(TAU * around, TAU * TORUS_TUBE),
    }
}

/// The inverse of [`torus`].
#[must_use]
pub fn torus_uv(p: Vec3) -> Vec2 {
    let radial = p.truncate().normalize_or_zero();
    let out = p.truncate().length() - TORUS_RING;
    let theta = p.z.atan2(out);
    // θ = π/2 − 2π·v' with v' = v, wrapped into [0, 1).
    let v = (0.25 - theta / TAU).rem_euclid(1.0);
    Vec2::new(radial.y.atan2(radial.x) / TAU + 0.5, v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> impl Iterator<Item = Vec2> {
        (0..=40).flat_map(|i| (1..40).map(move |j| Vec2::new(i as f32 / 40.0 * 0.999 + 0.0005, j as f32 / 40.0)))
    }

    #[test]
    fn every_mapping_round_trips() {
        type Pair = (&'static str, fn(Vec2) -> SurfacePoint, fn(Vec3) -> Vec2);
        let mappings: [Pair; 4] = [
            ("sphere", sphere, sphere_uv),
            ("cylinder", cylinder, cylinder_uv),
            ("plane", plane, plane_uv),
            ("torus", torus, torus_uv),
        ];
        for (name, forward, inverse) in mappings {
            for uv in grid() {
                let back = inverse(forward(uv).p);
                assert!((back - uv).length() < 1e-5, "{name}: {uv} -> {back}");
            }
        }
        for p in [Vec3::X, Vec3::Y, Vec3::new(0.3, -0.5, 0.8).normalize()] {
            assert!((sphere_point(sphere_uv(p)) - p).length() < 1e-5);
        }
    }

    #[test]
    fn row_zero_is_the_top_of_every_map() {
        assert!((sphere_point(Vec2::new(0.3, 0.0)) - Vec3::Z).length() < 1e-6, "north pole");
        assert_eq!(cylinder(Vec2::new(0.3, 0.0)).p.z, 1.0);
        assert_eq!(plane(Vec2::new(0.3, 0.0)).p.y, 1.0);
        assert!((torus(Vec2::new(0.3, 0.0)).n - Vec3::Z).length() < 1e-6, "the torus's top");
        // The left and right edges meet on the −X side.
        for f in [sphere, cylinder, torus] {
            let (left, right) = (f(Vec2::new(0.0, 0.5)).p, f(Vec2::new(1.0, 0.5)).p);
            assert!((left - right).length() < 1e-5 && left.x < 0.0);
        }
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
    fn frames_are_orthonormal_and_follow_the_map() {
        type Forward = fn(Vec2) -> SurfacePoint;
        let mappings: [Forward; 4] = [sphere, cylinder, plane, torus];
        for f in mappings {
            for uv in [Vec2::new(0.3, 0.4), Vec2::new(0.7, 0.2), Vec2::new(0.1, 0.9)] {
                let sp = f(uv);
                assert!((sp.n.length() - 1.0).abs() < 1e-5);
                assert!(sp.n.dot(sp.tangent).abs() < 1e-5 && sp.n.dot(sp.bitangent).abs() < 1e-5);
                assert!(sp.tangent.cross(sp.bitangent).dot(sp.n) > 0.99, "right-handed, normal outward");
                // The tangent is ∂p/∂u and the bitangent −∂p/∂v, at the
                // lengths `scale` gives (finite differences).
                let h = 1e-3;
                let du = (f(uv + Vec2::new(h, 0.0)).p - f(uv - Vec2::new(h, 0.0)).p) / (2.0 * h);
                let dv = (f(uv + Vec2::new(0.0, h)).p - f(uv - Vec2::new(0.0, h)).p) / (2.0 * h);
                assert!((du - sp.tangent * sp.scale.x).length() < 2e-2 * sp.scale.x, "{uv}: ∂p/∂u {du}");
                assert!((dv + sp.bitangent * sp.scale.y).length() < 2e-2 * sp.scale.y, "{uv}: ∂p/∂v {dv}");
            }
        }
    }
}
