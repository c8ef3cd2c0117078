//! Mappings from a scalar to what a texture applies: parameter remapping,
//! the four-level transition mapping and splines over attribute vectors.

mod remap;
mod spline;
mod transition;

pub use remap::Remap;
pub use spline::{ColorSpace, ColorSpline, Interpolation, Knot, PreparedColorSpline, Spline};
pub use transition::{Ramp, Transition};
