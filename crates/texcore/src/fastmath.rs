//! Branch-free `exp`, `ln`, `exp2`, `log2`, `pow` and `atan2` for batch loops.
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
    // whole number in [−126, 127].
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
    exponential_edges(x, (-87.3, 88.0), times_power_of_two(e_r, n))
}

/// `value` · 2^n, for a whole number `n` in [−126, 127].
#[inline(always)]
fn times_power_of_two(value: f32, n: f32) -> f32 {
    // SAFETY: the callers' `n` is finite and within i32's range: the
    // unchecked conversion is sound and one vector instruction, where
    // `as i32` saturates and LLVM converts lane by lane.
    let whole: i32 = unsafe { n.to_int_unchecked() };
    value * f32::from_bits(((whole + 127) as u32) << 23)
}

/// What an exponential gives at `x`: 0 below `range`, +∞ above it, NaN
/// for NaN, and `inside` within it.
#[inline(always)]
fn exponential_edges(x: f32, range: (f32, f32), inside: f32) -> f32 {
    if x > range.1 {
        f32::INFINITY
    } else if x < range.0 {
        0.0
    } else if x.is_nan() {
        x
    } else {
        inside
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

/// 2^x within 2.5·10⁻⁷ of itself, for x in [−126, 127]: 0 below (where
/// f32 goes subnormal), +∞ above, NaN for NaN. Cheaper than
/// [`exp`]: the exponent needs no splitting by ln 2, and its polynomial
/// is one degree shorter.
#[inline(always)]
#[must_use]
pub fn exp2(x: f32) -> f32 {
    // f32::max drops NaN (whose result is chosen below), so `n` is a
    // whole number in [−126, 127] (see exp).
    #[allow(clippy::manual_clamp)] // clamp would pass NaN through
    let clamped = x.max(-126.0).min(127.0);
    let n = (clamped + 0.5).floor();
    // In [−½, ½], exactly: n is the whole number nearest `clamped`.
    let f = clamped - n;
    // 2^f = 1 + f·P(f), P fitted to the relative error on [−½, ½]
    // (1.9e-7 at most, in f32 arithmetic).
    let mut p = 1.326_472_7e-3;
    p = p * f + 9.671_513e-3;
    p = p * f + 5.550_733_6e-2;
    p = p * f + 2.402_224_2e-1;
    // Fitted, a little below ln 2 (the derivative of 2^f at 0), as the
    // fit trades the error at 0 against the ends.
    #[allow(clippy::approx_constant)]
    let c1 = 6.931_47e-1;
    p = p * f + c1;
    let two_f = f * p + 1.0;
    exponential_edges(x, (-126.0, 127.0), times_power_of_two(two_f, n))
}

/// log₂ x for x > 0 (normal numbers), within 3·10⁻⁷ of itself, near
/// x = 1 too: −∞ at 0, NaN below 0 or for NaN. Cheaper than [`ln`]: one division buys a series
/// of four terms instead of a polynomial of nine.
#[inline(always)]
#[must_use]
pub fn log2(x: f32) -> f32 {
    use std::f32::consts::{LN_2, SQRT_2};
    // Below the smallest normal the exponent field would lie; those are
    // treated as 0.
    let positive = x.max(f32::MIN_POSITIVE);
    let bits = positive.to_bits();
    // x = m · 2^e with m in [1, 2), then in [√½, √2) so t below is small.
    let e = ((bits >> 23) & 0xff) as i32 - 127;
    let m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    let high = m > SQRT_2;
    let (e, m) = if high { (e + 1, m * 0.5) } else { (e, m) };
    // log₂ m = (2 / ln 2) atanh t, t = (m − 1)/(m + 1) in ±0.1716, and
    // atanh t = t (1 + t²/3 + t⁴/5 + t⁶/7 + …): the terms left out are
    // below 1e-7 of the sum.
    let t = (m - 1.0) / (m + 1.0);
    let u = t * t;
    let series = ((u * (1.0 / 7.0) + 0.2) * u + 1.0 / 3.0) * u + 1.0;
    let result = e as f32 + t * series * (2.0 / LN_2);
    if x < f32::MIN_POSITIVE {
        if x >= 0.0 { f32::NEG_INFINITY } else { f32::NAN }
    } else if x == f32::INFINITY || x.is_nan() {
        x
    } else {
        result
    }
}

/// x^y for x ≥ 0, as 2^(y log₂ x): 0^y is 0 for y > 0. Its relative
/// error grows with |y log₂ x| (about 2e-7 of it, plus 2e-7): ample for
/// a highlight, whose exponent reaches 2048.
///
/// ```
/// use texcore::fastmath::{exp2, log2, pow};
/// assert_eq!((exp2(3.0), log2(8.0)), (8.0, 3.0));
/// assert!((pow(0.9, 30.0) / 0.9f32.powi(30) - 1.0).abs() < 1e-5);
/// ```
#[inline(always)]
#[must_use]
pub fn pow(x: f32, y: f32) -> f32 {
    exp2(y * log2(x))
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
    fn exp2_and_log2_match_their_definitions() {
        let mut worst = (0.0f64, 0.0f64);
        for i in 0..=400_000 {
            let x = -126.0 + 253.0 * i as f32 / 400_000.0;
            let exact = 2f64.powf(f64::from(x));
            worst.0 = worst.0.max((f64::from(exp2(x)) / exact - 1.0).abs());
            let y = 2f32.powf(-126.0 + 253.0 * i as f32 / 400_000.0) * (1.0 + i as f32 % 7.0 / 7.0);
            let exact = f64::from(y).log2();
            if exact != 0.0 {
                worst.1 = worst.1.max((f64::from(log2(y)) / exact - 1.0).abs());
            }
        }
        // Near 1, where the highlight's power lives, log₂ stays accurate
        // relative to itself.
        for i in 1..20_000 {
            let y = 1.0 + (i as f32 - 10_000.0) * 1e-6;
            let exact = f64::from(y).log2();
            if exact != 0.0 {
                worst.1 = worst.1.max((f64::from(log2(y)) / exact - 1.0).abs());
            }
        }
        assert!(worst.0 < 2.5e-7 && worst.1 < 3e-7, "worst relative errors: exp2 {}, log2 {}", worst.0, worst.1);
    }

    #[test]
    fn pow_is_accurate_over_the_highlights_range() {
        // x in (0, 1], the exponents of every roughness: the error bound
        // the doc states, where the result is a number f32 can hold.
        for i in 1..=2_000 {
            let x = i as f32 / 2_000.0;
            for y in [1.0f32, 2.5, 30.0, 200.0, 2048.0] {
                let exact = f64::from(x).powf(f64::from(y));
                if exact < 1e-37 {
                    continue;
                }
                let error = (f64::from(pow(x, y)) / exact - 1.0).abs();
                let bound = 2e-7 * (1.0 + (f64::from(y) * f64::from(x).log2()).abs()) + 2e-7;
                assert!(error < bound, "{x}^{y}: {} vs {exact} ({error} > {bound})", pow(x, y));
            }
        }
    }

    /// One of the functions under test.
    type Unary = fn(f32) -> f32;

    #[test]
    fn edges_are_those_of_the_standard_library() {
        // Each exponential with a point below its range and one above.
        let exponentials: [(&str, Unary, f32, f32); 2] = [("exp", exp, -200.0, 100.0), ("exp2", exp2, -127.0, 128.0)];
        for (name, f, below, above) in exponentials {
            assert_eq!(f(0.0), 1.0, "{name}");
            assert_eq!((f(below), f(f32::NEG_INFINITY)), (0.0, 0.0), "{name}");
            assert_eq!(f(above), f32::INFINITY, "{name}");
            assert!(f(f32::NAN).is_nan(), "{name}");
        }
        let logarithms: [(&str, Unary); 2] = [("ln", ln), ("log2", log2)];
        for (name, f) in logarithms {
            assert_eq!((f(1.0), f(0.0), f(f32::INFINITY)), (0.0, f32::NEG_INFINITY, f32::INFINITY), "{name}");
            assert!(f(-1.0).is_nan() && f(f32::NAN).is_nan(), "{name}");
        }
        assert_eq!(pow(0.0, 3.0), 0.0);
        assert_eq!(pow(1.0, 2048.0), 1.0);
        for (x, y) in [(0.5f32, 30.0f32), (0.99, 2048.0), (0.9, 6.33), (0.3, 1.0)] {
            assert!(relative(pow(x, y), x.powf(y)) < 2e-5, "{x}^{y}: {} vs {}", pow(x, y), x.powf(y));
        }
    }
}
