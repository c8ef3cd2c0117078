//! The preview renderer: a shape, a light and a material, rendered coarse to
//! fine on all cores, cancellable between tiles, reporting every pass.
//!
//! Pass 0 evaluates every S-th pixel in x and y (S a power of two); each
//! later pass halves the step and evaluates only the pixels new at that
//! step, so every pixel is evaluated exactly once and the final image is
//! bit-identical to a one-pass render. Between passes each pixel shows its
//! nearest computed sample. Optional antialiasing passes then add one
//! jittered subsample each to the pixels beside a visible step, until a
//! pixel's samples agree (but on the silhouette). A render can keep the
//! shaded surface of every pixel ([`Shaded`]), so a new light is applied
//! without evaluating the material again. Lighting ([`Light`]) is a key light, a
//! sky-and-ground environment and roughness-sized highlights, tone mapped
//! so bright emission rolls off. Besides the lit shape, the preview shows
//! any shaded channel, and the map view shows the map the bake writes.

mod contrast;
mod image;
mod light;
mod progressive;
mod scene;
mod view;

pub use contrast::{VISIBLE_STEP, needs_more_samples, visibly_differ};
pub use image::Image;
pub use light::{
    LANES, Light, Pixels, RaysAndSurfaces, TONE_KNEE, blinn_phong_exponent, fresnel, reflectance, tone_map,
};
pub use progressive::{
    Cancelled, Generation, PassReport, RenderSettings, Scene, Shaded, antialias, render, render_keeping, render_once,
    render_thumbnails,
};
pub use scene::{Camera, Geometry, Hit, intersect};
pub use view::{Channel, HEIGHT_RANGE, MapView, View, into_view, map_aspect, map_point};
