//! Color spaces: linear RGB (texcore's working space), sRGB encoding, Oklab
//! (perceptual, for splines and evolution) and HSV (for hue rotation).

use glam::Vec3;

#[cfg(target_arch = "x86_64")]
mod srgb8_x86;

/// sRGB transfer function: linear [0, 1] to encoded [0, 1].
#[must_use]
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 { 12.92 * c.max(0.0) } else { 1.055 * c.min(1.0).powf(1.0 / 2.4) - 0.055 }
}

/// The 8-bit sRGB code of linear `c`: `linear_to_srgb(c)` scaled to 255
/// and rounded, found among the 255 linear values where the code steps up
/// (instead of a `powf`, which made converting a 1024² preview pass cost
/// more than rendering it). The float's exponent and top 8 mantissa bits
/// pick one of [`SRGB8_BUCKETS`] buckets, each narrow enough to hold at
/// most one step: the code at the bucket's start plus one compare with
/// that step gives the code, exactly, with no branch a color can mispredict.
///
/// ```
/// use texcore::color::{linear_to_srgb, linear_to_srgb8};
/// assert_eq!(linear_to_srgb8(0.5), (linear_to_srgb(0.5) * 255.0 + 0.5) as u8);
/// assert_eq!((linear_to_srgb8(-1.0), linear_to_srgb8(2.0), linear_to_srgb8(f32::NAN)), (0, 255, 0));
/// ```
#[inline]
#[must_use]
pub fn linear_to_srgb8(c: f32) -> u8 {
    srgb8_code(c, srgb8_tables()) as u8
}

/// The 8-bit sRGB codes of many linear values at once: `out[i]` receives
/// [`linear_to_srgb8`]`(values[i])`, the same codes, converted with the
/// vector instructions the processor has (the table lookups become
/// gathers). Converting a 1024² preview image one value at a time cost
/// more than relighting it.
///
/// ```
/// use texcore::color::{linear_to_srgb8, linear_to_srgb8_slice};
/// let values = [0.0, 0.2, 0.5, 1.0, -1.0, f32::NAN];
/// let mut codes = [0u8; 6];
/// linear_to_srgb8_slice(&values, &mut codes);
/// assert_eq!(codes, values.map(linear_to_srgb8));
/// ```
///
/// # Panics
/// When `out` is shorter than `values`.
pub fn linear_to_srgb8_slice(values: &[f32], out: &mut [u8]) {
    assert!(out.len() >= values.len(), "{} codes for {} values", out.len(), values.len());
    srgb8_lanes(values, &mut out[..values.len()], srgb8_tables());
}

crate::simd::multiversion! {
    fn srgb8_lanes<>(values: &[f32], out: &mut [u8], tables: &Srgb8Tables) {
        let mut values = values.chunks_exact(16);
        let mut outs = out.chunks_exact_mut(16);
        for (v, o) in (&mut values).zip(&mut outs) {
            let lanes: &[f32; 16] = v.try_into().unwrap_or(&[0.0; 16]);
            for (o, code) in o.iter_mut().zip(srgb8_codes(lanes, tables)) {
                *o = code as u8;
            }
        }
        // The last short chunk, padded.
        let mut lanes = [0.0f32; 16];
        lanes[..values.remainder().len()].copy_from_slice(values.remainder());
        for (o, code) in outs.into_remainder().iter_mut().zip(srgb8_codes(&lanes, tables)) {
            *o = code as u8;
        }
    }
}

/// The codes of 16 values ([`srgb8_code`] of each), with vector gathers
/// where the processor has them.
#[inline(always)]
pub(crate) fn srgb8_codes(values: &[f32; 16], tables: &Srgb8Tables) -> [u32; 16] {
    #[cfg(target_arch = "x86_64")]
    match crate::simd::current_level() {
        // SAFETY: current_level never exceeds what the processor has.
        crate::simd::SimdLevel::Avx512 => return unsafe { srgb8_x86::srgb8_codes_avx512(values, tables) },
        // SAFETY: as above.
        crate::simd::SimdLevel::Avx2 => return unsafe { srgb8_x86::srgb8_codes_avx2(values, tables) },
        crate::simd::SimdLevel::Scalar => {}
    }
    values.map(|c| srgb8_code(c, tables))
}

/// The code of `c` from the bucket tables, branch-free (see
/// [`linear_to_srgb8`]).
#[inline(always)]
pub(crate) fn srgb8_code(c: f32, table: &Srgb8Tables) -> u32 {
    // NaN, negatives and everything below the first step (at 1.5e-4) are
    // 0; 1 and above are 255.
    let inside = (SRGB8_FIRST_BUCKET..1.0).contains(&c);
    let b = if inside { (c.to_bits() >> 15).wrapping_sub(SRGB8_FIRST_BUCKET.to_bits() >> 15) } else { 0 };
    // Inside, b is below SRGB8_BUCKETS already; the min lets the compiler
    // drop the bounds check, so the lookups vectorize.
    let b = (b as usize).min(SRGB8_BUCKETS - 1);
    let entry = table[b];
    let code = (entry & 0xff) + u32::from(c.to_bits() & SRGB8_OFFSET_MASK >= entry >> 8);
    if inside {
        code
    } else if c >= 1.0 {
        255
    } else {
        0
    }
}

/// Where the first bucket starts (2^−13, below the first step at
/// 0.5/255/12.92 ≈ 1.5e-4).
const SRGB8_FIRST_BUCKET: f32 = 1.0 / 8192.0;

/// Buckets between 2^−13 (below the first code step) and 1: 13 binades of 256.
pub const SRGB8_BUCKETS: usize = 13 * 256;

/// The low bits of a float inside its bucket: every bucket starts at a
/// multiple of 2^15 in the bits.
const SRGB8_OFFSET_MASK: u32 = (1 << 15) - 1;

/// For each bucket, one 32-bit entry (the width a vector gather loads, so
/// one gather finds a code): the code at its start (the steps at or below
/// it) in the low 8 bits, and above them where the one step inside the
/// bucket lies, as its bits' offset from the bucket's start (2^15, past
/// every offset, when the bucket holds no step). A value steps up when
/// its own offset reaches the step's.
pub(crate) type Srgb8Tables = [u32; SRGB8_BUCKETS];

pub(crate) fn srgb8_tables() -> &'static Srgb8Tables {
    static TABLES: std::sync::OnceLock<Srgb8Tables> = std::sync::OnceLock::new();
    TABLES.get_or_init(|| {
        let steps: Vec<f32> = (0..255).map(|k| srgb_to_linear((k as f32 + 0.5) / 255.0)).collect();
        let start = |b: usize| f32::from_bits(SRGB8_FIRST_BUCKET.to_bits() + ((b as u32) << 15));
        std::array::from_fn(|b| {
            let code = steps.partition_point(|&s| s <= start(b));
            let offset = steps
                .get(code)
                .filter(|&&s| s < start(b + 1))
                .map_or(SRGB8_OFFSET_MASK + 1, |s| s.to_bits() - start(b).to_bits());
            code as u32 | offset << 8
        })
    })
}

/// Inverse sRGB transfer function: encoded [0, 1] to linear [0, 1].
#[must_use]
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.040_45 { c.max(0.0) / 12.92 } else { ((c.min(1.0) + 0.055) / 1.055).powf(2.4) }
}

/// Linear RGB to Oklab (L, a, b), after Björn Ottosson (2020).
#[must_use]
pub fn linear_to_oklab(rgb: Vec3) -> Vec3 {
    let l = 0.412_221_46 * rgb.x + 0.536_332_55 * rgb.y + 0.051_445_995 * rgb.z;
    let m = 0.211_903_5 * rgb.x + 0.680_699_5 * rgb.y + 0.107_396_96 * rgb.z;
    let s = 0.088_302_46 * rgb.x + 0.281_718_85 * rgb.y + 0.629_978_7 * rgb.z;
    let (l, m, s) = (l.cbrt(), m.cbrt(), s.cbrt());
    Vec3::new(
        0.210_454_26 * l + 0.793_617_8 * m - 0.004_072_047 * s,
        1.977_998_5 * l - 2.428_592_2 * m + 0.450_593_7 * s,
        0.025_904_037 * l + 0.782_771_77 * m - 0.808_675_77 * s,
    )
}

/// Oklab (L, a, b) to linear RGB.
#[must_use]
pub fn oklab_to_linear(lab: Vec3) -> Vec3 {
    let l = lab.x + 0.396_337_78 * lab.y + 0.215_803_76 * lab.z;
    let m = lab.x - 0.105_561_346 * lab.y - 0.063_854_17 * lab.z;
    let s = lab.x - 0.089_484_18 * lab.y - 1.291_485_5 * lab.z;
    let (l, m, s) = (l * l * l, m * m * m, s * s * s);
    Vec3::new(
        4.076_741_7 * l - 3.307_711_6 * m + 0.230_969_94 * s,
        -1.268_438 * l + 2.609_757_4 * m - 0.341_319_38 * s,
        -0.004_196_086_3 * l - 0.703_418_6 * m + 1.707_614_7 * s,
    )
}

/// RGB to HSV: hue in turns [0, 1), saturation and value in [0, 1] for
/// colors in [0, 1].
#[must_use]
pub fn rgb_to_hsv(rgb: Vec3) -> Vec3 {
    let max = rgb.max_element();
    let min = rgb.min_element();
    let delta = max - min;
    let hue = if delta <= 0.0 {
        0.0
    } else if max == rgb.x {
        ((rgb.y - rgb.z) / delta).rem_euclid(6.0) / 6.0
    } else if max == rgb.y {
        ((rgb.z - rgb.x) / delta + 2.0) / 6.0
    } else {
        ((rgb.x - rgb.y) / delta + 4.0) / 6.0
    };
    let saturation = if max > 0.0 { delta / max } else { 0.0 };
    Vec3::new(hue.rem_euclid(1.0), saturation, max)
}

/// HSV (hue in turns) to RGB.
#[must_use]
pub fn hsv_to_rgb(hsv: Vec3) -> Vec3 {
    let (h, s, v) = (hsv.x.rem_euclid(1.0) * 6.0, hsv.y, hsv.z);
    let c = v * s;
    let x = c * (1.0 - ((h % 2.0) - 1.0).abs());
    let m = v - c;
    let (r, g, b) = match h as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    Vec3::new(r + m, g + m, b + m)
}

#[cfg(test)]
mod tests {
    #[test]
    fn srgb8_codes_equal_rounding_the_curve() {
        let mut mismatches = 0;
        for i in 0..=200_000 {
            let c = i as f32 / 200_000.0;
            let exact = linear_to_srgb(c) * 255.0 + 0.5;
            if linear_to_srgb8(c) != exact as u8 {
                // Only where the curve sits on a rounding edge.
                assert!((exact - exact.round()).abs() < 1e-3, "{c}: {} vs {exact}", linear_to_srgb8(c));
                mismatches += 1;
            }
        }
        assert!(mismatches < 20, "{mismatches}");
    }

    use super::*;

    #[test]
    fn srgb8_codes_equal_the_search_among_the_steps() {
        let steps: [f32; 255] = std::array::from_fn(|k| srgb_to_linear((k as f32 + 0.5) / 255.0));
        let reference = |c: f32| steps.partition_point(|&step| step <= c) as u8;
        let mut values: Vec<f32> = (0..=200_000).map(|i| i as f32 / 200_000.0).collect();
        // Every step itself and its neighbouring floats, the edges, non-finite.
        for &s in &steps {
            values.extend([s, f32::from_bits(s.to_bits() - 1), f32::from_bits(s.to_bits() + 1)]);
        }
        values.extend([-0.0, -1.0, 1.0, 1.5, f32::MIN_POSITIVE, f32::INFINITY, f32::NEG_INFINITY, f32::NAN]);
        for &c in &values {
            assert_eq!(linear_to_srgb8(c), reference(c), "{c:e}");
        }
        // Many at once, with vector gathers: the same codes at every SIMD
        // level, a last short chunk included.
        let one_by_one: Vec<u8> = values.iter().map(|&c| reference(c)).collect();
        for level in crate::simd::available_levels() {
            let mut codes = vec![0u8; values.len()];
            crate::simd::with_forced_level(level, || linear_to_srgb8_slice(&values, &mut codes));
            assert!(!values.len().is_multiple_of(16), "the test covers a short chunk");
            for (i, (a, b)) in codes.iter().zip(&one_by_one).enumerate() {
                assert_eq!(a, b, "{level:?}: {:e}", values[i]);
            }
        }
        // No bucket holds two steps, so one compare finishes every code.
        let start = |b: usize| f32::from_bits(SRGB8_FIRST_BUCKET.to_bits() + ((b as u32) << 15));
        assert_eq!(start(SRGB8_BUCKETS), 1.0, "the buckets end at 1");
        for b in 0..SRGB8_BUCKETS {
            let held = steps.iter().filter(|&&s| s > start(b) && s < start(b + 1)).count();
            assert!(held <= 1, "bucket {b} holds {held} steps");
        }
        assert!(steps[0] > SRGB8_FIRST_BUCKET, "below the first bucket every code is 0");
    }

    #[test]
    fn srgb8_codes_many_at_once_equal_the_steps_all_over_0_to_1() {
        let steps: [f32; 255] = std::array::from_fn(|k| srgb_to_linear((k as f32 + 0.5) / 255.0));
        let reference = |c: f32| steps.partition_point(|&step| step <= c) as u8;
        // Every 61st float from 0 to 1 (17 million), and the 400 floats
        // around every step, where the codes change.
        let mut values: Vec<f32> = (0..1.0f32.to_bits()).step_by(61).map(f32::from_bits).collect();
        for &s in &steps {
            values.extend((s.to_bits() - 200..s.to_bits() + 200).map(f32::from_bits));
        }
        for level in crate::simd::available_levels() {
            let mut codes = vec![0u8; values.len()];
            crate::simd::with_forced_level(level, || linear_to_srgb8_slice(&values, &mut codes));
            for (&c, &code) in values.iter().zip(&codes) {
                assert_eq!(code, reference(c), "{level:?}: {c:e}");
            }
        }
    }

    #[test]
    fn srgb_round_trip_and_knots() {
        for i in 0..=100 {
            let c = i as f32 / 100.0;
            assert!((srgb_to_linear(linear_to_srgb(c)) - c).abs() < 1e-5);
        }
        assert_eq!(linear_to_srgb(0.0), 0.0);
        assert!((linear_to_srgb(1.0) - 1.0).abs() < 1e-6);
        assert!((srgb_to_linear(0.5) - 0.214_041).abs() < 1e-5);
    }

    /// `back(there(c))` is `c` within `tolerance` for 1000 random colors.
    fn assert_round_trips(seed: u64, there: fn(Vec3) -> Vec3, back: fn(Vec3) -> Vec3, tolerance: f32) {
        let mut rng = crate::hash::SplitMix64::new(seed);
        for _ in 0..1000 {
            let c = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
            let returned = back(there(c));
            assert!((returned - c).abs().max_element() < tolerance, "{c} -> {returned}");
        }
    }

    #[test]
    fn oklab_round_trip_and_reference_values() {
        assert_round_trips(3, linear_to_oklab, oklab_to_linear, 1e-4);
        // White is L = 1, a = b = 0; Ottosson's reference for pure red.
        let white = linear_to_oklab(Vec3::ONE);
        assert!((white - Vec3::X).abs().max_element() < 1e-3, "{white}");
        let red = linear_to_oklab(Vec3::X);
        assert!((red - Vec3::new(0.628, 0.2249, 0.1258)).abs().max_element() < 2e-3, "{red}");
    }

    #[test]
    fn hsv_round_trip() {
        assert_round_trips(4, rgb_to_hsv, hsv_to_rgb, 1e-5);
        assert!((rgb_to_hsv(Vec3::new(0.0, 1.0, 0.0)).x - 1.0 / 3.0).abs() < 1e-6);
    }
}
