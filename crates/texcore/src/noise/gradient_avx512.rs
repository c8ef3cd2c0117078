//! 3D gradient noise 16 points at a time with AVX-512, values alone or with
//! their analytic gradients, for the fractal sums' hottest loops.
//!
//! The portable kernel ([`super::gradient::corner3`]) picks each corner's
//! gradient with compares, selects and sign flips, about a dozen vector
//! operations per corner. Here the low four hash bits index the gradient's
//! components directly with three register permutes (no memory), and the
//! dot product is a multiply and two fused multiply-adds. Every product is
//! by 0 or ±1, so exact: the sum rounds once, like the portable `±u ± v`,
//! and the values are the same bits (only the sign of an exact zero can
//! differ, which every fractal sum's first addition erases). The fades and
//! blends repeat the portable arithmetic operation for operation, so they
//! round identically too; the only other fused operations sum the corner
//! gradients by their weights, products by 0 or ±1 again (see
//! `Cell3::blend`). The fBm kernel's gradient sums are fused too, on every
//! path (see `fractal::fbm_step`).

use std::arch::x86_64::{
    __m512, __m512i, _MM_FROUND_NO_EXC, _MM_FROUND_TO_NEG_INF, _mm512_add_epi32, _mm512_add_ps, _mm512_and_si512,
    _mm512_castps_si512, _mm512_cvt_roundps_epi32, _mm512_cvtepi32_ps, _mm512_fmadd_ps, _mm512_loadu_ps,
    _mm512_max_epi32, _mm512_max_ps, _mm512_min_ps, _mm512_mul_ps, _mm512_mullo_epi32, _mm512_permutexvar_ps,
    _mm512_reduce_max_epi32, _mm512_reduce_min_ps, _mm512_set1_epi32, _mm512_set1_ps, _mm512_srli_epi32,
    _mm512_storeu_ps, _mm512_sub_ps, _mm512_xor_si512,
};

use crate::hash::{COORD_LIMIT, MIX_MULTIPLIER, PRIME_X, PRIME_Y, PRIME_Z};

/// Lanes per vector.
pub(crate) const WIDTH: usize = 16;

/// Perlin's 16 gradients (the 12 cube edges, 4 of them twice) by the low
/// four hash bits, one table per axis, in the order `corner3` selects them.
pub(crate) const GRADIENT_X: [f32; 16] = [1., -1., 1., -1., 1., -1., 1., -1., 0., 0., 0., 0., 1., 0., -1., 0.];
pub(crate) const GRADIENT_Y: [f32; 16] = [1., 1., -1., -1., 0., 0., 0., 0., 1., -1., 1., -1., 1., -1., 1., -1.];
pub(crate) const GRADIENT_Z: [f32; 16] = [0., 0., 0., 0., 1., 1., -1., -1., 1., 1., -1., -1., 0., 1., 0., -1.];

/// Gradient noise values at the points `(x[l], y[l], z[l])` into `out[l]`
/// for every whole vector of lanes; returns how many lanes it did (the
/// rest, fewer than [`WIDTH`], is the caller's). Equal to
/// `gradient3::<false>` per point.
///
/// # Safety
/// The processor must support AVX-512F.
#[target_feature(enable = "avx512f")]
pub(crate) unsafe fn values3(seed: i32, p: [&[f32]; 3], out: &mut [f32]) -> usize {
    // SAFETY: the caller's.
    unsafe { lanes3::<false>(p, out, [&mut [], &mut [], &mut []], |p, tables| block::<false, true>(seed, p, tables)) }
}

/// Gradient noise values and gradients at the points `(x[l], y[l], z[l])`
/// into `value[l]` and `grad[..][l]` for every whole vector of lanes;
/// returns how many lanes it did. Equal to `gradient3::<true>` per point.
///
/// # Safety
/// The processor must support AVX-512F.
#[target_feature(enable = "avx512f")]
pub(crate) unsafe fn samples3(seed: i32, p: [&[f32]; 3], value: &mut [f32], grad: [&mut [f32]; 3]) -> usize {
    // SAFETY: the caller's.
    unsafe { lanes3::<true>(p, value, grad, |p, tables| block::<true, true>(seed, p, tables)) }
}

/// `block` (of 16 points and the gradient tables) at every whole vector of
/// lanes of `p`, its values into `value` and with `G` its gradients into
/// `grad` (which may be empty without); returns how many lanes it did.
///
/// # Safety
/// The processor must support AVX-512F.
#[inline]
#[target_feature(enable = "avx512f")]
pub(crate) unsafe fn lanes3<const G: bool>(
    [x, y, z]: [&[f32]; 3],
    value: &mut [f32],
    grad: [&mut [f32]; 3],
    block: impl Fn([__m512; 3], [__m512; 3]) -> Dual16,
) -> usize {
    let mut n = value.len().min(x.len()).min(y.len()).min(z.len());
    if G {
        n = n.min(grad.iter().map(|g| g.len()).min().unwrap_or(0));
    }
    let full = n - n % WIDTH;
    // SAFETY (loads): the tables are 16 floats.
    let tables = unsafe { [GRADIENT_X, GRADIENT_Y, GRADIENT_Z].map(|t| _mm512_loadu_ps(t.as_ptr())) };
    let [gx, gy, gz] = grad;
    let mut start = 0;
    while start < full {
        // SAFETY: start + 16 <= full <= every slice's length (the gradient
        // slices' too when they are written).
        unsafe {
            let p = [x, y, z].map(|c| _mm512_loadu_ps(c.as_ptr().add(start)));
            let d = block(p, tables);
            _mm512_storeu_ps(value.as_mut_ptr().add(start), d.value);
            if G {
                _mm512_storeu_ps(gx.as_mut_ptr().add(start), d.grad[0]);
                _mm512_storeu_ps(gy.as_mut_ptr().add(start), d.grad[1]);
                _mm512_storeu_ps(gz.as_mut_ptr().add(start), d.grad[2]);
            }
        }
        start += WIDTH;
    }
    full
}

/// One octave of an fBm sum, as [`fbm3`] needs it.
#[derive(Clone, Copy, Default)]
pub(crate) struct FbmOctave {
    /// Row-major rotation over wavelength, and the offset: q = m p + offset.
    pub m: [[f32; 3]; 3],
    pub offset: [f32; 3],
    pub seed: i32,
    /// Amplitude with normalization, and the wavelength for the footprint fade.
    pub weight: f32,
    pub wavelength: f32,
    /// Points no farther than this along any axis land, in this octave,
    /// well inside the lattice's coordinate limit, so their clamp is the
    /// identity and may be skipped (see [`FbmOctave::unclamped_reach`]).
    pub unclamped_reach: f32,
}

impl FbmOctave {
    /// The largest |coordinate| whose octave coordinates `m p + offset`
    /// stay within half of [`COORD_LIMIT`]: that half leaves room for every
    /// rounding of the products and sums. 0 (always clamp) when the octave
    /// is degenerate.
    pub(crate) fn unclamped_reach(m: [[f32; 3]; 3], offset: [f32; 3]) -> f32 {
        let half = f64::from(COORD_LIMIT) / 2.0;
        let reach = (0..3)
            .map(|r| {
                let spread: f64 = m[r].iter().map(|v| f64::from(v.abs())).sum();
                (half - f64::from(offset[r].abs())) / spread
            })
            .fold(f64::INFINITY, f64::min);
        if reach.is_finite() && reach > 0.0 { reach as f32 } else { 0.0 }
    }
}

/// A whole fBm sum of 3D gradient noise, 16 points at a time with every
/// octave in registers: Σ weight · fade · noise(m p + offset), the fade
/// being `(wavelength · inverse_footprint − 1)` clamped to [0, 1], and with
/// `G` its gradient (each octave's lattice gradient brought back through
/// mᵀ). Does every whole vector of lanes and returns how many; the
/// operations are the portable fractal loop's, in its order, so the bits
/// are the same. Without `G` the gradient slices may be empty.
///
/// # Safety
/// The processor must support AVX-512F.
#[target_feature(enable = "avx512f")]
pub(crate) unsafe fn fbm3<const G: bool>(
    octaves: &[FbmOctave],
    [x, y, z]: [&[f32]; 3],
    inverse_footprints: &[f32],
    value: &mut [f32],
    mut grad: [&mut [f32]; 3],
) -> usize {
    let mut n = value.len().min(x.len()).min(y.len()).min(z.len()).min(inverse_footprints.len());
    if G {
        n = grad.iter().fold(n, |n, g| n.min(g.len()));
    }
    let full = n - n % WIDTH;
    // SAFETY (loads): the tables are 16 floats.
    let tables = unsafe { [GRADIENT_X, GRADIENT_Y, GRADIENT_Z].map(|t| _mm512_loadu_ps(t.as_ptr())) };
    let (zero, one) = (_mm512_set1_ps(0.0), _mm512_set1_ps(1.0));
    let mut start = 0;
    while start < full {
        // SAFETY: start + 16 <= full <= every slice's length.
        let (p, inverse) = unsafe {
            (
                [x, y, z].map(|c| _mm512_loadu_ps(c.as_ptr().add(start))),
                _mm512_loadu_ps(inverse_footprints.as_ptr().add(start)),
            )
        };
        // Where even the finest-featured lane keeps an octave whole, its
        // fade is 1 in every lane and the weight needs no per-lane work.
        let least_inverse = _mm512_reduce_min_ps(inverse);
        // The farthest coordinate of the block, by its bits: NaN and the
        // infinities rank above every finite float, so they never pass for
        // near.
        let magnitude = |c: __m512| _mm512_and_si512(_mm512_castps_si512(c), _mm512_set1_epi32(i32::MAX));
        let farthest = _mm512_max_epi32(_mm512_max_epi32(magnitude(p[0]), magnitude(p[1])), magnitude(p[2]));
        let reach = f32::from_bits(_mm512_reduce_max_epi32(farthest) as u32);
        let mut acc = zero;
        let mut acc_g = [zero; 3];
        for o in octaves {
            let q: [__m512; 3] = std::array::from_fn(|r| {
                let [a, b, c] = o.m[r].map(|v| _mm512_set1_ps(v));
                let sum = _mm512_add_ps(_mm512_mul_ps(a, p[0]), _mm512_mul_ps(b, p[1]));
                let sum = _mm512_add_ps(sum, _mm512_mul_ps(c, p[2]));
                _mm512_add_ps(sum, _mm512_set1_ps(o.offset[r]))
            });
            // In reach, the clamp changes no lane: skip it.
            let noise = if reach < o.unclamped_reach {
                block::<G, false>(o.seed, q, tables)
            } else {
                block::<G, true>(o.seed, q, tables)
            };
            let w = if o.wavelength * least_inverse - 1.0 >= 1.0 {
                _mm512_set1_ps(o.weight)
            } else {
                let fade = _mm512_sub_ps(_mm512_mul_ps(_mm512_set1_ps(o.wavelength), inverse), one);
                let fade = _mm512_min_ps(_mm512_max_ps(fade, zero), one);
                _mm512_mul_ps(_mm512_set1_ps(o.weight), fade)
            };
            acc = _mm512_add_ps(acc, _mm512_mul_ps(w, noise.value));
            if G {
                // World gradient: the lattice gradient through the transpose,
                // fused as the portable `Octave::back` and `fbm_step` are.
                let g = noise.grad;
                for (a, acc) in acc_g.iter_mut().enumerate() {
                    let [r0, r1, r2] = [o.m[0][a], o.m[1][a], o.m[2][a]].map(|v| _mm512_set1_ps(v));
                    let back = _mm512_fmadd_ps(r1, g[1], _mm512_mul_ps(r0, g[0]));
                    let back = _mm512_fmadd_ps(r2, g[2], back);
                    *acc = _mm512_fmadd_ps(w, back, *acc);
                }
            }
        }
        // SAFETY: as for the loads.
        unsafe {
            _mm512_storeu_ps(value.as_mut_ptr().add(start), acc);
            if G {
                for (g, acc) in grad.iter_mut().zip(acc_g) {
                    _mm512_storeu_ps(g.as_mut_ptr().add(start), acc);
                }
            }
        }
        start += WIDTH;
    }
    full
}

/// A vector of noise values and, when `G`, their gradients.
#[derive(Clone, Copy)]
pub(crate) struct Dual16 {
    pub(crate) value: __m512,
    pub(crate) grad: [__m512; 3],
}

/// One vector of points: locate the cell, hash its corners, blend.
#[inline]
#[target_feature(enable = "avx512f")]
fn block<const G: bool, const CLAMP: bool>(seed: i32, [x, y, z]: [__m512; 3], tables: [__m512; 3]) -> Dual16 {
    let locate = |c| if CLAMP { floor_and_fraction(c) } else { floor_and_fraction_in_range(c) };
    let (ix, fx) = locate(x);
    let (iy, fy) = locate(y);
    let (iz, fz) = locate(z);
    let hx0 = _mm512_mullo_epi32(ix, _mm512_set1_epi32(PRIME_X));
    let hy0 = _mm512_mullo_epi32(iy, _mm512_set1_epi32(PRIME_Y));
    let hz = _mm512_mullo_epi32(iz, _mm512_set1_epi32(PRIME_Z));
    let hx1 = _mm512_add_epi32(hx0, _mm512_set1_epi32(PRIME_X));
    let hy1 = _mm512_add_epi32(hy0, _mm512_set1_epi32(PRIME_Y));
    // Every corner's hash xors in the seed: fold it into the two z planes.
    let seed = _mm512_set1_epi32(seed);
    let hz0 = _mm512_xor_si512(hz, seed);
    let hz1 = _mm512_xor_si512(_mm512_add_epi32(hz, _mm512_set1_epi32(PRIME_Z)), seed);
    let one = _mm512_set1_ps(1.0);
    let (gx0, gx1) = (fx, _mm512_sub_ps(fx, one));
    let (gy0, gy1) = (fy, _mm512_sub_ps(fy, one));
    let (gz0, gz1) = (fz, _mm512_sub_ps(fz, one));
    let h00 = _mm512_xor_si512(hx0, hy0);
    let h10 = _mm512_xor_si512(hx1, hy0);
    let h01 = _mm512_xor_si512(hx0, hy1);
    let h11 = _mm512_xor_si512(hx1, hy1);
    let c = |hxy: __m512i, hz: __m512i, dx: __m512, dy: __m512, dz: __m512| {
        corner::<G>(_mm512_xor_si512(hxy, hz), dx, dy, dz, tables)
    };
    let (u, du) = quintic::<G>(fx);
    let (v, dv) = quintic::<G>(fy);
    let (w, dw) = quintic::<G>(fz);
    let lerp = |a: __m512, b: __m512, t: __m512| {
        let diff = _mm512_sub_ps(b, a);
        (_mm512_add_ps(a, _mm512_mul_ps(t, diff)), diff)
    };
    // With G, the corners' gradients by their trilinear weights, summed
    // in `Cell3::blend`'s order as the edges are met (so they need not stay
    // in registers); the weights of the x edges first.
    let (iu, iv, iw) = (_mm512_sub_ps(one, u), _mm512_sub_ps(one, v), _mm512_sub_ps(one, w));
    let yz = [_mm512_mul_ps(iv, iw), _mm512_mul_ps(v, iw), _mm512_mul_ps(iv, w), _mm512_mul_ps(v, w)];
    let mut gsum = [_mm512_set1_ps(0.0); 3];
    let mut edge = |hxy: [__m512i; 2], hz: __m512i, dy: __m512, dz: __m512, e: usize| {
        let (a, b) = (c(hxy[0], hz, gx0, dy, dz), c(hxy[1], hz, gx1, dy, dz));
        if G {
            let (wa, wb) = (_mm512_mul_ps(iu, yz[e]), _mm512_mul_ps(u, yz[e]));
            for k in 0..3 {
                // Products by 0 or ±1 are exact: fused, they round as the
                // portable product and sum do.
                let first = if e == 0 { _mm512_mul_ps(wa, a.grad[k]) } else { _mm512_fmadd_ps(wa, a.grad[k], gsum[k]) };
                gsum[k] = _mm512_fmadd_ps(wb, b.grad[k], first);
            }
        }
        lerp(a.value, b.value, u)
    };
    let (x00, dx00) = edge([h00, h10], hz0, gy0, gz0, 0);
    let (x10, dx10) = edge([h01, h11], hz0, gy1, gz0, 1);
    let (x01, dx01) = edge([h00, h10], hz1, gy0, gz1, 2);
    let (x11, dx11) = edge([h01, h11], hz1, gy1, gz1, 3);
    let (y0, dy0) = lerp(x00, x10, v);
    let (y1, dy1) = lerp(x01, x11, v);
    let (value, dz) = lerp(y0, y1, w);
    if !G {
        return Dual16 { value, grad: [value; 3] };
    }
    // Each fade's slope times the differences along its axis, blended
    // over the other two.
    let sx = _mm512_add_ps(
        _mm512_add_ps(_mm512_mul_ps(yz[0], dx00), _mm512_mul_ps(yz[1], dx10)),
        _mm512_add_ps(_mm512_mul_ps(yz[2], dx01), _mm512_mul_ps(yz[3], dx11)),
    );
    let sy = _mm512_add_ps(_mm512_mul_ps(iw, dy0), _mm512_mul_ps(w, dy1));
    let grad = [
        _mm512_add_ps(gsum[0], _mm512_mul_ps(du, sx)),
        _mm512_add_ps(gsum[1], _mm512_mul_ps(dv, sy)),
        _mm512_add_ps(gsum[2], _mm512_mul_ps(dw, dz)),
    ];
    Dual16 { value, grad }
}

/// `floor(x)` as integers and `x - floor(x)`, as `Cell3::locate` computes
/// them: clamped to ±2^30 first (NaN to -2^30, as `f32::max` does).
#[inline]
#[target_feature(enable = "avx512f")]
pub(crate) fn floor_and_fraction(x: __m512) -> (__m512i, __m512) {
    // maxps returns its second operand when the first is NaN.
    let clamped = _mm512_min_ps(_mm512_max_ps(x, _mm512_set1_ps(-COORD_LIMIT)), _mm512_set1_ps(COORD_LIMIT));
    let (ints, _) = floor_and_fraction_in_range(clamped);
    // The fraction is of x itself, as the portable `x - i as f32`.
    (ints, _mm512_sub_ps(x, _mm512_cvtepi32_ps(ints)))
}

/// [`floor_and_fraction`] of coordinates known to lie within ±`COORD_LIMIT`
/// (and not NaN), where its clamp changes nothing.
#[inline]
#[target_feature(enable = "avx512f")]
fn floor_and_fraction_in_range(x: __m512) -> (__m512i, __m512) {
    // One conversion rounding down gives the floor as integers.
    let ints = _mm512_cvt_roundps_epi32::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(x);
    // Back from the integers, as the portable `x - i as f32`: floor(-0) is
    // -0, the integer 0 is +0, and the fraction's zero keeps x's sign.
    (ints, _mm512_sub_ps(x, _mm512_cvtepi32_ps(ints)))
}

/// One corner: the hash mixed as `hash::mix` does, its gradient looked up
/// by the low four bits, dotted with the offset (exact products, one
/// rounding); with `G`, the gradient itself.
#[inline]
#[target_feature(enable = "avx512f")]
pub(crate) fn corner<const G: bool>(
    hashed: __m512i,
    dx: __m512,
    dy: __m512,
    dz: __m512,
    [tx, ty, tz]: [__m512; 3],
) -> Dual16 {
    let h = _mm512_mullo_epi32(hashed, _mm512_set1_epi32(MIX_MULTIPLIER));
    let h = _mm512_xor_si512(h, _mm512_srli_epi32::<15>(h));
    // permutexvar reads only the low four bits of each index: h & 15.
    let (gx, gy, gz) = (_mm512_permutexvar_ps(h, tx), _mm512_permutexvar_ps(h, ty), _mm512_permutexvar_ps(h, tz));
    let value = _mm512_fmadd_ps(gz, dz, _mm512_fmadd_ps(gy, dy, _mm512_mul_ps(gx, dx)));
    Dual16 { value, grad: [gx, gy, gz] }
}

/// The quintic fade 6t^5 - 15t^4 + 10t^3 and, when `G`, its derivative
/// 30(t^2 - t)^2, in `lattice::quintic`'s order.
#[inline]
#[target_feature(enable = "avx512f")]
fn quintic<const G: bool>(t: __m512) -> (__m512, __m512) {
    let t2 = _mm512_mul_ps(t, t);
    let inner = _mm512_sub_ps(_mm512_mul_ps(t, _mm512_set1_ps(6.0)), _mm512_set1_ps(15.0));
    let inner = _mm512_add_ps(_mm512_mul_ps(t, inner), _mm512_set1_ps(10.0));
    let fade = _mm512_mul_ps(_mm512_mul_ps(t2, t), inner);
    if !G {
        return (fade, t);
    }
    let s = _mm512_sub_ps(t2, t);
    let slope = _mm512_mul_ps(_mm512_mul_ps(_mm512_set1_ps(30.0), s), s);
    (fade, slope)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::gradient::{corner3, gradient3};

    #[test]
    fn tables_hold_the_portable_gradients() {
        for h in 0..16 {
            let g = corner3::<true>(h, 0.0, 0.0, 0.0).grad;
            assert_eq!(g, [GRADIENT_X[h as usize], GRADIENT_Y[h as usize], GRADIENT_Z[h as usize]], "h = {h}");
        }
    }

    #[test]
    fn values_equal_the_portable_kernel_bit_for_bit() {
        if !is_x86_feature_detected!("avx512f") {
            return;
        }
        let n = 16 * 64 + 5;
        let p = crate::noise::hard_points(17, n, 40.0);
        for seed in [0, 1, -7, 0x5bd1_e995] {
            let mut out = vec![0.0; n];
            // SAFETY: checked above.
            let done = unsafe { values3(seed, [&p[0], &p[1], &p[2]], &mut out) };
            assert_eq!(done, n - n % WIDTH);
            for l in 0..done {
                let expected = gradient3::<false>(seed, p[0][l], p[1][l], p[2][l]).value;
                let same = expected.to_bits() == out[l].to_bits() || (expected == 0.0 && out[l] == 0.0);
                assert!(same || (expected.is_nan() && out[l].is_nan()), "lane {l}: {} vs {expected}", out[l]);
            }
        }
    }
}
