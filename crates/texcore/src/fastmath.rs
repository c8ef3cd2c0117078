//! Branch-free `exp`, `ln` and `atan2` for batch loops.
//!
//! The standard library's `exp`, `ln` and `powf` call libm one value at a
//! time, which stops LLVM from vectorizing a loop around them. These are
//! Cephes' single-precision polynomials (as in Julien Pommier's
//! `sse_mathfun`), written with selects instead of branches and plain
//! multiplies and adds (Rust never fuses them), so a loop of them
//! vectorizes and gives the same bits on every instruction set. Relative
//! error is a few units in the last place over the range that matters.

/// e^x, for any x: 0 below −87.3 (where f32 goes subnormal), +∞ above 88.
#[inline(always)]
#[must_use]
pub fn exp(x: f32) -> f32 {
    const LOG2E: f32 = std::f32::consts::LOG2_E;
    // ln 2 split in two, the first exact in few bits, so n·ln 2 is exact.
    const C1: f32 = 0.693_359_4;
    const C2: f32 = -2.121_944_4e-4;
    // f32::max drops NaN (whose result is chosen below), so `n` is a
    // whole number in [−126, 127]: the unchecked conversion is sound and
    // one vector instruction, where `as i32` saturates and LLVM converts
    // lane by lane.
    #[allow(clippy::manual_clamp)] // clamp would pass NaN through
    let clamped = x.max(-87.3).min(88.0);
    let n = (clamped * LOG2E + 0.5).floor();
    let r = clamped - n * C1 - n * C2;
    let mut p = 1.987_569_1e-4;
    p = p * r + 1.398_199_9e-3;
    p = p * r + 8.333_452e-3;
    p = p * r + 4.166_579_6e-2;
    p = p * r + 1.666_666_5e-1;
    p = p * r + 0.5; // Cephes' 5.0000001e-1, which is 0.5 in f32
    let e_r = p * r * r + r + 1.0;
    // SAFETY: `n` is finite and within i32's range (see above).
    let whole: i32 = unsafe { n.to_int_unchecked() };
    let scale = f32::from_bits(((whole + 127) as u32) << 23);
    let y = e_r * scale;
    if x > 88.0 {
        f32::INFINITY
    } else if x < -87.3 {
        0.0
    } else if x.is_nan() {
        x
    } else {
        y
    }
}

/// ln x for x > 0 (normal numbers): −∞ at 0, NaN below 0 or for NaN.
#[inline(always)]
#[must_use]
pub fn ln(x: f32) -> f32 {
    const SQRT_HALF: f32 = std::f32::consts::FRAC_1_SQRT_2;
    // Below the smallest normal the exponent field would lie; those are
    // treated as 0.
    let positive = x.max(f32::MIN_POSITIVE);
    let bits = positive.to_bits();
    // x = m · 2^e with m in [½, 1).
    let mut e = ((bits >> 23) & 0xff) as i32 - 126;
    let m = f32::from_bits((bits & 0x007f_ffff) | 0x3f00_0000);
    // Then into [√½, √2) − 1, so ln is accurate near 1.
    let low = m < SQRT_HALF;
    e -= i32::from(low);
    let z = if low { m + m - 1.0 } else { m - 1.0 };
    let e = e as f32;
    let z2 = z * z;
    let mut p = 7.037_683_6e-2;
    p = p * z - 1.151_461e-1;
    p = p * z + 1.167_699_9e-1;
    p = p * z - 1.242_014_1e-1;
    p = p * z + 1.424_932_3e-1;
    p = p * z - 1.666_805_8e-1;
    p = p * z + 2.000_071_5e-1;
    p = p * z - 2.499_999_4e-1;
    p = p * z + 3.333_333e-1;
    let mut y = z * z2 * p;
    y += e * -2.121_944_4e-4;
    y -= 0.5 * z2;
    let result = z + y + e * 0.693_359_4;
    if x < f32::MIN_POSITIVE {
        if x >= 0.0 { f32::NEG_INFINITY } else { f32::NAN }
    } else if x == f32::INFINITY || x.is_nan() {
        x
    } else {
        result
    }
}

/// x^y for x ≥ 0, as e^(y ln x): 0^y is 0 for y > 0.
#[inline(always)]
#[must_use]
pub fn pow(x: f32, y: f32) -> f32 {
    exp(y * ln(x))
}

/// The angle of (x, y) from the +x axis, in [−π, π], as `f32::atan2`
/// within 5·10⁻⁷ rad (two units in the last place of π), and its signs
/// of zero (atan2(±0, −0) = ±π).
/// Folded into [0, π/4] by min/max, then about π/8 onto [−tan π/8,
/// tan π/8], where Cephes' `atanf` polynomial holds; both sides of every
/// fold are computed and one kept, so a loop of it vectorizes.
///
/// ```
/// use texcore::fastmath::atan2;
/// assert!((atan2(1.0, -1.0) - 0.75 * std::f32::consts::PI).abs() < 1e-6);
/// assert_eq!(atan2(0.0, 0.0), 0.0);
/// ```
#[inline(always)]
#[must_use]
pub fn atan2(y: f32, x: f32) -> f32 {
    use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    const TAN_PI_8: f32 = 0.414_213_57;
    let (ax, ay) = (x.abs(), y.abs());
    let (lo, hi) = (ax.min(ay), ax.max(ay));
    // 0/0 at the origin: the angle is 0 (or π), as atan2's.
    let ratio = if hi > 0.0 { lo / hi } else { 0.0 };
    let folded = ratio > TAN_PI_8;
    let t = if folded { (ratio - 1.0) / (ratio + 1.0) } else { ratio };
    let z = t * t;
    let poly = (((8.053_744_6e-2 * z - 1.387_768_5e-1) * z + 1.997_771_1e-1) * z - 3.333_295e-1) * z * t + t;
    let octant = if folded { FRAC_PI_4 + poly } else { poly };
    let quadrant = if ay > ax { FRAC_PI_2 - octant } else { octant };
    let half = if x.is_sign_negative() { PI - quadrant } else { quadrant };
    half.copysign(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atan2_matches_the_standard_library_all_around() {
        let mut worst = 0.0f32;
        for i in 0..200_000 {
            let a = i as f32 / 200_000.0 * std::f32::consts::TAU;
            for r in [1e-30f32, 0.3, 1.0, 7.0, 1e30] {
                let (y, x) = (r * a.sin(), r * a.cos());
                worst = worst.max((atan2(y, x) - y.atan2(x)).abs());
            }
        }
        assert!(worst < 5e-7, "worst error {worst} rad");
        for (y, x) in [
            (0.0f32, 0.0f32),
            (-0.0, 0.0),
            (0.0, -0.0),
            (-0.0, -0.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (1.0, 0.0),
            (-1.0, 0.0),
        ] {
            assert_eq!(atan2(y, x), y.atan2(x), "atan2({y}, {x})");
        }
        assert_eq!(atan2(f32::INFINITY, 1.0), std::f32::consts::FRAC_PI_2);
    }

    fn relative(a: f32, b: f32) -> f32 {
        if a == b { 0.0 } else { ((a - b) / b).abs() }
    }

    #[test]
    fn exp_and_ln_match_the_standard_library() {
        let mut worst = (0.0f32, 0.0f32);
        for i in 0..=200_000 {
            let x = -87.0 + 175.0 * i as f32 / 200_000.0;
            worst.0 = worst.0.max(relative(exp(x), x.exp()));
            let y = 10f32.powf(-37.0 + 74.0 * i as f32 / 200_000.0);
            // ln near 1 is where relative error hurts pow; compare there
            // by absolute error over |ln| ≥ the f32 spacing at 1.
            worst.1 = worst.1.max((ln(y) - y.ln()).abs() / y.ln().abs().max(1e-6));
        }
        for i in 1..10_000 {
            let y = 1.0 + (i as f32 - 5000.0) * 1e-6;
            assert!((ln(y) - y.ln()).abs() <= 2.0 * f32::EPSILON * y.ln().abs().max(f32::EPSILON), "ln {y}");
        }
        assert!(worst.0 < 4e-7 && worst.1 < 4e-7, "worst relative errors: exp {}, ln {}", worst.0, worst.1);
    }

    #[test]
    fn edges_are_those_of_the_standard_library() {
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(-200.0), 0.0);
        assert_eq!(exp(f32::NEG_INFINITY), 0.0);
        assert_eq!(exp(100.0), f32::INFINITY);
        assert!(exp(f32::NAN).is_nan());
        assert_eq!(ln(1.0), 0.0);
        assert_eq!(ln(0.0), f32::NEG_INFINITY);
        assert!(ln(-1.0).is_nan() && ln(f32::NAN).is_nan());
        assert_eq!(ln(f32::INFINITY), f32::INFINITY);
        assert_eq!(pow(0.0, 3.0), 0.0);
        assert_eq!(pow(1.0, 2048.0), 1.0);
        for (x, y) in [(0.5f32, 30.0f32), (0.99, 2048.0), (0.9, 6.33), (0.3, 1.0)] {
            assert!(relative(pow(x, y), x.powf(y)) < 2e-5, "{x}^{y}: {} vs {}", pow(x, y), x.powf(y));
        }
    }
}
