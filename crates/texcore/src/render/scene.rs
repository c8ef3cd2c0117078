//! Preview scenes: a shape and a camera that frames it.
//!
//! Shapes sit at the origin (Z up). The sphere, cylinder, torus and box
//! are seen from the front and a little above; the plane is the XY plane seen from
//! above, which is where the flat textures (LED, radar, Mandelbrot) live.

use glam::{Vec2, Vec3};

pub use crate::shape::Geometry;
use crate::uv;

/// What a primary ray hits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// The point.
    pub p: Vec3,
    /// Unit outward normal.
    pub n: Vec3,
    /// Ray origin and unit direction.
    pub ray: (Vec3, Vec3),
    /// Distance along the ray.
    pub distance: f32,
    /// Where the hit is on the shape's map ([`crate::uv`]'s convention: v
    /// = 0 at the top).
    pub uv: Vec2,
    /// Mean curvature.
    pub curvature: f32,
    /// World length of one unit of `uv`'s u and of its v there.
    pub uv_scale: Vec2,
}

/// A camera: eye, looking at the origin, and the half-height of the view at
/// unit distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub eye: Vec3,
    /// Image up direction.
    pub up: Vec3,
    /// tan(half the vertical field of view).
    pub tan_half_fov: f32,
}

impl Camera {
    /// The camera that frames `geometry`.
    #[must_use]
    pub fn framing(geometry: Geometry) -> Self {
        match geometry {
            Geometry::Plane => Self { eye: Vec3::new(0.0, 0.0, 4.5), up: Vec3::Y, tan_half_fov: 0.98 / 4.5 },
            // The same view of a square twice as wide.
            Geometry::Tile => Self { eye: Vec3::new(0.0, 0.0, 9.0), up: Vec3::Y, tan_half_fov: 0.98 / 4.5 },
            _ => Self { eye: Vec3::new(0.0, -4.2, 1.4), up: Vec3::Z, tan_half_fov: 1.12 / 4.43 },
        }
    }

    /// The image's right and up directions and the view direction, unit
    /// vectors (the camera looks at the origin).
    #[must_use]
    pub fn basis(&self) -> (Vec3, Vec3, Vec3) {
        let forward = (-self.eye).normalize();
        let right = forward.cross(self.up).normalize();
        (right, right.cross(forward), forward)
    }

    /// The ray through normalized image coordinates (x right, y up, both
    /// -1 to 1 across the image's shorter side).
    #[must_use]
    pub fn ray(&self, x: f32, y: f32) -> (Vec3, Vec3) {
        let (right, up, forward) = self.basis();
        let dir = (forward + (right * x + up * y) * self.tan_half_fov).normalize();
        (self.eye, dir)
    }
}

/// The ray's nearer hit on the unit sphere, computed whether or not the
/// ray hits it (branch-free, so a loop of rays vectorizes): whether it
/// hits, and the hit (meaningless when it does not).
#[inline(always)]
#[must_use]
pub fn sphere_hit(origin: Vec3, dir: Vec3) -> (bool, Hit) {
    let b = origin.dot(dir);
    let disc = b * b - (origin.length_squared() - 1.0);
    let t = -b - disc.max(0.0).sqrt();
    let p = origin + dir * t;
    let n = p.normalize();
    let uv = uv::sphere_uv(n);
    let uv_scale = Vec2::new(std::f32::consts::TAU * n.truncate().length().max(1e-3), std::f32::consts::PI);
    (disc >= 0.0 && t > 0.0, Hit { p, n, ray: (origin, dir), distance: t, uv, curvature: 1.0, uv_scale })
}

/// Intersects the ray with `geometry`.
#[must_use]
pub fn intersect(geometry: Geometry, origin: Vec3, dir: Vec3) -> Option<Hit> {
    match geometry {
        Geometry::Sphere => {
            let (hits, hit) = sphere_hit(origin, dir);
            hits.then_some(hit)
        }
        Geometry::Plane => {
            if dir.z.abs() < 1e-6 {
                return None;
            }
            let t = -origin.z / dir.z;
            let p = origin + dir * t;
            (t > 0.0 && p.x.abs() <= 1.0 && p.y.abs() <= 1.0).then(|| Hit {
                p,
                n: Vec3::Z * -dir.z.signum(),
                ray: (origin, dir),
                distance: t,
                uv: uv::plane_uv(p),
                curvature: 0.0,
                uv_scale: Vec2::splat(2.0),
            })
        }
        Geometry::Tile => {
            // The 2 × 2 copies: a hit on any of them is the same point of
            // the one tile.
            if dir.z.abs() < 1e-6 {
                return None;
            }
            let t = -origin.z / dir.z;
            let on = origin + dir * t;
            let wrap = |c: f32| (c + 1.0).rem_euclid(2.0) - 1.0;
            let p = Vec3::new(wrap(on.x), wrap(on.y), 0.0);
            (t > 0.0 && on.x.abs() <= 2.0 && on.y.abs() <= 2.0).then(|| Hit {
                p,
                n: Vec3::Z * -dir.z.signum(),
                ray: (origin + (p - on), dir),
                distance: t,
                uv: uv::plane_uv(p),
                curvature: 0.0,
                uv_scale: Vec2::splat(2.0),
            })
        }
        Geometry::Cylinder => {
            let r = 0.7;
            let (o, d) = (origin.truncate(), dir.truncate());
            let a = d.length_squared();
            let b = o.dot(d);
            let c = o.length_squared() - r * r;
            let disc = b * b - a * c;
            let mut best: Option<Hit> = None;
            if a > 1e-9 && disc >= 0.0 {
                let t = (-b - disc.sqrt()) / a;
                let p = origin + dir * t;
                if t > 0.0 && p.z.abs() <= 1.0 {
                    let n = (p.truncate() / r).extend(0.0);
                    let uv = uv::cylinder_uv(p);
                    let uv_scale = Vec2::new(std::f32::consts::TAU * r, 2.0);
                    best = Some(Hit { p, n, ray: (origin, dir), distance: t, uv, curvature: 0.5 / r, uv_scale });
                }
            }
            // The top cap.
            if dir.z.abs() > 1e-6 {
                let t = (1.0 * origin.z.signum() - origin.z) / dir.z;
                let p = origin + dir * t;
                if t > 0.0 && p.truncate().length() <= r && best.is_none_or(|h| t < h.distance) {
                    let uv = uv::plane_uv(p / r);
                    best = Some(Hit {
                        p,
                        n: Vec3::Z * origin.z.signum(),
                        ray: (origin, dir),
                        distance: t,
                        uv,
                        curvature: 0.0,
                        uv_scale: Vec2::splat(2.0 * r),
                    });
                }
            }
            best
        }
        Geometry::Torus => torus(origin, dir),
        Geometry::Box => rounded_box(origin, dir),
    }
}

const RING: f32 = uv::TORUS_RING;
const TUBE: f32 = uv::TORUS_TUBE;

fn torus_sdf(p: Vec3) -> f32 {
    Vec2::new(p.truncate().length() - RING, p.z).length() - TUBE
}

/// The distance along the ray (origin, unit dir) to where it first meets
/// the surface of the exact distance field `sdf`, by sphere tracing from
/// where it enters the bounding sphere of radius `bound` at the origin.
fn sphere_trace(origin: Vec3, dir: Vec3, bound: f32, sdf: impl Fn(Vec3) -> f32) -> Option<f32> {
    let b = origin.dot(dir);
    let disc = b * b - (origin.length_squared() - bound * bound);
    if disc < 0.0 {
        return None;
    }
    march(origin, dir, (-b - disc.sqrt()).max(0.0), -b + disc.sqrt(), sdf)
}

/// The least step [`march`] takes: a ray grazing the surface passes it in
/// a few steps. Stepping by the distance alone took hundreds there, gave
/// up after 128, and missed the surface behind (rays through the torus's
/// hole that graze the near side of its ring). A crossing shorter than
/// this can be stepped over: a dip under the surface of less than 10⁻⁶.
const MIN_STEP: f32 = 1e-3;

/// Sphere tracing proper: steps along the ray by the distance `sdf` gives
/// (at least [`MIN_STEP`]), from `t` to at most `t_max`; the distance where
/// the field falls below 10⁻⁵, or where a step passed into the surface,
/// the crossing found by bisection; None once past `t_max`.
fn march(origin: Vec3, dir: Vec3, mut t: f32, t_max: f32, sdf: impl Fn(Vec3) -> f32) -> Option<f32> {
    let at = |t: f32| sdf(origin + dir * t);
    let mut outside = t;
    // Enough least steps for any bounding sphere here (diameter ≤ 4).
    for _ in 0..4096 {
        let d = at(t);
        if d.abs() < 1e-5 {
            return Some(t);
        }
        if d < 0.0 {
            // Between `outside` (in front of the surface) and `t` (behind).
            let (mut front, mut behind) = (outside, t);
            for _ in 0..32 {
                let mid = 0.5 * (front + behind);
                let d = at(mid);
                if d.abs() < 1e-5 {
                    return Some(mid);
                }
                if d > 0.0 { front = mid } else { behind = mid }
            }
            return Some(front);
        }
        outside = t;
        t += d.max(MIN_STEP);
        if t > t_max {
            return None;
        }
    }
    None
}

/// The torus, sphere traced.
fn torus(origin: Vec3, dir: Vec3) -> Option<Hit> {
    let t = sphere_trace(origin, dir, RING + TUBE + 0.01, torus_sdf)?;
    let p = origin + dir * t;
    let ring_dir = p.truncate().normalize_or_zero().extend(0.0);
    let centre = ring_dir * RING;
    let n = (p - centre).normalize();
    // Mean curvature of a torus: (R + 2r cos v) / (2r (R + r cos v)).
    let cos_v = n.dot(ring_dir);
    let curvature = (RING + 2.0 * TUBE * cos_v) / (2.0 * TUBE * (RING + TUBE * cos_v));
    let uv_scale = Vec2::new(std::f32::consts::TAU * (RING + TUBE * cos_v), std::f32::consts::TAU * TUBE);
    Some(Hit { p, n, ray: (origin, dir), distance: t, uv: uv::torus_uv(p), curvature, uv_scale })
}

/// The rounded box: half the side of its flat faces, and its edges' radius.
const BOX_HALF: f32 = 0.58;
const BOX_ROUND: f32 = 0.14;
/// The box turns this far about Z (radians), so two sides and the top show.
const BOX_TURN: f32 = 0.5;

/// The box's frame: world to box coordinates and back.
fn box_turn(p: Vec3, angle: f32) -> Vec3 {
    let (s, c) = angle.sin_cos();
    Vec3::new(c * p.x - s * p.y, s * p.x + c * p.y, p.z)
}

/// Exact distance to the rounded box, in box coordinates: what the tests
/// hold [`box_trace`] to.
#[cfg(test)]
fn box_sdf(q: Vec3) -> f32 {
    let d = q.abs() - Vec3::splat(BOX_HALF);
    d.max(Vec3::ZERO).length() + d.max_element().min(0.0) - BOX_ROUND
}

/// The distance along the ray (origin `o` outside the box, unit direction
/// `d`, in box coordinates) to where it first meets the rounded box, in
/// closed form. The rounded box is the union of convex pieces: three
/// crossed slabs (each pair of flat faces pushed out by the radius), twelve
/// edge cylinders and eight corner spheres; the ray meets it where it
/// first enters any of them. Most rays enter the bounding cube through a
/// flat face, which is the hit itself; the others are tried against every
/// piece. (Sphere tracing them gave up after 128 steps on rays grazing
/// the rounded silhouette, and so missed some that pass inside it.)
fn box_trace(o: Vec3, d: Vec3) -> Option<f32> {
    let h = Vec3::splat(BOX_HALF);
    let extent = Vec3::splat(BOX_HALF + BOX_ROUND);
    let enter = slab_entry(o, d, extent)?;
    let p = o + d * enter;
    let beyond_flat = (p.abs() - h).to_array().iter().filter(|&&c| c > 0.0).count();
    if enter > 0.0 && beyond_flat == 1 {
        return Some(enter);
    }
    let mut first: Option<f32> = None;
    let mut meet = |t: Option<f32>| {
        if let Some(t) = t {
            first = Some(first.map_or(t, |f| f.min(t)));
        }
    };
    for axis in 0..3 {
        // The slabs crossed along `axis`: the flat faces across it, pushed out.
        let mut crossed = h;
        crossed[axis] += BOX_ROUND;
        meet(slab_entry(o, d, crossed));
        // The four edges along `axis`.
        for corner in 0..4 {
            let mut centre = h;
            centre[axis] = 0.0;
            centre[(axis + 1) % 3] *= if corner & 1 == 0 { 1.0 } else { -1.0 };
            centre[(axis + 2) % 3] *= if corner & 2 == 0 { 1.0 } else { -1.0 };
            meet(cylinder_entry(o, d, centre, axis));
        }
    }
    for corner in 0..8 {
        let sign = |bit: usize| if corner & bit == 0 { 1.0 } else { -1.0 };
        meet(sphere_entry(o - h * Vec3::new(sign(1), sign(2), sign(4)), d, BOX_ROUND));
    }
    first
}

/// Where the ray (origin `o`, direction `d`) enters the box from −`half`
/// to `half`: 0 when it starts inside, None when it misses it.
fn slab_entry(o: Vec3, d: Vec3, half: Vec3) -> Option<f32> {
    // Division by a zero component gives ±∞: that slab never bounds the
    // ray (and `min_element`/`max_element` drop the NaN of 0 · ∞).
    let (near, far) = ((-half - o) / d, (half - o) / d);
    let enter = near.min(far).max_element().max(0.0);
    let exit = near.max(far).min_element();
    (!enter.is_nan() && !exit.is_nan() && enter <= exit).then_some(enter)
}

/// Where the ray (origin `o` relative to the sphere's centre, unit
/// direction `d`) enters the sphere of `radius`, if ahead of it.
fn sphere_entry(o: Vec3, d: Vec3, radius: f32) -> Option<f32> {
    let b = o.dot(d);
    let disc = b * b - (o.length_squared() - radius * radius);
    let t = -b - disc.max(0.0).sqrt();
    (disc >= 0.0 && t >= 0.0).then_some(t)
}

/// Where the ray (origin `o`, unit direction `d`) enters the side of the
/// box's edge cylinder along `axis` through `centre` (its middle), of the
/// edges' radius and the flat faces' length, if ahead of it. Rays through
/// its ends meet a corner sphere first.
fn cylinder_entry(o: Vec3, d: Vec3, centre: Vec3, axis: usize) -> Option<f32> {
    let (mut across_o, mut across_d) = (o - centre, d);
    across_o[axis] = 0.0;
    across_d[axis] = 0.0;
    let a = across_d.length_squared();
    if a < 1e-12 {
        return None; // along the axis: it can only enter by an end
    }
    let b = across_o.dot(across_d);
    let disc = b * b - a * (across_o.length_squared() - BOX_ROUND * BOX_ROUND);
    let t = (-b - disc.max(0.0).sqrt()) / a;
    let along = o[axis] + d[axis] * t;
    (disc >= 0.0 && t >= 0.0 && along.abs() <= BOX_HALF).then_some(t)
}

/// The rounded box, met by [`box_trace`]. Normals are exact
/// (the direction from the inner box to the point), curvature is 0 on the
/// faces, 1/(2r) on the edges and 1/r at the corners, and uv is the
/// dominant face's square.
fn rounded_box(origin: Vec3, dir: Vec3) -> Option<Hit> {
    let (o, d) = (box_turn(origin, -BOX_TURN), box_turn(dir, -BOX_TURN));
    let t = box_trace(o, d)?;
    let q = o + d * t;
    let outside = (q.abs() - Vec3::splat(BOX_HALF)).max(Vec3::ZERO);
    let n = (outside * q.signum()).normalize_or(Vec3::Z);
    let rounded = outside.to_array().iter().filter(|&&c| c > 1e-4).count();
    let curvature = match rounded {
        0 | 1 => 0.0,
        2 => 0.5 / BOX_ROUND,
        _ => 1.0 / BOX_ROUND,
    };
    // The dominant face's square, v down from its top edge.
    let extent = BOX_HALF + BOX_ROUND;
    let a = n.abs();
    let (x, y) = if a.z >= a.x && a.z >= a.y {
        (q.x, q.y)
    } else if a.x >= a.y {
        (q.y, q.z)
    } else {
        (q.x, q.z)
    };
    let uv = Vec2::new((x / extent + 1.0) * 0.5, (1.0 - y / extent) * 0.5);
    let uv_scale = Vec2::splat(2.0 * extent);
    Some(Hit {
        p: origin + dir * t,
        n: box_turn(n, BOX_TURN),
        ray: (origin, dir),
        distance: t,
        uv,
        curvature,
        uv_scale,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_geometry_is_hit_at_the_centre_and_normals_are_unit() {
        for g in Geometry::ALL {
            let cam = Camera::framing(g);
            let (o, d) = cam.ray(0.0, 0.0);
            let hit = intersect(g, o, d);
            if g == Geometry::Torus {
                // The torus has a hole; aim at the front of the ring instead.
                let o = cam.eye;
                let d = (Vec3::new(0.0, -0.7, 0.0) - o).normalize();
                let h = intersect(g, o, d).expect("torus");
                assert!((h.n.length() - 1.0).abs() < 1e-4);
                assert!(torus_sdf(h.p).abs() < 1e-4);
                continue;
            }
            let h = hit.unwrap_or_else(|| panic!("{g:?}"));
            assert!((h.n.length() - 1.0).abs() < 1e-5);
            assert!(h.n.dot(d) < 0.0, "{g:?} normal faces the camera");
            assert_eq!(Geometry::from_name(g.name()), Some(g));
        }
        let cam = Camera::framing(Geometry::Sphere);
        let (o, d) = cam.ray(0.99, 0.99);
        assert!(intersect(Geometry::Sphere, o, d).is_none(), "corners miss the sphere");
    }

    /// The preview camera's rays toward the box through a (2n + 1)²
    /// grid of view coordinates `spacing` apart.
    fn box_view_rays(n: i32, spacing: f32) -> impl Iterator<Item = (Vec3, Vec3)> {
        let cam = Camera::framing(Geometry::Box);
        (-n..=n).flat_map(move |i| (-n..=n).map(move |j| cam.ray(i as f32 * spacing, j as f32 * spacing)))
    }

    #[test]
    fn the_box_is_met_where_tracing_its_distance_field_from_afar_meets_it() {
        // Rays over the whole view and past its silhouette, through faces,
        // rounded edges and corners: entering by the bounding cube finds
        // the hits (and misses) a trace from the bounding sphere does.
        let (mut hits, mut rounded) = (0, 0);
        for (o, d) in box_view_rays(40, 1.0 / 36.0) {
            let (turned_o, turned_d) = (box_turn(o, -BOX_TURN), box_turn(d, -BOX_TURN));
            let reference = sphere_trace(turned_o, turned_d, (BOX_HALF + BOX_ROUND) * 3f32.sqrt() + 0.01, box_sdf);
            match (reference, intersect(Geometry::Box, o, d)) {
                (Some(t), Some(h)) => {
                    assert!((t - h.distance).abs() < 1e-3, "ray {d}: {t} vs {}", h.distance);
                    hits += 1;
                    rounded += usize::from(h.curvature > 0.0);
                }
                (None, None) => {}
                (t, h) => panic!("ray {d}: traced {t:?}, found {:?}", h.map(|h| h.distance)),
            }
        }
        assert!(hits > 1000 && rounded > 50, "{hits} hits, {rounded} on rounded edges or corners");
    }

    /// Traces `rays` rays from all around (3 units from the origin) toward
    /// points within `reach` of the origin on each axis, and holds `trace`
    /// to the distance field `sdf` it meets: a hit is on the surface with
    /// nothing of the shape before it along the ray, a miss never enters
    /// the shape. Returns the hits and the misses.
    fn assert_first_hits(
        trace: impl Fn(Vec3, Vec3) -> Option<f32>,
        sdf: impl Fn(Vec3) -> f32,
        reach: Vec3,
        rays: usize,
    ) -> (usize, usize) {
        let mut rng = crate::hash::SplitMix64::new(17);
        let (mut hits, mut misses) = (0, 0);
        for _ in 0..rays {
            let from = Vec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            let o = from.normalize_or(Vec3::X) * 3.0;
            let target =
                Vec3::new(rng.range(-reach.x, reach.x), rng.range(-reach.y, reach.y), rng.range(-reach.z, reach.z));
            let d = (target - o).normalize();
            let along = |t: f32| sdf(o + d * t);
            match trace(o, d) {
                Some(t) => {
                    assert!(along(t).abs() < 2e-5, "ray {o} {d}: {} off the surface at {t}", along(t));
                    let before = (0..2000).map(|k| along(t * k as f32 / 2000.0)).fold(f32::MAX, f32::min);
                    assert!(before > -1e-6, "ray {o} {d}: the shape is met before {t}");
                    hits += 1;
                }
                None => {
                    let least = (0..6000).map(|k| along(6.0 * k as f32 / 6000.0)).fold(f32::MAX, f32::min);
                    assert!(least > -1e-5, "ray {o} {d}: missed, though it passes {least} inside");
                    misses += 1;
                }
            }
        }
        (hits, misses)
    }

    #[test]
    fn box_trace_finds_the_first_point_of_the_distance_field_on_rays_from_every_side() {
        // Many rays graze the box's rounded edges and corners.
        let (hits, misses) = assert_first_hits(box_trace, box_sdf, Vec3::ONE, 4000);
        assert!(hits > 1000 && misses > 500, "{hits} hits, {misses} misses");
    }

    #[test]
    fn the_torus_is_met_at_the_first_point_of_its_distance_field_through_its_hole_too() {
        // Many rays graze the ring's near side on their way through the
        // hole to its far side.
        let trace = |o, d| intersect(Geometry::Torus, o, d).map(|h| h.distance);
        let (hits, misses) = assert_first_hits(trace, torus_sdf, Vec3::new(1.1, 1.1, 0.4), 6000);
        assert!(hits > 2000 && misses > 1000, "{hits} hits, {misses} misses");
    }

    #[test]
    fn the_box_normal_is_its_distance_gradient_and_its_faces_are_flat() {
        let (mut hits, mut flat) = (0, 0);
        for (o, d) in box_view_rays(6, 0.15) {
            let Some(h) = intersect(Geometry::Box, o, d) else { continue };
            hits += 1;
            let q = box_turn(h.p, -BOX_TURN);
            assert!(box_sdf(q).abs() < 1e-4, "on the surface");
            let e = 1e-3;
            let diff = |axis: Vec3| box_sdf(q + axis * e) - box_sdf(q - axis * e);
            let gradient = Vec3::new(diff(Vec3::X), diff(Vec3::Y), diff(Vec3::Z)).normalize();
            assert!((box_turn(gradient, BOX_TURN) - h.n).length() < 1e-2, "{} vs {}", gradient, h.n);
            assert!(h.n.dot(d) < 0.0 && (0.0..=1.0).contains(&h.uv.x) && (0.0..=1.0).contains(&h.uv.y));
            flat += usize::from(h.curvature == 0.0);
        }
        assert!(hits > 60 && flat > hits / 2, "{hits} hits, {flat} on flat faces");
    }
}
