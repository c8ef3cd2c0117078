//! UV mappings: which surface point each texel of a map shows. They are
//! texcore's ([`texcore::uv`]), shared with the preview's map view, so a
//! bake and the preview agree texel for texel: u left to right, v top to
//! bottom, row 0 the top of the map (the sphere's north pole), every texel
//! sampled at its centre.

pub use texcore::uv::{
    SurfacePoint, cylinder, cylinder_frame, cylinder_uv, latitude, longitude, plane, plane_uv, sin_cos, sphere,
    sphere_frame, sphere_point, sphere_uv,
};
