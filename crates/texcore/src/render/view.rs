//! What the preview shows of a material: the shape in 3D or the map the
//! bake writes, and which shaded channel.
//!
//! The map view places each pixel on the map exactly as the bake places a
//! texel (same mapping, same texel-centre sampling, same footprint, seen
//! along the normal), so an artist checks the maps they will bake; a 2×2
//! tiling shows whether its edges meet. Its light is the one dragged over
//! the shape, turned into each point's tangent frame: screen right is the
//! map's u, screen up its −v, the viewer the surface normal.

use glam::{Vec2, Vec3};

use super::scene::Geometry;
use crate::color::srgb_to_linear;
use crate::shading::{MapChannel, Surface};
use crate::uv::{self, SurfacePoint};

/// How the preview looks at the material.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum View {
    /// The shape in 3D.
    #[default]
    Shape,
    /// The map the bake writes through the shape's mapping.
    Map(MapView),
}

/// The map view's framing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapView {
    /// Show the map 2×2, repeating wherever the view is panned, to check
    /// that its edges meet.
    pub tiled: bool,
    /// Magnification: 1 fits the whole map (or its 2×2 tiling) in the image.
    pub zoom: f32,
    /// How far the view's centre is moved from the middle of what it
    /// shows, in map heights (x right, y down).
    pub pan: Vec2,
}

impl Default for MapView {
    fn default() -> Self {
        Self { tiled: false, zoom: 1.0, pan: Vec2::ZERO }
    }
}

/// What the preview's pixels show: the lit surface, or one of the maps a
/// bake writes as that map stores it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Channel {
    /// The lit surface.
    #[default]
    Lit,
    /// One quantity of the surface, as its map stores it: normals as
    /// (x, y, z) ↦ ½ + ½·(x, y, z) in the view's frame (in the map view,
    /// the tangent frame, as the bake's tangent-space maps), heights mid
    /// gray at 0, white and black at ±[`HEIGHT_RANGE`] world units.
    Map(MapChannel),
}

/// The heights the height view shows from black to white (±, world units).
pub const HEIGHT_RANGE: f32 = 0.05;

impl Channel {
    /// Every channel, for menus: the lit surface, then every map.
    pub const ALL: [Channel; 1 + MapChannel::ALL.len()] = {
        let mut all = [Channel::Lit; 1 + MapChannel::ALL.len()];
        let mut i = 0;
        while i < MapChannel::ALL.len() {
            all[i + 1] = Channel::Map(MapChannel::ALL[i]);
            i += 1;
        }
        all
    };

    /// Lowercase name (a map's is the bake's).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Channel::Lit => "lit",
            Channel::Map(map) => map.name(),
        }
    }

    /// The displayed linear color of a channel that is not lit: colors as
    /// they are, data (normals, heights, roughness, specular, opacity) decoded from
    /// sRGB so that the screen shows the same 8-bit values a PNG bake
    /// stores. `basis` is the view's right, up and toward-the-viewer.
    #[must_use]
    pub fn value(self, surface: &Surface, basis: [Vec3; 3]) -> Vec3 {
        let data = |v: Vec3| v.clamp(Vec3::ZERO, Vec3::ONE).to_array().map(srgb_to_linear).into();
        let Channel::Map(map) = self else { return surface.color };
        match map {
            MapChannel::Color => surface.color,
            MapChannel::Emission => surface.emission,
            MapChannel::Normal => {
                let n = surface.normal;
                data(Vec3::new(n.dot(basis[0]), n.dot(basis[1]), n.dot(basis[2])) * 0.5 + Vec3::splat(0.5))
            }
            MapChannel::Height => data(Vec3::splat(0.5 + 0.5 * surface.height / HEIGHT_RANGE)),
            MapChannel::Roughness => data(Vec3::splat(surface.roughness)),
            MapChannel::Specular => data(Vec3::splat(surface.specular)),
            MapChannel::Opacity => data(Vec3::splat(surface.opacity)),
        }
    }
}

/// Width over height of the map of `geometry`'s mapping, as the bake's
/// default sizes have it.
#[must_use]
pub fn map_aspect(geometry: Geometry) -> f32 {
    match geometry {
        Geometry::Plane | Geometry::Box | Geometry::Tile => 1.0,
        Geometry::Sphere | Geometry::Cylinder | Geometry::Torus => 2.0,
    }
}

/// The surface point and frame map position `uv` shows for `geometry`
/// (the box's map is the plane's).
#[must_use]
pub fn map_point(geometry: Geometry, uv: Vec2) -> SurfacePoint {
    match geometry {
        Geometry::Sphere => uv::sphere(uv),
        Geometry::Cylinder => uv::cylinder(uv),
        Geometry::Plane | Geometry::Box | Geometry::Tile => uv::plane(uv),
        Geometry::Torus => uv::torus(uv),
    }
}

impl MapView {
    /// The map position pixel point (px, py) of a `width` × `height` image
    /// shows, and the map extent of one pixel (du, dv); None off the map
    /// (never when tiled).
    #[must_use]
    pub fn locate(&self, geometry: Geometry, width: usize, height: usize, px: f32, py: f32) -> Option<(Vec2, Vec2)> {
        let aspect = map_aspect(geometry);
        let copies = if self.tiled { 2.0 } else { 1.0 };
        // What is shown, in map heights, fits the image's shorter side.
        let content = Vec2::new(aspect * copies, copies);
        let per_pixel = content.max_element() / (width.min(height) as f32 * self.zoom.max(1e-3));
        let offset = Vec2::new(px - width as f32 * 0.5, py - height as f32 * 0.5) * per_pixel;
        let at = content * 0.5 + self.pan + offset;
        let mut uv = Vec2::new(at.x / aspect, at.y);
        if self.tiled {
            uv = uv.map(|c| c.rem_euclid(1.0));
        } else if !(0.0..1.0).contains(&uv.x) || !(0.0..1.0).contains(&uv.y) {
            return None;
        }
        Some((uv, Vec2::new(per_pixel / aspect, per_pixel)))
    }
}

/// A normal of the surface at `sp`, re-expressed so that the frame of the
/// map (tangent, bitangent, normal) becomes the view's `basis` (right, up,
/// toward the viewer): lit by a light given in the view, the map shows
/// each point as if it faced the viewer.
#[must_use]
pub fn into_view(normal: Vec3, sp: &SurfacePoint, basis: [Vec3; 3]) -> Vec3 {
    basis[0] * normal.dot(sp.tangent) + basis[1] * normal.dot(sp.bitangent) + basis[2] * normal.dot(sp.n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_map_of_twice_the_images_width_puts_pixels_on_texel_centres() {
        // A 256² image of the sphere map shows a 256 × 128 map in its
        // middle rows, one texel per pixel.
        let view = MapView::default();
        for (x, y) in [(0usize, 0usize), (17, 5), (255, 127)] {
            let (uv, size) =
                view.locate(Geometry::Sphere, 256, 256, x as f32 + 0.5, (y + 64) as f32 + 0.5).expect("on the map");
            let centre = Vec2::new((x as f32 + 0.5) / 256.0, (y as f32 + 0.5) / 128.0);
            assert!((uv - centre).length() < 1e-6, "{uv} vs {centre}");
            assert_eq!(size, Vec2::new(1.0 / 256.0, 1.0 / 128.0));
        }
        assert!(view.locate(Geometry::Sphere, 256, 256, 10.0, 10.0).is_none(), "above the map");
    }

    #[test]
    fn the_tiled_view_repeats_the_map_two_by_two() {
        let view = MapView { tiled: true, ..MapView::default() };
        let (a, _) = view.locate(Geometry::Plane, 200, 200, 30.5, 40.5).unwrap();
        let (b, _) = view.locate(Geometry::Plane, 200, 200, 130.5, 140.5).unwrap();
        assert!((a - b).length() < 1e-6, "one map to the right and down is the same place");
        let zoomed = MapView { zoom: 2.0, pan: Vec2::new(0.25, 0.0), ..view };
        let (c, size) = zoomed.locate(Geometry::Plane, 200, 200, 100.0, 100.0).unwrap();
        assert!((c - Vec2::new(0.25, 0.0)).length() < 1e-6, "{c}");
        assert_eq!(size, Vec2::splat(1.0 / 200.0));
    }

    #[test]
    fn data_channels_show_the_bytes_a_png_stores() {
        let surface = Surface {
            color: Vec3::new(0.2, 0.4, 0.6),
            normal: Vec3::Z,
            emission: Vec3::ZERO,
            opacity: 1.0,
            height: HEIGHT_RANGE,
            roughness: 0.5,
            specular: 0.25,
        };
        let basis = [Vec3::X, Vec3::Y, Vec3::Z];
        let shown = |c: Channel| crate::color::linear_to_srgb(c.value(&surface, basis).x);
        assert!((shown(Channel::Map(MapChannel::Roughness)) - 0.5).abs() < 1e-5);
        assert!(
            (shown(Channel::Map(MapChannel::Specular)) - 0.25).abs() < 1e-5,
            "the specular map's byte, not roughness"
        );
        assert!((shown(Channel::Map(MapChannel::Height)) - 1.0).abs() < 1e-5, "the top of the range is white");
        assert!((shown(Channel::Map(MapChannel::Normal)) - 0.5).abs() < 1e-5, "a flat normal is (½, ½, 1)");
        assert_eq!(Channel::Map(MapChannel::Color).value(&surface, basis), surface.color);
    }

    #[test]
    fn into_view_turns_the_map_frame_into_the_view() {
        let sp = uv::sphere(Vec2::new(0.3, 0.4));
        let basis = [Vec3::X, Vec3::Y, Vec3::Z];
        assert!((into_view(sp.n, &sp, basis) - Vec3::Z).length() < 1e-5);
        assert!((into_view(sp.tangent, &sp, basis) - Vec3::X).length() < 1e-5);
        assert!((into_view(sp.bitangent, &sp, basis) - Vec3::Y).length() < 1e-5);
    }
}
