//! [`super::srgb8_codes`] with explicit vector gathers. The compiler does
//! not turn the portable loop's table lookup into a gather inside the
//! relight's lane loop, and one lookup at a time cost more than lighting
//! the pixel. Each kernel gives exactly the portable codes.

use std::arch::x86_64::{
    _CMP_GE_OQ, _CMP_LT_OQ, _mm256_and_ps, _mm256_and_si256, _mm256_andnot_si256, _mm256_castps_si256, _mm256_cmp_ps,
    _mm256_cmpgt_epi32, _mm256_i32gather_epi32, _mm256_loadu_ps, _mm256_or_si256, _mm256_set1_epi32, _mm256_set1_ps,
    _mm256_srli_epi32, _mm256_storeu_si256, _mm256_sub_epi32, _mm512_and_si512, _mm512_castps_si512,
    _mm512_cmp_ps_mask, _mm512_cmpge_epu32_mask, _mm512_i32gather_epi32, _mm512_loadu_ps, _mm512_mask_add_epi32,
    _mm512_mask_mov_epi32, _mm512_maskz_mov_epi32, _mm512_set1_epi32, _mm512_set1_ps, _mm512_srli_epi32,
    _mm512_storeu_si512, _mm512_sub_epi32,
};

use super::{SRGB8_FIRST_BUCKET, SRGB8_OFFSET_MASK, Srgb8Tables};

/// The first bucket's index bits: a value's bucket is its bits shifted
/// right by 15, less this.
const FIRST_BUCKET_BITS: i32 = (SRGB8_FIRST_BUCKET.to_bits() >> 15) as i32;

/// The codes of 16 values, one vector of 16 lanes.
///
/// # Safety
/// The processor must support AVX-512F.
#[target_feature(enable = "avx512f")]
pub(super) unsafe fn srgb8_codes_avx512(values: &[f32; 16], table: &Srgb8Tables) -> [u32; 16] {
    // SAFETY: `values` holds 16 floats; every gather index is a bucket
    // (below SRGB8_BUCKETS: inside values only, 0 for the others).
    unsafe {
        let c = _mm512_loadu_ps(values.as_ptr());
        let inside = _mm512_cmp_ps_mask::<_CMP_GE_OQ>(c, _mm512_set1_ps(SRGB8_FIRST_BUCKET))
            & _mm512_cmp_ps_mask::<_CMP_LT_OQ>(c, _mm512_set1_ps(1.0));
        let bucket =
            _mm512_sub_epi32(_mm512_srli_epi32::<15>(_mm512_castps_si512(c)), _mm512_set1_epi32(FIRST_BUCKET_BITS));
        let bucket = _mm512_maskz_mov_epi32(inside, bucket);
        let entry = _mm512_i32gather_epi32::<4>(bucket, table.as_ptr().cast());
        let code = _mm512_and_si512(entry, _mm512_set1_epi32(0xff));
        let offset = _mm512_and_si512(_mm512_castps_si512(c), _mm512_set1_epi32(SRGB8_OFFSET_MASK as i32));
        let up = _mm512_cmpge_epu32_mask(offset, _mm512_srli_epi32::<8>(entry));
        let code = _mm512_mask_add_epi32(code, up, code, _mm512_set1_epi32(1));
        // Outside: 255 from 1 up, 0 below the first step and for NaN.
        let high = _mm512_cmp_ps_mask::<_CMP_GE_OQ>(c, _mm512_set1_ps(1.0));
        let code = _mm512_mask_mov_epi32(_mm512_maskz_mov_epi32(inside, code), high, _mm512_set1_epi32(255));
        let mut out = [0u32; 16];
        _mm512_storeu_si512(out.as_mut_ptr().cast(), code);
        out
    }
}

/// The codes of 16 values, two vectors of 8 lanes.
///
/// # Safety
/// The processor must support AVX2.
#[target_feature(enable = "avx2")]
pub(super) unsafe fn srgb8_codes_avx2(values: &[f32; 16], table: &Srgb8Tables) -> [u32; 16] {
    let mut out = [0u32; 16];
    for half in 0..2 {
        // SAFETY: lanes 8·half to 8·half + 7 of 16; every gather index is
        // a bucket (below SRGB8_BUCKETS: inside values only, 0 for the
        // others).
        unsafe {
            let c = _mm256_loadu_ps(values.as_ptr().add(8 * half));
            let inside = _mm256_castps_si256(_mm256_and_ps(
                _mm256_cmp_ps::<_CMP_GE_OQ>(c, _mm256_set1_ps(SRGB8_FIRST_BUCKET)),
                _mm256_cmp_ps::<_CMP_LT_OQ>(c, _mm256_set1_ps(1.0)),
            ));
            let bucket = _mm256_and_si256(
                _mm256_sub_epi32(_mm256_srli_epi32::<15>(_mm256_castps_si256(c)), _mm256_set1_epi32(FIRST_BUCKET_BITS)),
                inside,
            );
            let entry = _mm256_i32gather_epi32::<4>(table.as_ptr().cast(), bucket);
            let code = _mm256_and_si256(entry, _mm256_set1_epi32(0xff));
            let offset = _mm256_and_si256(_mm256_castps_si256(c), _mm256_set1_epi32(SRGB8_OFFSET_MASK as i32));
            // Offsets and steps are below 2^16, so a signed compare is
            // theirs; a true compare is all ones, −1: subtracting it adds 1.
            let below = _mm256_cmpgt_epi32(_mm256_srli_epi32::<8>(entry), offset);
            let code = _mm256_sub_epi32(code, _mm256_andnot_si256(below, _mm256_set1_epi32(-1)));
            let high = _mm256_castps_si256(_mm256_cmp_ps::<_CMP_GE_OQ>(c, _mm256_set1_ps(1.0)));
            let code = _mm256_or_si256(_mm256_and_si256(code, inside), _mm256_and_si256(high, _mm256_set1_epi32(255)));
            _mm256_storeu_si256(out.as_mut_ptr().add(8 * half).cast(), code);
        }
    }
    out
}
