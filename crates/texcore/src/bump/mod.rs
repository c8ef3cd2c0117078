//! Bump mapping and the shapes it is made of: Hermite blending functions,
//! ridge profiles at edges, ridges on scalar fields, and the normal
//! perturbation itself.

mod field;
pub mod hermite;
mod perturb;
mod ridge;

pub use field::FieldRidge;
pub use perturb::{BumpMethod, bump_normal};
pub use ridge::RidgeProfile;
