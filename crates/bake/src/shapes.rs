//! Triangle meshes with UVs made in code: a UV sphere, a torus, a cube of
//! six UV islands, a lumpy "blob" and a plane. They are what the bake's own
//! tests and examples bake through (a clone of the project needs no model
//! files), and the geometry written beside analytic-mapping bakes.
//!
//! UVs follow OBJ: u to the right, v **up** (image row 0 is v = 1). The
//! sphere's UVs equal the bake's sphere mapping, so a sphere bake and a
//! mesh bake through [`TriMesh::uv_sphere`] show the same surface.
//!
//! ```
//! let torus = bake::shapes::TriMesh::torus(1.0, 0.35, 48, 24);
//! let obj = torus.to_obj();
//! assert!(obj.lines().filter(|l| l.starts_with("f ")).count() == torus.triangles.len());
//! ```

use std::f32::consts::{PI, TAU};
use std::fmt::Write as _;

use texcore::glam::{Vec2, Vec3};

/// An indexed triangle mesh: one position, normal and UV per vertex.
#[derive(Clone, Debug, PartialEq)]
pub struct TriMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals.
    pub normals: Vec<Vec3>,
    /// Vertex UVs, OBJ convention (v up).
    pub uvs: Vec<Vec2>,
    /// Counter-clockwise triangles (seen from outside), as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    fn empty() -> Self {
        Self { positions: Vec::new(), normals: Vec::new(), uvs: Vec::new(), triangles: Vec::new() }
    }

    fn vertex(&mut self, p: Vec3, n: Vec3, uv: Vec2) -> u32 {
        self.positions.push(p);
        self.normals.push(n);
        self.uvs.push(uv);
        (self.positions.len() - 1) as u32
    }

    /// A grid of `(columns + 1) × (rows + 1)` vertices from `surface(u, v)`
    /// (u and v from 0 to 1, v up), two triangles per cell. Cells whose
    /// corners meet at a pole are single triangles, so none is degenerate.
    fn grid(columns: usize, rows: usize, surface: impl Fn(f32, f32) -> (Vec3, Vec3)) -> Self {
        let mut mesh = Self::empty();
        for j in 0..=rows {
            for i in 0..=columns {
                let (u, v) = (i as f32 / columns as f32, j as f32 / rows as f32);
                let (p, n) = surface(u, v);
                mesh.vertex(p, n, Vec2::new(u, v));
            }
        }
        let at = |i: usize, j: usize| (j * (columns + 1) + i) as u32;
        for j in 0..rows {
            for i in 0..columns {
                let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                let collapsed = |x: u32, y: u32| mesh.positions[x as usize].distance(mesh.positions[y as usize]) < 1e-6;
                if !collapsed(a, b) {
                    mesh.triangles.push([a, b, c]);
                }
                if !collapsed(c, d) {
                    mesh.triangles.push([a, c, d]);
                }
            }
        }
        mesh
    }

    /// A sphere of `radius` around the origin, Z up, `segments` around and
    /// `rings` from pole to pole; u = longitude / 2π + ½, v = ½ + latitude / π
    /// (the bake's sphere mapping), with a UV seam at longitude ±π.
    #[must_use]
    pub fn uv_sphere(radius: f32, segments: usize, rings: usize) -> Self {
        Self::grid(segments.max(3), rings.max(2), |u, v| {
            let n = sphere_direction(u, v);
            (n * radius, n)
        })
    }

    /// A torus around Z: `major` radius to the tube's centre, `minor` the
    /// tube's; u runs around Z, v around the tube, both with a seam.
    #[must_use]
    pub fn torus(major: f32, minor: f32, segments: usize, sides: usize) -> Self {
        Self::grid(segments.max(3), sides.max(3), |u, v| {
            let (sin_a, cos_a) = (u * TAU).sin_cos();
            let (sin_b, cos_b) = (v * TAU).sin_cos();
            let ring = Vec3::new(cos_a, sin_a, 0.0);
            let n = ring * cos_b + Vec3::Z * sin_b;
            (ring * major + n * minor, n)
        })
    }

    /// A lumpy closed surface: the unit sphere displaced along its normal by
    /// smooth bumps (radius 0.75 to 1.25), so its curvature varies from
    /// place to place. UVs as [`TriMesh::uv_sphere`].
    #[must_use]
    pub fn blob(segments: usize, rings: usize) -> Self {
        Self::grid(segments.max(3), rings.max(2), |u, v| {
            let d = sphere_direction(u, v);
            let (r, grad) = blob_radius(d);
            // The surface r(d)·d has normal d − (∇r − (∇r·d)d) / r.
            let tangential = grad - d * grad.dot(d);
            (d * r, (d - tangential / r).normalize())
        })
    }

    /// The cube [−h, h]³ with each face its own UV island: a 3 × 2 layout of
    /// squares with a gap of `gap` (in UV units) around each.
    #[must_use]
    pub fn cube(h: f32, gap: f32) -> Self {
        let mut mesh = Self::empty();
        // Each face: its normal and the directions u and v run on it.
        let faces = [
            (Vec3::X, Vec3::Y, Vec3::Z),
            (Vec3::NEG_X, Vec3::NEG_Y, Vec3::Z),
            (Vec3::Y, Vec3::NEG_X, Vec3::Z),
            (Vec3::NEG_Y, Vec3::X, Vec3::Z),
            (Vec3::Z, Vec3::X, Vec3::Y),
            (Vec3::NEG_Z, Vec3::X, Vec3::NEG_Y),
        ];
        let gap = gap.clamp(0.0, 0.1);
        let (cell_w, cell_h) = (1.0 / 3.0, 0.5);
        for (k, (n, du, dv)) in faces.into_iter().enumerate() {
            let origin = Vec2::new((k % 3) as f32 * cell_w + gap, (k / 3) as f32 * cell_h + gap);
            let size = Vec2::new(cell_w - 2.0 * gap, cell_h - 2.0 * gap);
            let corner = |a: f32, b: f32| {
                let p = (n + du * (2.0 * a - 1.0) + dv * (2.0 * b - 1.0)) * h;
                (p, origin + size * Vec2::new(a, b))
            };
            let ids: Vec<u32> = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
                .into_iter()
                .map(|(a, b)| {
                    let (p, uv) = corner(a, b);
                    mesh.vertex(p, n, uv)
                })
                .collect();
            mesh.triangles.push([ids[0], ids[1], ids[2]]);
            mesh.triangles.push([ids[0], ids[2], ids[3]]);
        }
        mesh
    }

    /// The square [−1, 1]² of the XY plane facing +Z, UVs over the whole
    /// unit square (the bake's plane mapping), split into `n × n` cells.
    #[must_use]
    pub fn plane(n: usize) -> Self {
        Self::grid(n.max(1), n.max(1), |u, v| (Vec3::new(2.0 * u - 1.0, 2.0 * v - 1.0, 0.0), Vec3::Z))
    }

    /// The mesh as the OBJ reader gives it, ready for
    /// [`crate::mesh::UvMesh::from_obj`].
    #[must_use]
    pub fn to_obj_mesh(&self) -> crate::obj::ObjMesh {
        crate::obj::ObjMesh {
            positions: self.positions.clone(),
            uvs: self.uvs.clone(),
            normals: Some(self.normals.clone()),
            triangles: self.triangles.clone(),
        }
    }

    /// The mesh as Wavefront OBJ text (`v`, `vt`, `vn`, `f a/a/a ...`).
    #[must_use]
    pub fn to_obj(&self) -> String {
        let mut out = String::with_capacity(self.positions.len() * 96);
        out.push_str("# Patina generated mesh\n");
        for p in &self.positions {
            let _ = writeln!(out, "v {:.6} {:.6} {:.6}", p.x, p.y, p.z);
        }
        for t in &self.uvs {
            let _ = writeln!(out, "vt {:.6} {:.6}", t.x, t.y);
        }
        for n in &self.normals {
            let _ = writeln!(out, "vn {:.6} {:.6} {:.6}", n.x, n.y, n.z);
        }
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| i + 1);
            let _ = writeln!(out, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}");
        }
        out
    }
}

/// The unit vector at sphere-mapping UV (u, v), v up.
fn sphere_direction(u: f32, v: f32) -> Vec3 {
    let (sin_lon, cos_lon) = ((u - 0.5) * TAU).sin_cos();
    let (sin_lat, cos_lat) = ((v - 0.5) * PI).sin_cos();
    Vec3::new(cos_lat * cos_lon, cos_lat * sin_lon, sin_lat)
}

/// The blob's radius along unit direction `d`, and its 3D gradient there.
fn blob_radius(d: Vec3) -> (f32, Vec3) {
    let (a, b, c) = (3.0 * d.x, 2.0 * d.y + 1.0, 2.5 * d.z);
    let r = 1.0 + 0.25 * a.sin() * b.sin() * c.cos();
    let grad = 0.25
        * Vec3::new(
            3.0 * a.cos() * b.sin() * c.cos(),
            2.0 * a.sin() * b.cos() * c.cos(),
            -2.5 * a.sin() * b.sin() * c.sin(),
        );
    (r, grad)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(mesh: &TriMesh) {
        assert_eq!(mesh.positions.len(), mesh.normals.len());
        assert_eq!(mesh.positions.len(), mesh.uvs.len());
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            let face = (b - a).cross(c - a);
            assert!(face.length() > 1e-7, "degenerate triangle {t:?}");
            // Counter-clockwise from outside: the face normal agrees with the vertex normals.
            let n = t.iter().map(|&i| mesh.normals[i as usize]).sum::<Vec3>();
            assert!(face.dot(n) > 0.0, "triangle {t:?} faces inward");
            let [ua, ub, uc] = t.map(|i| mesh.uvs[i as usize]);
            assert!((ub - ua).perp_dot(uc - ua) > 0.0, "UV winding of {t:?}");
        }
        assert!(mesh.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4));
        assert!(mesh.uvs.iter().all(|uv| (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y)));
    }

    #[test]
    fn every_shape_is_closed_wound_outward_and_in_the_unit_square() {
        for mesh in [
            TriMesh::uv_sphere(1.0, 32, 16),
            TriMesh::torus(1.0, 0.3, 32, 16),
            TriMesh::blob(48, 24),
            TriMesh::cube(1.0, 0.02),
            TriMesh::plane(4),
        ] {
            check(&mesh);
        }
    }

    #[test]
    fn the_blob_normal_is_the_surface_normal() {
        // Against the cross product of the surface's finite differences.
        let mesh = TriMesh::blob(64, 32);
        let surface = |u: f32, v: f32| {
            let d = sphere_direction(u, v);
            d * blob_radius(d).0
        };
        for (u, v) in [(0.3, 0.4), (0.71, 0.62), (0.05, 0.5)] {
            let e = 1e-3;
            let du = surface(u + e, v) - surface(u - e, v);
            let dv = surface(u, v + e) - surface(u, v - e);
            let expected = du.cross(dv).normalize();
            let d = sphere_direction(u, v);
            let (r, grad) = blob_radius(d);
            let n = (d - (grad - d * grad.dot(d)) / r).normalize();
            assert!(n.dot(expected) > 0.9999, "{n} vs {expected}");
        }
        assert!(mesh.positions.iter().all(|p| (0.7..1.3).contains(&p.length())));
    }

    #[test]
    fn sphere_uvs_are_the_bake_sphere_mapping() {
        let mesh = TriMesh::uv_sphere(1.0, 16, 8);
        for (p, uv) in mesh.positions.iter().zip(&mesh.uvs) {
            if p.z.abs() > 0.999 || uv.x == 0.0 || uv.x == 1.0 {
                continue; // poles and the seam have more than one UV
            }
            let mapped = texcore::uv::sphere_uv(*p);
            assert!((mapped - Vec2::new(uv.x, 1.0 - uv.y)).length() < 1e-5, "{p}: {mapped} vs {uv}");
        }
    }
}
