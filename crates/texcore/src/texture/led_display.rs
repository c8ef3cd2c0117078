//! An LED seven-segment display showing a decimal number, like a watch or a
//! calculator, with a time-driven countdown: an animated countdown without
//! hundreds of image maps. The display lies in the XY plane, centred on the
//! origin, reading along +X.

use glam::{Vec2, Vec3};

use super::{Shader, Texture, texture_info};
use crate::handle::{Float, Int, Rgb};
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const BACKGROUND: Rgb = Rgb::new("background");
const COUNTDOWN: Float = Float::new("countdown");
const DECIMALS: Int = Int::new("decimals");
const DIGIT_HEIGHT: Float = Float::new("digit_height");
const DIGITS: Int = Int::new("digits");
const GLOW: Float = Float::new("glow");
const LIT_COLOR: Rgb = Rgb::new("lit_color");
const UNLIT_COLOR: Rgb = Rgb::new("unlit_color");
const VALUE: Float = Float::new("value");

pub(crate) struct LedDisplay {
    specs: Vec<ParamSpec>,
}

/// Segment bits a..g (bit 0 = a, the top; then clockwise b, c, d, e, f; g
/// the middle), the standard seven-segment encoding.
const SEGMENTS_OF_DIGIT: [u8; 10] = [0x3f, 0x06, 0x5b, 0x4f, 0x66, 0x6d, 0x7d, 0x07, 0x7f, 0x6f];
/// The minus sign: the middle segment alone.
const MINUS: u8 = 0x40;
/// "E", shown first when the number needs more positions than there are.
const OVERFLOW: u8 = 0x79;
/// What the positions after the overflow "E" show: the bottom segment, so
/// the display reads "E___" and never passes for a number.
const OVERFLOW_REST: u8 = 0x08;

/// Which segments (bit 0 = a … bit 6 = g) are lit for digit `d` (0–9).
#[cfg(test)]
fn segments_of_digit(d: u8) -> u8 {
    SEGMENTS_OF_DIGIT[usize::from(d.min(9))]
}

/// Digit cell: 0.6 wide, 1 tall, in units of the digit height.
const CELL_WIDTH: f32 = 0.6;
/// Distance from one digit's origin to the next.
const PITCH: f32 = 0.8;
/// Segment thickness.
const THICKNESS: f32 = 0.1;

/// Segment a..g as line pieces (start, end) in digit units.
const SEGMENTS: [(Vec2, Vec2); 7] = [
    (Vec2::new(0.1, 0.95), Vec2::new(0.5, 0.95)),  // a top
    (Vec2::new(0.55, 0.55), Vec2::new(0.55, 0.9)), // b upper right
    (Vec2::new(0.55, 0.1), Vec2::new(0.55, 0.45)), // c lower right
    (Vec2::new(0.1, 0.05), Vec2::new(0.5, 0.05)),  // d bottom
    (Vec2::new(0.05, 0.1), Vec2::new(0.05, 0.45)), // e lower left
    (Vec2::new(0.05, 0.55), Vec2::new(0.05, 0.9)), // f upper left
    (Vec2::new(0.1, 0.5), Vec2::new(0.5, 0.5)),    // g middle
];

/// Centre of segment `k` in digit units.
#[cfg(test)]
fn segment_centre(k: usize) -> Vec2 {
    (SEGMENTS[k].0 + SEGMENTS[k].1) * 0.5
}

fn segment_distance(p: Vec2, (a, b): (Vec2, Vec2)) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    (a + ab * t - p).length()
}

impl LedDisplay {
    pub(crate) fn new() -> Self {
        Self {
            specs: vec![
                VALUE.spec("Value shown", "The number shown (at time 0)", 1234.0, (-999.0, 9999.0)),
                DIGITS.spec("Digits", "How many digit positions", 4, (1, 8)).limited(1.0, 16.0),
                DECIMALS.spec("Decimals", "Digits after the decimal point", 0, (0, 3)).limited(0.0, 15.0),
                COUNTDOWN.spec("Countdown rate", "Units the number falls per second, toward 0 where it stops: it shows each whole step of its last decimal place once that step has fully elapsed", 0.0, (0.0, 10.0), ),
                DIGIT_HEIGHT.spec("Digit height", "Height of one digit", 0.5, (0.05, 2.0))
                    .with_unit("world units"),
                LIT_COLOR.spec("Lit color", "Color of lit segments", Vec3::new(1.0, 0.15, 0.05)),
                UNLIT_COLOR.spec("Unlit color", "Color of dark segments", Vec3::new(0.06, 0.02, 0.02)),
                BACKGROUND.spec("Background", "Color of the display face", Vec3::new(0.01, 0.01, 0.01)),
                GLOW.spec("Glow", "Emission of lit segments", 2.0, (0.0, 8.0)),
            ],
        }
    }
}

struct Prepared {
    value: f32,
    digits: usize,
    decimals: usize,
    countdown: f32,
    height: f32,
    lit: Vec3,
    unlit: Vec3,
    background: Vec3,
    glow: f32,
}

impl Texture for LedDisplay {
    texture_info!("led_display", "LED display", "A seven-segment display of a decimal number, with a countdown");

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        Box::new(Prepared {
            value: params.read(s, VALUE),
            digits: params.read(s, DIGITS).clamp(1, 12) as usize,
            decimals: params.read(s, DECIMALS).clamp(0, 6) as usize,
            countdown: params.read(s, COUNTDOWN).max(0.0),
            height: params.read(s, DIGIT_HEIGHT).abs().max(1e-4),
            lit: params.read(s, LIT_COLOR),
            unlit: params.read(s, UNLIT_COLOR),
            background: params.read(s, BACKGROUND),
            glow: params.read(s, GLOW),
        })
    }

    fn animated(&self) -> bool {
        true
    }
}

impl Prepared {
    /// The number shown at `time`, as its magnitude in units of the last
    /// decimal place and whether it is negative: the value rounded to the
    /// shown decimals, then counted toward 0 in whole units, each shown
    /// once it has fully elapsed (a countdown from 9 at one a second shows
    /// 9 for the whole first second), stopping at 0.
    fn shown_at(&self, time: f32) -> (u64, bool) {
        let unit = 10f64.powi(self.decimals as i32);
        // Beyond 1e18 every display overflows anyway.
        let start = (f64::from(self.value.abs()) * unit).round().min(1e18);
        let steps = (f64::from(self.countdown) * f64::from(time.max(0.0)) * unit).floor();
        let magnitude = if steps.is_finite() { (start - steps).max(0.0) } else { 0.0 } as u64;
        (magnitude, self.value < 0.0 && magnitude > 0)
    }

    /// Segment masks per position (left to right) and the position carrying
    /// the decimal point, for a number of `magnitude` units of the last
    /// decimal place. A number needing more positions than the display has
    /// (its sign included) shows the overflow sign instead of losing
    /// digits or its minus.
    fn masks(&self, magnitude: u64, negative: bool) -> (Vec<u8>, Option<usize>) {
        let point = (self.decimals > 0 && self.decimals < self.digits).then(|| self.digits - 1 - self.decimals);
        // Digits down from the first significant one, and at least the
        // units digit and the decimals.
        let significant = magnitude.checked_ilog10().map_or(1, |l| l as usize + 1);
        let needed = significant.max(self.decimals + 1) + usize::from(negative);
        let mut masks = vec![0u8; self.digits];
        if needed > self.digits {
            masks.fill(OVERFLOW_REST);
            masks[0] = OVERFLOW;
            return (masks, None);
        }
        let mut rest = magnitude;
        for slot in masks.iter_mut().rev().take(needed - usize::from(negative)) {
            *slot = SEGMENTS_OF_DIGIT[(rest % 10) as usize];
            rest /= 10;
        }
        if negative {
            masks[self.digits - needed] = MINUS;
        }
        (masks, point)
    }
}

impl Shader for Prepared {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        let total = self.digits as f32 * PITCH;
        // Display coordinates in digit units, origin at the lower left.
        let q = Vec2::new(ctx.p.x / self.height + total * 0.5, ctx.p.y / self.height + 0.5);
        s.color = self.background;
        s.emission = Vec3::ZERO;
        if q.y < -0.1 || q.y > 1.1 || q.x < 0.0 || q.x >= total {
            return;
        }
        let index = (q.x / PITCH) as usize;
        let local = Vec2::new(q.x - index as f32 * PITCH - 0.5 * (PITCH - CELL_WIDTH), q.y);
        let (magnitude, negative) = self.shown_at(ctx.time);
        let (masks, point) = self.masks(magnitude, negative);
        let mask = masks[index.min(self.digits - 1)];
        // Soft edge one pixel wide (at least a hundredth of a digit).
        let edge = (ctx.footprint / self.height).max(0.01);
        let mut lit = 0.0f32;
        let mut any = 0.0f32;
        for (k, seg) in SEGMENTS.iter().enumerate() {
            let d = segment_distance(local, *seg) - THICKNESS * 0.5;
            let cover = (0.5 - d / edge).clamp(0.0, 1.0);
            any = any.max(cover);
            if mask >> k & 1 == 1 {
                lit = lit.max(cover);
            }
        }
        if point == Some(index) {
            let d = (local - Vec2::new(CELL_WIDTH + 0.04, 0.05)).length() - THICKNESS * 0.6;
            let cover = (0.5 - d / edge).clamp(0.0, 1.0);
            any = any.max(cover);
            lit = lit.max(cover);
        }
        let segment_color = self.unlit.lerp(self.lit, lit / any.max(1e-6));
        s.color = self.background.lerp(segment_color, any);
        s.emission = self.lit * (self.glow * lit);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::param::ParamValue;
    use crate::texture::tests::params_with;

    /// Shades the centre of segment `k` of the rightmost digit.
    fn lit(shader: &dyn Shader, digits: usize, k: usize, time: f32) -> bool {
        let c = segment_centre(k);
        let total = digits as f32 * PITCH;
        let x = (digits - 1) as f32 * PITCH + 0.5 * (PITCH - CELL_WIDTH) + c.x - total * 0.5;
        let mut ctx = ShadingContext::at(Vec3::new(x * 0.5, (c.y - 0.5) * 0.5, 0.0), Vec3::Z);
        ctx.time = time;
        let mut s = Surface::base(&ctx);
        shader.shade(&ctx, &mut s);
        s.emission.length() > 0.1
    }

    #[test]
    fn each_digit_lights_its_segments() {
        let t = LedDisplay::new();
        for d in 0..10u8 {
            let mut p = ParamSet::defaults(&t.specs);
            p.set("value", ParamValue::Float(f32::from(d)));
            p.set("digits", ParamValue::Int(1));
            let shader = t.prepare(&p);
            for k in 0..7 {
                assert_eq!(
                    lit(shader.as_ref(), 1, k, 0.0),
                    segments_of_digit(d) >> k & 1 == 1,
                    "digit {d} segment {k}"
                );
            }
        }
        // The classic patterns: 8 lights all seven, 1 only b and c.
        assert_eq!(segments_of_digit(8), 0x7f);
        assert_eq!(segments_of_digit(1), 0b0000110);
    }

    /// The masks of `value` on `digits` positions with `decimals`, at `time`
    /// with a countdown of `rate`.
    fn shown(value: f32, digits: i64, decimals: i64, rate: f32, time: f32) -> Vec<u8> {
        let prepared = Prepared {
            value,
            digits: digits as usize,
            decimals: decimals as usize,
            countdown: rate,
            height: 1.0,
            lit: Vec3::ONE,
            unlit: Vec3::ZERO,
            background: Vec3::ZERO,
            glow: 1.0,
        };
        let (magnitude, negative) = prepared.shown_at(time);
        prepared.masks(magnitude, negative).0
    }

    #[test]
    fn numbers_too_long_show_the_overflow_sign_and_the_minus_is_never_dropped() {
        let d = |k: u8| segments_of_digit(k);
        assert_eq!(shown(-123.0, 4, 0, 0.0, 0.0), [MINUS, d(1), d(2), d(3)]);
        assert_eq!(shown(-7.0, 4, 0, 0.0, 0.0), [0, 0, MINUS, d(7)]);
        assert_eq!(shown(12.5, 4, 1, 0.0, 0.0), [0, d(1), d(2), d(5)]);
        assert_eq!(shown(0.5, 3, 2, 0.0, 0.0), [d(0), d(5), d(0)], "the units digit and the decimals always show");
        // Five digits on four positions, or four and a minus: "E___".
        let overflow = [OVERFLOW, OVERFLOW_REST, OVERFLOW_REST, OVERFLOW_REST];
        assert_eq!(shown(12345.0, 4, 0, 0.0, 0.0), overflow);
        assert_eq!(shown(-1234.0, 4, 0, 0.0, 0.0), overflow, "the minus is not dropped to make room");
        assert_eq!(shown(99.96, 3, 1, 0.0, 0.0), [OVERFLOW, OVERFLOW_REST, OVERFLOW_REST], "rounds up to 100.0");
        // A negative countdown runs toward 0 too, and 0 has no minus.
        assert_eq!(shown(-5.0, 2, 0, 1.0, 2.5), [MINUS, d(3)]);
        assert_eq!(shown(-5.0, 2, 0, 1.0, 10.0), [0, d(0)]);
    }

    #[test]
    fn countdown_counts_down_and_stops_at_zero() {
        let t = LedDisplay::new();
        let p = params_with(&t.specs, "value = 9, digits = 1, countdown = 1");
        let shader = t.prepare(&p);
        // Each number stays for its whole second (floor of the elapsed
        // count, not rounding: rounding showed 8 after half a second).
        for (time, digit) in [(0.0, 9u8), (0.6, 9), (0.99, 9), (1.0, 8), (4.0, 5), (8.6, 1), (9.0, 0), (100.0, 0)] {
            for k in 0..7 {
                assert_eq!(lit(shader.as_ref(), 1, k, time), segments_of_digit(digit) >> k & 1 == 1, "t={time}");
            }
        }
    }
}
