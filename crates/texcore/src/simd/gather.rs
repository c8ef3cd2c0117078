//! Table lookups of sixteen lanes at once. LLVM does not turn a lane
//! loop's table reads into vector gathers on its own (a loop reading a
//! table stays scalar, all of it), so kernels that read tables ask here:
//! one gather instruction with AVX-512, two with AVX2, sixteen loads
//! otherwise, the same values on every level. A table read by linear
//! interpolation is kept as pairs (both ends of each interval), fetched
//! with half as many gathered elements.

use super::{SimdLevel, current_level};

/// `table[index[k]]` for each of the sixteen lanes, an index past the
/// table's end reading its last entry (and an empty table reading 0), so
/// no index is out of bounds.
#[inline(always)]
#[must_use]
pub(crate) fn gather16(table: &[f32], index: &[u32; 16]) -> [f32; 16] {
    let Some(last) = table.len().checked_sub(1) else {
        return [0.0; 16];
    };
    // The gathers take signed 32-bit indices.
    let last = last.min(i32::MAX as usize) as u32;
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{
            __m256, __m256i, __m512, __m512i, _mm256_i32gather_ps, _mm256_min_epu32, _mm256_set1_epi32,
            _mm512_i32gather_ps, _mm512_min_epu32, _mm512_set1_epi32,
        };
        // The intrinsics are written here rather than in functions of
        // their own: this function is inlined into the kernels, which are
        // compiled for the level, while LLVM kept a function of its own
        // out of line, a call per lookup. Vectors and arrays of the same
        // size are converted by transmuting, so the lanes stay in
        // registers.
        match current_level() {
            // SAFETY: current_level never exceeds what the processor has;
            // every index is clamped to `last`, within the table.
            SimdLevel::Avx512 => unsafe {
                let i =
                    _mm512_min_epu32(std::mem::transmute::<[u32; 16], __m512i>(*index), _mm512_set1_epi32(last as i32));
                return std::mem::transmute::<__m512, [f32; 16]>(_mm512_i32gather_ps::<4>(i, table.as_ptr()));
            },
            // SAFETY: as above, one half of the lanes at a time.
            SimdLevel::Avx2 => unsafe {
                // No closures or array maps: those compile apart from the
                // kernel, without its instruction set.
                let [low, high] = std::mem::transmute::<[u32; 16], [__m256i; 2]>(*index);
                let last = _mm256_set1_epi32(last as i32);
                let low = _mm256_i32gather_ps::<4>(table.as_ptr(), _mm256_min_epu32(low, last));
                let high = _mm256_i32gather_ps::<4>(table.as_ptr(), _mm256_min_epu32(high, last));
                return std::mem::transmute::<[__m256; 2], [f32; 16]>([low, high]);
            },
            SimdLevel::Scalar => {}
        }
    }
    index.map(|i| table[i.min(last) as usize])
}

/// Both entries of `pairs[index[k]]` for each of the sixteen lanes, as
/// (firsts, seconds), an index past the end reading the last pair (and
/// an empty table reading 0): the two ends of a table's interval, for
/// linear interpolation, in one lookup. With AVX-512 that is two gathers
/// of eight 64-bit pairs instead of two of sixteen floats: the gathers
/// load element by element, so half the elements take about half the
/// time.
#[inline(always)]
#[must_use]
pub(crate) fn gather16_pairs(pairs: &[[f32; 2]], index: &[u32; 16]) -> ([f32; 16], [f32; 16]) {
    let Some(last) = pairs.len().checked_sub(1) else {
        return ([0.0; 16], [0.0; 16]);
    };
    // The gathers take signed 32-bit indices.
    let last = last.min(i32::MAX as usize) as u32;
    #[cfg(target_arch = "x86_64")]
    if current_level() == SimdLevel::Avx512 {
        use std::arch::x86_64::{
            __m256i, __m512, __m512i, _mm512_castsi512_ps, _mm512_i32gather_epi64, _mm512_min_epu32,
            _mm512_permutex2var_ps, _mm512_set1_epi32, _mm512_setr_epi32,
        };
        // SAFETY: current_level never exceeds what the processor has;
        // every index is clamped to `last`, within the table, and a pair is
        // eight bytes, the gathers' element.
        unsafe {
            let i = _mm512_min_epu32(std::mem::transmute::<[u32; 16], __m512i>(*index), _mm512_set1_epi32(last as i32));
            let [low, high] = std::mem::transmute::<__m512i, [__m256i; 2]>(i);
            let base = pairs.as_ptr().cast();
            // Lanes 0–7 and 8–15, each as sixteen floats: first, second,
            // first, second, …
            let low = _mm512_castsi512_ps(_mm512_i32gather_epi64::<8>(low, base));
            let high = _mm512_castsi512_ps(_mm512_i32gather_epi64::<8>(high, base));
            let evens = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
            let odds = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
            let firsts = _mm512_permutex2var_ps(low, evens, high);
            let seconds = _mm512_permutex2var_ps(low, odds, high);
            return (
                std::mem::transmute::<__m512, [f32; 16]>(firsts),
                std::mem::transmute::<__m512, [f32; 16]>(seconds),
            );
        }
    }
    // Elsewhere, the pairs as one list of floats, each end gathered.
    let clamped = index.map(|i| i.min(last));
    let flat = pairs.as_flattened();
    (gather16(flat, &clamped.map(|i| 2 * i)), gather16(flat, &clamped.map(|i| 2 * i + 1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_level_reads_the_table_and_clamps_past_its_end() {
        let table: Vec<f32> = (0..100).map(|i| i as f32 * 0.5).collect();
        let index: [u32; 16] =
            std::array::from_fn(|k| [0, 1, 7, 98, 99, 100, 5000, u32::MAX][k % 8].saturating_add((k / 8) as u32));
        let expected = index.map(|i| table[(i as usize).min(99)]);
        for level in crate::simd::available_levels() {
            crate::simd::with_forced_level(level, || {
                assert_eq!(gather16(&table, &index), expected, "{level:?}");
                assert_eq!(gather16(&[], &index), [0.0; 16], "{level:?}");
                assert_eq!(gather16(&[4.0], &index), [4.0; 16], "{level:?}");
            });
        }
    }

    #[test]
    fn every_level_reads_both_ends_of_each_pair_and_clamps_past_the_end() {
        let pairs: Vec<[f32; 2]> = (0..100).map(|i| [i as f32, -(i as f32) - 0.5]).collect();
        let index: [u32; 16] =
            std::array::from_fn(|k| [0, 1, 7, 98, 99, 100, 5000, u32::MAX][k % 8].saturating_add((k / 8) as u32));
        let firsts = index.map(|i| pairs[(i as usize).min(99)][0]);
        let seconds = index.map(|i| pairs[(i as usize).min(99)][1]);
        for level in crate::simd::available_levels() {
            crate::simd::with_forced_level(level, || {
                assert_eq!(gather16_pairs(&pairs, &index), (firsts, seconds), "{level:?}");
                assert_eq!(gather16_pairs(&[], &index), ([0.0; 16], [0.0; 16]), "{level:?}");
                assert_eq!(gather16_pairs(&[[4.0, 5.0]], &index), ([4.0; 16], [5.0; 16]), "{level:?}");
            });
        }
    }
}
