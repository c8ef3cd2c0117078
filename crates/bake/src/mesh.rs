//! Meshes with UVs: read an OBJ, find the triangle under each point of UV
//! space, interpolate position and normal there, and grow UV islands by a
//! margin so mip-maps show no seams.

use std::path::Path;

use texcore::glam::{Vec2, Vec3};

use crate::mapping::SurfacePoint;

/// A triangle mesh in UV space.
pub struct UvMesh {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    triangles: Vec<[u32; 3]>,
    /// MikkTSpace tangent (xyz) and bitangent sign (w) per triangle corner.
    tangents: Vec<[f32; 4]>,
    /// Triangles overlapping each cell of a GRID × GRID grid over [0, 1]².
    cells: Vec<Vec<u32>>,
}

/// The mesh as MikkTSpace sees it: triangle corners, with OBJ's upward v.
impl mikktspace::Geometry for UvMesh {
    fn num_faces(&self) -> usize {
        self.triangles.len()
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.positions[self.triangles[face][vert] as usize].to_array()
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.normals[self.triangles[face][vert] as usize].to_array()
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        let uv = self.uvs[self.triangles[face][vert] as usize];
        [uv.x, 1.0 - uv.y]
    }
    fn set_tangent_encoded(&mut self, tangent: [f32; 4], face: usize, vert: usize) {
        self.tangents[face * 3 + vert] = tangent;
    }
}

const GRID: usize = 128;

impl UvMesh {
    /// Reads an OBJ file (all its models), triangulated. Fails when the file
    /// cannot be read or has no texture coordinates.
    ///
    /// # Errors
    /// A message naming the file.
    pub fn load(path: &Path) -> Result<Self, String> {
        let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
        let (models, _) = tobj::load_obj(path, &options).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut mesh = Self {
            positions: vec![],
            normals: vec![],
            uvs: vec![],
            triangles: vec![],
            tangents: vec![],
            cells: vec![],
        };
        for m in models {
            let m = m.mesh;
            if m.texcoords.is_empty() {
                return Err(format!(
                    "{}: the mesh has no texture coordinates (vt); UV-unwrap it first",
                    path.display()
                ));
            }
            let base = mesh.positions.len() as u32;
            let n = m.positions.len() / 3;
            mesh.positions
                .extend((0..n).map(|i| Vec3::new(m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2])));
            // OBJ's v runs upward; image rows run downward.
            mesh.uvs.extend((0..n).map(|i| Vec2::new(m.texcoords[2 * i], 1.0 - m.texcoords[2 * i + 1])));
            let has_normals = m.normals.len() == m.positions.len();
            if has_normals {
                mesh.normals
                    .extend((0..n).map(|i| Vec3::new(m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2])));
            } else {
                mesh.normals.extend(std::iter::repeat_n(Vec3::ZERO, n));
            }
            for t in m.indices.chunks_exact(3) {
                mesh.triangles.push([base + t[0], base + t[1], base + t[2]]);
            }
            if !has_normals {
                // Area-weighted vertex normals from the faces.
                let start = mesh.triangles.len() - m.indices.len() / 3;
                for &[a, b, c] in &mesh.triangles[start..] {
                    let (pa, pb, pc) =
                        (mesh.positions[a as usize], mesh.positions[b as usize], mesh.positions[c as usize]);
                    let face = (pb - pa).cross(pc - pa);
                    for v in [a, b, c] {
                        mesh.normals[v as usize] += face;
                    }
                }
            }
        }
        if mesh.triangles.is_empty() {
            return Err(format!("{}: no triangles", path.display()));
        }
        for n in &mut mesh.normals {
            *n = n.try_normalize().unwrap_or(Vec3::Z);
        }
        // Smooth tangent frames shared across triangles; where MikkTSpace
        // gives up (degenerate UVs) the per-triangle frame below is used.
        mesh.tangents = vec![[0.0; 4]; mesh.triangles.len() * 3];
        if !mikktspace::generate_tangents(&mut mesh) {
            mesh.tangents.iter_mut().for_each(|t| *t = [0.0; 4]);
        }
        mesh.cells = vec![Vec::new(); GRID * GRID];
        for (i, &[a, b, c]) in mesh.triangles.iter().enumerate() {
            let (ua, ub, uc) = (mesh.uvs[a as usize], mesh.uvs[b as usize], mesh.uvs[c as usize]);
            let lo = ua.min(ub).min(uc);
            let hi = ua.max(ub).max(uc);
            let cell = |v: f32| ((v * GRID as f32).floor().max(0.0) as usize).min(GRID - 1);
            for y in cell(lo.y)..=cell(hi.y) {
                for x in cell(lo.x)..=cell(hi.x) {
                    mesh.cells[y * GRID + x].push(i as u32);
                }
            }
        }
        Ok(mesh)
    }

    /// The surface point at `uv`, if a triangle covers it.
    #[must_use]
    pub fn point(&self, uv: Vec2) -> Option<SurfacePoint> {
        if !(0.0..1.0).contains(&uv.x) || !(0.0..1.0).contains(&uv.y) {
            return None;
        }
        let cell = (uv.y * GRID as f32) as usize * GRID + (uv.x * GRID as f32) as usize;
        for &t in &self.cells[cell.min(GRID * GRID - 1)] {
            let [a, b, c] = self.triangles[t as usize].map(|i| i as usize);
            let (ua, ub, uc) = (self.uvs[a], self.uvs[b], self.uvs[c]);
            let area = (ub - ua).perp_dot(uc - ua);
            if area.abs() < 1e-12 {
                continue;
            }
            let w1 = (uc - ub).perp_dot(uv - ub) / area;
            let w2 = (ua - uc).perp_dot(uv - uc) / area;
            let w3 = 1.0 - w1 - w2;
            if w1 < -1e-6 || w2 < -1e-6 || w3 < -1e-6 {
                continue;
            }
            let (pa, pb, pc) = (self.positions[a], self.positions[b], self.positions[c]);
            let p = pa * w1 + pb * w2 + pc * w3;
            let n =
                (self.normals[a] * w1 + self.normals[b] * w2 + self.normals[c] * w3).try_normalize().unwrap_or(Vec3::Z);
            let (e1, e2) = (pb - pa, pc - pa);
            let (d1, d2) = (ub - ua, uc - ua);
            let r = 1.0 / (d1.x * d2.y - d2.x * d1.y);
            let dpdu = (e1 * d2.y - e2 * d1.y) * r;
            let dpdv = (e2 * d1.x - e1 * d2.x) * r;
            // MikkTSpace's tangent interpolated across the triangle, with its
            // bitangent sign; the triangle's own UV derivatives otherwise.
            let corners = [0, 1, 2].map(|k| self.tangents[t as usize * 3 + k]);
            let mikk = Vec3::from_slice(&corners[0][..3]) * w1
                + Vec3::from_slice(&corners[1][..3]) * w2
                + Vec3::from_slice(&corners[2][..3]) * w3;
            let (tangent, sign) = match (mikk - n * n.dot(mikk)).try_normalize() {
                Some(t) => (t, if corners[0][3] < 0.0 { -1.0 } else { 1.0 }),
                None => {
                    let t = (dpdu - n * n.dot(dpdu)).try_normalize().unwrap_or(Vec3::X);
                    (t, if (-dpdv).dot(n.cross(t)) < 0.0 { -1.0 } else { 1.0 })
                }
            };
            let bitangent = n.cross(tangent) * sign;
            return Some(SurfacePoint {
                p,
                n,
                tangent,
                bitangent,
                curvature: None,
                scale: Vec2::new(dpdu.length(), dpdv.length()),
            });
        }
        None
    }
}

/// Grows covered texels into their uncovered neighbours `margin` times:
/// each newly covered texel takes the mean of its covered 8-neighbours.
pub fn dilate<T: Copy + Default + std::ops::Add<Output = T> + std::ops::Mul<f32, Output = T>>(
    pixels: &mut [T],
    covered: &mut [bool],
    width: usize,
    height: usize,
    margin: usize,
) {
    for _ in 0..margin {
        let before = covered.to_vec();
        let source = pixels.to_vec();
        for y in 0..height {
            for x in 0..width {
                let i = y * width + x;
                if before[i] {
                    continue;
                }
                let (mut sum, mut count) = (T::default(), 0usize);
                for dy in -1i64..=1 {
                    for dx in -1i64..=1 {
                        let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                        if nx >= 0 && ny >= 0 && (nx as usize) < width && (ny as usize) < height {
                            let j = ny as usize * width + nx as usize;
                            if before[j] {
                                sum = sum + source[j];
                                count += 1;
                            }
                        }
                    }
                }
                if count > 0 {
                    pixels[i] = sum * (1.0 / count as f32);
                    covered[i] = true;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mikktspace_frames_follow_the_uv_layout() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("torus.obj");
        std::fs::write(&path, crate::shapes::TriMesh::torus(1.0, 0.35, 64, 32).to_obj()).unwrap();
        let mesh = UvMesh::load(&path).unwrap();
        assert!(mesh.tangents.iter().any(|t| t[0] != 0.0 || t[1] != 0.0 || t[2] != 0.0), "MikkTSpace ran");
        let mut checked = 0;
        for i in 0..400 {
            let uv = Vec2::new((i % 20) as f32 / 20.0 + 0.013, (i / 20) as f32 / 20.0 + 0.017);
            let Some(sp) = mesh.point(uv) else { continue };
            assert!(sp.tangent.dot(sp.n).abs() < 1e-4 && (sp.tangent.length() - 1.0).abs() < 1e-4);
            // The tangent runs the way u grows, the bitangent the way the
            // image goes up: step across the map and compare.
            let (Some(right), Some(up)) =
                (mesh.point(uv + Vec2::new(0.004, 0.0)), mesh.point(uv - Vec2::new(0.0, 0.004)))
            else {
                continue;
            };
            assert!((right.p - sp.p).normalize().dot(sp.tangent) > 0.7, "tangent at {uv}");
            assert!((up.p - sp.p).normalize().dot(sp.bitangent) > 0.7, "bitangent at {uv}");
            checked += 1;
        }
        assert!(checked > 200, "{checked}");
    }
}
