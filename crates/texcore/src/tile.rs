//! The tile mapping: the plane's square ([`crate::uv::plane`]) made to
//! repeat seamlessly, so a baked map laid edge to edge on a floor shows no
//! grid of seams.
//!
//! The material is shaded as on the plane, except in a band along the
//! tile's right and bottom edges ([`BLEND`] of the tile wide). There each
//! point crossfades, with a smoothstep weight, into the point one tile to
//! the left (and one tile up): at the right edge the tile shows exactly
//! what its left edge shows, so the last column continues into the first.
//! The weight's slope is 0 at both ends of the band, so values and slopes
//! (and the bump normals that come from them) are continuous across the
//! wrap. Every texture and every channel tiles this way, animated ones at
//! every time, with nothing stretched: the rest of the tile is the
//! material itself.
//!
//! Why a crossfade and not periodic noise: it works for every texture as it
//! is — lattice noise, cellular noise, patterns, pictures, glyphs, the
//! Mandelbrot set — where periodic lattices would have to be threaded
//! through every basis, every octave's rotation and every texture's own
//! scaling. Its cost is in the band only: two or four evaluations per
//! sample there, one elsewhere; and where two unrelated parts of a noise
//! are mixed, the band has a little less contrast (at its middle the mix of
//! two independent values has 0.71 of their spread). A texture that
//! repeats every tile by itself (figures, which
//! [`crate::material::Material::prepare_tiled_at`] snaps to a whole number per
//! tile) mixes with itself and looks unchanged.
//!
//! ```
//! use texcore::glam::Vec2;
//! use texcore::tile;
//!
//! // Away from the band a point is itself; at the right edge it is the
//! // point a tile to the left.
//! assert_eq!(tile::sources(Vec2::new(0.3, 0.4)), [(Vec2::ZERO, 1.0)].into_iter().collect());
//! let edge = tile::sources(Vec2::new(1.0, 0.4));
//! assert_eq!(edge.iter().map(|s| s.1).sum::<f32>(), 1.0);
//! assert!(edge.contains(&(Vec2::new(-1.0, 0.0), 1.0)));
//! ```

use glam::{Vec2, Vec3};

use crate::material::PreparedMaterial;
use crate::shading::{ShadingContext, Surface};

/// The tile's side in world units: the plane's square [−1, 1]².
pub const SIDE: f32 = 2.0;

/// The width of the crossfade band at the right and bottom edges, as a
/// fraction of the tile.
pub const BLEND: f32 = 0.25;

/// The smoothstep weight of the next tile's point at coordinate `t`
/// (0..1 across the tile): 0 before the band, 1 at the edge.
#[must_use]
pub fn weight(t: f32) -> f32 {
    let x = ((t - (1.0 - BLEND)) / BLEND).clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Where the tile mapping evaluates the material for map position `uv`
/// (0..1 each way): shifts of `uv` (0 or −1 along each axis) with their
/// weights, which add up to 1. One source away from the band, two along
/// an edge, four at the corner.
#[must_use]
pub fn sources(uv: Vec2) -> Sources {
    let (su, sv) = (weight(uv.x), weight(uv.y));
    let mut out = Sources::default();
    for (shift_v, wv) in [(0.0, 1.0 - sv), (-1.0, sv)] {
        for (shift_u, wu) in [(0.0, 1.0 - su), (-1.0, su)] {
            let w = wu * wv;
            if w > 0.0 {
                out.push((Vec2::new(shift_u, shift_v), w));
            }
        }
    }
    out
}

/// Up to four (uv shift, weight) pairs; see [`sources`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sources {
    items: [(Vec2, f32); 4],
    len: usize,
}

impl Sources {
    fn push(&mut self, item: (Vec2, f32)) {
        self.items[self.len] = item;
        self.len += 1;
    }
}

/// The pairs as a slice: their count, iteration and lookup are the slice's.
impl std::ops::Deref for Sources {
    type Target = [(Vec2, f32)];

    fn deref(&self) -> &Self::Target {
        &self.items[..self.len]
    }
}

impl FromIterator<(Vec2, f32)> for Sources {
    fn from_iter<I: IntoIterator<Item = (Vec2, f32)>>(iter: I) -> Self {
        let mut out = Sources::default();
        for item in iter.into_iter().take(4) {
            out.push(item);
        }
        out
    }
}

/// The world offset of a uv shift on the plane's square, whose u runs
/// along +X over 2 units and v along −Y over 2 units.
#[must_use]
pub fn world_offset(shift: Vec2) -> Vec3 {
    Vec3::new(2.0 * shift.x, -2.0 * shift.y, 0.0)
}

/// The weighted mean of surfaces (weights adding up to 1): every
/// attribute mixed linearly, the normal renormalized. A single surface of
/// weight 1 comes back unchanged.
#[must_use]
pub fn blend(parts: &[(Surface, f32)]) -> Surface {
    if let [(only, _)] = parts {
        return *only;
    }
    let mut out = Surface {
        color: Vec3::ZERO,
        normal: Vec3::ZERO,
        emission: Vec3::ZERO,
        opacity: 0.0,
        height: 0.0,
        roughness: 0.0,
        specular: 0.0,
    };
    for (s, w) in parts {
        out.color += s.color * *w;
        out.normal += s.normal * *w;
        out.emission += s.emission * *w;
        out.opacity += s.opacity * w;
        out.height += s.height * w;
        out.roughness += s.roughness * w;
        out.specular += s.specular * w;
    }
    out.normal = out.normal.try_normalize().unwrap_or(parts.first().map_or(Vec3::Z, |p| p.0.normal));
    out
}

impl PreparedMaterial {
    /// The surfaces of the tile mapping at contexts `ctxs` of the plane's
    /// square (each with its map position in `uv`), into `surfaces`: each
    /// the blend of the material at its [`sources`], shaded as one batch.
    pub fn shade_tiled_into(&self, ctxs: &[ShadingContext], surfaces: &mut Vec<Surface>) {
        let mut shifted = Vec::with_capacity(ctxs.len() + ctxs.len() / 2);
        let mut weights = Vec::with_capacity(shifted.capacity());
        let mut counts = Vec::with_capacity(ctxs.len());
        for ctx in ctxs {
            let found = sources(ctx.uv);
            counts.push(found.len());
            for &(shift, w) in found.iter() {
                let offset = world_offset(shift);
                shifted.push(ShadingContext {
                    p: ctx.p + offset,
                    ray_origin: ctx.ray_origin + offset,
                    uv: ctx.uv + shift,
                    ..*ctx
                });
                weights.push(w);
            }
        }
        let mut shaded = Vec::new();
        self.shade_batch_into(&shifted, &mut shaded);
        surfaces.clear();
        let mut parts = Vec::with_capacity(4);
        let mut at = 0;
        for n in counts {
            parts.clear();
            parts.extend(shaded[at..at + n].iter().copied().zip(weights[at..at + n].iter().copied()));
            surfaces.push(blend(&parts));
            at += n;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_weight_is_a_smoothstep_over_the_band() {
        assert_eq!(weight(0.0), 0.0);
        assert_eq!(weight(1.0 - BLEND), 0.0);
        assert_eq!(weight(1.0), 1.0);
        assert!((weight(1.0 - BLEND / 2.0) - 0.5).abs() < 1e-6);
        // Flat at both ends of the band (finite differences).
        let h = 1e-4;
        assert!((weight(1.0 - BLEND + h) - weight(1.0 - BLEND)) / h < 0.01);
        assert!((weight(1.0) - weight(1.0 - h)) / h < 0.01);
    }

    #[test]
    fn sources_add_up_to_one_and_the_edge_is_the_next_tile() {
        for i in 0..=40 {
            for j in 0..=40 {
                let uv = Vec2::new(i as f32, j as f32) / 40.0;
                let s = sources(uv);
                let total: f32 = s.iter().map(|p| p.1).sum();
                assert!((total - 1.0).abs() < 1e-6, "{uv}: {total}");
            }
        }
        // The right edge at v shows exactly the left edge at v (and the
        // bottom edge the top): the same world points, the same weights.
        for v in [0.1, 0.5, 0.8, 0.9] {
            let left: Vec<_> = sources(Vec2::new(0.0, v)).iter().map(|&(s, w)| (Vec2::new(0.0, v) + s, w)).collect();
            let right: Vec<_> = sources(Vec2::new(1.0, v)).iter().map(|&(s, w)| (Vec2::new(1.0, v) + s, w)).collect();
            assert_eq!(left, right, "v = {v}");
        }
        assert_eq!(world_offset(Vec2::new(-1.0, -1.0)), Vec3::new(-2.0, 2.0, 0.0));
        let p = crate::uv::plane(Vec2::new(0.75, 0.6)).p + world_offset(Vec2::new(-1.0, -1.0));
        assert!((p - crate::uv::plane(Vec2::new(-0.25, -0.4)).p).length() < 1e-6, "the shift is the plane's");
    }

    #[test]
    fn a_lone_surface_blends_to_itself_and_normals_stay_unit() {
        let a = Surface::base(&ShadingContext::at(Vec3::ZERO, Vec3::Z));
        assert_eq!(blend(&[(a, 1.0)]), a);
        let b = Surface { normal: Vec3::X, color: Vec3::ONE, ..a };
        let m = blend(&[(a, 0.5), (b, 0.5)]);
        assert!((m.normal.length() - 1.0).abs() < 1e-6);
        assert!((m.color - Vec3::splat(0.75)).length() < 1e-6);
    }
}
