//! Mean curvature at a mesh's vertices, for the textures that look at the
//! geometry (dragon scales shrink where the skin bends): the cotangent
//! Laplacian of the surface, whose length is twice the mean curvature
//! (Meyer, Desbrun, Schröder and Barr, "Discrete Differential-Geometry
//! Operators for Triangulated 2-Manifolds", 2003).
//!
//! Corners that share a position are one vertex here, so the estimate
//! crosses UV seams (where the OBJ splits vertices) as the surface does.
//! The sign follows the renderer's: positive where the surface curves away
//! from its normal, as on a sphere (1/r).

use std::collections::HashMap;

use texcore::glam::Vec3;

/// The mean curvature at each vertex of `positions` (one value per
/// vertex), from `triangles` and the vertices' unit `normals`. Vertices on
/// an open border get the mean of their neighbours' values inside (the
/// Laplacian there is one-sided), or 0 with none.
#[must_use]
pub fn mean_curvature(positions: &[Vec3], normals: &[Vec3], triangles: &[[u32; 3]]) -> Vec<f32> {
    // Weld corners by their exact position.
    let mut ids: HashMap<[u32; 3], usize> = HashMap::new();
    let weld: Vec<usize> = positions
        .iter()
        .map(|p| {
            let next = ids.len();
            *ids.entry(p.to_array().map(f32::to_bits)).or_insert(next)
        })
        .collect();
    let count = ids.len();
    let mut point = vec![Vec3::ZERO; count];
    let mut normal = vec![Vec3::ZERO; count];
    for (i, &w) in weld.iter().enumerate() {
        point[w] = positions[i];
        normal[w] += normals[i];
    }
    // Σ (cot α + cot β)(x_j − x_i) and a third of the incident area, per
    // welded vertex; edges counted by how many triangles share them.
    let mut laplacian = vec![Vec3::ZERO; count];
    let mut area = vec![0.0f32; count];
    let mut edges: HashMap<(usize, usize), u32> = HashMap::new();
    for t in triangles {
        let v = t.map(|i| weld[i as usize]);
        if v[0] == v[1] || v[1] == v[2] || v[0] == v[2] {
            continue;
        }
        let x = v.map(|i| point[i]);
        let third = (x[1] - x[0]).cross(x[2] - x[0]).length() / 6.0;
        for k in 0..3 {
            let (i, j, o) = (v[(k + 1) % 3], v[(k + 2) % 3], k);
            // The angle at corner o faces edge (i, j).
            let (a, b) = (x[(k + 1) % 3] - x[o], x[(k + 2) % 3] - x[o]);
            let cot = a.dot(b) / a.cross(b).length().max(f32::MIN_POSITIVE);
            laplacian[i] += (point[j] - point[i]) * cot;
            laplacian[j] += (point[i] - point[j]) * cot;
            area[v[k]] += third;
            *edges.entry((i.min(j), i.max(j))).or_insert(0) += 1;
        }
    }
    let mut border = vec![false; count];
    for (&(i, j), &n) in &edges {
        if n == 1 {
            border[i] = true;
            border[j] = true;
        }
    }
    let mut curvature: Vec<f32> = (0..count)
        .map(|i| {
            let n = normal[i].normalize_or_zero();
            // Δx = L / (2A) and |Δx| = 2H, pointing against the normal on
            // a sphere.
            if area[i] > 0.0 { -laplacian[i].dot(n) / (4.0 * area[i]) } else { 0.0 }
        })
        .collect();
    // Borders: the mean of the neighbours already known, starting from the
    // inner ones (a corner where two open borders meet may need a second
    // round).
    let mut known: Vec<bool> = border.iter().map(|b| !b).collect();
    for _ in 0..4 {
        let (mut sum, mut seen) = (vec![0.0f32; count], vec![0u32; count]);
        for &(i, j) in edges.keys() {
            for (a, b) in [(i, j), (j, i)] {
                if !known[a] && known[b] {
                    sum[a] += curvature[b];
                    seen[a] += 1;
                }
            }
        }
        let fresh: Vec<usize> = (0..count).filter(|&i| !known[i] && seen[i] > 0).collect();
        if fresh.is_empty() {
            break;
        }
        for i in fresh {
            curvature[i] = sum[i] / seen[i] as f32;
            known[i] = true;
        }
    }
    for i in (0..count).filter(|&i| !known[i]) {
        curvature[i] = 0.0;
    }
    weld.iter().map(|&w| curvature[w]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::TriMesh;

    fn curvatures(mesh: &TriMesh) -> Vec<f32> {
        mean_curvature(&mesh.positions, &mesh.normals, &mesh.triangles)
    }

    #[test]
    fn a_sphere_of_radius_r_has_mean_curvature_one_over_r() {
        for r in [0.5f32, 2.0] {
            let sphere = TriMesh::uv_sphere(r, 64, 32);
            let k = curvatures(&sphere);
            // Away from the poles, where the grid's triangles are fans.
            let worst = sphere
                .positions
                .iter()
                .zip(&k)
                .filter(|(p, _)| p.z.abs() < 0.8 * r)
                .map(|(_, k)| (k * r - 1.0).abs())
                .fold(0.0f32, f32::max);
            assert!(worst < 0.02, "radius {r}: curvature off 1/r by {worst} (relative)");
        }
    }

    #[test]
    fn a_flat_grid_has_none_and_a_torus_follows_its_formula() {
        let plane = TriMesh::plane(8);
        assert!(curvatures(&plane).iter().all(|k| k.abs() < 1e-4));
        // A torus's mean curvature (R + 2r cos v) / (2r (R + r cos v)) runs
        // from positive outside to negative on the inner equator.
        let (major, minor) = (1.0f32, 0.35f32);
        let torus = TriMesh::torus(major, minor, 128, 64);
        let k = curvatures(&torus);
        let mut worst = 0.0f32;
        for (p, k) in torus.positions.iter().zip(&k) {
            let cos_v = (p.truncate().length() - major) / minor;
            let expected = (major + 2.0 * minor * cos_v) / (2.0 * minor * (major + minor * cos_v));
            worst = worst.max((k - expected).abs());
        }
        assert!(worst < 0.05, "torus curvature off by {worst}");
    }
}
