//! Where an image needs more samples than one per pixel: adaptive
//! supersampling (Whitted's, Mitchell's) spends the antialiasing passes
//! only on pixels that stand visibly off the line through their
//! neighbours: silhouettes, joints, sharp veins, speckle. Textures already
//! filter themselves by the pixel's footprint (the fractals fade octaves
//! finer than a pixel), so elsewhere extra samples would average values
//! that are nearly equal, at two thirds of a full render's cost. A smooth
//! gradient, however steep (a gas giant's bands, a lit sphere's falloff),
//! is linear across a pixel, and there the average over the pixel is the
//! centre's value: a test for a visible step to any neighbour would spend
//! nearly two thirds of the gas giant's antialiasing samples there.

use glam::Vec3;
use rayon::prelude::*;

/// The difference between neighbours, in square-root (roughly perceptual)
/// units of linear color on any channel, above which a pixel is
/// supersampled: about four steps of an 8-bit sRGB display in the mid
/// tones. Smaller steps do not show as stair-steps.
pub const VISIBLE_STEP: f32 = 4.0 / 255.0;

/// For each pixel of the `width` × `height` image `pixels` (row-major),
/// whether it differs by more than [`VISIBLE_STEP`], on some channel, from
/// the mean of its two neighbours along a row or a column (from its one
/// neighbour at the image's border). Non-finite values always do.
///
/// ```
/// use texcore::glam::Vec3;
/// use texcore::render::needs_more_samples;
/// // A 4 × 1 image with one edge between pixels 1 and 2.
/// let pixels = [Vec3::ZERO, Vec3::ZERO, Vec3::ONE, Vec3::ONE];
/// assert_eq!(needs_more_samples(&pixels, 4, 1), [false, true, true, false]);
/// ```
///
/// # Panics
/// When `pixels` does not hold `width × height` values.
#[must_use]
pub fn needs_more_samples(pixels: &[Vec3], width: usize, height: usize) -> Vec<bool> {
    assert_eq!(pixels.len(), width * height, "pixels for a {width} × {height} image");
    let perceived: Vec<Vec3> = pixels.par_iter().map(|&c| sqrt_units(c)).collect();
    let mut needs = vec![false; pixels.len()];
    needs.par_chunks_mut(width.max(1)).enumerate().for_each(|(y, row)| {
        let at = |x: usize, y: usize| perceived[y * width + x];
        for (x, need) in row.iter_mut().enumerate() {
            let here = at(x, y);
            let left = (x > 0).then(|| at(x - 1, y));
            let right = (x + 1 < width).then(|| at(x + 1, y));
            let up = (y > 0).then(|| at(x, y - 1));
            let down = (y + 1 < height).then(|| at(x, y + 1));
            *need = bends(here, left, right) || bends(here, up, down) || !here.is_finite();
        }
    });
    needs
}

/// Whether the linear colors `a` and `b` differ by more than
/// [`VISIBLE_STEP`] on some channel, in the square-root units
/// [`needs_more_samples`] compares (non-finite values always do).
///
/// ```
/// use texcore::glam::Vec3;
/// use texcore::render::visibly_differ;
/// assert!(!visibly_differ(Vec3::splat(0.25), Vec3::splat(0.2505)));
/// assert!(visibly_differ(Vec3::splat(0.25), Vec3::new(0.25, 0.3, 0.25)));
/// ```
#[must_use]
pub fn visibly_differ(a: Vec3, b: Vec3) -> bool {
    differs(sqrt_units(a), sqrt_units(b))
}

/// A linear color in square-root units: roughly perceptual, cheap.
fn sqrt_units(c: Vec3) -> Vec3 {
    c.max(Vec3::ZERO).to_array().map(f32::sqrt).into()
}

/// Whether `here` stands visibly off the line through its two neighbours
/// along one axis (or, at the image's border, off its one neighbour).
/// Where the image is locally linear, a pixel's average over its area is
/// its centre's value, so more samples would change nothing.
fn bends(here: Vec3, before: Option<Vec3>, after: Option<Vec3>) -> bool {
    match (before, after) {
        (Some(a), Some(b)) => differs(here, (a + b) * 0.5),
        (Some(n), None) | (None, Some(n)) => differs(here, n),
        (None, None) => false,
    }
}

/// Whether two colors in square-root units differ by a visible step.
fn differs(a: Vec3, b: Vec3) -> bool {
    let d = (a - b).abs().max_element();
    // NaN compares false: treat it as different.
    d > VISIBLE_STEP || d.is_nan()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_pixels_beside_a_visible_step_need_more_samples() {
        // A smooth ramp of steps below the threshold, then a hard edge.
        let (w, h) = (8, 3);
        let step = VISIBLE_STEP * 0.5;
        let value = |x: usize| if x < 6 { (0.3 + step * x as f32).powi(2) } else { 1.0 };
        let pixels: Vec<Vec3> = (0..w * h).map(|i| Vec3::splat(value(i % w))).collect();
        let needs = needs_more_samples(&pixels, w, h);
        for y in 0..h {
            let row: Vec<bool> = needs[y * w..(y + 1) * w].to_vec();
            assert_eq!(row, [false, false, false, false, false, true, true, false], "row {y}");
        }
        // One channel is enough, and a NaN pixel and its neighbours are marked.
        let mut colored = vec![Vec3::splat(0.25); 9];
        colored[4] = Vec3::new(0.25, 0.25, 0.5);
        assert_eq!(needs_more_samples(&colored, 3, 3), [false, true, false, true, true, true, false, true, false]);
        colored[4] = Vec3::splat(f32::NAN);
        assert_eq!(needs_more_samples(&colored, 3, 3), [false, true, false, true, true, true, false, true, false]);
    }

    #[test]
    fn a_steep_but_straight_gradient_needs_no_more_samples_but_its_bend_does() {
        // Steps of three visible steps a pixel, in the square-root units the
        // test compares, up to x = 5, then flat: only the bend and the
        // image's borders (one neighbour) are marked.
        let (w, h) = (9, 2);
        let level = |x: usize| 0.1 + 3.0 * VISIBLE_STEP * x.min(5) as f32;
        let pixels: Vec<Vec3> = (0..w * h).map(|i| Vec3::splat(level(i % w).powi(2))).collect();
        let needs = needs_more_samples(&pixels, w, h);
        for y in 0..h {
            let row: Vec<bool> = needs[y * w..(y + 1) * w].to_vec();
            assert_eq!(row, [true, false, false, false, false, true, false, false, false], "row {y}");
        }
    }
}
