//! Value noise: a random value in [-1, 1] at every lattice point, blended by
//! the quintic fade. Blockier than gradient noise; its zeros are not pinned
//! to the lattice, which some patterns want.

use super::lattice::{Cell3, Cell4, Dual, quintic};
use crate::hash::{mix, to_unit_signed};

/// 3D value noise: value in [-1, 1] and, when `G`, its gradient.
#[inline(always)]
pub(crate) fn value3<const G: bool>(seed: i32, x: f32, y: f32, z: f32) -> Dual<3> {
    Cell3::locate(x, y, z).blend::<G>(quintic, |hashed, _| Dual::new(to_unit_signed(mix(seed, hashed)), [0.0; 3]))
}

/// 4D value noise: value in [-1, 1] and, when `G`, its gradient.
#[inline(always)]
pub(crate) fn value4<const G: bool>(seed: i32, x: f32, y: f32, z: f32, w: f32) -> Dual<4> {
    Cell4::locate([x, y, z, w]).blend::<G>(|hashed, _| Dual::new(to_unit_signed(mix(seed, hashed)), [0.0; 4]))
}
