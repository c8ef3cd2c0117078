//! Mappings from a scalar to what a texture applies: parameter remapping,
//! the four-level transition mapping, splines over attribute vectors, and
//! their prefiltered forms for pixels that miss part of the noise.

mod prefilter;
mod remap;
mod spline;
mod transition;

pub use prefilter::Prefiltered;
pub use remap::Remap;
pub use spline::{ColorSpace, ColorSpline, Interpolation, Knot, PreparedColorSpline, Spline};
pub use transition::{Ramp, Transition};
