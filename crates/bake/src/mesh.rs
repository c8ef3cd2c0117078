//! Meshes with UVs: read an OBJ, find the triangle under each point of UV
//! space, interpolate position and normal there, and grow UV islands by a
//! margin so mip-maps show no seams.

mod curvature;
mod seams;

use std::path::Path;
use std::sync::{Arc, Mutex};

use texcore::glam::{Vec2, Vec3};

use texcore::uv::SurfacePoint;

use crate::obj::MeshError;

pub use seams::SeamFill;

/// A triangle mesh in UV space.
pub struct UvMesh {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    triangles: Vec<[u32; 3]>,
    /// MikkTSpace tangent (xyz) and bitangent sign (w) per triangle corner.
    tangents: Vec<[f32; 4]>,
    /// Mean curvature per vertex, for textures that look at the geometry.
    curvature: Vec<f32>,
    /// Which triangles may cover each cell of UV space.
    grid: CellGrid,
    /// Triangles left out for having no area in 3D or in UV space.
    skipped: usize,
    /// The edges of the UV islands, with the face across where the
    /// surface goes on in another island.
    borders: Vec<seams::BorderEdge>,
    /// The last margin lookup built, kept for the next band of the bake.
    fill: Mutex<Option<Arc<SeamFill>>>,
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

/// Whether a triangle has too little area to bake: relative to its longest
/// edge squared, in 3D and in UV space.
fn degenerate(points: [Vec3; 3], uvs: [Vec2; 3]) -> bool {
    let [a, b, c] = points;
    let longest = (b - a).length_squared().max((c - b).length_squared()).max((a - c).length_squared());
    let [ta, tb, tc] = uvs;
    let longest_uv = (tb - ta).length_squared().max((tc - tb).length_squared()).max((ta - tc).length_squared());
    (b - a).cross(c - a).length() <= 1e-7 * longest
        || (tb - ta).perp_dot(tc - ta).abs() <= 1e-7 * longest_uv
        || longest_uv == 0.0
}

impl UvMesh {
    /// Reads an OBJ file (all its objects), triangulated; see [`crate::obj`]
    /// for what it refuses. Triangles without area (in 3D or UV space)
    /// cannot be baked and would break the tangent frames: they are left
    /// out and counted ([`UvMesh::skipped`]).
    ///
    /// # Errors
    /// A [`MeshError`]: `FILE:LINE: what is wrong`, or `FILE: reason` when
    /// it cannot be read or no triangle has area.
    pub fn load(path: &Path) -> Result<Self, MeshError> {
        let obj = crate::obj::read(path)?;
        Self::from_obj(obj).map_err(|e| match e {
            MeshError::NoArea { total, .. } => MeshError::NoArea { path: Some(path.to_path_buf()), total },
            other => other,
        })
    }

    /// The mesh of parsed OBJ data.
    ///
    /// # Errors
    /// [`MeshError::NoArea`] when no triangle has area.
    pub fn from_obj(obj: crate::obj::ObjMesh) -> Result<Self, MeshError> {
        let crate::obj::ObjMesh { positions, uvs, normals, triangles } = obj;
        let total = triangles.len();
        let triangles: Vec<[u32; 3]> = triangles
            .into_iter()
            .filter(|t| !degenerate(t.map(|i| positions[i as usize]), t.map(|i| uvs[i as usize])))
            .collect();
        if triangles.is_empty() {
            return Err(MeshError::NoArea { path: None, total });
        }
        let has_normals = normals.is_some();
        let mut mesh = Self {
            normals: normals.unwrap_or_else(|| vec![Vec3::ZERO; positions.len()]),
            positions,
            // OBJ's v runs upward; image rows run downward.
            uvs: uvs.into_iter().map(|t| Vec2::new(t.x, 1.0 - t.y)).collect(),
            skipped: total - triangles.len(),
            triangles,
            tangents: vec![],
            curvature: vec![],
            grid: CellGrid::default(),
            borders: Vec::new(),
            fill: Mutex::new(None),
        };
        if !has_normals {
            // Area-weighted vertex normals from the faces.
            for &[a, b, c] in &mesh.triangles {
                let (pa, pb, pc) = (mesh.positions[a as usize], mesh.positions[b as usize], mesh.positions[c as usize]);
                let face = (pb - pa).cross(pc - pa);
                for v in [a, b, c] {
                    mesh.normals[v as usize] += face;
                }
            }
        }
        for n in &mut mesh.normals {
            *n = n.try_normalize().unwrap_or(Vec3::Z);
        }
        mesh.curvature = curvature::mean_curvature(&mesh.positions, &mesh.normals, &mesh.triangles);
        // Smooth tangent frames shared across triangles; where MikkTSpace
        // gives up the per-triangle frame of `point` is used.
        mesh.tangents = vec![[0.0; 4]; mesh.triangles.len() * 3];
        if !mikktspace::generate_tangents(&mut mesh) {
            mesh.tangents.iter_mut().for_each(|t| *t = [0.0; 4]);
        }
        let uv_triangles: Vec<[Vec2; 3]> = mesh.triangles.iter().map(|t| t.map(|i| mesh.uvs[i as usize])).collect();
        mesh.grid = CellGrid::new(&uv_triangles);
        mesh.borders = seams::border_edges(&mesh.positions, &mesh.uvs, &mesh.triangles);
        Ok(mesh)
    }

    /// How many triangles were left out for having no area.
    #[must_use]
    pub fn skipped(&self) -> usize {
        self.skipped
    }

    /// Entries of the cell grid that finds triangles: bounded by a small
    /// multiple of the triangle count, whatever the UV layout.
    #[must_use]
    pub fn grid_entries(&self) -> usize {
        self.grid.triangles.len()
    }

    /// How the island borders of a `width × height` map are filled over a
    /// `margin` of texels: across seams from the face on the other side
    /// (see [`SeamFill`]). Built once per map size and margin.
    #[must_use]
    pub fn seam_fill(&self, width: usize, height: usize, margin: usize) -> Arc<SeamFill> {
        let mut kept = self.fill.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        match &*kept {
            Some(fill) if fill.fits(width, height, margin) => fill.clone(),
            _ => {
                let fill = Arc::new(SeamFill::new(self, width, height, margin));
                *kept = Some(fill.clone());
                fill
            }
        }
    }

    /// Island border edges, and how many of them are seams (the surface
    /// goes on across them in another island).
    #[must_use]
    pub fn border_counts(&self) -> (usize, usize) {
        (self.borders.len(), self.borders.iter().filter(|e| e.has_face_across()).count())
    }

    /// Every seam edge as its two ends' UVs on this side and on the other
    /// (image rows down), the ends paired by position.
    #[must_use]
    pub fn seam_edges(&self) -> Vec<([Vec2; 2], [Vec2; 2])> {
        self.borders.iter().filter_map(|e| Some((self.edge_uvs(e), self.across_uvs(e)?))).collect()
    }

    /// The UVs of a border edge's two ends.
    fn edge_uvs(&self, edge: &seams::BorderEdge) -> [Vec2; 2] {
        let (t, k) = edge.location();
        let tri = self.triangles[t];
        [self.uvs[tri[k] as usize], self.uvs[tri[(k + 1) % 3] as usize]]
    }

    /// The UVs, in the island across, of a seam edge's two ends.
    fn across_uvs(&self, edge: &seams::BorderEdge) -> Option<[Vec2; 2]> {
        let (t, from, to) = edge.across_location()?;
        let tri = self.triangles[t];
        Some([self.uvs[tri[from] as usize], self.uvs[tri[to] as usize]])
    }

    /// The unit normal of triangle `t`'s plane.
    fn face_normal(&self, t: usize) -> Option<Vec3> {
        let [a, b, c] = self.triangles[t].map(|i| self.positions[i as usize]);
        (b - a).cross(c - a).try_normalize()
    }

    /// The surface point of triangle `t` at barycentric weights `w`: the
    /// interpolated position and normal, and the tangent frame.
    fn surface_at(&self, t: usize, [w1, w2, w3]: [f32; 3]) -> SurfacePoint {
        let [a, b, c] = self.triangles[t].map(|i| i as usize);
        let (ua, ub, uc) = (self.uvs[a], self.uvs[b], self.uvs[c]);
        let (pa, pb, pc) = (self.positions[a], self.positions[b], self.positions[c]);
        let p = pa * w1 + pb * w2 + pc * w3;
        let n = (self.normals[a] * w1 + self.normals[b] * w2 + self.normals[c] * w3).try_normalize().unwrap_or(Vec3::Z);
        let (e1, e2) = (pb - pa, pc - pa);
        let (d1, d2) = (ub - ua, uc - ua);
        let r = 1.0 / (d1.x * d2.y - d2.x * d1.y);
        let dpdu = (e1 * d2.y - e2 * d1.y) * r;
        let dpdv = (e2 * d1.x - e1 * d2.x) * r;
        // MikkTSpace's tangent interpolated across the triangle, with its
        // bitangent sign; the triangle's own UV derivatives otherwise.
        let corners = [0, 1, 2].map(|k| self.tangents[t * 3 + k]);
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
        let curvature = self.curvature[a] * w1 + self.curvature[b] * w2 + self.curvature[c] * w3;
        SurfacePoint {
            p,
            n,
            tangent,
            bitangent,
            curvature: Some(curvature),
            scale: Vec2::new(dpdu.length(), dpdv.length()),
        }
    }

    /// Every triangle corner, three per triangle in order: the surface
    /// point there and its UV (image rows down, as glTF stores it).
    #[must_use]
    pub fn corners(&self) -> Vec<(SurfacePoint, Vec2)> {
        let mut out = Vec::with_capacity(self.triangles.len() * 3);
        for (t, corners) in self.triangles.iter().enumerate() {
            for (k, &i) in corners.iter().enumerate() {
                let mut w = [0.0; 3];
                w[k] = 1.0;
                out.push((self.surface_at(t, w), self.uvs[i as usize]));
            }
        }
        out
    }

    /// The surface point at `uv`, if a triangle covers it.
    #[must_use]
    pub fn point(&self, uv: Vec2) -> Option<SurfacePoint> {
        if !(0.0..1.0).contains(&uv.x) || !(0.0..1.0).contains(&uv.y) {
            return None;
        }
        for &t in self.grid.candidates(uv) {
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
            return Some(self.surface_at(t as usize, [w1, w2, w3]));
        }
        None
    }
}

/// The triangles that overlap each cell of a `size` × `size` grid over
/// UV space [0, 1]², found exactly row by row (each triangle clipped to the
/// row's strip gives the run of cells it touches), in triangle order, in
/// one flat array. The grid coarsens until the entries fit a budget of a
/// few per triangle, so memory stays bounded for any layout, even one
/// where every triangle spans the whole square.
#[derive(Default)]
struct CellGrid {
    size: usize,
    /// Cell `c`'s triangles are `triangles[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    triangles: Vec<u32>,
}

/// The finest grid; and entries allowed per triangle (beyond a floor of
/// four per cell of the finest grid).
const FINEST_GRID: usize = 128;
const ENTRIES_PER_TRIANGLE: usize = 16;

impl CellGrid {
    fn new(triangles: &[[Vec2; 3]]) -> Self {
        let budget = (ENTRIES_PER_TRIANGLE * triangles.len()).max(4 * FINEST_GRID * FINEST_GRID);
        let mut size = FINEST_GRID;
        while size > 1 && Self::entries(triangles, size) > budget {
            size /= 2;
        }
        let mut counts = vec![0u32; size * size + 1];
        for t in triangles {
            Self::cells_of(t, size, |c| counts[c + 1] += 1);
        }
        for c in 1..counts.len() {
            counts[c] += counts[c - 1];
        }
        let mut fill = counts.clone();
        let mut list = vec![0u32; counts[size * size] as usize];
        for (i, t) in triangles.iter().enumerate() {
            Self::cells_of(t, size, |c| {
                list[fill[c] as usize] = i as u32;
                fill[c] += 1;
            });
        }
        Self { size, start: counts, triangles: list }
    }

    /// How many entries a grid of `size` would hold (counted a row of
    /// cells at a time, without visiting cells).
    fn entries(triangles: &[[Vec2; 3]], size: usize) -> usize {
        triangles.iter().map(|t| Self::runs(t, size).map(|(_, x)| x.len()).sum::<usize>()).sum()
    }

    /// Calls `f` with every cell triangle `t` overlaps.
    fn cells_of(t: &[Vec2; 3], size: usize, mut f: impl FnMut(usize)) {
        for (row, xs) in Self::runs(t, size) {
            for x in xs {
                f(row * size + x);
            }
        }
    }

    /// For each cell row the triangle reaches, the run of columns it
    /// overlaps there: the x extent of the triangle clipped to the row's
    /// strip (a convex piece, so every column in between is touched),
    /// widened by a hair so points on cell borders find their triangle.
    fn runs(t: &[Vec2; 3], size: usize) -> impl Iterator<Item = (usize, std::ops::Range<usize>)> + '_ {
        const HAIR: f32 = 1e-5;
        let scale = size as f32;
        let cell = move |v: f32| ((v * scale).floor().max(0.0) as usize).min(size - 1);
        let lo = t[0].min(t[1]).min(t[2]);
        let hi = t[0].max(t[1]).max(t[2]);
        let outside = hi.x < 0.0 || hi.y < 0.0 || lo.x >= 1.0 || lo.y >= 1.0;
        let rows = if outside { 0..0 } else { cell(lo.y - HAIR)..cell(hi.y + HAIR) + 1 };
        rows.map(move |row| {
            let (y0, y1) = (row as f32 / scale - HAIR, (row + 1) as f32 / scale + HAIR);
            let (mut x0, mut x1) = (f32::INFINITY, f32::NEG_INFINITY);
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                if (y0..=y1).contains(&a.y) {
                    (x0, x1) = (x0.min(a.x), x1.max(a.x));
                }
                for y in [y0, y1] {
                    if (a.y - y) * (b.y - y) < 0.0 {
                        let x = a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y);
                        (x0, x1) = (x0.min(x), x1.max(x));
                    }
                }
            }
            let columns = if x0 > x1 || x1 < 0.0 || x0 >= 1.0 { 0..0 } else { cell(x0 - HAIR)..cell(x1 + HAIR) + 1 };
            (row, columns)
        })
    }

    /// The triangles that may cover `uv` (in [0, 1)²), in triangle order.
    fn candidates(&self, uv: Vec2) -> &[u32] {
        let cell = |v: f32| ((v * self.size as f32) as usize).min(self.size - 1);
        let c = cell(uv.y) * self.size + cell(uv.x);
        &self.triangles[self.start[c] as usize..self.start[c + 1] as usize]
    }
}

/// Grows covered texels into their uncovered neighbours `margin` times:
/// each newly covered texel takes the mean of its covered 8-neighbours.
/// Stops early once a pass covers nothing new (everything reachable is
/// covered), so a margin larger than the map costs no more than the map.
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
        let mut grew = false;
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
                    grew = true;
                }
            }
        }
        if !grew {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn load_errors_say_what_is_wrong_as_values_a_caller_can_match() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("missing.obj");
        let Err(e) = UvMesh::load(&missing) else { panic!("missing loads") };
        assert!(matches!(e, MeshError::Read(_)), "{e:?}");
        assert!(e.to_string().contains("missing.obj"), "{e}");

        let bad = dir.path().join("bad.obj");
        std::fs::write(&bad, "v 0 0 0\nv 1 0 0\nv 0 1 nan\n").unwrap();
        let Err(e) = UvMesh::load(&bad) else { panic!("bad loads") };
        assert!(matches!(e, MeshError::Content { line: Some(3), .. }), "{e:?}");
        assert!(e.to_string().starts_with(&format!("{}:3: ", bad.display())), "{e}");

        // One triangle, flat in UV space.
        let flat = dir.path().join("flat.obj");
        std::fs::write(&flat, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5 0.5\nf 1/1 2/1 3/1\n").unwrap();
        let Err(e) = UvMesh::load(&flat) else { panic!("flat loads") };
        assert!(matches!(e, MeshError::NoArea { total: 1, path: Some(_) }), "{e:?}");
        assert_eq!(
            e.to_string(),
            format!("{}: none of its 1 triangles has area in 3D and in UV space; nothing to bake", flat.display())
        );
    }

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
