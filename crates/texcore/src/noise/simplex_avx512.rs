//! 3D simplex noise 16 points at a time with AVX-512, values alone or with
//! their analytic gradients.
//!
//! The operations are [`super::simplex::simplex3`]'s, in its order and with
//! no fused multiply-adds outside the exact dot product, so the bits are
//! the same; each corner's gradient comes from the gradient kernel's
//! register permutes ([`super::gradient_avx512::corner`]) instead of
//! compares and selects.

use std::arch::x86_64::{
    __m512, __m512i, __mmask16, _CMP_GT_OQ, _mm512_add_epi32, _mm512_add_ps, _mm512_cmp_ps_mask,
    _mm512_cmpge_epi32_mask, _mm512_cvtepi32_ps, _mm512_mask_add_epi32, _mm512_maskz_mov_epi32, _mm512_maskz_mov_ps,
    _mm512_max_ps, _mm512_mul_ps, _mm512_mullo_epi32, _mm512_set1_epi32, _mm512_set1_ps, _mm512_setzero_ps,
    _mm512_sub_ps, _mm512_xor_si512,
};

#[cfg(test)]
use super::gradient_avx512::WIDTH;
use super::gradient_avx512::{Dual16, corner, floor_and_fraction, lanes3};
use super::simplex::{F3, G3, RADIUS2, SCALE3};
use crate::hash::{PRIME_X, PRIME_Y, PRIME_Z};

/// Simplex values (and, with `G`, gradients into `grad`) at the points
/// `(x[l], y[l], z[l])` for every whole vector of lanes; returns how many
/// lanes it did (the rest, fewer than [`WIDTH`], is the caller's). Equal
/// to `simplex3::<G>` per point. Without `G` the gradient slices may be
/// empty.
///
/// # Safety
/// The processor must support AVX-512F.
#[target_feature(enable = "avx512f")]
pub(crate) unsafe fn samples3<const G: bool>(
    seed: i32,
    p: [&[f32]; 3],
    value: &mut [f32],
    grad: [&mut [f32]; 3],
) -> usize {
    // SAFETY: the caller's.
    unsafe { lanes3::<G>(p, value, grad, |p, tables| block::<G>(seed, p, tables)) }
}

/// One vector of points: skew to the simplex lattice, rank the offsets to
/// find the simplex, add its four corners.
#[inline]
#[target_feature(enable = "avx512f")]
fn block<const G: bool>(seed: i32, [x, y, z]: [__m512; 3], tables: [__m512; 3]) -> Dual16 {
    let s = _mm512_mul_ps(_mm512_add_ps(_mm512_add_ps(x, y), z), _mm512_set1_ps(F3));
    let cell = [x, y, z].map(|c| floor_and_fraction(_mm512_add_ps(c, s)).0);
    let sum = _mm512_add_epi32(_mm512_add_epi32(cell[0], cell[1]), cell[2]);
    let t = _mm512_mul_ps(_mm512_cvtepi32_ps(sum), _mm512_set1_ps(G3));
    let d0: [__m512; 3] =
        std::array::from_fn(|a| _mm512_sub_ps([x, y, z][a], _mm512_sub_ps(_mm512_cvtepi32_ps(cell[a]), t)));
    let (cxy, cxz, cyz) = (
        _mm512_cmp_ps_mask::<_CMP_GT_OQ>(d0[0], d0[1]),
        _mm512_cmp_ps_mask::<_CMP_GT_OQ>(d0[0], d0[2]),
        _mm512_cmp_ps_mask::<_CMP_GT_OQ>(d0[1], d0[2]),
    );
    let one = |m: __mmask16| _mm512_maskz_mov_epi32(m, _mm512_set1_epi32(1));
    let rank = [
        _mm512_add_epi32(one(cxy), one(cxz)),
        _mm512_add_epi32(one(!cxy), one(cyz)),
        _mm512_add_epi32(one(!cxz), one(!cyz)),
    ];
    let step = |min_rank: i32| rank.map(|r| _mm512_cmpge_epi32_mask(r, _mm512_set1_epi32(min_rank)));
    let primes = [PRIME_X, PRIME_Y, PRIME_Z];
    let base: [__m512i; 3] = std::array::from_fn(|a| _mm512_mullo_epi32(cell[a], _mm512_set1_epi32(primes[a])));
    let zero = _mm512_setzero_ps();
    let mut acc = Dual16 { value: zero, grad: [zero; 3] };
    let mut add = |o: [__mmask16; 3], n: f32| {
        let ng = _mm512_set1_ps(n * G3);
        let d: [__m512; 3] = std::array::from_fn(|a| {
            _mm512_add_ps(_mm512_sub_ps(d0[a], _mm512_maskz_mov_ps(o[a], _mm512_set1_ps(1.0))), ng)
        });
        let h = std::array::from_fn::<__m512i, 3, _>(|a| {
            _mm512_mask_add_epi32(base[a], o[a], base[a], _mm512_set1_epi32(primes[a]))
        });
        let hashed = _mm512_xor_si512(_mm512_set1_epi32(seed), _mm512_xor_si512(_mm512_xor_si512(h[0], h[1]), h[2]));
        add_corner::<G>(&mut acc, d, corner::<true>(hashed, d[0], d[1], d[2], tables));
    };
    add([0; 3], 0.0);
    add(step(2), 1.0);
    add(step(1), 2.0);
    add([0xffff; 3], 3.0);
    let scale = _mm512_set1_ps(SCALE3);
    Dual16 { value: _mm512_mul_ps(acc.value, scale), grad: acc.grad.map(|g| _mm512_mul_ps(g, scale)) }
}

/// One corner's (r0² − |d|²)^4 (g·d) into `acc`, with `G` its gradient
/// t^4 g − 8 t^3 (g·d) d, as `simplex::add_corner3`.
#[inline]
#[target_feature(enable = "avx512f")]
fn add_corner<const G: bool>(acc: &mut Dual16, d: [__m512; 3], corner: Dual16) {
    let r2 =
        _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(d[0], d[0]), _mm512_mul_ps(d[1], d[1])), _mm512_mul_ps(d[2], d[2]));
    // maxps returns its second operand when the first is NaN, as f32::max.
    let t = _mm512_max_ps(_mm512_sub_ps(_mm512_set1_ps(RADIUS2), r2), _mm512_setzero_ps());
    let t2 = _mm512_mul_ps(t, t);
    let t4 = _mm512_mul_ps(t2, t2);
    acc.value = _mm512_add_ps(acc.value, _mm512_mul_ps(t4, corner.value));
    if G {
        let k8 = _mm512_mul_ps(_mm512_mul_ps(_mm512_mul_ps(_mm512_set1_ps(8.0), t2), t), corner.value);
        for a in 0..3 {
            let term = _mm512_sub_ps(_mm512_mul_ps(t4, corner.grad[a]), _mm512_mul_ps(k8, d[a]));
            acc.grad[a] = _mm512_add_ps(acc.grad[a], term);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::simplex::simplex3;

    #[test]
    fn simplex_equals_the_portable_kernel_bit_for_bit() {
        if !is_x86_feature_detected!("avx512f") {
            return;
        }
        let n = 16 * 64 + 3;
        let p = crate::noise::hard_points(23, n, 40.0);
        let same = |a: f32, b: f32| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        for seed in [0, 1, -7, 0x5bd1_e995] {
            let mut v = vec![0.0; n];
            let mut g = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
            let [gx, gy, gz] = &mut g;
            // SAFETY: checked above.
            let done = unsafe { samples3::<true>(seed, [&p[0], &p[1], &p[2]], &mut v, [gx, gy, gz]) };
            assert_eq!(done, n - n % WIDTH);
            let mut values = vec![0.0; n];
            // SAFETY: checked above.
            unsafe { samples3::<false>(seed, [&p[0], &p[1], &p[2]], &mut values, [&mut [], &mut [], &mut []]) };
            for l in 0..done {
                let e = simplex3::<true>(seed, p[0][l], p[1][l], p[2][l]);
                assert!(same(v[l], e.value) && same(values[l], e.value), "lane {l}: {} vs {}", v[l], e.value);
                for a in 0..3 {
                    assert!(same(g[a][l], e.grad[a]), "lane {l} axis {a}: {} vs {}", g[a][l], e.grad[a]);
                }
            }
        }
    }
}
