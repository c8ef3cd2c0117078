//! Where an image needs more samples than one per pixel: adaptive
//! supersampling (Whitted's, Mitchell's) spends the antialiasing passes
//! only on pixels that differ visibly from a neighbour: silhouettes,
//! joints, sharp veins. Textures already filter themselves by the pixel's
//! footprint (the fractals fade octaves finer than a pixel), so elsewhere
//! extra samples would average values that are nearly equal, at two thirds
//! of a full render's cost.

use glam::Vec3;
use rayon::prelude::*;

/// The difference between neighbours, in square-root (roughly perceptual)
/// units of linear color on any channel, above which a pixel is
/// supersampled: about four steps of an 8-bit sRGB display in the mid
/// tones. Smaller steps do not show as stair-steps.
pub const VISIBLE_STEP: f32 = 4.0 / 255.0;

/// For each pixel of the `width` × `height` image `pixels` (row-major),
/// whether it or one of its four neighbours differs from it by more than
/// [`VISIBLE_STEP`] on some channel (non-finite values always do).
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
        for (x, need) in row.iter_mut().enumerate() {
            let here = perceived[y * width + x];
            let mut near = [None; 4];
            if x > 0 {
                near[0] = Some(perceived[y * width + x - 1]);
            }
            if x + 1 < width {
                near[1] = Some(perceived[y * width + x + 1]);
            }
            if y > 0 {
                near[2] = Some(perceived[(y - 1) * width + x]);
            }
            if y + 1 < height {
                near[3] = Some(perceived[(y + 1) * width + x]);
            }
            *need = near.into_iter().flatten().any(|n| differs(here, n)) || !here.is_finite();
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
}
