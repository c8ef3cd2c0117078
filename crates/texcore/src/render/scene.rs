//! Preview scenes: a shape, a camera that frames it, and a light.
//!
//! Shapes sit at the origin (Z up). The sphere, cylinder and torus are seen
//! from the front and a little above; the plane is the XY plane seen from
//! above, which is where the flat textures (LED, radar, Mandelbrot) live.

use glam::{Vec2, Vec3};

/// The preview shape.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Geometry {
    /// Unit sphere.
    #[default]
    Sphere,
    /// The square [-1, 1]² of the XY plane.
    Plane,
    /// Cylinder of radius 0.7 around Z, from z = -1 to 1.
    Cylinder,
    /// Torus around Z: ring radius 0.7, tube radius 0.3.
    Torus,
}

impl Geometry {
    /// Every shape, for menus.
    pub const ALL: [Geometry; 4] = [Geometry::Sphere, Geometry::Plane, Geometry::Cylinder, Geometry::Torus];

    /// Lowercase name, as presets write it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Geometry::Sphere => "sphere",
            Geometry::Plane => "plane",
            Geometry::Cylinder => "cylinder",
            Geometry::Torus => "torus",
        }
    }

    /// The shape called `name`.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|g| g.name() == name)
    }
}

/// Where the light comes from and how the surface answers it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Unit direction toward the light.
    pub direction: Vec3,
    /// Light reaching every point regardless of its normal.
    pub ambient: f32,
    /// Strength of the specular highlight.
    pub specular: f32,
}

impl Default for Light {
    fn default() -> Self {
        Self { direction: Vec3::new(-0.5, -0.8, 0.6).normalize(), ambient: 0.15, specular: 0.25 }
    }
}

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
    /// Surface parameterization.
    pub uv: Vec2,
    /// Mean curvature.
    pub curvature: f32,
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

/// Intersects the ray with `geometry`.
#[must_use]
pub fn intersect(geometry: Geometry, origin: Vec3, dir: Vec3) -> Option<Hit> {
    match geometry {
        Geometry::Sphere => {
            let b = origin.dot(dir);
            let disc = b * b - (origin.length_squared() - 1.0);
            if disc < 0.0 {
                return None;
            }
            let t = -b - disc.sqrt();
            (t > 0.0).then(|| {
                let p = origin + dir * t;
                let n = p.normalize();
                let uv = Vec2::new(
                    n.y.atan2(n.x) / std::f32::consts::TAU + 0.5,
                    n.z.clamp(-1.0, 1.0).asin() / std::f32::consts::PI + 0.5,
                );
                Hit { p, n, ray: (origin, dir), distance: t, uv, curvature: 1.0 }
            })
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
                uv: (p.truncate() + Vec2::ONE) * 0.5,
                curvature: 0.0,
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
                    let uv = Vec2::new(p.y.atan2(p.x) / std::f32::consts::TAU + 0.5, (p.z + 1.0) * 0.5);
                    best = Some(Hit { p, n, ray: (origin, dir), distance: t, uv, curvature: 0.5 / r });
                }
            }
            // The top cap.
            if dir.z.abs() > 1e-6 {
                let t = (1.0 * origin.z.signum() - origin.z) / dir.z;
                let p = origin + dir * t;
                if t > 0.0 && p.truncate().length() <= r && best.is_none_or(|h| t < h.distance) {
                    let uv = (p.truncate() / r + Vec2::ONE) * 0.5;
                    best = Some(Hit {
                        p,
                        n: Vec3::Z * origin.z.signum(),
                        ray: (origin, dir),
                        distance: t,
                        uv,
                        curvature: 0.0,
                    });
                }
            }
            best
        }
        Geometry::Torus => torus(origin, dir),
    }
}

const RING: f32 = 0.7;
const TUBE: f32 = 0.3;

fn torus_sdf(p: Vec3) -> f32 {
    Vec2::new(p.truncate().length() - RING, p.z).length() - TUBE
}

/// Sphere tracing of the torus's exact distance field.
fn torus(origin: Vec3, dir: Vec3) -> Option<Hit> {
    // Start where the ray enters the torus's bounding sphere.
    let bound = RING + TUBE + 0.01;
    let b = origin.dot(dir);
    let disc = b * b - (origin.length_squared() - bound * bound);
    if disc < 0.0 {
        return None;
    }
    let mut t = (-b - disc.sqrt()).max(0.0);
    let t_max = -b + disc.sqrt();
    for _ in 0..128 {
        let p = origin + dir * t;
        let d = torus_sdf(p);
        if d < 1e-5 {
            let ring_dir = p.truncate().normalize_or_zero().extend(0.0);
            let centre = ring_dir * RING;
            let n = (p - centre).normalize();
            // Mean curvature of a torus: (R + 2r cos v) / (2r (R + r cos v)).
            let cos_v = n.dot(ring_dir);
            let curvature = (RING + 2.0 * TUBE * cos_v) / (2.0 * TUBE * (RING + TUBE * cos_v));
            let uv =
                Vec2::new(p.y.atan2(p.x) / std::f32::consts::TAU + 0.5, n.z.atan2(cos_v) / std::f32::consts::TAU + 0.5);
            return Some(Hit { p, n, ray: (origin, dir), distance: t, uv, curvature });
        }
        t += d;
        if t > t_max {
            return None;
        }
    }
    None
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
}
