//! Gradient noise: Perlin's improved noise (quintic fade, edge gradients) with
//! hashed lattice cells instead of a permutation table.
//!
//! 3D picks one of the 12 cube-edge gradients (as in Perlin 2002), 4D one of
//! the 32 gradients with one zero and three ±1 components; both are chosen by
//! hash bits that select and negate coordinates, with no table loads.

use super::lattice::{Cell3, Cell4, Dual, flip_if, quintic};
use crate::hash::mix;

/// Scale for 4D: keeps it inside [-1, 1] (measured max |v| 0.94) with a
/// spread close to 3D's.
const SCALE4: f32 = 0.8;

/// Dot product of corner gradient `h` with the offset `(x, y, z)`, and the
/// gradient vector itself.
#[inline(always)]
pub(crate) fn corner3<const G: bool>(h: i32, x: f32, y: f32, z: f32) -> Dual<3> {
    let h = h & 15;
    // Perlin's selection: u is x or y, v is y, x or z (12 and 14 repeat edges).
    let u_is_x = h < 8;
    let v_is_y = h < 4;
    let v_is_x = !v_is_y & ((h == 12) | (h == 14));
    let u = if u_is_x { x } else { y };
    let v = if v_is_y {
        y
    } else if v_is_x {
        x
    } else {
        z
    };
    let value = flip_if(h, 0, u) + flip_if(h, 1, v);
    let mut grad = [0.0; 3];
    if G {
        let su = flip_if(h, 0, 1.0);
        let sv = flip_if(h, 1, 1.0);
        let pick = |c: bool, s: f32| if c { s } else { 0.0 };
        grad = [pick(u_is_x, su) + pick(v_is_x, sv), pick(!u_is_x, su) + pick(v_is_y, sv), pick(!v_is_y & !v_is_x, sv)];
    }
    Dual::new(value, grad)
}

/// 3D gradient noise at `(x, y, z)`: value in [-1, 1] and, when `G`, its
/// analytic gradient.
#[inline(always)]
pub(crate) fn gradient3<const G: bool>(seed: i32, x: f32, y: f32, z: f32) -> Dual<3> {
    gradient3_with_fade::<G>(seed, x, y, z, quintic)
}

/// 3D gradient noise with a chosen fade curve (tests compare the quintic
/// with Perlin's original cubic).
#[inline(always)]
pub(crate) fn gradient3_with_fade<const G: bool>(
    seed: i32,
    x: f32,
    y: f32,
    z: f32,
    fade: impl Fn(f32) -> (f32, f32),
) -> Dual<3> {
    Cell3::locate(x, y, z).blend::<G>(fade, |hashed, d| corner3::<G>(mix(seed, hashed), d[0], d[1], d[2]))
}

/// Dot product of 4D corner gradient `h` with the offset, and the gradient.
#[inline(always)]
pub(crate) fn corner4<const G: bool>(h: i32, x: f32, y: f32, z: f32, w: f32) -> Dual<4> {
    // Bits 3..4 choose the axis that is zero; bits 0..2 the three signs.
    let zero = (h >> 3) & 3;
    let a = if zero == 0 { y } else { x };
    let b = if zero <= 1 { z } else { y };
    let c = if zero <= 2 { w } else { z };
    let value = flip_if(h, 0, a) + flip_if(h, 1, b) + flip_if(h, 2, c);
    let mut grad = [0.0; 4];
    if G {
        let (sa, sb, sc) = (flip_if(h, 0, 1.0), flip_if(h, 1, 1.0), flip_if(h, 2, 1.0));
        let pick = |cond: bool, s: f32| if cond { s } else { 0.0 };
        grad = [
            pick(zero != 0, sa),
            pick(zero == 0, sa) + pick(zero >= 2, sb),
            pick(zero <= 1, sb) + pick(zero == 3, sc),
            pick(zero <= 2, sc),
        ];
    }
    Dual::new(value, grad)
}

/// 4D gradient noise: value in [-1, 1] and, when `G`, its analytic gradient.
#[inline(always)]
pub(crate) fn gradient4<const G: bool>(seed: i32, x: f32, y: f32, z: f32, w: f32) -> Dual<4> {
    let r = Cell4::locate([x, y, z, w]).blend::<G>(|hashed, d| corner4::<G>(mix(seed, hashed), d[0], d[1], d[2], d[3]));
    Dual::new(r.value * SCALE4, r.grad.map(|g| g * SCALE4))
}
