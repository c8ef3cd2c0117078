//! Margins that continue the surface across UV seams.
//!
//! A UV island's border is either the edge of the surface itself (an open
//! boundary) or a **seam**: the surface goes on in 3D, but in another
//! island. A texture sampled with bilinear or mip-mapped filtering reads a
//! texel or more past an island's border, so the margin there must hold
//! what the surface would show if the island went on. Across a seam that
//! is the face on the other side: each margin texel is mapped over the
//! seam by unfolding that face into the plane of the island's own
//! triangle (so distances along and away from the edge are kept), and the
//! material is evaluated at the point it lands on. Where there is no face
//! across, the bake extends the island instead ([`super::dilate`]).
//!
//! The frame a margin texel is baked in is the island's: its triangle's
//! tangent frame carried over the hinge, so a normal map's margin is
//! expressed in the frame the island's texels use.

use std::collections::HashMap;

use texcore::glam::{Quat, Vec2, Vec3};

use texcore::uv::SurfacePoint;

use super::UvMesh;

/// One edge of an island's border: edge `corner` → `corner + 1` of
/// `triangle`, and the triangle across it in 3D with its corners on the
/// edge, where there is one.
#[derive(Clone, Copy, Debug)]
pub(super) struct BorderEdge {
    triangle: u32,
    corner: u8,
    across: Option<Across>,
}

impl BorderEdge {
    /// The triangle and the corner the edge starts at.
    pub(super) fn location(&self) -> (usize, usize) {
        (self.triangle as usize, self.corner as usize)
    }

    /// The triangle across and its corners at the edge's two ends.
    pub(super) fn across_location(&self) -> Option<(usize, usize, usize)> {
        self.across.map(|a| (a.triangle as usize, a.from as usize, a.to as usize))
    }

    /// Whether the surface goes on across the edge.
    pub(super) fn has_face_across(&self) -> bool {
        self.across.is_some()
    }
}

/// The face on the other side of a seam: `triangle`, whose corner `from`
/// has the position of the border edge's first end and `to` of its second.
#[derive(Clone, Copy, Debug)]
struct Across {
    triangle: u32,
    from: u8,
    to: u8,
}

/// Finds the island borders of `mesh`'s triangles and, for each, the
/// triangle across in 3D (corners welded by exact position). An edge is a
/// border when no other triangle shares it in UV space; it is a seam when
/// exactly one other triangle shares its two positions (a non-manifold
/// edge is treated as open).
pub(super) fn border_edges(positions: &[Vec3], uvs: &[Vec2], triangles: &[[u32; 3]]) -> Vec<BorderEdge> {
    let key3 = |p: Vec3| p.to_array().map(f32::to_bits);
    let mut position_ids: HashMap<[u32; 3], u32> = HashMap::new();
    let mut uv_ids: HashMap<(u32, [u32; 2]), u32> = HashMap::new();
    let corner_ids: Vec<(u32, u32)> = positions
        .iter()
        .zip(uvs)
        .map(|(&p, &uv)| {
            let next = position_ids.len() as u32;
            let pid = *position_ids.entry(key3(p)).or_insert(next);
            let next = uv_ids.len() as u32;
            let uid = *uv_ids.entry((pid, uv.to_array().map(f32::to_bits))).or_insert(next);
            (pid, uid)
        })
        .collect();
    let sorted = |a: u32, b: u32| if a < b { (a, b) } else { (b, a) };
    let mut uv_edges: HashMap<(u32, u32), u32> = HashMap::new();
    let mut edges_3d: HashMap<(u32, u32), Vec<(u32, u8)>> = HashMap::new();
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (corner_ids[tri[k] as usize], corner_ids[tri[(k + 1) % 3] as usize]);
            *uv_edges.entry(sorted(a.1, b.1)).or_insert(0) += 1;
            edges_3d.entry(sorted(a.0, b.0)).or_default().push((t as u32, k as u8));
        }
    }
    let mut borders = Vec::new();
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (corner_ids[tri[k] as usize], corner_ids[tri[(k + 1) % 3] as usize]);
            if uv_edges[&sorted(a.1, b.1)] != 1 {
                continue;
            }
            let sharing = &edges_3d[&sorted(a.0, b.0)];
            let across = match sharing.as_slice() {
                [x, y] => {
                    let &(other, j) = if x.0 == t as u32 { y } else { x };
                    let o = triangles[other as usize];
                    // The other triangle runs the edge the other way round
                    // when both are wound alike; find which end is which.
                    let (j0, j1) = (j, (j + 1) % 3);
                    let from_is_j0 = corner_ids[o[j0 as usize] as usize].0 == a.0;
                    let (from, to) = if from_is_j0 { (j0, j1) } else { (j1, j0) };
                    (other != t as u32).then_some(Across { triangle: other, from, to })
                }
                _ => None,
            };
            borders.push(BorderEdge { triangle: t as u32, corner: k as u8, across });
        }
    }
    borders
}

/// The border edges near each cell of a map, for one margin: which edge is
/// nearest to a texel centre, and whether it is within the margin.
pub struct SeamFill {
    /// Map size in texels.
    size: Vec2,
    /// Texel distance within which the margin is filled across seams.
    radius: f32,
    /// Cells of `cell` texels; cell `c`'s edges are `edges[start[c]..start[c + 1]]`.
    cell: f32,
    columns: usize,
    rows: usize,
    start: Vec<u32>,
    edges: Vec<u32>,
}

/// The most cells a fill's lookup grid has; beyond it cells grow.
const MAX_CELLS: usize = 1 << 20;

impl SeamFill {
    /// The lookup for a `width × height` map with a `margin` of texels.
    pub(super) fn new(mesh: &UvMesh, width: usize, height: usize, margin: usize) -> Self {
        let size = Vec2::new(width.max(1) as f32, height.max(1) as f32);
        // The 8-neighbour growth of the margin reaches texel centres up to
        // `margin` texels away on both axes from an island's texel centre,
        // which is within a texel of the border.
        let radius = (margin as f32 + 1.0) * std::f32::consts::SQRT_2;
        let mut cell = radius.max(4.0);
        while ((size.x / cell).ceil() * (size.y / cell).ceil()) as usize > MAX_CELLS {
            cell *= 2.0;
        }
        let (columns, rows) = ((size.x / cell).ceil() as usize, (size.y / cell).ceil() as usize);
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); columns * rows];
        for (e, edge) in mesh.borders.iter().enumerate() {
            let [a, b] = mesh.edge_uvs(edge).map(|uv| uv * size);
            // Every cell within `radius` of the segment: per row of cells,
            // the x extent of the segment clipped to the row's strip
            // widened by the radius, then widened again by the radius.
            let (lo, hi) = (a.min(b) - radius, a.max(b) + radius);
            let row_range = cell_range(lo.y, hi.y, cell, rows);
            for row in row_range {
                let (y0, y1) = (row as f32 * cell - radius, (row + 1) as f32 * cell + radius);
                let Some((x0, x1)) = clip_x(a, b, y0, y1) else { continue };
                for column in cell_range(x0 - radius, x1 + radius, cell, columns) {
                    lists[row * columns + column].push(e as u32);
                }
            }
        }
        let mut start = Vec::with_capacity(lists.len() + 1);
        start.push(0u32);
        let mut edges = Vec::new();
        for list in lists {
            edges.extend(list);
            start.push(edges.len() as u32);
        }
        Self { size, radius, cell, columns, rows, start, edges }
    }

    /// The map size in texels and the margin this fill was built for.
    pub(super) fn fits(&self, width: usize, height: usize, margin: usize) -> bool {
        self.size == Vec2::new(width.max(1) as f32, height.max(1) as f32)
            && self.radius == (margin as f32 + 1.0) * std::f32::consts::SQRT_2
    }

    /// The surface point that the margin texel at `texel` (texel
    /// coordinates, x right and y down) shows: across the seam its nearest
    /// border edge lies on, when that edge is within the margin and has a
    /// face across. None for texels farther out or nearest an open border.
    #[must_use]
    pub fn point(&self, mesh: &UvMesh, texel: Vec2) -> Option<SurfacePoint> {
        if !(texel.x >= 0.0 && texel.y >= 0.0 && texel.x < self.size.x && texel.y < self.size.y) {
            return None;
        }
        let column = ((texel.x / self.cell) as usize).min(self.columns - 1);
        let row = ((texel.y / self.cell) as usize).min(self.rows - 1);
        let c = row * self.columns + column;
        let mut nearest: Option<(f32, u32)> = None;
        for &e in &self.edges[self.start[c] as usize..self.start[c + 1] as usize] {
            let [a, b] = mesh.edge_uvs(&mesh.borders[e as usize]).map(|uv| uv * self.size);
            let d = distance_to_segment(texel, a, b);
            // Ties go to the first edge, so the result never depends on
            // the order cells list their edges in.
            if d <= self.radius && nearest.is_none_or(|(best, f)| d < best || (d == best && e < f)) {
                nearest = Some((d, e));
            }
        }
        let edge = mesh.borders[nearest?.1 as usize];
        unfold(mesh, edge, texel / self.size)
    }
}

/// The cells of `count`, each `cell` long, that [lo, hi] overlaps.
fn cell_range(lo: f32, hi: f32, cell: f32, count: usize) -> std::ops::Range<usize> {
    if hi < 0.0 || lo >= cell * count as f32 {
        return 0..0;
    }
    let first = (lo.max(0.0) / cell) as usize;
    let last = ((hi / cell) as usize).min(count - 1);
    first..last + 1
}

/// The x extent of segment `a`–`b` within the strip y0 ≤ y ≤ y1.
fn clip_x(a: Vec2, b: Vec2, y0: f32, y1: f32) -> Option<(f32, f32)> {
    let (t0, t1) = if a.y == b.y {
        if a.y < y0 || a.y > y1 {
            return None;
        }
        (0.0, 1.0)
    } else {
        let (ta, tb) = ((y0 - a.y) / (b.y - a.y), (y1 - a.y) / (b.y - a.y));
        let (lo, hi) = (ta.min(tb).max(0.0), ta.max(tb).min(1.0));
        if lo > hi {
            return None;
        }
        (lo, hi)
    };
    let (xa, xb) = (a.x + (b.x - a.x) * t0, a.x + (b.x - a.x) * t1);
    Some((xa.min(xb), xa.max(xb)))
}

fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 { ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0) } else { 0.0 };
    p.distance(a + ab * t)
}

/// Barycentric weights of `p` in triangle `a b c` of a plane (outside
/// it, some are negative).
fn barycentric(p: Vec2, [a, b, c]: [Vec2; 3]) -> [f32; 3] {
    let area = (b - a).perp_dot(c - a);
    let w1 = (c - b).perp_dot(p - b) / area;
    let w2 = (a - c).perp_dot(p - c) / area;
    [w1, w2, 1.0 - w1 - w2]
}

/// The point of the face across `edge` that map position `uv`, outside
/// `edge`'s triangle, shows when that face is unfolded into the
/// triangle's plane; in the triangle's tangent frame carried over the
/// hinge.
fn unfold(mesh: &UvMesh, edge: BorderEdge, uv: Vec2) -> Option<SurfacePoint> {
    let across = edge.across?;
    let t = edge.triangle as usize;
    let (k0, k1) = (edge.corner as usize, (edge.corner as usize + 1) % 3);
    let k2 = 3 - k0 - k1;
    let tri = mesh.triangles[t].map(|i| i as usize);
    let w = barycentric(uv, tri.map(|i| mesh.uvs[i]));
    // The extrapolated point in the plane of the island's triangle, in 2D
    // coordinates along the shared edge (x) and toward the triangle (y).
    let (a, b, c) = (mesh.positions[tri[k0]], mesh.positions[tri[k1]], mesh.positions[tri[k2]]);
    let p = mesh.positions[tri[0]] * w[0] + mesh.positions[tri[1]] * w[1] + mesh.positions[tri[2]] * w[2];
    let x_axis = (b - a).try_normalize()?;
    let y_axis = ((c - a) - x_axis * x_axis.dot(c - a)).try_normalize()?;
    let flat = |q: Vec3| Vec2::new(x_axis.dot(q - a), y_axis.dot(q - a));
    // The face across, unfolded about the edge onto the other side.
    let other = mesh.triangles[across.triangle as usize].map(|i| i as usize);
    let far = 3 - across.from as usize - across.to as usize;
    let d = mesh.positions[other[far]];
    let along = x_axis.dot(d - a);
    let away = ((d - a) - x_axis * along).length();
    let mut unfolded = [Vec2::ZERO; 3];
    unfolded[across.from as usize] = Vec2::ZERO;
    unfolded[across.to as usize] = Vec2::new(a.distance(b), 0.0);
    unfolded[far] = Vec2::new(along, -away);
    let mut w_across = barycentric(flat(p), unfolded);
    if w_across.iter().any(|w| !w.is_finite()) {
        return None;
    }
    // A margin wider than the face across would leave it: stay on its
    // nearest side (clamped weights keep the point on the face).
    if w_across.iter().any(|&w| w < 0.0) {
        w_across = w_across.map(|w| w.max(0.0));
        let sum: f32 = w_across.iter().sum();
        w_across = w_across.map(|w| w / sum);
    }
    let mut sp = mesh.surface_at(across.triangle as usize, w_across);
    // The island's frame, turned over the hinge onto the face across.
    let own = mesh.surface_at(t, w);
    // The hinge turns about the shared edge by the angle between the faces.
    let (n_own, n_across) = (mesh.face_normal(t)?, mesh.face_normal(across.triangle as usize)?);
    let hinge = Quat::from_axis_angle(x_axis, x_axis.dot(n_own.cross(n_across)).atan2(n_own.dot(n_across)));
    let turned = hinge * own.tangent;
    let tangent = (turned - sp.n * sp.n.dot(turned)).try_normalize().unwrap_or(sp.tangent);
    let sign = if own.bitangent.dot(own.n.cross(own.tangent)) < 0.0 { -1.0 } else { 1.0 };
    sp.tangent = tangent;
    sp.bitangent = sp.n.cross(tangent) * sign;
    sp.scale = own.scale;
    Some(sp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::TriMesh;

    fn cube() -> UvMesh {
        UvMesh::from_obj(TriMesh::cube(1.0, 0.02).to_obj_mesh()).unwrap()
    }

    #[test]
    fn a_cube_of_six_islands_has_every_border_a_seam() {
        let mesh = cube();
        // Four border edges per face, each with a face across.
        assert_eq!(mesh.borders.len(), 24);
        assert!(mesh.borders.iter().all(|e| e.across.is_some()));
        // A plane of one island has only open borders.
        let plane = UvMesh::from_obj(TriMesh::plane(4).to_obj_mesh()).unwrap();
        assert_eq!(plane.borders.len(), 16);
        assert!(plane.borders.iter().all(|e| e.across.is_none()));
    }

    #[test]
    fn a_margin_texel_lands_on_the_face_across_at_its_distance_from_the_edge() {
        let mesh = cube();
        let (w, h) = (300, 200);
        let fill = SeamFill::new(&mesh, w, h, 8);
        let mut checked = 0;
        for y in 0..h {
            for x in (y % 7..w).step_by(7) {
                let texel = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                let uv = texel / Vec2::new(w as f32, h as f32);
                if mesh.point(uv).is_some() {
                    continue;
                }
                let Some(sp) = fill.point(&mesh, texel) else { continue };
                // On the cube's surface, and a unit tangent frame.
                assert!((sp.p.abs().max_element() - 1.0).abs() < 1e-4, "{texel}: {}", sp.p);
                assert!((sp.tangent.length() - 1.0).abs() < 1e-4 && sp.tangent.dot(sp.n).abs() < 1e-4);
                // Its distance from the island's nearest 3D point equals
                // the texel's distance from the island in UV (times the
                // world size of a UV unit), measured over the cube's edge.
                let nearest = (0..48)
                    .flat_map(|i| (0..48).map(move |j| Vec2::new(i as f32, j as f32)))
                    .filter_map(|d| {
                        let offset = (d - 24.0) * 0.5;
                        let probe = texel + offset;
                        mesh.point(probe / Vec2::new(w as f32, h as f32)).map(|s| (offset, s.p))
                    })
                    .min_by(|a, b| a.0.length().total_cmp(&b.0.length()));
                if let Some((offset, p)) = nearest {
                    // Over the cube edge the path bends, so the straight
                    // distance is shorter than the unfolded one, never
                    // longer; straight out from an edge (not past a corner,
                    // where the fill stays on the face across) it bends by
                    // a right angle at most.
                    let world = offset.length() * (sp.scale.x / w as f32).max(sp.scale.y / h as f32);
                    assert!(sp.p.distance(p) <= world * 1.05 + 0.03, "{texel}: {} from {p}", sp.p);
                    if offset.x == 0.0 || offset.y == 0.0 {
                        assert!(sp.p.distance(p) >= world * 0.6 - 0.03, "{texel}: {} from {p}", sp.p);
                    }
                }
                checked += 1;
            }
        }
        assert!(checked > 200, "{checked} margin texels");
    }
}
