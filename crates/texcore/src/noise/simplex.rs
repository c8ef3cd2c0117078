//! Simplex noise (Perlin 2001, in Gustavson's formulation) with analytic
//! gradients. Fewer corners than the cube lattice (4 in 3D, 5 in 4D instead of
//! 8 and 16) and no axis-aligned artifacts.
//!
//! Each corner contributes (r0² - |d|²)^4 (g·d). The radius r0² = 0.5 (not the
//! 0.6 of the original papers) keeps every kernel inside the simplices that
//! share its corner, so the noise and its gradient are continuous.

use super::gradient::{corner3, corner4};
use super::lattice::Dual;
use crate::hash::{PRIME_W, PRIME_X, PRIME_Y, PRIME_Z, floor_to_int, hash3, hash4};

pub(crate) const RADIUS2: f32 = 0.5;
/// Brings the 3D sum into [-1, 1] (measured max |v| 0.91 over 2M points).
pub(crate) const SCALE3: f32 = 70.0;
/// Brings the 4D sum into [-1, 1] (measured max |v| 0.92 over 2M points).
const SCALE4: f32 = 58.0;

/// One corner's kernel (r0² - |d|²)^4 (g·d) and its gradient
/// t^4 g - 8 t^3 (g·d) d, for the squared distance `r2`. Written per
/// dimension without loops so the point loop around it vectorizes.
#[inline(always)]
fn kernel(r2: f32, dot: f32) -> (f32, f32, f32) {
    let t = (RADIUS2 - r2).max(0.0);
    let t2 = t * t;
    let t4 = t2 * t2;
    (t4 * dot, t4, 8.0 * t2 * t * dot)
}

#[inline(always)]
fn add_corner3<const G: bool>(acc: &mut Dual<3>, d: [f32; 3], corner: Dual<3>) {
    let (value, t4, k8) = kernel(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], corner.value);
    acc.value += value;
    if G {
        acc.grad[0] += t4 * corner.grad[0] - k8 * d[0];
        acc.grad[1] += t4 * corner.grad[1] - k8 * d[1];
        acc.grad[2] += t4 * corner.grad[2] - k8 * d[2];
    }
}

#[inline(always)]
fn add_corner4<const G: bool>(acc: &mut Dual<4>, d: [f32; 4], corner: Dual<4>) {
    let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + d[3] * d[3];
    let (value, t4, k8) = kernel(r2, corner.value);
    acc.value += value;
    if G {
        acc.grad[0] += t4 * corner.grad[0] - k8 * d[0];
        acc.grad[1] += t4 * corner.grad[1] - k8 * d[1];
        acc.grad[2] += t4 * corner.grad[2] - k8 * d[2];
        acc.grad[3] += t4 * corner.grad[3] - k8 * d[3];
    }
}

pub(crate) const F3: f32 = 1.0 / 3.0;
pub(crate) const G3: f32 = 1.0 / 6.0;
const F4: f32 = 0.309_017; // (sqrt 5 - 1) / 4
const G4: f32 = 0.138_196_6; // (5 - sqrt 5) / 20

/// 3D simplex noise: value in [-1, 1] and, when `G`, its gradient.
#[inline(always)]
pub(crate) fn simplex3<const G: bool>(seed: i32, x: f32, y: f32, z: f32) -> Dual<3> {
    let s = (x + y + z) * F3;
    let (i, j, k) = (floor_to_int(x + s), floor_to_int(y + s), floor_to_int(z + s));
    let t = (i.wrapping_add(j).wrapping_add(k)) as f32 * G3;
    let d0 = [x - (i as f32 - t), y - (j as f32 - t), z - (k as f32 - t)];
    // Rank the coordinates to find the simplex (branch-free, after Gustavson's 4D method).
    let (cxy, cxz, cyz) = (d0[0] > d0[1], d0[0] > d0[2], d0[1] > d0[2]);
    let rank = [i32::from(cxy) + i32::from(cxz), i32::from(!cxy) + i32::from(cyz), i32::from(!cxz) + i32::from(!cyz)];
    let step = |min_rank: i32| {
        [i32::from(rank[0] >= min_rank), i32::from(rank[1] >= min_rank), i32::from(rank[2] >= min_rank)]
    };
    let base = [i.wrapping_mul(PRIME_X), j.wrapping_mul(PRIME_Y), k.wrapping_mul(PRIME_Z)];
    let mut acc = Dual::new(0.0, [0.0; 3]);
    let mut add = |o: [i32; 3], n: f32| {
        let d = [d0[0] - o[0] as f32 + n * G3, d0[1] - o[1] as f32 + n * G3, d0[2] - o[2] as f32 + n * G3];
        let h = hash3(
            seed,
            base[0].wrapping_add(PRIME_X & -o[0]),
            base[1].wrapping_add(PRIME_Y & -o[1]),
            base[2].wrapping_add(PRIME_Z & -o[2]),
        );
        add_corner3::<G>(&mut acc, d, corner3::<true>(h, d[0], d[1], d[2]));
    };
    add([0, 0, 0], 0.0);
    add(step(2), 1.0);
    add(step(1), 2.0);
    add([1, 1, 1], 3.0);
    Dual::new(acc.value * SCALE3, acc.grad.map(|g| g * SCALE3))
}

/// 4D simplex noise: value in [-1, 1] and, when `G`, its gradient.
#[inline(always)]
pub(crate) fn simplex4<const G: bool>(seed: i32, x: f32, y: f32, z: f32, w: f32) -> Dual<4> {
    let s = (x + y + z + w) * F4;
    let cell = [floor_to_int(x + s), floor_to_int(y + s), floor_to_int(z + s), floor_to_int(w + s)];
    let t = (cell[0].wrapping_add(cell[1]).wrapping_add(cell[2]).wrapping_add(cell[3])) as f32 * G4;
    let d0 = [x - (cell[0] as f32 - t), y - (cell[1] as f32 - t), z - (cell[2] as f32 - t), w - (cell[3] as f32 - t)];
    let gt = |a: usize, b: usize| i32::from(d0[a] > d0[b]);
    let (xy, xz, xw, yz, yw, zw) = (gt(0, 1), gt(0, 2), gt(0, 3), gt(1, 2), gt(1, 3), gt(2, 3));
    let rank = [xy + xz + xw, (1 - xy) + yz + yw, (1 - xz) + (1 - yz) + zw, (1 - xw) + (1 - yw) + (1 - zw)];
    let step = |min_rank: i32| {
        [
            i32::from(rank[0] >= min_rank),
            i32::from(rank[1] >= min_rank),
            i32::from(rank[2] >= min_rank),
            i32::from(rank[3] >= min_rank),
        ]
    };
    let base = [
        cell[0].wrapping_mul(PRIME_X),
        cell[1].wrapping_mul(PRIME_Y),
        cell[2].wrapping_mul(PRIME_Z),
        cell[3].wrapping_mul(PRIME_W),
    ];
    let mut acc = Dual::new(0.0, [0.0; 4]);
    let mut add = |o: [i32; 4], n: f32| {
        let d = [
            d0[0] - o[0] as f32 + n * G4,
            d0[1] - o[1] as f32 + n * G4,
            d0[2] - o[2] as f32 + n * G4,
            d0[3] - o[3] as f32 + n * G4,
        ];
        let h = hash4(
            seed,
            base[0].wrapping_add(PRIME_X & -o[0]),
            base[1].wrapping_add(PRIME_Y & -o[1]),
            base[2].wrapping_add(PRIME_Z & -o[2]),
            base[3].wrapping_add(PRIME_W & -o[3]),
        );
        add_corner4::<G>(&mut acc, d, corner4::<true>(h, d[0], d[1], d[2], d[3]));
    };
    add([0, 0, 0, 0], 0.0);
    add(step(3), 1.0);
    add(step(2), 2.0);
    add(step(1), 3.0);
    add([1, 1, 1, 1], 4.0);
    Dual::new(acc.value * SCALE4, acc.grad.map(|g| g * SCALE4))
}

/// Reference sum over every lattice corner near `p` (3D), for tests.
#[cfg(test)]
pub(crate) fn brute_force3(seed: i32, p: [f32; 3]) -> f32 {
    let s = (p[0] + p[1] + p[2]) * F3;
    let base = p.map(|c| floor_to_int(c + s));
    let mut acc = Dual::new(0.0, [0.0; 3]);
    for di in -2..=2 {
        for dj in -2..=2 {
            for dk in -2..=2 {
                let v = [base[0] + di, base[1] + dj, base[2] + dk];
                let t = (v[0] + v[1] + v[2]) as f32 * G3;
                let d: [f32; 3] = std::array::from_fn(|a| p[a] - (v[a] as f32 - t));
                let h = hash3(seed, v[0].wrapping_mul(PRIME_X), v[1].wrapping_mul(PRIME_Y), v[2].wrapping_mul(PRIME_Z));
                add_corner3::<false>(&mut acc, d, corner3::<true>(h, d[0], d[1], d[2]));
            }
        }
    }
    acc.value * SCALE3
}

/// Reference sum over every lattice corner near `p` (4D), for tests.
#[cfg(test)]
pub(crate) fn brute_force4(seed: i32, p: [f32; 4]) -> f32 {
    let s = (p[0] + p[1] + p[2] + p[3]) * F4;
    let base = p.map(|c| floor_to_int(c + s));
    let mut acc = Dual::new(0.0, [0.0; 4]);
    for n in 0..625 {
        let off = [n % 5 - 2, n / 5 % 5 - 2, n / 25 % 5 - 2, n / 125 - 2];
        let v: [i32; 4] = std::array::from_fn(|a| base[a] + off[a]);
        let t = (v[0] + v[1] + v[2] + v[3]) as f32 * G4;
        let d: [f32; 4] = std::array::from_fn(|a| p[a] - (v[a] as f32 - t));
        let h = hash4(
            seed,
            v[0].wrapping_mul(PRIME_X),
            v[1].wrapping_mul(PRIME_Y),
            v[2].wrapping_mul(PRIME_Z),
            v[3].wrapping_mul(PRIME_W),
        );
        add_corner4::<false>(&mut acc, d, corner4::<true>(h, d[0], d[1], d[2], d[3]));
    }
    acc.value * SCALE4
}
