//! The shapes Patina previews textures on. A preset names the one it is
//! best judged on, so the material depends on this list and not on the
//! renderer, which knows how to intersect each shape
//! ([`crate::render::intersect`]).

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
    /// A box with rounded edges, turned to show two sides and the top:
    /// flat faces to judge tiles and bricks on.
    Box,
    /// The tile mapping's square ([`crate::tile`]), four copies laid edge
    /// to edge over [−2, 2]² of the XY plane: where the copies meet shows
    /// whether the maps repeat seamlessly.
    Tile,
}

impl Geometry {
    /// Every shape, for menus.
    pub const ALL: [Geometry; 6] =
        [Geometry::Sphere, Geometry::Plane, Geometry::Cylinder, Geometry::Torus, Geometry::Box, Geometry::Tile];

    /// Lowercase name, as presets write it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Geometry::Sphere => "sphere",
            Geometry::Plane => "plane",
            Geometry::Cylinder => "cylinder",
            Geometry::Torus => "torus",
            Geometry::Box => "box",
            Geometry::Tile => "tile",
        }
    }

    /// The shape called `name`.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|g| g.name() == name)
    }
}
